import { EMOTIONS, GAZE_AHEAD } from '../../protocol/wire.js';
import { SnapshotBuffer } from './interpolation.js';
import { BalloonAnimator } from './balloon-motion.js';
import { wrapAngle } from './movement.js';
import { AVATAR_RADIUS_M, SOLID_CIRCLES } from './scenery.js';
import { DEFAULT_LOOK, normaliseLook } from '../../protocol/look.js';

/** Chat messages kept (and reported by state().chat), oldest dropped first. */
export const CHAT_KEPT = 50;
/** A reaction shows above its sender's balloon this long, ms. */
export const REACTION_SHOWN_MS = 4000;
/** A chat message shows as a bubble above its sender's balloon this long, ms. */
export const CHAT_BUBBLE_MS = 6000;

/**
 * What this client knows about the room: itself and every peer, as plain data. The network layer
 * writes into it, the render layer reads poses out of it, and `window.cyberspace.state()` reports it.
 */
export class WorldState {
  /** @param {{interpolationDelayMs?:number}} [opts] */
  constructor({ interpolationDelayMs = 100 } = {}) {
    this.interpolationDelayMs = interpolationDelayMs;
    /** Standard balloon reactions by emotion (emotions.json), set once it has loaded. */
    this.balloonReactions = {};
    const reactions = () => this.balloonReactions;
    this.newAnimator = () => new BalloonAnimator(reactions);
    this.self = {
      id: 0,
      name: '',
      position: [0, 0, 0],
      heading: 0,
      expression: { emotion: 'neutral', intensity: 1, aus: {} },
      animator: this.newAnimator(),
      look: { ...DEFAULT_LOOK },
      muted: false,
      /** @type {{emoji:string, untilMs:number}|null} */
      reaction: null,
      /** @type {{text:string, untilMs:number}|null} */
      bubble: null,
      /** @type {import('../../protocol/wire.js').Gaze} where this user looks (web/app/room-gaze.js) */
      gaze: { ...GAZE_AHEAD },
    };
    /** @type {{from:number, name:string, text:string, atMs:number}[]} the last CHAT_KEPT messages, oldest first */
    this.chat = [];
    /** @type {Map<number, {id:number, name:string, buffer:SnapshotBuffer, expression:object, animator:BalloonAnimator}>} */
    this.peers = new Map();
  }

  /**
   * Replaces the peer set with a room snapshot (WELCOME).
   * @param {number} selfId
   * @param {import('../../protocol/wire.js').UserRecord[]} users
   * @param {number} nowMs
   * @returns {{added:object[], removed:number[]}}
   */
  applySnapshot(selfId, users, nowMs) {
    const removed = [...this.peers.keys()];
    this.peers.clear();
    this.self.id = selfId;
    const added = [];
    for (const u of users) {
      if (u.id === selfId) continue;
      added.push(this.addPeer(u, nowMs));
    }
    return { added, removed };
  }

  /** @param {import('../../protocol/wire.js').UserRecord} u @param {number} nowMs */
  addPeer(u, nowMs) {
    const buffer = new SnapshotBuffer({ delayMs: this.interpolationDelayMs });
    buffer.reset(nowMs, u.position, u.heading);
    const peer = {
      id: u.id, name: u.name, buffer, expression: wireExpression(u.expression), animator: this.newAnimator(),
      look: normaliseLook(u.look) ?? { ...DEFAULT_LOOK }, muted: Boolean(u.muted), reaction: null, bubble: null,
      gaze: { ...GAZE_AHEAD },
    };
    peer.animator.set(peer.expression.emotion, peer.expression.intensity, nowMs / 1000, peer.expression.balloon);
    this.peers.set(u.id, peer);
    return peer;
  }

  /** @param {number} id */
  removePeer(id) {
    return this.peers.delete(id);
  }

  /**
   * A peer's STATE: its position and heading (interpolated) and its gaze (as sent).
   * @param {{id:number, position:number[], heading:number, gaze?:import('../../protocol/wire.js').Gaze}} s
   * @param {number} nowMs
   */
  applyState(s, nowMs) {
    const peer = this.peers.get(s.id);
    if (!peer) return;
    peer.buffer.push(nowMs, s.position, s.heading);
    if (s.gaze) peer.gaze = { ...s.gaze };
  }

  /** @param {{id:number, emotion:number, intensity:number, aus:object}} e @param {number} nowMs */
  applyExpression(e, nowMs) {
    const peer = this.peers.get(e.id);
    if (!peer) return;
    peer.expression = wireExpression(e);
    peer.animator.set(peer.expression.emotion, peer.expression.intensity, nowMs / 1000, peer.expression.balloon);
  }

  /**
   * A peer's new look or mute state (PRESENCE).
   * @param {{id:number, look:import('../../protocol/look.js').Look, muted:boolean}} p
   * @returns {boolean} whether the peer is known
   */
  applyPresence(p) {
    const peer = this.peers.get(p.id);
    if (!peer) return false;
    peer.look = normaliseLook(p.look) ?? peer.look;
    peer.muted = Boolean(p.muted);
    return true;
  }

  /**
   * A chat message from `from` (this user's own id for what it sent): kept in the log and shown
   * as a bubble above the sender.
   * @param {number} from @param {string} text @param {number} nowMs
   * @returns {{from:number, name:string, text:string, atMs:number}|null} null for an unknown sender
   */
  addChat(from, text, nowMs) {
    const who = from === this.self.id ? this.self : this.peers.get(from);
    if (!who) return null;
    const m = { from, name: who.name, text, atMs: Date.now() };
    this.chat.push(m);
    if (this.chat.length > CHAT_KEPT) this.chat.splice(0, this.chat.length - CHAT_KEPT);
    who.bubble = { text, untilMs: nowMs + CHAT_BUBBLE_MS };
    return m;
  }

  /**
   * A reaction from `from` (this user's own id for its own), shown for REACTION_SHOWN_MS.
   * @param {number} from @param {string} emoji @param {number} nowMs
   * @returns {boolean} whether the sender is known
   */
  addReaction(from, emoji, nowMs) {
    const who = from === this.self.id ? this.self : this.peers.get(from);
    if (!who) return false;
    who.reaction = { emoji, untilMs: nowMs + REACTION_SHOWN_MS };
    return true;
  }

  /** @param {string} emotion @param {number} nowMs */
  setSelfEmotion(emotion, nowMs, intensity = 1, aus = {}, balloon = null) {
    this.self.expression = { emotion, intensity, aus, balloon };
    this.self.animator.set(emotion, intensity, nowMs / 1000, balloon);
  }

  /**
   * The circles this client's own avatar must stay out of when it walks: the scenery and every
   * peer's footprint at its newest known position (web/world/movement.js `step`).
   * @returns {{x:number, z:number, r:number}[]}
   */
  solids() {
    const out = SOLID_CIRCLES.slice();
    for (const p of this.peers.values()) {
      const at = p.buffer.latestPosition();
      if (at) out.push({ x: at[0], z: at[2], r: AVATAR_RADIUS_M });
    }
    return out;
  }

  /**
   * Plain-data report for tests and debugging (docs/testing.md).
   * @param {number} nowMs
   */
  report(nowMs) {
    const s = this.self;
    return {
      self: {
        id: s.id, name: s.name, position: s.position.slice(), heading: s.heading, emotion: s.expression.emotion,
        look: { ...s.look }, muted: s.muted, reaction: shownReaction(s, nowMs), bubble: shownBubble(s, nowMs),
        gaze: { ...s.gaze },
      },
      peers: [...this.peers.values()].map((p) => {
        const shown = p.buffer.sample(nowMs);
        const latest = p.buffer.latest();
        return {
          id: p.id,
          name: p.name,
          position: latest.position,
          heading: wrapAngle(latest.heading),
          shownPosition: shown.position,
          shownHeading: wrapAngle(shown.heading),
          emotion: p.expression.emotion,
          emotionLabel: p.expression.label,
          intensity: p.expression.intensity,
          look: { ...p.look },
          muted: p.muted,
          reaction: shownReaction(p, nowMs),
          bubble: shownBubble(p, nowMs),
          gaze: { ...p.gaze },
        };
      }),
      chat: this.chat.map(({ from, name, text }) => ({ from, name, text })),
    };
  }
}

/** The reaction a user shows at `nowMs`, or null. */
export function shownReaction(who, nowMs) {
  return who.reaction && nowMs < who.reaction.untilMs ? who.reaction.emoji : null;
}

/** The chat bubble a user shows at `nowMs`, or null. */
export function shownBubble(who, nowMs) {
  return who.bubble && nowMs < who.bubble.untilMs ? who.bubble.text : null;
}

/**
 * Wire expression (numeric emotion id) to app expression (emotion name; a custom emotion is
 * `customN` inside the app and shows by the name its user gave it, `label`).
 */
function wireExpression(e) {
  const emotion = EMOTIONS[e.emotion] ?? `custom${e.emotion}`;
  return { emotion, label: e.label || (EMOTIONS[e.emotion] ? emotion : 'own emotion'), intensity: e.intensity, aus: e.aus ?? {}, balloon: e.balloon ?? null };
}
