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
   * Relays a client's payload to every other member, prefixed by the sender's id. The message is
   * encoded once and shared by every recipient's queue.
   * @param {number} type MsgType
   * @param {number} senderId
   * @param {Uint8Array} payload the sender's payload, already validated
   * @param {boolean} droppable whether a backlogged recipient may skip it (state, mouth, audio)
   * @returns {number} recipients
   */
  relay(type, senderId, payload, droppable) {
    const msg = encodeRelayed(type, senderId, payload);
    let n = 0;
    for (const other of this.members.values()) {
      if (other.id === senderId) continue;
      if (droppable) other.enqueueStream(msg); else other.enqueueControl(msg);
      n++;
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
