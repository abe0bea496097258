/**
 * The room page's composition root: reads the room and name from the URL (/r/<room>?name=<name>),
 * places this user, builds the shared {@link RoomContext} and hands it to the modules that do the
 * work: the connection wiring (room-connection-wiring.js), faces (room-faces.js), voice
 * (room-voice.js), input (room-input.js), the frame loop (room-frame-loop.js) and the test API
 * `window.cyberspace` (room-test-api.js, docs/testing.md).
 * @module web/app/room-app
 */
import { normaliseName, normaliseRoomName } from '../../protocol/wire.js';
import { WorldState } from '../world/world-state.js';
import { wrapAngle } from '../world/movement.js';
import { SceneRenderer } from '../render/scene-renderer.js';
import { createHud } from '../ui/hud.js';
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';
import { openRoomConnection, wireRoomConnection } from './room-connection-wiring.js';
import { loadFaces } from './room-faces.js';
import { startVoice } from './room-voice.js';
import { bindRoomInput } from './room-input.js';
import { startFrameLoop } from './room-frame-loop.js';
import { installTestApi } from './room-test-api.js';
import { loadViewChoices, saveViewChoices } from './view-choices.js';
import { loadLook } from './look-choice.js';
import { createChatPanel } from '../ui/chat-panel.js';
import { startPeople } from './room-people.js';
import { createEmotionBar } from '../ui/emotion-bar.js';
import { keepHudLayout } from '../ui/hud-layout.js';
import { createJoystick } from '../ui/joystick.js';
import { hasTouchScreen } from '../input/controls.js';
import { startRoomCamera } from './room-camera.js';

/**
 * What the room page's modules share; each reads and sets only the fields named for it.
 * @typedef {object} RoomContext
 * @property {string} room
 * @property {string} name this user's name
 * @property {HTMLCanvasElement} canvas
 * @property {SceneRenderer} renderer
 * @property {WorldState} world
 * @property {ReturnType<typeof createHud>} hud
 * @property {'walk'|'fly'} mode the view mode
 * @property {(mode:string) => void} setMode switches the view mode (menu, test API)
 * @property {() => void} refreshPeople redraws the people panel (set by startPeople)
 * @property {import('./room-people.js').RoomPeople} people the people panel, this listener's
 *   volumes, "go to", join and leave notices, Leave (set by startPeople)
 * @property {ReturnType<typeof createEmotionBar>} emotionBar the emotion buttons
 * @property {ReturnType<typeof createJoystick>} joystick the on-screen joystick (shown on a touch
 *   screen, or from the first touch)
 * @property {(name:string) => boolean} chooseEmotionNamed shows and sends an emotion of this
 *   user's set by name, as its key does (set by bindRoomInput)
 * @property {() => void} layoutHud lays the panels out again (web/ui/hud-layout.js)
 * @property {import('../net/room-connection.js').RoomConnection|null} conn set by openRoomConnection
 * @property {(id:number, profileId:string|undefined) => void} loadProfile shows a user's own
 *   face (set by loadFaces)
 * @property {{set:object, standard:object}|null} emotionSet this user's emotion set, once the face
 *   model is loaded (set by loadFaces)
 * @property {import('../voice-chat/voice-session.js').VoiceSession|null} voice once the mouth
 *   model is loaded (set by startVoice)
 * @property {ReturnType<typeof createChatPanel>} chat the chat panel
 * @property {(emoji: string) => boolean} react sends a quick reaction (chat panel, test API)
 * @property {Storage|null} storage localStorage, or null where the page may not use it
 * @property {import('./view-choices.js').ViewChoices} view the view choices kept across reloads
 *   (Walk or Fly Mode, self-view, ambient sound); change a field, then call saveView
 * @property {() => void} saveView keeps `view`
 * @property {ReturnType<typeof import('../ui/audio-settings.js').createAudioSettings>|null} audioSettings
 *   the Audio settings panel (set by startVoice)
 * @property {ReturnType<typeof startRoomCamera>|null} camera camera-driven expression (issue 19;
 *   off until the user turns it on in the camera panel)
 */

/**
 * The room page: joins the room from the URL (/r/<room>?name=<name>), runs the frame loop and
 * exposes `window.cyberspace` for tests (docs/testing.md).
 */
export async function startRoomApp() {
  const params = new URLSearchParams(location.search);
  const raw = (() => { try { return decodeURIComponent(location.pathname.split('/')[2] ?? ''); } catch { return location.pathname.split('/')[2] ?? ''; } })();
  const checked = normaliseRoomName(raw);
  if ('error' in checked || checked.shortened) {
    // A link that leads nowhere goes to the lobby, which explains the name's problem with the
    // fields kept (web/app/lobby.js), instead of a dead end.
    location.replace(`/?room=${encodeURIComponent(raw)}&problem=room`);
    return;
  }
  const { room } = checked;
  if (room !== raw) {
    // The same room under its canonical name (NFC, trimmed): one room, one link.
    location.replace(`/r/${encodeURIComponent(room)}${location.search}`);
    return;
  }
  const name = normaliseName(params.get('name') ?? localStorage.getItem(STORAGE_KEYS.NAME) ?? '');
  if (name === null) {
    location.replace(`/?room=${encodeURIComponent(room)}`);
    return;
  }
  localStorage.setItem(STORAGE_KEYS.NAME, name);
  document.title = `${room} · Cyberspace`;

  const canvas = document.getElementById('view');
  const renderer = new SceneRenderer(canvas, { quality: params.get('quality') ?? 'auto' });
  const world = new WorldState();
  world.self.name = name;
  placeSelf(world.self, params);
  // Web Storage may be unavailable (a sandboxed frame): then nothing is kept.
  const storage = (() => { try { return window.localStorage; } catch { return null; } })();
  // The look chosen in the lobby (a starter look on a first visit), the same after every reload.
  world.self.look = loadLook(storage);

  /** @type {RoomContext} */
  const ctx = {
    room, name, canvas, renderer, world, hud: null, mode: 'walk', setMode, refreshPeople: () => {},
    conn: null, loadProfile: null, emotionSet: null, voice: null, chat: null, react: null,
    people: null, emotionBar: null, joystick: null, chooseEmotionNamed: () => false, layoutHud: () => {},
    storage, view: null, saveView: () => {}, audioSettings: null, camera: null,
  };
  const roomLink = `${location.origin}/r/${encodeURIComponent(room)}`;
  // Walk or Fly Mode and the self-view are kept across reloads (web/app/view-choices.js).
  const view = loadViewChoices(storage);
  ctx.view = view;
  ctx.saveView = () => saveViewChoices(storage, view);
  const onSelfView = (on) => {
    renderer.setSelfView(on);
    view.selfView = on;
    saveViewChoices(storage, view);
    ctx.layoutHud();
  };
  const touch = hasTouchScreen();
  ctx.hud = createHud({ root: document.getElementById('hud'), room, roomLink, onMode: setMode, onSelfView, touch });
  ctx.chat = createChatPanel({
    root: document.getElementById('hud'),
    onSend: (text) => {
      if (!ctx.conn?.sendChat(text)) throw new Error('Not connected to the room just now: the message was not sent. Try again in a moment.');
      world.addChat(world.self.id, text, performance.now());
      ctx.chat.add({ name, text, self: true });
    },
    onReact: (emoji) => react(emoji),
  });
  /** Sends a quick reaction and shows it above this user's balloon; false when not connected. */
  function react(emoji) {
    if (!ctx.conn?.sendReaction(emoji)) return false;
    world.addReaction(world.self.id, emoji, performance.now());
    return true;
  }
  ctx.react = react;
  const hudRoot = document.getElementById('hud');
  startPeople(ctx);
  ctx.emotionBar = createEmotionBar({ root: hudRoot, onChoose: (emotion) => ctx.chooseEmotionNamed(emotion) });
  ctx.joystick = createJoystick({ root: hudRoot, shown: touch });
  ctx.layoutHud = keepHudLayout({
    root: hudRoot,
    menubar: hudRoot.querySelector('.menubar'),
    panel: ctx.people.panel.element,
    below: [document.getElementById('chat'), ctx.emotionBar.element],
    help: document.getElementById('help'),
    joystick: ctx.joystick.element,
    chat: document.getElementById('chat'),
    micNotice: document.getElementById('mic-notice'),
    toasts: document.getElementById('toasts'),
    renderer,
  });
  function setMode(m) {
    ctx.mode = m === 'fly' ? 'fly' : 'walk';
    renderer.setMode(ctx.mode);
    ctx.hud.setMode(ctx.mode);
    view.mode = ctx.mode;
    saveViewChoices(storage, view);
  }

  await openRoomConnection(ctx);
  wireRoomConnection(ctx);
  loadFaces(ctx);
  startVoice(ctx);
  const controls = bindRoomInput(ctx);
  ctx.camera = startRoomCamera(ctx);
  const loop = startFrameLoop(ctx, controls);
  installTestApi(ctx, loop);
  const { mode: savedMode, selfView: savedSelfView } = view;
  setMode(savedMode);
  if (!savedSelfView) ctx.hud.toggleSelfView(false);
  ctx.refreshPeople();
}

/**
 * Everyone starts somewhere on a circle around the fountain, facing it, unless the link says
 * where (?x=&z=&heading=, e.g. "meet me by the tower").
 * @param {{position:number[], heading:number}} self
 * @param {URLSearchParams} params
 */
function placeSelf(self, params) {
  const a = Math.random() * Math.PI * 2;
  self.position = [Math.sin(a) * 6, 0, Math.cos(a) * 6];
  self.heading = wrapAngle(a);
  const at = ['x', 'z', 'heading'].map((k) => Number(params.get(k)));
  if (params.has('x') && params.has('z') && at.slice(0, 2).every(Number.isFinite)) {
    self.position = [at[0], 0, at[1]];
    self.heading = Number.isFinite(at[2]) ? wrapAngle(at[2]) : 0;
  }
}
