/**
 * The room page's input: the controls (movement intents read by the frame loop, Fly Mode orbit,
 * emotion keys sent as this user's expression; on a touch screen the joystick, a finger to look
 * round and a pinch to zoom), the emotion bar's buttons (the same function as the keys:
 * chooseEmotion) and the key C for the self-view.
 * @module web/app/room-input
 */
import { createControls } from '../input/controls.js';
import { EmotionId } from '../../protocol/wire.js';

/** Wire id of the first custom emotion (ids 0-6 are neutral and the six basic emotions). */
const CUSTOM_EMOTION_ID = 7;

/**
 * Binds the keys and pointer of the room page, and the emotion bar's buttons.
 * @param {import('./room-app.js').RoomContext} ctx reads canvas, renderer, world, conn, hud,
 *   emotionBar, joystick, refreshPeople, and (as the user acts) mode and emotionSet
 * @returns {ReturnType<typeof createControls>} the controls, whose intent() the frame loop reads
 */
export function bindRoomInput(ctx) {
  const { canvas, renderer, hud } = ctx;
  window.addEventListener('keydown', (ev) => {
    if (ev.code === 'KeyC' && !ev.repeat && ev.target?.tagName !== 'INPUT' && !ev.ctrlKey && !ev.metaKey) hud.toggleSelfView();
  });
  // A touch screen that did not say so (a laptop's) gets the joystick from its first touch.
  window.addEventListener('pointerdown', (ev) => { if (ev.pointerType === 'touch') ctx.joystick?.show(); });
  ctx.chooseEmotionNamed = (name) => chooseEmotion(ctx, resolveEmotionNamed(name, ctx.emotionSet));
  return createControls({
    surface: canvas,
    mode: () => ctx.mode,
    onOrbit: (dy, dp, z) => renderer.adjustOrbit(dy, dp, z),
    stick: () => ctx.joystick?.vector() ?? { x: 0, y: 0 },
    onEmotion: (standardEmotion, keyCode) => chooseEmotion(ctx, resolveEmotion(standardEmotion, keyCode, ctx.emotionSet)),
  });
}

/**
 * Shows an emotion on this user's avatar and sends it to the room: what an emotion key and an
 * emotion bar button both do.
 * @param {import('./room-app.js').RoomContext} ctx reads world, conn, emotionBar, refreshPeople
 * @param {ReturnType<typeof resolveEmotion>} e
 * @returns {boolean} whether there was an emotion to show
 */
export function chooseEmotion(ctx, e) {
  if (!e) return false;
  ctx.world.setSelfEmotion(e.name, performance.now(), 1, e.aus, e.balloon);
  // A custom emotion travels with its name (EXPRESSION label), so that the others see "wink".
  ctx.conn.sendExpression({ emotion: e.id, intensity: 1, aus: e.aus, balloon: e.balloon, label: e.id === CUSTOM_EMOTION_ID ? e.choice : '' });
  ctx.emotionBar?.setCurrent(e.choice);
  ctx.refreshPeople();
  return true;
}

/**
 * The emotion a key stands for: the user's binding when the AU editor has one, else the standard.
 * AU weights and the balloon reaction are sent only when they differ from the standard definition
 * (redefined or custom), so that the others see exactly this user's expression.
 * @param {string|null} standardEmotion the key's standard emotion (null for F8-F12)
 * @param {string} keyCode
 * @param {{set:object, standard:object}|null} emotionSet this user's set and the standard one
 * @returns {{name:string, choice:string, id:number, aus:Record<string, number>, balloon:object|null}|null}
 */
export function resolveEmotion(standardEmotion, keyCode, emotionSet) {
  const bound = emotionSet && Object.entries(emotionSet.set.emotions).find(([, d]) => d.key === keyCode);
  return emotionToSend(bound?.[0] ?? standardEmotion, bound?.[1], emotionSet);
}

/**
 * The emotion of that name in this user's set (an emotion bar button): as its key would send it.
 * @param {string} name 'neutral', a standard emotion or one of the user's own
 * @param {{set:object, standard:object}|null} emotionSet
 * @returns {ReturnType<typeof resolveEmotion>} null for a name the set does not have
 */
export function resolveEmotionNamed(name, emotionSet) {
  const def = emotionSet?.set.emotions[name];
  if (!def && name !== 'neutral' && !(name in EmotionId)) return null;
  return emotionToSend(name, def, emotionSet);
}

/**
 * What to show and send for the emotion `name` defined by `def` (the user's definition, or none
 * for the standard one). `choice` is the name in the user's set (what the emotion bar marks),
 * `name` the one the room sees (custom emotions are `custom7` on the wire).
 */
function emotionToSend(name, def, emotionSet) {
  if (!name) return null;
  if (name === 'neutral') return { name, choice: name, id: 0, aus: {}, balloon: null };
  const id = EmotionId[name] ?? CUSTOM_EMOTION_ID;
  const standard = emotionSet?.standard.emotions[name];
  const same = def && standard && JSON.stringify(def.aus) === JSON.stringify(standard.aus);
  const sameBalloon = def && standard && JSON.stringify(def.balloon) === JSON.stringify(standard.balloon);
  return {
    name: id === CUSTOM_EMOTION_ID ? `custom${id}` : name,
    choice: name,
    id,
    aus: def && !same ? { ...def.aus } : {},
    balloon: def?.balloon && !sameBalloon ? { ...standard?.balloon, ...def.balloon } : null,
  };
}
