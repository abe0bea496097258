/**
 * The cyberspace wire protocol: one binary layout shared by the browser, the server and the tests.
 *
 * Every WebSocket frame is binary and starts with one byte, the protocol version, followed by one or
 * more messages. Each message is `type (u8) | length (u16 LE) | payload (length bytes)`. The server
 * bundles all messages for one recipient into one frame every `bundleIntervalMs`. The full byte
 * layout is documented in docs/protocol.md; this module is its single implementation.
 *
 * Works unchanged in Node (Buffer is a Uint8Array) and in the browser.
 * @module protocol/wire
 */
import { VOWELS } from './voice-constants.js';
import { DEFAULT_LOOK, FACE_STYLES, normaliseLook } from './look.js';

/**
 * Protocol version carried in byte 0 of every frame. 2: JOIN ends with profileProof, WELCOME with
 * mediaToken, MEDIA_READY with the next media token (issue 16 items 7 and 12). 3: WELCOME carries
 * the hearing radius after maxUsersPerRoom (issue 17 §2). 4: user records and JOIN end with the
 * look and the presence flags; PRESENCE, CHAT and REACTION (issue 18). 5: STATE ends with the
 * sender's gaze (issue 19, eye contact). 6: MOUTH ends with the voice's pitch (issue 19, expression
 * from the voice).
 */
export const PROTOCOL_VERSION = 6;

/** Bytes before the first message: the version byte. */
export const FRAME_HEADER_BYTES = 1;
/** Bytes of a message header: type (u8) + payload length (u16 LE). */
export const MESSAGE_HEADER_BYTES = 3;
/** Largest payload one message can carry (u16 length). */
export const MAX_MESSAGE_PAYLOAD = 0xffff;

/** Message types. Client-to-server (C2S) and server-to-client (S2C) share one numbering. */
export const MsgType = Object.freeze({
  /** C2S: room, name, initial position, heading and emotion. */
  JOIN: 0x01,
  /** S2C: your id, limits and the room snapshot. */
  WELCOME: 0x02,
  /** S2C: a user record (same layout as in the snapshot). */
  PEER_JOINED: 0x03,
  /** S2C: user id. */
  PEER_LEFT: 0x04,
  /** C2S: position + heading. S2C: sender id + the same. */
  STATE: 0x05,
  /** C2S: emotion, intensity and optional AU weights. S2C: sender id + the same. */
  EXPRESSION: 0x06,
  /** C2S: capture time + 13 quantised mouth values, vowel, level, pitch. S2C: sender id + the same. */
  MOUTH: 0x07,
  /** C2S: capture time + one Opus packet. S2C: sender id + the same. */
  AUDIO: 0x08,
  /** S2C: error code and message, sent just before the server closes the connection. */
  ERROR: 0x09,
  /** C2S: client clock (f64 ms). S2C PONG echoes it with the server clock. */
  PING: 0x0a,
  /** S2C: echoed client clock + server clock (f64 ms each). */
  PONG: 0x0b,
  /**
   * C2S, first message on a second connection: a media token of a joined session (str8, from
   * WELCOME or the last MEDIA_READY; single use). The connection then carries that session's media
   * (AUDIO and MOUTH, both ways), so a browser can send and receive voice from a worker, away from
   * its main thread. Answered by MEDIA_READY.
   */
  MEDIA_ATTACH: 0x0c,
  /** S2C: the media connection is attached; payload: the session's id (u32), the next media token (str8). */
  MEDIA_READY: 0x0d,
  /** C2S: the sender's look and presence flags (muted). S2C: sender id + the same. */
  PRESENCE: 0x0e,
  /** C2S: a chat message (str16, 1..MAX_CHAT_CHARS characters). S2C: sender id + the same. */
  CHAT: 0x0f,
  /** C2S: a quick reaction (u8 index into REACTIONS). S2C: sender id + the same. */
  REACTION: 0x10,
});

/** Longest chat message, in characters (after trimming and NFC). */
export const MAX_CHAT_CHARS = 500;
/** Quick reactions in wire order (the reaction byte indexes it). */
export const REACTIONS = Object.freeze(['👍', '👏', '😂', '❤️', '😮', '🎉', '👋', '🤔']);
/** Presence flag bits. */
export const PresenceFlag = Object.freeze({ MUTED: 1 });

/** Emotions in wire order; the index is the emotion id on the wire. */
export const EMOTIONS = Object.freeze(['neutral', 'anger', 'sadness', 'happiness', 'disgust', 'surprise', 'fear']);
/** Emotion id by name. */
export const EmotionId = Object.freeze(Object.fromEntries(EMOTIONS.map((name, i) => [name, i])));

/**
 * Default hearing radius, metres: AUDIO only from speakers this close (the server's interest
 * management), and the distance at which a client's volume reaches 0 (web/voice-chat/spatial.js).
 * The server sends the radius in force in WELCOME; this value is the default of both ends.
 */
export const HEARING_RADIUS_M = 25;

/**
 * Default limits. The server enforces them before buffering; WELCOME tells the client the ones it
 * needs (bundleIntervalMs, maxUsersPerRoom, hearingRadiusM). Every option is documented in
 * docs/protocol.md.
 */
export const DEFAULT_LIMITS = Object.freeze({
  /** Largest client frame in bytes (checked by ws from the frame header, before buffering). */
  maxFrameBytes: 16 * 1024,
  /** Users per room. */
  maxUsersPerRoom: 256,
  /** Sustained messages per second per client (token bucket). */
  maxMessagesPerSecond: 300,
  /** Token bucket burst, in messages. */
  messageBurst: 600,
  /** Longest display name, in characters (after trimming). */
  maxNameLength: 32,
  /** Longest room name, in characters. */
  maxRoomNameLength: 64,
  /** A connection that has not joined within this time is closed. */
  joinTimeoutMs: 10000,
  /** Server bundles each recipient's messages every this many ms. */
  bundleIntervalMs: 20,
  /** Media connections (MEDIA_ATTACH) are flushed this often: voice waits less in the relay. */
  mediaBundleIntervalMs: 10,
  /** A recipient whose socket buffers more than this is skipped for droppable traffic. */
  softBufferedBytes: 128 * 1024,
  /** A recipient whose socket buffers more than this is closed with ERR_SLOW_CLIENT. */
  hardBufferedBytes: 1024 * 1024,
  /**
   * Outgoing bytes buffered for all connections of the server together; over it, the connections
   * holding the most are closed with ERR_SLOW_CLIENT until the total is back under it.
   */
  maxTotalBufferedBytes: 128 * 1024 * 1024,
  /** WebSocket connections (main and media) per server; one more is closed with ERR_SERVER_FULL. */
  maxConnections: 2048,
  /** Sustained EXPRESSION messages per second per client (token bucket, beside maxMessagesPerSecond). */
  maxExpressionsPerSecond: 5,
  /** EXPRESSION token bucket burst, in messages. */
  expressionBurst: 20,
  /** Sustained PRESENCE and REACTION messages per second per client (token bucket). */
  maxPresencePerSecond: 5,
  /** PRESENCE and REACTION token bucket burst, in messages. */
  presenceBurst: 20,
  /** Sustained CHAT messages per second per client (token bucket). */
  maxChatsPerSecond: 2,
  /** CHAT token bucket burst, in messages. */
  chatBurst: 8,
  /** Coordinates must stay within +-worldExtent metres on x and z. */
  worldExtent: 10000,
  /** Interest management: full-rate state and mouth from avatars within this distance, metres. */
  nearRadiusM: 15,
  /** Audio only from speakers within this distance, metres (sent in WELCOME). */
  hearingRadiusM: HEARING_RADIUS_M,
  /** Reduced-rate state (at most every farStateIntervalMs) and mouth up to this distance. */
  viewRangeM: 60,
  farStateIntervalMs: 200,
  /** Beyond viewRangeM: the far crowd's positions at most this often. */
  crowdStateIntervalMs: 1000,
  /** Mouth frames between near and view range: one in this many. */
  farMouthDivisor: 3,
  /** A connection lost without a close frame keeps its seat (id, position, emotion) this long. */
  resumeGraceMs: 15000,
  /** Concurrent WebSocket connections from one address (IPv6: one /64); counted until the socket closes. */
  maxConnectionsPerAddress: 64,
  /** New WebSocket connections per minute from one address (token bucket, remembered until refilled). */
  maxConnectsPerMinute: 240,
  /** Wrong passcodes one address may try at once (then passcodeTriesPerMinutePerAddress) → ERR_PASSCODE_BACKOFF. */
  passcodeTriesBurstPerAddress: 5,
  /** Wrong passcodes per minute from one address once its burst is spent. */
  passcodeTriesPerMinutePerAddress: 3,
  /** Wrong passcodes one room takes at once, from all addresses together (then passcodeTriesPerMinutePerRoom). */
  passcodeTriesBurstPerRoom: 20,
  /** Wrong passcodes per minute for one room once its burst is spent. */
  passcodeTriesPerMinutePerRoom: 10,
  /** Open TCP sockets (HTTP and WebSocket) from one address; more are closed at the 'connection' event. */
  maxSocketsPerAddress: 256,
  /** An HTTP request whose headers have not all arrived after this long is answered 408 and closed. */
  headersTimeoutMs: 10000,
  /** An HTTP request (headers and body) not complete after this long is answered 408 and closed. */
  requestTimeoutMs: 30000,
  /** Joined WebSockets are pinged this often; one that has not answered the previous ping is closed. */
  pingIntervalMs: 30000,
  /**
   * Addresses of reverse proxies in front of the server (e.g. ['127.0.0.1'] for a TLS proxy on the
   * same machine): for their sockets the client's address is taken from X-Forwarded-For.
   */
  trustedProxies: [],
  /**
   * Rooms that are always public: a JOIN with a passcode gets ERR_ROOM_PUBLIC, so nobody can lock
   * the others out of them (issue 16 item 9). The lobby page's default room is the first.
   */
  publicRooms: ['lobby'],
  /**
   * Cluster: how long the first member of a room on a relay waits for the other relays to say
   * whether the room exists and is private; no answer in time → ERR_CLUSTER_UNAVAILABLE.
   */
  clusterSettingsTimeoutMs: 2000,
  /** Messages a connection may send while its JOIN waits for the cluster; more → ERR_RATE_LIMITED. */
  maxMessagesWhileJoining: 64,
  /** Origins allowed to open the WebSocket; null = the page's own origin (Origin host = Host). */
  allowedOrigins: null,
  /** Test switch: fraction of AUDIO packets the server drops on purpose (0 in production). */
  testDropAudioFraction: 0,
});

/**
 * Protocol errors: stable string code, numeric code on the wire, and the WebSocket close status.
 * Close statuses 4000-4999 are application-defined (RFC 6455 §7.4.2); oversized frames use the
 * standard 1009 "message too big" because ws rejects them from the frame header before buffering.
 */
export const ErrorCode = Object.freeze({
  ERR_MALFORMED_FRAME: { id: 1, status: 4001, text: 'frame is not a valid sequence of messages' },
  ERR_UNSUPPORTED_VERSION: { id: 2, status: 4002, text: 'unsupported protocol version' },
  ERR_FRAME_TOO_LARGE: { id: 3, status: 1009, text: 'frame exceeds maxFrameBytes' },
  ERR_UNKNOWN_TYPE: { id: 4, status: 4004, text: 'unknown message type' },
  ERR_BAD_PAYLOAD: { id: 5, status: 4005, text: 'payload does not match its message type' },
  ERR_NOT_JOINED: { id: 6, status: 4006, text: 'message sent before JOIN' },
  ERR_ALREADY_JOINED: { id: 7, status: 4007, text: 'JOIN sent twice' },
  ERR_ROOM_FULL: { id: 8, status: 4008, text: 'room has reached maxUsersPerRoom' },
  ERR_RATE_LIMITED: { id: 9, status: 4009, text: 'more messages than maxMessagesPerSecond' },
  ERR_NAME_INVALID: { id: 10, status: 4010, text: 'name is empty, too long or has control characters' },
  ERR_ROOM_INVALID: { id: 11, status: 4011, text: 'room name is empty, too long, not NFC-normalised or has characters other than letters, marks and digits of any script, spaces inside, _ and -' },
  ERR_TEXT_FRAME: { id: 12, status: 4012, text: 'text frames are not accepted; the protocol is binary' },
  ERR_JOIN_TIMEOUT: { id: 13, status: 4013, text: 'no JOIN within joinTimeoutMs' },
  ERR_SLOW_CLIENT: { id: 14, status: 4014, text: 'client reads too slowly; outbound buffer over hardBufferedBytes' },
  ERR_BAD_VALUE: { id: 15, status: 4015, text: 'value out of range (non-finite or outside the world)' },
  ERR_DIRECTION: { id: 16, status: 4016, text: 'message type may not be sent by a client' },
  ERR_PASSCODE: { id: 17, status: 4017, text: 'this room is private and the passcode does not match' },
  ERR_MEDIA_TOKEN: { id: 18, status: 4018, text: 'MEDIA_ATTACH names no current media token of a joined session from this address, or the connection has already joined or attached' },
  ERR_PASSCODE_BACKOFF: { id: 19, status: 4019, text: 'too many wrong passcodes from this address or for this room; try again later' },
  ERR_SERVER_FULL: { id: 20, status: 4020, text: 'the server has reached maxConnections' },
  ERR_CLUSTER_UNAVAILABLE: { id: 21, status: 4021, text: 'the other relays did not say in time whether this room is private; try again' },
  ERR_ROOM_PUBLIC: { id: 22, status: 4022, text: 'this room is always public: join it without a passcode' },
  ERR_PROFILE_PROOF: { id: 23, status: 4023, text: 'the JOIN does not prove that its sender may wear this profile' },
});

/** Error code name by numeric id. */
export const ErrorCodeById = Object.freeze(
  Object.fromEntries(Object.entries(ErrorCode).map(([name, e]) => [e.id, name])),
);
/** Error code name by close status (4xxx and 1009). */
export const ErrorCodeByStatus = Object.freeze(
  Object.fromEntries(Object.entries(ErrorCode).map(([name, e]) => [e.status, name])),
);

/** A protocol violation with a stable `code` (e.g. 'ERR_BAD_PAYLOAD'). */
export class ProtocolError extends Error {
  /**
   * @param {keyof typeof ErrorCode} code
   * @param {string} [detail] what exactly was wrong
   */
  constructor(code, detail) {
    const entry = ErrorCode[code];
    if (!entry) throw new TypeError(`unknown protocol error code ${code}`);
    super(detail ? `${code}: ${entry.text} (${detail})` : `${code}: ${entry.text}`);
    this.name = 'ProtocolError';
    this.code = code;
    this.status = entry.status;
    this.detail = detail ?? '';
  }
}

const textEncoder = new TextEncoder();
const textDecoder = new TextDecoder('utf-8', { fatal: true });

/** Most AU weights one EXPRESSION may carry (each AU at most once). */
export const MAX_EXPRESSION_AUS = 64;

/**
 * Checks a position and heading: finite, and |x|, |y|, |z| within `worldExtent` metres. Used for
 * client STATE and JOIN and for what other relays send (protocol/cluster.js), so that no
 * coordinate from outside ever reaches the interest grid.
 * @param {{position:number[], heading:number}} s
 * @param {number} [worldExtent=DEFAULT_LIMITS.worldExtent]
 * @throws {ProtocolError} ERR_BAD_VALUE
 */
export function checkInWorld(s, worldExtent = DEFAULT_LIMITS.worldExtent) {
  const finite = s.position.every(Number.isFinite) && Number.isFinite(s.heading);
  if (!finite || Math.abs(s.position[0]) > worldExtent || Math.abs(s.position[1]) > worldExtent || Math.abs(s.position[2]) > worldExtent) {
    throw new ProtocolError('ERR_BAD_VALUE', `position ${s.position.join(',')} heading ${s.heading}, allowed |x|, |y|, |z| <= ${worldExtent}`);
  }
}

/**
 * Gaze on the wire (issue 19): where the sender looks, relative to its heading. `target` is the id
 * of the person looked at (0 on the wire = nobody), so that every viewer aims the eyes at where
 * that person is in its own view (at its own camera when it is the one looked at); `yaw` and
 * `pitch` are the direction in whole degrees (i8 each), for viewers who do not know the target and
 * for a gaze at nobody. Yaw grows to the sender's left (as heading does), pitch upwards.
 */
export const GAZE_BYTES = 6;
/** Largest |yaw| of a gaze on the wire, degrees: further round, the avatar would have turned. */
export const GAZE_MAX_YAW_DEG = 90;
/** Largest |pitch| of a gaze on the wire, degrees. */
export const GAZE_MAX_PITCH_DEG = 60;
/** A gaze at nothing in particular: straight ahead along the heading. */
export const GAZE_AHEAD = Object.freeze({ target: null, yaw: 0, pitch: 0 });

/**
 * Checks a decoded gaze against its sender: nobody looks at themselves (a client's own id as its
 * target is a bug or a forgery). Used by the relay for client STATE and for what other relays send.
 * @param {{target:number|null}} gaze @param {number} senderId
 * @throws {ProtocolError} ERR_BAD_VALUE
 */
export function checkGaze(gaze, senderId) {
  if (gaze.target !== null && gaze.target === senderId) throw new ProtocolError('ERR_BAD_VALUE', `gaze target ${gaze.target} is the sender itself`);
}

/** Sizes of fixed payloads. */
export const STATE_BYTES = 16 + GAZE_BYTES; // x, y, z, heading as f32, then the gaze
export const USER_ID_BYTES = 4;

/**
 * Growable little-endian byte writer.
 */
export class ByteWriter {
  /** @param {number} [capacity=256] */
  constructor(capacity = 256) {
    this.bytes = new Uint8Array(capacity);
    this.view = new DataView(this.bytes.buffer);
    this.length = 0;
  }
  /** @param {number} n bytes about to be written */
  reserve(n) {
    if (this.length + n <= this.bytes.length) return;
    let cap = this.bytes.length * 2;
    while (cap < this.length + n) cap *= 2;
    const next = new Uint8Array(cap);
    next.set(this.bytes.subarray(0, this.length));
    this.bytes = next;
    this.view = new DataView(next.buffer);
  }
  u8(v) { this.reserve(1); this.view.setUint8(this.length, v); this.length += 1; return this; }
  u16(v) { this.reserve(2); this.view.setUint16(this.length, v, true); this.length += 2; return this; }
  u32(v) { this.reserve(4); this.view.setUint32(this.length, v, true); this.length += 4; return this; }
  f32(v) { this.reserve(4); this.view.setFloat32(this.length, v, true); this.length += 4; return this; }
  f64(v) { this.reserve(8); this.view.setFloat64(this.length, v, true); this.length += 8; return this; }
  /** @param {Uint8Array} b */
  raw(b) { this.reserve(b.length); this.bytes.set(b, this.length); this.length += b.length; return this; }
  /** UTF-8 string with a u8 byte-length prefix (at most 255 bytes). */
  str8(s) {
    const b = textEncoder.encode(s);
    if (b.length > 255) throw new RangeError(`string of ${b.length} bytes exceeds 255`);
    return this.u8(b.length).raw(b);
  }
  /** UTF-8 string with a u16 byte-length prefix (at most 65535 bytes). */
  str16(s) {
    const b = textEncoder.encode(s);
    if (b.length > 0xffff) throw new RangeError(`string of ${b.length} bytes exceeds 65535`);
    return this.u16(b.length).raw(b);
  }
  /** @returns {Uint8Array} a view of what was written */
  finish() { return this.bytes.subarray(0, this.length); }
}

/**
 * Bounds-checked little-endian reader over one payload. Reading past the end throws
 * ERR_BAD_PAYLOAD, so a truncated message can never be half-applied.
 */
export class ByteReader {
  /** @param {Uint8Array} bytes */
  constructor(bytes) {
    this.bytes = bytes;
    this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.offset = 0;
  }
  need(n, what) {
    if (this.offset + n > this.bytes.length) {
      throw new ProtocolError('ERR_BAD_PAYLOAD', `truncated ${what}: need ${n} bytes at offset ${this.offset}, payload has ${this.bytes.length}`);
    }
  }
  u8(what = 'u8') { this.need(1, what); return this.view.getUint8(this.offset++); }
  u16(what = 'u16') { this.need(2, what); const v = this.view.getUint16(this.offset, true); this.offset += 2; return v; }
  u32(what = 'u32') { this.need(4, what); const v = this.view.getUint32(this.offset, true); this.offset += 4; return v; }
  f32(what = 'f32') { this.need(4, what); const v = this.view.getFloat32(this.offset, true); this.offset += 4; return v; }
  f64(what = 'f64') { this.need(8, what); const v = this.view.getFloat64(this.offset, true); this.offset += 8; return v; }
  raw(n, what = 'bytes') { this.need(n, what); const b = this.bytes.subarray(this.offset, this.offset + n); this.offset += n; return b; }
  str8(what = 'string') {
    const n = this.u8(`${what} length`);
    const b = this.raw(n, what);
    try { return textDecoder.decode(b); } catch { throw new ProtocolError('ERR_BAD_PAYLOAD', `${what} is not valid UTF-8`); }
  }
  str16(what = 'string') {
    const n = this.u16(`${what} length`);
    const b = this.raw(n, what);
    try { return textDecoder.decode(b); } catch { throw new ProtocolError('ERR_BAD_PAYLOAD', `${what} is not valid UTF-8`); }
  }
  get remaining() { return this.bytes.length - this.offset; }
  /** Throws when bytes are left over: every payload has an exact layout. */
  end(what) {
    if (this.offset !== this.bytes.length) {
      throw new ProtocolError('ERR_BAD_PAYLOAD', `${what}: ${this.bytes.length - this.offset} unexpected trailing bytes`);
    }
  }
}

/**
 * Encodes one message (header + payload).
 * @param {number} type a MsgType value
 * @param {Uint8Array} payload
 * @returns {Uint8Array}
 */
export function encodeMessage(type, payload) {
  if (payload.length > MAX_MESSAGE_PAYLOAD) throw new RangeError(`payload of ${payload.length} bytes exceeds ${MAX_MESSAGE_PAYLOAD}`);
  const out = new Uint8Array(MESSAGE_HEADER_BYTES + payload.length);
  out[0] = type;
  out[1] = payload.length & 0xff;
  out[2] = payload.length >>> 8;
  out.set(payload, MESSAGE_HEADER_BYTES);
  return out;
}

/**
 * Joins encoded messages into one frame: version byte + messages.
 * @param {Uint8Array[]} messages outputs of encodeMessage
 * @returns {Uint8Array}
 */
export function encodeFrame(messages) {
  let total = FRAME_HEADER_BYTES;
  for (const m of messages) total += m.length;
  const out = new Uint8Array(total);
  out[0] = PROTOCOL_VERSION;
  let o = FRAME_HEADER_BYTES;
  for (const m of messages) { out.set(m, o); o += m.length; }
  return out;
}

/**
 * Splits a frame into messages without copying payloads.
 * @param {Uint8Array} frame
 * @returns {{type:number, payload:Uint8Array}[]}
 * @throws {ProtocolError} ERR_MALFORMED_FRAME or ERR_UNSUPPORTED_VERSION
 */
export function decodeFrame(frame) {
  if (frame.length < FRAME_HEADER_BYTES + MESSAGE_HEADER_BYTES) {
    throw new ProtocolError('ERR_MALFORMED_FRAME', `frame of ${frame.length} bytes is shorter than one message header`);
  }
  if (frame[0] !== PROTOCOL_VERSION) {
    throw new ProtocolError('ERR_UNSUPPORTED_VERSION', `got version ${frame[0]}, this server speaks ${PROTOCOL_VERSION}`);
  }
  const messages = [];
  let o = FRAME_HEADER_BYTES;
  while (o < frame.length) {
    if (o + MESSAGE_HEADER_BYTES > frame.length) {
      throw new ProtocolError('ERR_MALFORMED_FRAME', `${frame.length - o} stray bytes after message ${messages.length}`);
    }
    const type = frame[o];
    const len = frame[o + 1] | (frame[o + 2] << 8);
    const start = o + MESSAGE_HEADER_BYTES;
    if (start + len > frame.length) {
      throw new ProtocolError('ERR_MALFORMED_FRAME', `message ${messages.length} declares ${len} payload bytes, ${frame.length - start} remain`);
    }
    messages.push({ type, payload: frame.subarray(start, start + len) });
    o = start + len;
  }
  return messages;
}

// ---------------------------------------------------------------------------------------------
// Payload codecs. encodeX returns a payload (no header); decodeX takes a payload and validates it.
// ---------------------------------------------------------------------------------------------

/** Emotion intensity is quantised to u8: 0..255 maps to 0..1. */
const quantUnit = (v) => Math.max(0, Math.min(255, Math.round(v * 255)));

function writeState(w, s) {
  w.f32(s.position[0]).f32(s.position[1]).f32(s.position[2]).f32(s.heading);
}
function readState(r, what) {
  const position = [r.f32(`${what} x`), r.f32(`${what} y`), r.f32(`${what} z`)];
  const heading = r.f32(`${what} heading`);
  return { position, heading };
}

/**
 * @typedef {object} Gaze
 * @property {number|null} target id of the person looked at, or null
 * @property {number} yaw degrees from the heading, + to the left (|yaw| <= GAZE_MAX_YAW_DEG)
 * @property {number} pitch degrees, + up (|pitch| <= GAZE_MAX_PITCH_DEG)
 */

/**
 * Writes a gaze: target (u32, 0 = none), yaw and pitch (i8, whole degrees, clamped to the limits).
 * @param {ByteWriter} w @param {Gaze} [g=GAZE_AHEAD]
 * @throws {RangeError} a target that is not a u32 id, or a NaN angle
 */
function writeGaze(w, g = GAZE_AHEAD) {
  const target = g.target ?? 0;
  if (!Number.isInteger(target) || target < 0 || target > 0xffffffff) throw new RangeError(`gaze target ${target} is not a user id`);
  if (Number.isNaN(g.yaw) || Number.isNaN(g.pitch)) throw new RangeError(`gaze yaw ${g.yaw} pitch ${g.pitch} is not a direction`);
  const deg = (v, max) => Math.max(-max, Math.min(max, Math.round(v ?? 0)));
  const yaw = deg(g.yaw, GAZE_MAX_YAW_DEG);
  const pitch = deg(g.pitch, GAZE_MAX_PITCH_DEG);
  w.u32(target).u8(yaw & 0xff).u8(pitch & 0xff);
}
/**
 * @param {ByteReader} r
 * @returns {Gaze}
 * @throws {ProtocolError} ERR_BAD_PAYLOAD (truncated), ERR_BAD_VALUE (an angle past its limit)
 */
function readGaze(r) {
  const target = r.u32('gaze target');
  const yaw = (r.u8('gaze yaw') << 24) >> 24;
  const pitch = (r.u8('gaze pitch') << 24) >> 24;
  if (Math.abs(yaw) > GAZE_MAX_YAW_DEG) throw new ProtocolError('ERR_BAD_VALUE', `gaze yaw ${yaw} degrees, allowed -${GAZE_MAX_YAW_DEG}..${GAZE_MAX_YAW_DEG}`);
  if (Math.abs(pitch) > GAZE_MAX_PITCH_DEG) throw new ProtocolError('ERR_BAD_VALUE', `gaze pitch ${pitch} degrees, allowed -${GAZE_MAX_PITCH_DEG}..${GAZE_MAX_PITCH_DEG}`);
  return { target: target === 0 ? null : target, yaw, pitch };
}

/**
 * @typedef {object} Expression
 * @property {number} emotion emotion id (index into EMOTIONS; ids above 6 are custom emotions)
 * @property {number} intensity 0..1
 * @property {Object<string, number>} [aus] AU weights 0..1 keyed 'AU12'; carried for custom emotions
 * @property {object|null} [balloon] the user's own balloon reaction (emotions.json `balloon`
 *   fields), carried when it differs from the standard one
 * @property {string} [label] a custom emotion's name as its user gave it ('' for the standard
 *   ones), so that the others see "giggle", not an id; at most MAX_EMOTION_LABEL characters
 */

/** Longest custom emotion name on the wire, characters. */
export const MAX_EMOTION_LABEL = 32;

/**
 * The balloon reaction parameters on the wire, in order, with their allowed ranges (the fields of
 * static/models/emotions.json `balloon`; the tint travels as three 0..1 components).
 */
export const BALLOON_PARAMS = Object.freeze([
  ['scale', 0.2, 5], ['scaleTimeS', 0, 60], ['tintR', 0, 1], ['tintG', 0, 1], ['tintB', 0, 1], ['tintAmount', 0, 1],
  ['bounceAmplitudeM', 0, 5], ['bounceHz', 0, 30], ['swayPitchDeg', -90, 90], ['swayRollDeg', -90, 90], ['swayHz', 0, 30],
  ['tiltForwardDeg', -90, 90], ['yawAwayDeg', -180, 180], ['shiverAmplitudeM', 0, 2], ['shiverHz', 0, 60], ['sinkM', -5, 5],
]);

const hex2 = (v) => Math.round(Math.max(0, Math.min(1, v)) * 255).toString(16).padStart(2, '0');

function writeBalloon(w, b) {
  if (!b) return w.u8(0);
  const tint = /^#([0-9a-f]{6})$/i.exec(b.tint ?? '#ffffff')?.[1] ?? 'ffffff';
  const rgb = [0, 2, 4].map((i) => parseInt(tint.slice(i, i + 2), 16) / 255);
  const value = { ...b, tintR: rgb[0], tintG: rgb[1], tintB: rgb[2] };
  w.u8(BALLOON_PARAMS.length);
  for (const [name] of BALLOON_PARAMS) w.f32(value[name] ?? 0);
}

function readBalloon(r) {
  const n = r.u8('balloon parameter count');
  if (n === 0) return null;
  if (n !== BALLOON_PARAMS.length) throw new ProtocolError('ERR_BAD_PAYLOAD', `balloon block of ${n} parameters, expected 0 or ${BALLOON_PARAMS.length}`);
  const v = {};
  for (const [name, lo, hi] of BALLOON_PARAMS) {
    const x = r.f32(`balloon ${name}`);
    if (!(x >= lo && x <= hi)) throw new ProtocolError('ERR_BAD_VALUE', `balloon ${name} = ${x}, allowed ${lo}..${hi}`);
    v[name] = x;
  }
  const { tintR, tintG, tintB, ...rest } = v;
  return { ...rest, tint: `#${hex2(tintR)}${hex2(tintG)}${hex2(tintB)}` };
}

function writeExpression(w, e) {
  w.u8(e.emotion).u8(quantUnit(e.intensity ?? 1));
  const aus = Object.entries(e.aus ?? {});
  w.u8(aus.length);
  for (const [key, weight] of aus) {
    const n = Number(key.replace(/^AU/, ''));
    if (!Number.isInteger(n) || n < 0 || n > 255) throw new RangeError(`bad AU key ${key}`);
    w.u8(n).u8(quantUnit(weight));
  }
  writeBalloon(w, e.balloon);
  w.str8([...String(e.label ?? '')].slice(0, MAX_EMOTION_LABEL).join(''));
}
function readExpression(r) {
  const emotion = r.u8('emotion');
  const intensity = r.u8('intensity') / 255;
  const count = r.u8('AU count');
  if (count > MAX_EXPRESSION_AUS) throw new ProtocolError('ERR_BAD_PAYLOAD', `${count} AU weights, at most ${MAX_EXPRESSION_AUS}`);
  const aus = {};
  for (let i = 0; i < count; i++) {
    const n = r.u8('AU number');
    const key = `AU${n}`;
    // one weight per AU (issue 16 item 10: 255 copies of AU12 were accepted)
    if (key in aus) throw new ProtocolError('ERR_BAD_PAYLOAD', `${key} appears more than once in one expression`);
    aus[key] = r.u8('AU weight') / 255;
  }
  const balloon = readBalloon(r);
  const label = r.str8('emotion label');
  // eslint-disable-next-line no-control-regex
  if ([...label].length > MAX_EMOTION_LABEL || /[\u0000-\u001f\u007f-\u009f]/.test(label)) {
    throw new ProtocolError('ERR_BAD_VALUE', `emotion label of ${[...label].length} characters or with control characters (at most ${MAX_EMOTION_LABEL}, none)`);
  }
  return { emotion, intensity, aus, balloon, label };
}

/**
 * @typedef {object} UserRecord
 * @property {number} id server-assigned user id
 * @property {string} name
 * @property {number[]} position [x, y, z] metres
 * @property {number} heading radians, 0 = facing -z, growing counter-clockwise seen from above
 * @property {Expression} expression
 * @property {string} profileId saved profile whose face and texture peers fetch over HTTP ('' = none)
 * @property {import('./look.js').Look} look balloon colour and face style
 * @property {boolean} muted the user's microphone is muted
 */

/**
 * Look and presence flags: balloon colour (r, g, b u8), face style (u8, FACE_STYLES index), flags
 * (u8, PresenceFlag bits; the others must be 0). Five bytes.
 * @param {ByteWriter} w
 * @param {{look?: import('./look.js').Look, muted?: boolean}} p
 */
function writePresence(w, p) {
  const look = normaliseLook(p.look) ?? DEFAULT_LOOK;
  for (const i of [1, 3, 5]) w.u8(parseInt(look.balloonColor.slice(i, i + 2), 16));
  w.u8(FACE_STYLES.indexOf(look.faceStyle)).u8(p.muted ? PresenceFlag.MUTED : 0);
}
function readPresence(r) {
  const rgb = [r.u8('balloon red'), r.u8('balloon green'), r.u8('balloon blue')];
  const style = r.u8('face style');
  const flags = r.u8('presence flags');
  if (style >= FACE_STYLES.length) throw new ProtocolError('ERR_BAD_VALUE', `face style ${style} is not 0..${FACE_STYLES.length - 1}`);
  if (flags & ~PresenceFlag.MUTED) throw new ProtocolError('ERR_BAD_VALUE', `presence flags 0x${flags.toString(16)} set unknown bits`);
  const balloonColor = `#${rgb.map((v) => v.toString(16).padStart(2, '0')).join('')}`;
  return { look: { balloonColor, faceStyle: FACE_STYLES[style] }, muted: Boolean(flags & PresenceFlag.MUTED) };
}

function writeUser(w, u) {
  w.u32(u.id).str8(u.name);
  writeState(w, u);
  writeExpression(w, u.expression);
  w.str8(u.profileId ?? '');
  writePresence(w, u);
}
function readUser(r) {
  const id = r.u32('user id');
  const name = r.str8('name');
  const { position, heading } = readState(r, 'user');
  const expression = readExpression(r);
  const profileId = r.str8('profile id');
  const { look, muted } = readPresence(r);
  return { id, name, position, heading, expression, profileId, look, muted };
}

/**
 * JOIN payload: room (str8), name (str8), initial state (16 B), expression, profileId (str8),
 * passcode (str8, '' = none), resumeToken (str8, '' = a new seat), profileProof (str8: that the
 * sender may wear profileId, protocol/profile-proof.js; '' without a profile), look and presence
 * flags (5 B, see PRESENCE).
 * @param {{room:string, name:string, position:number[], heading:number, expression?:Expression,
 *   profileId?:string, passcode?:string, resumeToken?:string, profileProof?:string,
 *   look?:import('./look.js').Look, muted?:boolean}} j
 */
export function encodeJoin(j) {
  const w = new ByteWriter(160);
  w.str8(j.room).str8(j.name);
  writeState(w, j);
  writeExpression(w, j.expression ?? { emotion: 0, intensity: 0 });
  w.str8(j.profileId ?? '').str8(j.passcode ?? '').str8(j.resumeToken ?? '').str8(j.profileProof ?? '');
  writePresence(w, j);
  return w.finish();
}
/** @param {Uint8Array} p */
export function decodeJoin(p) {
  const r = new ByteReader(p);
  const room = r.str8('room');
  const name = r.str8('name');
  const { position, heading } = readState(r, 'join');
  const expression = readExpression(r);
  const profileId = r.str8('profile id');
  const passcode = r.str8('passcode');
  const resumeToken = r.str8('resume token');
  const profileProof = r.str8('profile proof');
  const { look, muted } = readPresence(r);
  r.end('JOIN');
  return { room, name, position, heading, expression, profileId, passcode, resumeToken, profileProof, look, muted };
}

/**
 * WELCOME payload: your id (u32), server time (f64 ms), bundle interval (u16 ms),
 * max users per room (u16), hearing radius (f32 m), user count (u16), then that many user records
 * (you included), then the resume token (str8) that re-claims this seat after a lost connection,
 * and the media token (str8) that attaches one media connection (MEDIA_ATTACH; single use, from
 * this address).
 * @param {{selfId:number, serverTimeMs:number, bundleIntervalMs:number, maxUsersPerRoom:number, hearingRadiusM?:number, users:UserRecord[], resumeToken?:string, mediaToken?:string}} m
 *   hearingRadiusM defaults to HEARING_RADIUS_M
 * @throws {RangeError} a hearing radius that is not a finite number > 0
 */
export function encodeWelcome(m) {
  const hearingRadiusM = m.hearingRadiusM ?? HEARING_RADIUS_M;
  if (!(Number.isFinite(hearingRadiusM) && hearingRadiusM > 0)) throw new RangeError(`hearing radius ${hearingRadiusM} m is not a finite number > 0`);
  const w = new ByteWriter(64 + m.users.length * 56);
  w.u32(m.selfId).f64(m.serverTimeMs).u16(m.bundleIntervalMs).u16(m.maxUsersPerRoom).f32(hearingRadiusM).u16(m.users.length);
  for (const u of m.users) writeUser(w, u);
  w.str8(m.resumeToken ?? '').str8(m.mediaToken ?? '');
  return w.finish();
}
/**
 * @param {Uint8Array} p
 * @throws {ProtocolError} ERR_BAD_PAYLOAD (layout), ERR_BAD_VALUE (a hearing radius that is not a
 *   finite number > 0)
 */
export function decodeWelcome(p) {
  const r = new ByteReader(p);
  const selfId = r.u32('self id');
  const serverTimeMs = r.f64('server time');
  const bundleIntervalMs = r.u16('bundle interval');
  const maxUsersPerRoom = r.u16('max users');
  const hearingRadiusM = r.f32('hearing radius');
  if (!(Number.isFinite(hearingRadiusM) && hearingRadiusM > 0)) throw new ProtocolError('ERR_BAD_VALUE', `hearing radius ${hearingRadiusM} m`);
  const n = r.u16('user count');
  const users = [];
  for (let i = 0; i < n; i++) users.push(readUser(r));
  const resumeToken = r.str8('resume token');
  const mediaToken = r.str8('media token');
  r.end('WELCOME');
  return { selfId, serverTimeMs, bundleIntervalMs, maxUsersPerRoom, hearingRadiusM, users, resumeToken, mediaToken };
}

/** MEDIA_ATTACH payload: a media token from WELCOME or MEDIA_READY (str8). @param {string} token */
export function encodeMediaAttach(token) { return new ByteWriter(4 + token.length * 3).str8(token).finish(); }
/** @param {Uint8Array} p */
export function decodeMediaAttach(p) { const r = new ByteReader(p); const token = r.str8('token'); r.end('MEDIA_ATTACH'); return token; }

/**
 * MEDIA_READY payload: the session id (u32), the media token for the next MEDIA_ATTACH (str8:
 * the one just used is spent).
 * @param {number} id @param {string} nextMediaToken
 */
export function encodeMediaReady(id, nextMediaToken) { return new ByteWriter(40).u32(id).str8(nextMediaToken).finish(); }
/** @param {Uint8Array} p @returns {{sessionId:number, nextMediaToken:string}} */
export function decodeMediaReady(p) {
  const r = new ByteReader(p);
  const sessionId = r.u32('session id');
  const nextMediaToken = r.str8('next media token');
  r.end('MEDIA_READY');
  return { sessionId, nextMediaToken };
}

/** PEER_JOINED payload: one user record. @param {UserRecord} u */
export function encodePeerJoined(u) { const w = new ByteWriter(56); writeUser(w, u); return w.finish(); }
/** @param {Uint8Array} p */
export function decodePeerJoined(p) { const r = new ByteReader(p); const u = readUser(r); r.end('PEER_JOINED'); return u; }

/** PEER_LEFT payload: user id (u32). @param {number} id */
export function encodePeerLeft(id) { return new ByteWriter(4).u32(id).finish(); }
/** @param {Uint8Array} p */
export function decodePeerLeft(p) { const r = new ByteReader(p); const id = r.u32('user id'); r.end('PEER_LEFT'); return id; }

/**
 * STATE payload from a client: x, y, z, heading (f32 each), then the gaze (target u32, yaw i8,
 * pitch i8): STATE_BYTES (22) exactly.
 * @param {{position:number[], heading:number, gaze?:Gaze}} s gaze defaults to GAZE_AHEAD
 */
export function encodeState(s) {
  const w = new ByteWriter(STATE_BYTES);
  writeState(w, s);
  writeGaze(w, s.gaze ?? GAZE_AHEAD);
  return w.finish();
}
/**
 * @param {Uint8Array} p
 * @returns {{position:number[], heading:number, gaze:Gaze}}
 * @throws {ProtocolError} ERR_BAD_PAYLOAD (not STATE_BYTES long), ERR_BAD_VALUE (a gaze angle past
 *   its limit; positions are checked by {@link checkInWorld})
 */
export function decodeState(p) {
  if (p.length !== STATE_BYTES) throw new ProtocolError('ERR_BAD_PAYLOAD', `STATE payload of ${p.length} bytes, expected ${STATE_BYTES}`);
  const r = new ByteReader(p);
  const s = readState(r, 'state');
  const gaze = readGaze(r);
  r.end('STATE');
  return { ...s, gaze };
}

/** EXPRESSION payload from a client: emotion (u8), intensity (u8), AU count (u8), (AU u8, weight u8)*. */
export function encodeExpression(e) { const w = new ByteWriter(8); writeExpression(w, e); return w.finish(); }
/** @param {Uint8Array} p */
export function decodeExpression(p) { const r = new ByteReader(p); const e = readExpression(r); r.end('EXPRESSION'); return e; }

/**
 * PRESENCE payload: look and presence flags (5 B; layout in docs/protocol.md).
 * @param {{look: import('./look.js').Look, muted: boolean}} p
 */
export function encodePresence(p) { const w = new ByteWriter(5); writePresence(w, p); return w.finish(); }
/**
 * @param {Uint8Array} p
 * @returns {{look: import('./look.js').Look, muted: boolean}}
 * @throws {ProtocolError} ERR_BAD_PAYLOAD (layout), ERR_BAD_VALUE (unknown style or flag bits)
 */
export function decodePresence(p) { const r = new ByteReader(p); const v = readPresence(r); r.end('PRESENCE'); return v; }

/**
 * A chat message's text as sent: trimmed, NFC, 1..maxChars characters, no control characters
 * other than line breaks (at most 8 lines).
 * @param {unknown} text
 * @param {number} [maxChars=MAX_CHAT_CHARS]
 * @returns {{text: string}|{error: string}} the text, or why it cannot be sent (plain words)
 */
export function checkChatText(text, maxChars = MAX_CHAT_CHARS) {
  const t = String(text ?? '').trim().normalize('NFC');
  const n = [...t].length;
  if (n === 0) return { error: 'The message is empty.' };
  if (n > maxChars) return { error: `The message is ${n} characters long; the limit is ${maxChars}.` };
  // eslint-disable-next-line no-control-regex
  if (/[\u0000-\u0009\u000b-\u001f\u007f-\u009f]/.test(t)) return { error: 'The message has control characters.' };
  if (t.split('\n').length > 8) return { error: 'The message has more than 8 lines.' };
  return { text: t };
}
/** CHAT payload: the text (str16). @param {string} text checked by {@link checkChatText} */
export function encodeChat(text) {
  const c = checkChatText(text);
  if ('error' in c) throw new RangeError(c.error);
  return new ByteWriter(8 + c.text.length * 3).str16(c.text).finish();
}
/**
 * @param {Uint8Array} p
 * @returns {string}
 * @throws {ProtocolError} ERR_BAD_PAYLOAD (layout, or text that {@link checkChatText} refuses
 *   or that is not in its checked form)
 */
export function decodeChat(p) {
  const r = new ByteReader(p);
  const raw = r.str16('chat text');
  r.end('CHAT');
  const c = checkChatText(raw);
  if ('error' in c) throw new ProtocolError('ERR_BAD_PAYLOAD', `chat: ${c.error}`);
  if (c.text !== raw) throw new ProtocolError('ERR_BAD_PAYLOAD', 'chat text is not trimmed and NFC-normalised');
  return c.text;
}
/** REACTION payload: index into REACTIONS (u8). @param {string} emoji one of REACTIONS */
export function encodeReaction(emoji) {
  const i = REACTIONS.indexOf(emoji);
  if (i < 0) throw new RangeError(`reaction ${emoji} is not one of ${REACTIONS.join(' ')}`);
  return new ByteWriter(1).u8(i).finish();
}
/** @param {Uint8Array} p @returns {string} the emoji */
export function decodeReaction(p) {
  const r = new ByteReader(p);
  const i = r.u8('reaction');
  r.end('REACTION');
  if (i >= REACTIONS.length) throw new ProtocolError('ERR_BAD_VALUE', `reaction ${i} is not 0..${REACTIONS.length - 1}`);
  return REACTIONS[i];
}

/**
 * Relayed payloads (S2C STATE, EXPRESSION, MOUTH, AUDIO, PRESENCE, CHAT, REACTION) are the sender's payload prefixed by the
 * sender's id, which the server writes: a client can never speak for another id.
 * @param {number} senderId
 * @param {Uint8Array} payload
 * @returns {Uint8Array} a complete message (header included)
 */
export function encodeRelayed(type, senderId, payload) {
  const len = USER_ID_BYTES + payload.length;
  const out = new Uint8Array(MESSAGE_HEADER_BYTES + len);
  out[0] = type;
  out[1] = len & 0xff;
  out[2] = len >>> 8;
  out[3] = senderId & 0xff;
  out[4] = (senderId >>> 8) & 0xff;
  out[5] = (senderId >>> 16) & 0xff;
  out[6] = senderId >>> 24;
  out.set(payload, MESSAGE_HEADER_BYTES + USER_ID_BYTES);
  return out;
}
/**
 * @param {Uint8Array} p relayed payload
 * @returns {{senderId:number, payload:Uint8Array}}
 */
export function decodeRelayed(p) {
  if (p.length < USER_ID_BYTES) throw new ProtocolError('ERR_BAD_PAYLOAD', `relayed payload of ${p.length} bytes has no sender id`);
  const senderId = (p[0] | (p[1] << 8) | (p[2] << 16) | (p[3] << 24)) >>> 0;
  return { senderId, payload: p.subarray(USER_ID_BYTES) };
}

/** ERROR payload: code id (u16), message (str8). */
export function encodeError(code, detail = '') {
  const entry = ErrorCode[code];
  let text = `${code}: ${detail || entry.text}`;
  while (textEncoder.encode(text).length > 255) text = text.slice(0, -1);
  return new ByteWriter(64).u16(entry.id).str8(text).finish();
}
/** @param {Uint8Array} p */
export function decodeError(p) {
  const r = new ByteReader(p);
  const id = r.u16('error code');
  const message = r.str8('error message');
  return { code: ErrorCodeById[id] ?? `ERR_UNKNOWN_${id}`, message };
}

/** Mouth parameters per MOUTH message (static/models/mouth.json). */
export const MOUTH_VALUES = 13;
/** MOUTH payload size: capture sample (u32), 13 values (u8), vowel (u8), level (u8), pitch (u8). */
export const MOUTH_BYTES = 4 + MOUTH_VALUES + 3;
/**
 * The pitch byte of MOUTH (issue 19): OFF (0) when the sender does not share its prosody (the
 * option is off: receivers show none), UNVOICED (1) for a frame without pitch, else the voice's
 * F0 as `MOUTH_PITCH_BASE_HZ * 2 ** ((q - 2) / MOUTH_PITCH_STEPS_PER_OCTAVE)` (quarter
 * semitones from 50 Hz: 2..255 cover 50-1932 Hz). web/voice-chat/mouth-codec.js quantises it.
 */
export const MOUTH_PITCH = Object.freeze({ OFF: 0, UNVOICED: 1, BASE_HZ: 50, STEPS_PER_OCTAVE: 48 });
/** Key shapes in wire order (the vowel byte indexes it). */
export { VOWELS };
/** Capture timestamps count samples at this rate on the sender's audio clock (u32, wraps after 74 h). */
export const CAPTURE_CLOCK_HZ = 16000;
/** Largest Opus packet carried in one AUDIO message. */
export const MAX_OPUS_BYTES = 1275;

/**
 * MOUTH payload. Values are already quantised to u8 (see web/voice-chat/mouth-codec.js).
 * @param {{captureSample:number, values:Uint8Array|number[], vowel:number, level:number, pitch?:number}} m
 *   pitch: the MOUTH_PITCH byte (default OFF)
 */
export function encodeMouth(m) {
  if (m.values.length !== MOUTH_VALUES) throw new RangeError(`expected ${MOUTH_VALUES} mouth values, got ${m.values.length}`);
  const w = new ByteWriter(MOUTH_BYTES).u32(m.captureSample >>> 0);
  for (const v of m.values) w.u8(v);
  return w.u8(m.vowel).u8(m.level).u8(m.pitch ?? MOUTH_PITCH.OFF).finish();
}
/** @param {Uint8Array} p */
export function decodeMouth(p) {
  if (p.length !== MOUTH_BYTES) throw new ProtocolError('ERR_BAD_PAYLOAD', `MOUTH payload of ${p.length} bytes, expected ${MOUTH_BYTES}`);
  const r = new ByteReader(p);
  const captureSample = r.u32('capture sample');
  const values = r.raw(MOUTH_VALUES, 'mouth values');
  const vowel = r.u8('vowel');
  const level = r.u8('level');
  const pitch = r.u8('pitch');
  if (vowel >= VOWELS.length) throw new ProtocolError('ERR_BAD_PAYLOAD', `vowel ${vowel} is not 0..${VOWELS.length - 1}`);
  return { captureSample, values, vowel, level, pitch };
}

/**
 * AUDIO payload: capture sample of the packet's first sample (u32), then one Opus packet.
 * @param {{captureSample:number, opus:Uint8Array}} a
 */
export function encodeAudio(a) {
  if (a.opus.length < 1 || a.opus.length > MAX_OPUS_BYTES) throw new RangeError(`Opus packet of ${a.opus.length} bytes (1..${MAX_OPUS_BYTES})`);
  return new ByteWriter(4 + a.opus.length).u32(a.captureSample >>> 0).raw(a.opus).finish();
}
/** @param {Uint8Array} p */
export function decodeAudio(p) {
  if (p.length < 5 || p.length > 4 + MAX_OPUS_BYTES) throw new ProtocolError('ERR_BAD_PAYLOAD', `AUDIO payload of ${p.length} bytes (5..${4 + MAX_OPUS_BYTES})`);
  const r = new ByteReader(p);
  return { captureSample: r.u32('capture sample'), opus: r.raw(p.length - 4, 'opus') };
}

/** PING payload: client clock (f64 ms). */
export function encodePing(clientTimeMs) { return new ByteWriter(8).f64(clientTimeMs).finish(); }
/** @param {Uint8Array} p */
export function decodePing(p) { const r = new ByteReader(p); const t = r.f64('client time'); r.end('PING'); return t; }
/** PONG payload: echoed client clock, server clock (f64 ms each). */
export function encodePong(clientTimeMs, serverTimeMs) { return new ByteWriter(16).f64(clientTimeMs).f64(serverTimeMs).finish(); }
/** @param {Uint8Array} p */
export function decodePong(p) {
  const r = new ByteReader(p);
  const clientTimeMs = r.f64('client time');
  const serverTimeMs = r.f64('server time');
  r.end('PONG');
  return { clientTimeMs, serverTimeMs };
}

/**
 * Validates a display name: trimmed, 1..maxNameLength characters, no control characters.
 * @returns {string|null} the trimmed name, or null when invalid
 */
export function normaliseName(name, maxNameLength = DEFAULT_LIMITS.maxNameLength) {
  const n = String(name ?? '').trim().normalize('NFC');
  const chars = [...n];
  // eslint-disable-next-line no-control-regex
  if (chars.length < 1 || chars.length > maxNameLength || /[\u0000-\u001f\u007f-\u009f]/.test(n)) return null;
  return n;
}

/** Longest room name in UTF-8 bytes (it travels as a str8 and names NATS subjects). */
export const MAX_ROOM_NAME_BYTES = 200;
const ROOM_CHARS_RE = /^[\p{L}\p{M}\p{N}_ -]+$/u;

/**
 * A room name as typed or linked, made canonical: NFC-normalised, trimmed, inner runs of spaces
 * made one; names are letters, marks and digits of any script ("日本語の部屋" and "café" work),
 * spaces inside, _ and -, at most maxRoomNameLength characters and MAX_ROOM_NAME_BYTES bytes.
 * A name that is too long is shortened (and says so); one with other characters is refused,
 * with the characters named.
 * @param {unknown} raw
 * @param {number} [maxRoomNameLength]
 * @returns {{room: string, shortened: boolean}|{error: string}} the error in plain words
 */
export function normaliseRoomName(raw, maxRoomNameLength = DEFAULT_LIMITS.maxRoomNameLength) {
  const n = String(raw ?? '').normalize('NFC').trim().replace(/ {2,}/g, ' ');
  if (!n) return { error: 'Please enter a room name.' };
  if (!ROOM_CHARS_RE.test(n)) {
    const bad = [...new Set([...n].filter((c) => !ROOM_CHARS_RE.test(c)))].slice(0, 5);
    const shown = bad.map((c) => (/[\p{L}\p{N}\p{P}\p{S}]/u.test(c) ? `"${c}"` : `U+${c.codePointAt(0).toString(16).toUpperCase().padStart(4, '0')}`));
    return { error: `Room names can use letters and digits of any script, spaces, _ and -, but not ${shown.join(' ')}.` };
  }
  let chars = [...n];
  let shortened = false;
  if (chars.length > maxRoomNameLength) { chars = chars.slice(0, maxRoomNameLength); shortened = true; }
  while (textEncoder.encode(chars.join('')).length > MAX_ROOM_NAME_BYTES) { chars.pop(); shortened = true; }
  // A name cut inside a word may end in a space or a lone combining mark: trim and normalise again.
  const room = chars.join('').trim().normalize('NFC');
  return { room, shortened };
}

/** Whether `room` is a canonical room name (what {@link normaliseRoomName} gives, unshortened). */
export function isValidRoomName(room, maxRoomNameLength = DEFAULT_LIMITS.maxRoomNameLength) {
  if (typeof room !== 'string') return false;
  const r = normaliseRoomName(room, maxRoomNameLength);
  return 'room' in r && !r.shortened && r.room === room;
}
