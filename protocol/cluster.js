/**
 * The relay-to-relay protocol of a cluster (signaling-server/cluster/nats-bridge.js): one binary
 * layout, imported by the bridge and the tests. docs/protocol.md ("Relay-to-relay messages")
 * documents it; this module is its single implementation.
 *
 * Everything that arrives from NATS is untrusted input (issue 16 item 3: a 1-byte message killed
 * the reader, a forged MOUTH at x = 1e18 hung the relay). decodeClusterMessage validates it as
 * strictly as a client frame: version byte, whitelisted kinds and relayed types, exact layouts,
 * finite coordinates inside the world, the same payload decoders as for client messages. It throws
 * a ProtocolError with the same codes; the bridge counts and logs what it drops.
 *
 *   message = version:u8 (=1) kind:u8 relayId:u32 body
 *
 * @module protocol/cluster
 */
import {
  MsgType, ProtocolError, ByteWriter, ByteReader, DEFAULT_LIMITS,
  encodePeerJoined, decodePeerJoined, decodeState, decodeExpression, decodeMouth, decodeAudio,
  decodePresence, decodeChat, decodeReaction,
  checkInWorld, checkGaze, normaliseName,
} from './wire.js';

/** Version carried in byte 0 of every relay-to-relay message. */
export const CLUSTER_VERSION = 1;
/** Bytes before the body: version, kind, relay id. */
export const CLUSTER_HEADER_BYTES = 6;
/** Relay ids are 1..MAX_RELAY_ID (12 bits: they are the top bits of user ids). */
export const MAX_RELAY_ID = 4095;
/** Bytes of a passcode hash (SHA-256) in ROOM. */
export const PASSCODE_HASH_BYTES = 32;

/** Message kinds. */
export const ClusterKind = Object.freeze({
  /** A member of the sending relay is in the room: user record (the PEER_JOINED layout). */
  JOIN: 1,
  /** A member of the sending relay left: id u32. */
  LEAVE: 2,
  /** A member's STATE, EXPRESSION, MOUTH, AUDIO, PRESENCE, CHAT or REACTION: type u8, senderId u32, x f32, z f32, client payload. */
  RELAY: 3,
  /** The sending relay has just subscribed to the room: the others answer with their JOINs. */
  HELLO: 4,
  /** Heartbeat: count u16, member ids u32 × count (the sending relay's members in the room). */
  BEAT: 5,
  /** The room's settings: createdAtMs f64, hashLength u8 (0 or 32), passcode hash (SHA-256). */
  ROOM: 6,
});
const KIND_NAMES = Object.freeze(Object.fromEntries(Object.entries(ClusterKind).map(([k, v]) => [v, k])));

/** The client types a relay may forward to the others. */
export const RELAYED_TYPES = Object.freeze([MsgType.STATE, MsgType.EXPRESSION, MsgType.MOUTH, MsgType.AUDIO, MsgType.PRESENCE, MsgType.CHAT, MsgType.REACTION]);
const RELAYED = new Set(RELAYED_TYPES);

/** Profile ids on the wire: '' or up to 64 of [A-Za-z0-9_-]. */
const PROFILE_ID_WIRE_RE = /^[A-Za-z0-9_-]{0,64}$/;

/**
 * A room name as one NATS subject token: names of A-Z a-z 0-9 _ - as they are; any other (a
 * name in another script, or with spaces) as "~" and the hex of its UTF-8 bytes, which no plain
 * name can be (names never contain "~"), so two rooms never share a subject.
 * @param {string} room a canonical room name (protocol/wire.js normaliseRoomName)
 * @returns {string}
 */
export function roomSubjectToken(room) {
  if (/^[A-Za-z0-9_-]+$/.test(room)) return room;
  return `~${[...new TextEncoder().encode(room)].map((b) => b.toString(16).padStart(2, '0')).join('')}`;
}

/** NATS subjects of a room (each room one token, {@link roomSubjectToken}: never a dot or a space). */
export const clusterSubjects = Object.freeze({
  /** Joins, leaves, heartbeats, hellos, settings, state, expression and mouth. */
  room: (room) => `cs.${roomSubjectToken(room)}`,
  /** Requests for the room's settings (answered with ROOM by any relay holding the room). */
  settings: (room) => `cs.${roomSubjectToken(room)}.settings`,
  /** Audio of speakers in grid cell (cx, cz) of hearingRadiusM metres. */
  audio: (room, cx, cz) => `cs.${roomSubjectToken(room)}.a.${cx}.${cz}`,
});

function header(kind, relayId, capacity = 64) {
  if (!Number.isInteger(relayId) || relayId < 1 || relayId > MAX_RELAY_ID) throw new RangeError(`relay id ${relayId} is not 1..${MAX_RELAY_ID}`);
  return new ByteWriter(capacity).u8(CLUSTER_VERSION).u8(kind).u32(relayId);
}

/** @param {number} relayId @returns {Uint8Array} */
export function encodeHello(relayId) { return header(ClusterKind.HELLO, relayId).finish(); }
/** @param {number} relayId @param {import('./wire.js').UserRecord} user */
export function encodeClusterJoin(relayId, user) { return header(ClusterKind.JOIN, relayId).raw(encodePeerJoined(user)).finish(); }
/** @param {number} relayId @param {number} id */
export function encodeClusterLeave(relayId, id) { return header(ClusterKind.LEAVE, relayId).u32(id).finish(); }
/** @param {number} relayId @param {Iterable<number>} ids */
export function encodeBeat(relayId, ids) {
  const list = [...ids];
  const w = header(ClusterKind.BEAT, relayId, 8 + 4 * list.length).u16(list.length);
  for (const id of list) w.u32(id);
  return w.finish();
}
/**
 * @param {number} relayId
 * @param {{createdAtMs:number, passcodeHash:Uint8Array|null}} settings
 */
export function encodeRoomSettings(relayId, { createdAtMs, passcodeHash }) {
  const w = header(ClusterKind.ROOM, relayId, 48).f64(createdAtMs);
  if (passcodeHash) w.u8(passcodeHash.length).raw(passcodeHash);
  else w.u8(0);
  return w.finish();
}
/**
 * @param {number} relayId
 * @param {number} type one of RELAYED_TYPES
 * @param {number} senderId
 * @param {number[]} position the sender's [x, y, z] (x and z travel: the receivers' interest management)
 * @param {Uint8Array} payload the client's payload, already validated
 */
export function encodeClusterRelay(relayId, type, senderId, position, payload) {
  return header(ClusterKind.RELAY, relayId, 20 + payload.length).u8(type).u32(senderId).f32(position[0]).f32(position[2]).raw(payload).finish();
}

/**
 * @typedef {object} ClusterMessage
 * @property {number} kind a ClusterKind value
 * @property {string} kindName
 * @property {number} relayId the sending relay (1..MAX_RELAY_ID)
 * @property {import('./wire.js').UserRecord} [user] JOIN
 * @property {number} [id] LEAVE
 * @property {number[]} [ids] BEAT
 * @property {{createdAtMs:number, passcodeHash:Uint8Array|null}} [settings] ROOM
 * @property {number} [type] RELAY: the client message type
 * @property {number} [senderId] RELAY
 * @property {number} [x] RELAY
 * @property {number} [z] RELAY
 * @property {Uint8Array} [payload] RELAY: the client payload, validated
 * @property {object} [decoded] RELAY: the decoded payload (state, expression, mouth or audio)
 */

/**
 * Decodes and validates one relay-to-relay message.
 * @param {Uint8Array} bytes
 * @param {{worldExtent?:number, maxNameLength?:number, maxUsersPerRoom?:number}} [limits=DEFAULT_LIMITS]
 * @returns {ClusterMessage}
 * @throws {ProtocolError} ERR_MALFORMED_FRAME (shorter than the header), ERR_UNSUPPORTED_VERSION,
 *   ERR_UNKNOWN_TYPE (kind or relayed type), ERR_BAD_PAYLOAD (layout), ERR_BAD_VALUE (ids,
 *   coordinates, names out of range)
 */
export function decodeClusterMessage(bytes, limits = DEFAULT_LIMITS) {
  const worldExtent = limits.worldExtent ?? DEFAULT_LIMITS.worldExtent;
  if (!(bytes instanceof Uint8Array) || bytes.length < CLUSTER_HEADER_BYTES) {
    throw new ProtocolError('ERR_MALFORMED_FRAME', `relay message of ${bytes?.length ?? 0} bytes, the header alone is ${CLUSTER_HEADER_BYTES}`);
  }
  if (bytes[0] !== CLUSTER_VERSION) throw new ProtocolError('ERR_UNSUPPORTED_VERSION', `relay message version ${bytes[0]}, expected ${CLUSTER_VERSION}`);
  const kind = bytes[1];
  const kindName = KIND_NAMES[kind];
  if (!kindName) throw new ProtocolError('ERR_UNKNOWN_TYPE', `relay message kind ${kind}`);
  const r = new ByteReader(bytes.subarray(2));
  const relayId = r.u32('relay id');
  if (relayId < 1 || relayId > MAX_RELAY_ID) throw new ProtocolError('ERR_BAD_VALUE', `relay id ${relayId} is not 1..${MAX_RELAY_ID}`);
  const body = bytes.subarray(CLUSTER_HEADER_BYTES);
  const m = { kind, kindName, relayId };
  switch (kind) {
    case ClusterKind.HELLO:
      if (body.length) throw new ProtocolError('ERR_BAD_PAYLOAD', `HELLO: ${body.length} unexpected trailing bytes`);
      return m;
    case ClusterKind.JOIN: {
      const user = decodePeerJoined(body);
      if (user.id === 0) throw new ProtocolError('ERR_BAD_VALUE', 'user id 0');
      if (normaliseName(user.name, limits.maxNameLength ?? DEFAULT_LIMITS.maxNameLength) !== user.name) throw new ProtocolError('ERR_NAME_INVALID', 'relayed user name');
      checkInWorld(user, worldExtent);
      if (!PROFILE_ID_WIRE_RE.test(user.profileId)) throw new ProtocolError('ERR_BAD_VALUE', 'relayed profile id');
      m.user = user;
      return m;
    }
    case ClusterKind.LEAVE: {
      const b = new ByteReader(body);
      m.id = b.u32('user id');
      b.end('LEAVE');
      return m;
    }
    case ClusterKind.BEAT: {
      const b = new ByteReader(body);
      const n = b.u16('member count');
      const max = limits.maxUsersPerRoom ?? DEFAULT_LIMITS.maxUsersPerRoom;
      if (n > max) throw new ProtocolError('ERR_BAD_VALUE', `BEAT lists ${n} members, a room holds at most ${max}`);
      m.ids = [];
      for (let i = 0; i < n; i++) m.ids.push(b.u32('member id'));
      b.end('BEAT');
      return m;
    }
    case ClusterKind.ROOM: {
      const b = new ByteReader(body);
      const createdAtMs = b.f64('created at');
      if (!Number.isFinite(createdAtMs) || createdAtMs < 0) throw new ProtocolError('ERR_BAD_VALUE', `room created at ${createdAtMs}`);
      const n = b.u8('passcode hash length');
      if (n !== 0 && n !== PASSCODE_HASH_BYTES) throw new ProtocolError('ERR_BAD_PAYLOAD', `passcode hash of ${n} bytes, expected 0 or ${PASSCODE_HASH_BYTES}`);
      const passcodeHash = n ? Uint8Array.from(b.raw(n, 'passcode hash')) : null;
      b.end('ROOM');
      m.settings = { createdAtMs, passcodeHash };
      return m;
    }
    case ClusterKind.RELAY: {
      const b = new ByteReader(body);
      const type = b.u8('relayed type');
      if (!RELAYED.has(type)) throw new ProtocolError('ERR_UNKNOWN_TYPE', `relayed type 0x${type.toString(16).padStart(2, '0')}`);
      m.type = type;
      m.senderId = b.u32('sender id');
      m.x = b.f32('x');
      m.z = b.f32('z');
      checkInWorld({ position: [m.x, 0, m.z], heading: 0 }, worldExtent);
      m.payload = body.subarray(b.offset);
      if (type === MsgType.STATE) {
        m.decoded = decodeState(m.payload);
        checkInWorld(m.decoded, worldExtent);
        checkGaze(m.decoded.gaze, m.senderId);
      } else if (type === MsgType.EXPRESSION) {
        m.decoded = decodeExpression(m.payload); // at most MAX_EXPRESSION_AUS, each once
      } else if (type === MsgType.MOUTH) {
        m.decoded = decodeMouth(m.payload);
      } else if (type === MsgType.PRESENCE) {
        m.decoded = decodePresence(m.payload);
      } else if (type === MsgType.CHAT) {
        m.decoded = decodeChat(m.payload);
      } else if (type === MsgType.REACTION) {
        m.decoded = decodeReaction(m.payload);
      } else {
        m.decoded = decodeAudio(m.payload);
      }
      return m;
    }
    default:
      throw new ProtocolError('ERR_UNKNOWN_TYPE', `relay message kind ${kind}`);
  }
}
