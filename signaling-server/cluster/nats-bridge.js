import { connect } from 'nats';
import {
  MsgType, ByteWriter, ByteReader, encodePeerJoined, decodePeerJoined, decodeState, decodeExpression,
} from '../../protocol/wire.js';
import { RemoteMember } from '../room.js';

/**
 * Several relay processes serving the same rooms through NATS. Each relay publishes what its own
 * clients do and subscribes to the rooms its clients are in; members of other relays appear in a
 * room as RemoteMembers and their messages go through the same interest management as local ones.
 *
 * Subjects (room names are [A-Za-z0-9_-], safe in NATS subjects):
 * - `cs.<room>`: joins, leaves, heartbeats, hellos, state, expression and mouth.
 * - `cs.<room>.a.<cx>.<cz>`: audio of speakers in grid cell (cx, cz) of `hearingRadiusM` metres;
 *   a relay subscribes only to the cells within hearing of its own clients.
 *
 * Message layout (binary): kind u8, relayId u32, then per kind — JOIN: user record;
 * LEAVE: id u32; RELAY: type u8, senderId u32, x f32, z f32, payload; HELLO: nothing;
 * BEAT: count u16, ids u32 × count (the relay's members in that room).
 */
export const Kind = Object.freeze({ JOIN: 1, LEAVE: 2, RELAY: 3, HELLO: 4, BEAT: 5 });

/** A relay not heard for this long is taken for dead: its members leave the room. */
export const RELAY_TIMEOUT_MS = 3000;
const BEAT_INTERVAL_MS = 1000;

const roomSubject = (room) => `cs.${room}`;
const cellOf = (x, z, size) => [Math.floor(x / size), Math.floor(z / size)];
const audioSubject = (room, cx, cz) => `cs.${room}.a.${cx}.${cz}`;

/**
 * @param {object} opts
 * @param {string} opts.servers NATS URL(s), e.g. 'nats://127.0.0.1:4222'
 * @param {number} opts.relayId this relay's id (unique in the cluster)
 * @param {import('../room.js').RoomRegistry} opts.rooms
 * @param {object} opts.limits
 * @param {object} opts.stats
 * @param {(m:string) => void} opts.log
 */
export async function createNatsBridge({ servers, relayId, rooms, limits, stats, log }) {
  const nc = await connect({ servers, name: `cyberspace-relay-${relayId}`, maxReconnectAttempts: -1 });
  log(`cluster: relay ${relayId} connected to NATS at ${servers}`);
  stats.cluster = { published: 0, received: 0, remoteJoins: 0, remoteTimeouts: 0 };
  /** Per room: the room subscription and the audio-cell subscriptions. */
  const subs = new Map();
  /** Last time each relay was heard, per room. */
  const heard = new Map();

  const publish = (subject, bytes) => {
    nc.publish(subject, bytes);
    stats.cluster.published++;
  };
  const head = (kind) => new ByteWriter(64).u8(kind).u32(relayId);

  function roomSubs(room) {
    let s = subs.get(room.name);
    if (!s) {
      s = { main: nc.subscribe(roomSubject(room.name), { callback: (err, m) => err || onMessage(room.name, m.data) }), cells: new Map() };
      subs.set(room.name, s);
      publish(roomSubject(room.name), head(Kind.HELLO).finish());
    }
    return s;
  }

  /** Subscribes to exactly the audio cells within hearing of this relay's clients in the room. */
  function updateCells(room) {
    const s = subs.get(room.name);
    if (!s) return;
    const size = limits.hearingRadiusM;
    const want = new Set();
    for (const m of room.members.values()) {
      const [cx, cz] = cellOf(m.position[0], m.position[2], size);
      for (let dx = -1; dx <= 1; dx++) for (let dz = -1; dz <= 1; dz++) want.add(`${cx + dx}.${cz + dz}`);
    }
    for (const [key, sub] of s.cells) if (!want.has(key)) { sub.unsubscribe(); s.cells.delete(key); }
    for (const key of want) {
      if (s.cells.has(key)) continue;
      const [cx, cz] = key.split('.').map(Number);
      s.cells.set(key, nc.subscribe(audioSubject(room.name, cx, cz), { callback: (err, m) => err || onMessage(room.name, m.data) }));
    }
  }

  function onMessage(roomName, data) {
    const r = new ByteReader(data);
    const kind = r.u8();
    const from = r.u32();
    if (from === relayId) return;
    stats.cluster.received++;
    const room = rooms.rooms.get(roomName);
    if (!room) return;
    let beats = heard.get(roomName);
    if (!beats) heard.set(roomName, (beats = new Map()));
    beats.set(from, Date.now());
    switch (kind) {
      case Kind.HELLO:
        // A relay has just joined this room: tell it who is here.
        for (const m of room.members.values()) publish(roomSubject(roomName), head(Kind.JOIN).raw(encodePeerJoined(m.record())).finish());
        return;
      case Kind.JOIN: {
        const record = decodePeerJoined(r.raw(r.remaining));
        if (room.members.has(record.id)) return;
        room.addRemote(new RemoteMember(record, from, limits, stats));
        stats.cluster.remoteJoins++;
        return;
      }
      case Kind.LEAVE:
        room.removeRemote(r.u32());
        return;
      case Kind.BEAT: {
        const n = r.u16();
        const ids = new Set();
        for (let i = 0; i < n; i++) ids.add(r.u32());
        // A leave that was lost: drop members of that relay it no longer lists.
        for (const m of [...room.remote.values()]) if (m.relayId === from && !ids.has(m.id)) room.removeRemote(m.id);
        return;
      }
      case Kind.RELAY: {
        const type = r.u8();
        const senderId = r.u32();
        const x = r.f32();
        const z = r.f32();
        const payload = r.raw(r.remaining);
        const sender = room.remote.get(senderId);
        if (!sender) return; // its JOIN is still on the way
        if (type === MsgType.STATE) {
          const s = decodeState(payload);
          sender.position = s.position;
          sender.heading = s.heading;
        } else if (type === MsgType.EXPRESSION) {
          sender.expression = decodeExpression(payload);
        } else {
          sender.position = [x, sender.position[1], z];
        }
        room.relay(type, sender, payload, performance.now());
        return;
      }
      default:
        log(`cluster: unknown message kind ${kind} from relay ${from}`);
    }
  }

  const beatTimer = setInterval(() => {
    const now = Date.now();
    for (const room of rooms.rooms.values()) {
      if (!subs.has(room.name)) continue;
      const w = head(Kind.BEAT).u16(room.members.size);
      for (const id of room.members.keys()) w.u32(id);
      publish(roomSubject(room.name), w.finish());
      // Members of relays that went silent (killed, cut off) leave the room.
      const beats = heard.get(room.name) ?? new Map();
      for (const m of [...room.remote.values()]) {
        const last = beats.get(m.relayId) ?? 0;
        if (now - last > RELAY_TIMEOUT_MS) {
          room.removeRemote(m.id);
          stats.cluster.remoteTimeouts++;
        }
      }
    }
  }, BEAT_INTERVAL_MS);

  const bridge = {
    relayId,
    /** @param {import('../room.js').Room} room @param {import('../client-session.js').ClientSession} session */
    localJoin(room, session) {
      roomSubs(room);
      publish(roomSubject(room.name), head(Kind.JOIN).raw(encodePeerJoined(session.record())).finish());
      updateCells(room);
    },
    localLeave(room, id) {
      publish(roomSubject(room.name), head(Kind.LEAVE).u32(id).finish());
      updateCells(room);
    },
    localRelay(room, type, session, payload) {
      if (!subs.has(room.name)) return;
      const [x, , z] = session.position;
      const bytes = head(Kind.RELAY).u8(type).u32(session.id).f32(x).f32(z).raw(payload).finish();
      if (type === MsgType.AUDIO) {
        const [cx, cz] = cellOf(x, z, limits.hearingRadiusM);
        publish(audioSubject(room.name, cx, cz), bytes);
      } else {
        publish(roomSubject(room.name), bytes);
        if (type === MsgType.STATE) {
          // Re-subscribe only when a client crossed into another audio cell.
          const cell = cellOf(x, z, limits.hearingRadiusM).join('.');
          if (session.audioCell !== cell) {
            session.audioCell = cell;
            updateCells(room);
          }
        }
      }
    },
    roomReleased(room) {
      const s = subs.get(room.name);
      if (!s) return;
      s.main.unsubscribe();
      for (const sub of s.cells.values()) sub.unsubscribe();
      subs.delete(room.name);
      heard.delete(room.name);
    },
    async close() {
      clearInterval(beatTimer);
      await nc.drain().catch(() => nc.close());
    },
  };
  rooms.bridge = bridge;
  return bridge;
}
