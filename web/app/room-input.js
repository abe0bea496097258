/**
 * The room page's input: the controls (movement intents read by the frame loop, Fly Mode orbit,
 * emotion keys sent as this user's expression) and the key C for the self-view.
 * @module web/app/room-input
 */
import { createControls } from '../input/controls.js';
import { EmotionId } from '../../protocol/wire.js';

/** Wire id of the first custom emotion (ids 0-6 are neutral and the six basic emotions). */
const CUSTOM_EMOTION_ID = 7;

/**
 * Binds the keys and pointer of the room page.
 * @param {import('./room-app.js').RoomContext} ctx reads canvas, renderer, world, conn, hud,
 *   refreshPeople, and (as the user acts) mode and emotionSet
 * @returns {ReturnType<typeof createControls>} the controls, whose intent() the frame loop reads
 */
export function bindRoomInput(ctx) {
  const { canvas, renderer, world, conn, hud } = ctx;
  window.addEventListener('keydown', (ev) => {
    if (ev.code === 'KeyC' && !ev.repeat && ev.target?.tagName !== 'INPUT' && !ev.ctrlKey && !ev.metaKey) hud.toggleSelfView();
  });
  return createControls({
    surface: canvas,
    mode: () => ctx.mode,
    onOrbit: (dy, dp, z) => renderer.adjustOrbit(dy, dp, z),
    onEmotion: (standardEmotion, keyCode) => {
      const e = resolveEmotion(standardEmotion, keyCode, ctx.emotionSet);
      if (!e) return;
      world.setSelfEmotion(e.name, performance.now(), 1, e.aus, e.balloon);
      conn.sendExpression({ emotion: e.id, intensity: 1, aus: e.aus, balloon: e.balloon });
      ctx.refreshPeople();
    },
  });
}

/**
 * The emotion a key stands for: the user's binding when the AU editor has one, else the standard.
 * AU weights and the balloon reaction are sent only when they differ from the standard definition
 * (redefined or custom), so that the others see exactly this user's expression.
 * @param {string|null} standardEmotion the key's standard emotion (null for F8-F12)
 * @param {string} keyCode
 * @param {{set:object, standard:object}|null} emotionSet this user's set and the standard one
 * @returns {{name:string, id:number, aus:Record<string, number>}|null}
 */
export function resolveEmotion(standardEmotion, keyCode, emotionSet) {
  const bound = emotionSet && Object.entries(emotionSet.set.emotions).find(([, d]) => d.key === keyCode);
  const name = bound?.[0] ?? standardEmotion;
  if (!name) return null;
  if (name === 'neutral') return { name, id: 0, aus: {} };
  const id = EmotionId[name] ?? CUSTOM_EMOTION_ID;
  const def = bound?.[1];
  const standard = emotionSet?.standard.emotions[name];
  const same = def && standard && JSON.stringify(def.aus) === JSON.stringify(standard.aus);
  const sameBalloon = def && standard && JSON.stringify(def.balloon) === JSON.stringify(standard.balloon);
  return {
    name: id === CUSTOM_EMOTION_ID ? `custom${id}` : name,
    id,
    aus: def && !same ? { ...def.aus } : {},
    balloon: def?.balloon && !sameBalloon ? { ...standard?.balloon, ...def.balloon } : null,
  };
}
