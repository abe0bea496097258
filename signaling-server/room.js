import { timingSafeEqual, createHash } from 'node:crypto';
import { MsgType, DEFAULT_LIMITS, encodeMessage, encodePeerJoined, encodePeerLeft, encodeRelayed } from '../protocol/wire.js';
import { InterestGrid } from './interest-grid.js';

/** Relayed types that go to everyone in the room, through the control queue (they must arrive). */
export const ROOM_WIDE_TYPES = new Set([MsgType.EXPRESSION, MsgType.PRESENCE, MsgType.CHAT, MsgType.REACTION]);

/**
 * SHA-256 of a room passcode, as rooms keep and compare it (null for '': no passcode).
 * @param {string} [passcode]
 * @returns {Buffer|null}
 */
export function hashPasscode(passcode) {
  return passcode ? createHash('sha256').update(passcode).digest() : null;
}

/**
 * A room: its members and the fan-out of their messages. Rooms are created on first join and
 * dropped when the last member leaves (see RoomRegistry).
 */
export class Room {
  /**
   * @param {string} name
   * @param {number} [cellSizeM] interest grid cell (the near radius)
   */
  constructor(name, cellSizeM = DEFAULT_LIMITS.nearRadiusM) {
    this.name = name;
    /** Local members by grid cell, for interest management. */
    this.grid = new InterestGrid(cellSizeM);
    /** Members connected to this process. @type {Map<number, import('./client-session.js').ClientSession>} */
    this.members = new Map();
    /** Members connected to other relays of a cluster (signaling-server/cluster/). @type {Map<number, RemoteMember>} */
    this.remote = new Map();
    /** Set by a cluster bridge: told of local joins, leaves and relayed messages. */
    this.bridge = null;
    /**
     * The room's settings, the same on every relay of a cluster (protocol/cluster.js ROOM):
     * SHA-256 of the passcode of a private room (set by its first member), or null; and when the
     * room was created (the older settings win when two relays created the room at once).
     */
    this.passcodeHash = null;
    this.createdAtMs = Date.now();
  }

  /** Makes the room private with `passcode` ('' leaves it public); the room is created now. */
  setPasscode(passcode) {
    this.passcodeHash = hashPasscode(passcode);
    this.createdAtMs = Date.now();
  }

  /**
   * Takes the cluster's settings for this room (from another relay).
   * @param {{createdAtMs:number, passcodeHash:Uint8Array|null}} settings
   */
  adoptSettings({ createdAtMs, passcodeHash }) {
    this.createdAtMs = createdAtMs;
    this.passcodeHash = passcodeHash ? Buffer.from(passcodeHash) : null;
  }

  /** Whether `passcode` opens this room (always true for a public room). */
  admits(passcode) {
    return this.admitsHash(hashPasscode(passcode ?? ''));
  }

  /**
   * Whether a passcode of this hash opens the room (null: no passcode was given).
   * @param {Uint8Array|null} hash
   */
  admitsHash(hash) {
    if (!this.passcodeHash) return true;
    return hash !== null && hash.length === this.passcodeHash.length && timingSafeEqual(this.passcodeHash, hash);
  }

  /**
   * Hands a held seat to the session that resumed it: same id, no leave/join for the others,
   * who get the resumed state, expression and presence instead.
   * @param {import('./client-session.js').ClientSession} session
   * @param {Uint8Array} statePayload @param {Uint8Array} expressionPayload @param {Uint8Array} presencePayload
   */
  takeOver(session, statePayload, expressionPayload, presencePayload) {
    const old = this.members.get(session.id);
    if (old) this.grid.remove(old);
    this.members.set(session.id, session);
    this.grid.place(session);
    const state = encodeRelayed(MsgType.STATE, session.id, statePayload);
    const expression = encodeRelayed(MsgType.EXPRESSION, session.id, expressionPayload);
    const presence = encodeRelayed(MsgType.PRESENCE, session.id, presencePayload);
    for (const other of this.members.values()) {
      if (other === session) continue;
      other.enqueueControl(state);
      other.enqueueControl(expression);
      other.enqueueControl(presence);
    }
    this.bridge?.localRelay(this, MsgType.STATE, session, statePayload);
    this.bridge?.localRelay(this, MsgType.EXPRESSION, session, expressionPayload);
    this.bridge?.localRelay(this, MsgType.PRESENCE, session, presencePayload);
  }

  /** Everyone in the room, on this relay and on the others. */
  get size() { return this.members.size + this.remote.size; }

  /** Snapshot of every member, for WELCOME. */
  users() {
    return [...this.members.values(), ...this.remote.values()].map((s) => s.record());
  }

  /**
   * A member of another relay arrived: the local members are told as for a local join.
   * @param {RemoteMember} member
   */
  addRemote(member) {
    if (this.remote.has(member.id)) return;
    this.remote.set(member.id, member);
    const joined = encodeMessage(MsgType.PEER_JOINED, encodePeerJoined(member.record()));
    for (const other of this.members.values()) other.enqueueControl(joined);
  }

  /** @param {number} id */
  removeRemote(id) {
    if (!this.remote.delete(id)) return;
    const left = encodeMessage(MsgType.PEER_LEFT, encodePeerLeft(id));
    for (const other of this.members.values()) other.enqueueControl(left);
  }

  /**
   * Adds a member and tells the others.
   * @param {import('./client-session.js').ClientSession} session
   */
  add(session) {
    const joined = encodeMessage(MsgType.PEER_JOINED, encodePeerJoined(session.record()));
    for (const other of this.members.values()) other.enqueueControl(joined);
    this.members.set(session.id, session);
    this.grid.place(session);
    this.bridge?.localJoin(this, session);
  }

  /**
   * Removes a member and tells the others.
   * @param {number} id
   */
  remove(id) {
    const member = this.members.get(id);
    if (!member) return;
    this.members.delete(id);
    this.grid.remove(member);
    const left = encodeMessage(MsgType.PEER_LEFT, encodePeerLeft(id));
    for (const other of this.members.values()) other.enqueueControl(left);
    this.bridge?.localLeave(this, id);
  }

  /**
   * Relays a client's payload to the other members, prefixed by the sender's id, with interest
   * management by distance: STATE and MOUTH at full rate within nearRadiusM, reduced within
   * viewRangeM, positions only at a low rate beyond (the far crowd); AUDIO only within
   * hearingRadiusM; EXPRESSION, PRESENCE, CHAT and REACTION to everyone (ROOM_WIDE_TYPES). The message is encoded once and shared by every
   * recipient's queue.
   * @param {number} type MsgType
   * @param {import('./client-session.js').ClientSession} sender
   * @param {Uint8Array} payload the sender's payload, already validated
   * @param {number} nowMs
   * @returns {number} recipients
   */
  relay(type, sender, payload, nowMs) {
    if (this.bridge && !(sender instanceof RemoteMember)) this.bridge.localRelay(this, type, sender, payload);
    const msg = encodeRelayed(type, sender.id, payload);
    const lim = sender.limits;
    if (ROOM_WIDE_TYPES.has(type)) {
      for (const other of this.members.values()) if (other !== sender) other.enqueueControl(msg);
      return this.members.size;
    }
    const near2 = lim.nearRadiusM ** 2;
    const view2 = lim.viewRangeM ** 2;
    const hear2 = lim.hearingRadiusM ** 2;
    let far = false;
    let crowd = false;
    if (type === MsgType.STATE) {
      far = nowMs - sender.lastFarStateMs >= lim.farStateIntervalMs;
      crowd = nowMs - sender.lastCrowdStateMs >= lim.crowdStateIntervalMs;
      if (far) sender.lastFarStateMs = nowMs;
      if (crowd) sender.lastCrowdStateMs = nowMs;
    } else if (type === MsgType.MOUTH) {
      far = ++sender.mouthSeq % lim.farMouthDivisor === 0;
    }
    const [sx, , sz] = sender.position;
    if (type === MsgType.STATE && this.members.get(sender.id) === sender) this.grid.place(sender);
    let n = 0;
    const consider = (other) => {
      if (other === sender) return;
      const dx = other.position[0] - sx;
      const dz = other.position[2] - sz;
      const d2 = dx * dx + dz * dz;
      let send;
      if (type === MsgType.AUDIO) send = d2 <= hear2;
      else if (d2 <= near2) send = true;
      else if (d2 <= view2) send = far;
      else send = type === MsgType.STATE && crowd;
      if (send) {
        // Media goes to the recipient's media connection where it attached one.
        (type === MsgType.STATE ? other : other.media ?? other).enqueueStream(msg);
        n++;
      }
    };
    // Only a crowd-rate state goes to the whole room; everything else to the cells in range: the
    // view range for a far-rate STATE or MOUTH, otherwise only the near radius (or hearing, for
    // AUDIO), where anything is sent at all (most messages: a quarter of the cells' area).
    if (type === MsgType.STATE && crowd) for (const other of this.members.values()) consider(other);
    else this.grid.forEachNear(sx, sz, type === MsgType.AUDIO ? lim.hearingRadiusM : far ? Math.max(lim.viewRangeM, lim.nearRadiusM) : lim.nearRadiusM, consider);
    sender.stats.filteredByInterest += this.members.size - (this.members.has(sender.id) ? 1 : 0) - n;
    return n;
  }
}

/**
 * A member connected to another relay: what this relay needs to show it and to apply interest
 * management to its messages. Same shape as a ClientSession where Room.relay reads it.
 */
export class RemoteMember {
  /**
   * @param {import('../protocol/wire.js').UserRecord} record
   * @param {number} relayId the relay it is connected to
   * @param {object} limits this relay's limits (interest radii)
   * @param {object} stats this relay's counters
   */
  constructor(record, relayId, limits, stats) {
    this.id = record.id;
    this.name = record.name;
    this.position = record.position;
    this.heading = record.heading;
    this.expression = record.expression;
    this.profileId = record.profileId;
    this.look = record.look;
    this.muted = record.muted;
    this.relayId = relayId;
    this.limits = limits;
    this.stats = stats;
    this.lastFarStateMs = -Infinity;
    this.lastCrowdStateMs = -Infinity;
    this.mouthSeq = 0;
  }

  record() {
    return { id: this.id, name: this.name, position: this.position, heading: this.heading, expression: this.expression, profileId: this.profileId, look: this.look, muted: this.muted };
  }
}

/**
 * All rooms of one server process.
 */
export class RoomRegistry {
  /** @param {number} [cellSizeM] interest grid cell size of every room */
  constructor(cellSizeM = DEFAULT_LIMITS.nearRadiusM) {
    this.cellSizeM = cellSizeM;
    /** @type {Map<string, Room>} */
    this.rooms = new Map();
    /** Seats of connections lost without a close frame, by resume token. */
    this.held = new Map();
    /**
     * Joined sessions by their current media token, for MEDIA_ATTACH (issue 16 item 12: the resume
     * token used to double as it). Each token attaches once. @type {Map<string, object>}
     */
    this.mediaTokens = new Map();
    /** Cluster bridge (signaling-server/cluster/nats-bridge.js), or null for a single process. */
    this.bridge = null;
  }

  /** @param {string} name @returns {Room} the room, created on first use */
  getOrCreate(name) {
    let room = this.rooms.get(name);
    if (!room) {
      room = new Room(name, this.cellSizeM);
      room.bridge = this.bridge ?? null;
      this.rooms.set(name, room);
    }
    return room;
  }

  /**
   * Keeps a disconnected member's seat for `graceMs`; `expire` runs when nobody resumed it.
   * @param {string} token @param {object} session @param {number} graceMs @param {() => void} expire
   */
  hold(token, session, graceMs, expire) {
    const timer = setTimeout(() => {
      this.held.delete(token);
      expire();
    }, graceMs);
    timer.unref?.();
    this.held.set(token, { session, timer });
  }

  /** Takes a held seat back (null when the token is unknown or expired). */
  resume(token, roomName) {
    const h = token ? this.held.get(token) : null;
    if (!h || h.session.room?.name !== roomName) return null;
    clearTimeout(h.timer);
    this.held.delete(token);
    return h.session;
  }

  /** Drops the room when it is empty. @param {Room} room */
  releaseIfEmpty(room) {
    if (room.members.size === 0 && this.rooms.get(room.name) === room) {
      this.rooms.delete(room.name);
      this.bridge?.roomReleased(room);
    }
  }
}
