/**
 * The room page's people: the people panel (web/ui/people-panel.js) filled from the world state,
 * this listener's own volume and "mute for me" for each of the others (the voice session
 * multiplies them into the distance gain; kept by name for the next visit), "go to" (this user's avatar glides next to someone,
 * web/world/go-to.js, driven by the frame loop), the join and leave notices, and Leave.
 * @module web/app/room-people
 */
import { createPeoplePanel } from '../ui/people-panel.js';
import { createToasts } from '../ui/toasts.js';
import { displayLabels, sortPeople } from '../world/people.js';
import { goToAt, planGoTo } from '../world/go-to.js';
import { keepOutside } from '../world/movement.js';
import { AVATAR_RADIUS_M } from '../world/scenery.js';
import { WIDE_MIN_PX } from '../ui/hud-layout.js';
import { listeningPrefs } from './listening-prefs.js';

/** How often the panel's "speaking" marks follow the avatars' speaking glow, ms. */
const SPEAKING_POLL_MS = 200;

/**
 * The people part of the room context.
 * @typedef {object} RoomPeople
 * @property {ReturnType<typeof createPeoplePanel>} panel
 * @property {() => void} refresh redraws the panel (and the avatars' labels) from the world state
 * @property {(peer: {id:number}) => void} joined after a peer was added to the world (PEER_JOINED)
 * @property {(peer: {id:number, name:string}) => void} left before a peer is removed from the world
 * @property {(id:number) => number} userGain this listener's gain for a peer: 0 when muted for me
 * @property {(id:number) => {volume:number, mutedForMe:boolean}} listening
 * @property {() => Map<number, string>} labels everyone's display label by id
 * @property {(id:number) => boolean} goTo starts gliding next to that peer
 * @property {(nowMs:number, intent:import('../world/movement.js').MoveIntent) => ({position:number[], heading:number, moved:boolean}|null)} goToFrame
 *   the frame loop's step while a "go to" runs (null when none does; movement keys cancel it)
 * @property {() => number|null} goingTo the id being gone to, or null
 * @property {() => void} leave closes the connection and goes back to the lobby
 */

/**
 * Sets `ctx.people` and `ctx.refreshPeople`.
 * @param {import('./room-app.js').RoomContext} ctx reads world, renderer, hud, room, and (when
 *   called) conn and voice
 * @returns {RoomPeople}
 */
export function startPeople(ctx) {
  const { world, renderer, hud, room } = ctx;
  const root = document.getElementById('hud');
  /** @type {Map<number, {volume:number, mutedForMe:boolean}>} */
  const prefs = new Map();
  // Kept by name across reloads and visits (web/app/listening-prefs.js).
  const stored = listeningPrefs((() => { try { return window.localStorage; } catch { return null; } })());
  const listening = (id) => prefs.get(id) ?? stored.get(world.peers.get(id)?.name ?? '');
  const setListening = (id, change) => {
    const next = { ...listening(id), ...change };
    prefs.set(id, next);
    const name = world.peers.get(id)?.name;
    if (name) stored.set(name, next);
    refresh();
  };
  const toasts = createToasts({ root });
  const panel = createPeoplePanel({
    root,
    open: window.innerWidth >= WIDE_MIN_PX,
    onVolume: (id, volume) => setListening(id, { volume }),
    onMuteForMe: (id, on) => setListening(id, { mutedForMe: on }),
    onGoTo: (id) => goTo(id),
    onLeave: () => leave(),
    onToggle: () => root.dispatchEvent(new Event('hudlayout')),
  });
  hud.addMenuItem(panel.toggleButton);

  const everyone = () => [world.self, ...world.peers.values()];
  const labels = () => displayLabels(everyone().map((p) => ({ id: p.id, name: p.name })));
  const speaking = (id) => Boolean(renderer.shownPresence(id)?.speakingGlow);

  function refresh() {
    const l = labels();
    const rows = everyone().map((p) => {
      const self = p === world.self;
      const { volume, mutedForMe } = self ? { volume: 1, mutedForMe: false } : listening(p.id);
      // Emotions by name: your own as your set names it, the others' by the label they sent
      // (a custom emotion is customN inside the app).
      const emotion = self ? ctx.emotionBar?.current ?? p.expression.emotion : p.expression.label || p.expression.emotion;
      return { id: p.id, label: l.get(p.id), self, emotion, muted: Boolean(p.muted), speaking: speaking(p.id), volume, mutedForMe };
    });
    panel.setPeople(sortPeople(rows));
    for (const [id, label] of l) renderer.setName(id, label);
  }
  setInterval(() => {
    for (const p of everyone()) panel.setSpeaking(p.id, speaking(p.id));
  }, SPEAKING_POLL_MS);

  /** @type {ReturnType<typeof planGoTo>|null} */
  let plan = null;
  function goTo(id) {
    const target = world.peers.get(id)?.buffer.latestPosition();
    if (!target) return false;
    plan = planGoTo(world.self, id, target, performance.now());
    return true;
  }
  function goToFrame(nowMs, intent) {
    if (!plan) return null;
    const target = world.peers.get(plan.targetId)?.buffer.latestPosition();
    const solids = world.solids();
    if (!target || intent.forward || intent.turn || intent.yaw) {
      // Taken over by the keys, the joystick or a finger (or the other left): land where the glide got to.
      plan = null;
      const [x, , z] = world.self.position;
      return { position: keepOutside([x, 0, z], solids, AVATAR_RADIUS_M), heading: world.self.heading, moved: true };
    }
    const at = goToAt(plan, target, solids, nowMs);
    if (at.done) plan = null;
    return { position: at.position, heading: at.heading, moved: true };
  }

  function leave() {
    plan = null;
    ctx.conn?.close();
    location.assign(`/?room=${encodeURIComponent(room)}`);
  }

  const people = {
    panel,
    refresh,
    joined(peer) {
      refresh();
      toasts.show(`${labels().get(peer.id) ?? peer.name} joined`, 'join');
    },
    left(peer) {
      // Labelled as the room had them, with the one leaving still in it.
      toasts.show(`${labels().get(peer.id) ?? peer.name} left`, 'leave');
      prefs.delete(peer.id);
      if (plan?.targetId === peer.id) plan = null;
    },
    userGain: (id) => {
      const p = listening(id);
      return p.mutedForMe ? 0 : p.volume;
    },
    listening,
    labels,
    goTo,
    goToFrame,
    goingTo: () => plan?.targetId ?? null,
    leave,
  };
  ctx.people = people;
  ctx.refreshPeople = refresh;
  return people;
}
