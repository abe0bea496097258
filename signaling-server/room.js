import { MsgType, encodeMessage, encodePeerJoined, encodePeerLeft, encodeRelayed } from '../protocol/wire.js';

/**
 * A room: its members and the fan-out of their messages. Rooms are created on first join and
 * dropped when the last member leaves (see RoomRegistry).
 */
export class Room {
  /** @param {string} name */
  constructor(name) {
    this.name = name;
    /** @type {Map<number, import('./client-session.js').ClientSession>} */
    this.members = new Map();
  }

  get size() { return this.members.size; }

  /** Snapshot of every member, for WELCOME. */
  users() {
    return [...this.members.values()].map((s) => s.record());
  }

  /**
   * Adds a member and tells the others.
   * @param {import('./client-session.js').ClientSession} session
   */
  add(session) {
    const joined = encodeMessage(MsgType.PEER_JOINED, encodePeerJoined(session.record()));
    for (const other of this.members.values()) other.enqueueControl(joined);
    this.members.set(session.id, session);
  }

  /**
   * Removes a member and tells the others.
   * @param {number} id
   */
  remove(id) {
    if (!this.members.delete(id)) return;
    const left = encodeMessage(MsgType.PEER_LEFT, encodePeerLeft(id));
    for (const other of this.members.values()) other.enqueueControl(left);
  }

  /**
   * Relays a client's payload to the other members, prefixed by the sender's id, with interest
   * management by distance: STATE and MOUTH at full rate within nearRadiusM, reduced within
   * viewRangeM, positions only at a low rate beyond (the far crowd); AUDIO only within
   * hearingRadiusM; EXPRESSION to everyone. The message is encoded once and shared by every
   * recipient's queue.
   * @param {number} type MsgType
   * @param {import('./client-session.js').ClientSession} sender
   * @param {Uint8Array} payload the sender's payload, already validated
   * @param {number} nowMs
   * @returns {number} recipients
   */
  relay(type, sender, payload, nowMs) {
    const msg = encodeRelayed(type, sender.id, payload);
    const lim = sender.limits;
    if (type === MsgType.EXPRESSION) {
      for (const other of this.members.values()) if (other !== sender) other.enqueueControl(msg);
      return this.members.size - 1;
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
    let n = 0;
    for (const other of this.members.values()) {
      if (other === sender) continue;
      const dx = other.position[0] - sx;
      const dz = other.position[2] - sz;
      const d2 = dx * dx + dz * dz;
      let send;
      if (type === MsgType.AUDIO) send = d2 <= hear2;
      else if (d2 <= near2) send = true;
      else if (d2 <= view2) send = far;
      else send = type === MsgType.STATE && crowd;
      if (send) {
        other.enqueueStream(msg);
        n++;
      } else {
        sender.stats.filteredByInterest++;
      }
    }
    return n;
  }
}

/**
 * All rooms of one server process.
 */
export class RoomRegistry {
  constructor() {
    /** @type {Map<string, Room>} */
    this.rooms = new Map();
  }

  /** @param {string} name @returns {Room} the room, created on first use */
  getOrCreate(name) {
    let room = this.rooms.get(name);
    if (!room) {
      room = new Room(name);
      this.rooms.set(name, room);
    }
    return room;
  }

  /** Drops the room when it is empty. @param {Room} room */
  releaseIfEmpty(room) {
    if (room.size === 0 && this.rooms.get(room.name) === room) this.rooms.delete(room.name);
  }
}
