import {
  MsgType, ErrorCodeByStatus, EmotionId, HEARING_RADIUS_M,
  decodeFrame, decodeWelcome, decodePeerJoined, decodePeerLeft, decodeRelayed, decodeState,
  decodeExpression, decodeError, decodePong, decodePresence, decodeChat, decodeReaction,
  encodeFrame, encodeMessage, encodeJoin, encodeState, encodeExpression, encodePing, encodePresence, encodeChat, encodeReaction,
} from '../../protocol/wire.js';

/** Close codes after which reconnecting cannot help: the same JOIN would fail the same way. */
const FATAL = new Set(['ERR_NAME_INVALID', 'ERR_ROOM_INVALID', 'ERR_UNSUPPORTED_VERSION', 'ERR_PASSCODE', 'ERR_ROOM_PUBLIC',
  // retrying on its own would only lengthen the back-off: the user tries again when they choose
  'ERR_PASSCODE_BACKOFF']);

/**
 * The client end of the relay: joins a room, sends this user's state and expression, and emits
 * what the others do. Reconnects with exponential back-off and re-joins with the last state, so a
 * lost connection costs nothing but the gap.
 *
 * Events (listen with `on(name, fn)`): 'welcome' {selfId, users, hearingRadiusM, ...}, 'peerJoined' user,
 * 'peerLeft' id, 'state' {id, position, heading}, 'expression' {id, emotion, intensity, aus},
 * 'mouth' {id, payload}, 'audio' {id, payload}, 'presence' {id, look, muted}, 'chat' {id, text},
 * 'reaction' {id, emoji}, 'status' {connected, reconnectInMs, error, code?}, 'error' {code, message}.
 * A status with reconnectInMs -1 is final (it carries the error `code`): {@link RoomConnection#connect}
 * again, e.g. with a passcode, to retry.
 */
export class RoomConnection {
  /**
   * @param {object} opts
   * @param {string} opts.url WebSocket URL (ws://host/ws)
   * @param {string[]} [opts.alternates=[]] other relays of the same cluster, tried in turn when a
   *   connection attempt fails
   * @param {string} opts.room
   * @param {string} opts.name
   * @param {() => {position:number[], heading:number, expression:object, look?:object, muted?:boolean}} opts.currentState
   *   called at every (re)join so the room sees where this user is now, how they look and
   *   whether they are muted
   * @param {string} [opts.passcode=''] for a private room
   * @param {string} [opts.profileId='']
   * @param {string} [opts.profileProof=''] that this browser may wear profileId (protocol/profile-proof.js)
   * @param {typeof WebSocket} [opts.WebSocketImpl=globalThis.WebSocket]
   * @param {number} [opts.minBackoffMs=500]
   * @param {number} [opts.maxBackoffMs=8000]
   */
  constructor({ url, alternates = [], room, name, currentState, passcode = '', profileId = '', profileProof = '', WebSocketImpl = globalThis.WebSocket, minBackoffMs = 500, maxBackoffMs = 8000 }) {
    this.passcode = passcode;
    this.profileId = profileId;
    this.profileProof = profileProof;
    /** Re-claims this seat (same id) after a lost connection; from WELCOME. */
    this.resumeToken = '';
    /** Attaches one media connection (the voice worker's); from WELCOME, single use. */
    this.mediaToken = '';
    /** The server's hearing radius, metres: from WELCOME, the protocol's default until then. */
    this.hearingRadiusM = HEARING_RADIUS_M;
    this.urls = [url, ...alternates.filter((u) => u !== url)];
    this.urlIndex = 0;
    this.url = url;
    this.room = room;
    this.name = name;
    this.currentState = currentState;
    this.WebSocketImpl = WebSocketImpl;
    this.minBackoffMs = minBackoffMs;
    this.maxBackoffMs = maxBackoffMs;
    this.listeners = new Map();
    this.ws = null;
    this.selfId = 0;
    this.connected = false;
    this.attempt = 0;
    this.stopped = false;
    this.reconnectTimer = null;
    this.lastError = null;
    /** Estimated server clock minus local clock, ms (from PING/PONG). */
    this.clockOffsetMs = 0;
    this.rttMs = NaN;
    this.pingTimer = null;
  }

  /** @param {string} event @param {(data:any) => void} fn */
  on(event, fn) {
    if (!this.listeners.has(event)) this.listeners.set(event, []);
    this.listeners.get(event).push(fn);
    return this;
  }

  emit(event, data) {
    for (const fn of this.listeners.get(event) ?? []) fn(data);
  }

  /** Opens the connection (and keeps it open until close()). */
  connect() {
    this.stopped = false;
    this.welcomed = false;
    this.url = this.urls[this.urlIndex];
    const ws = new this.WebSocketImpl(this.url);
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => {
      const s = this.currentState();
      const join = {
        room: this.room, name: this.name, ...s, expression: toWireExpression(s.expression),
        passcode: this.passcode, profileId: this.profileId, profileProof: this.profileProof, resumeToken: this.resumeToken,
      };
      ws.send(encodeFrame([encodeMessage(MsgType.JOIN, encodeJoin(join))]));
    };
    ws.onmessage = (ev) => this.socketOnMessage(new Uint8Array(ev.data));
    ws.onclose = (ev) => this.socketOnClose(ev.code, ev.reason);
    ws.onerror = () => {}; // the close event that follows carries what we need
  }

  socketOnMessage(frame) {
    let messages;
    try {
      messages = decodeFrame(frame);
    } catch (err) {
      this.emit('error', { code: err.code ?? 'ERR_MALFORMED_FRAME', message: err.message });
      return;
    }
    for (const { type, payload } of messages) this.dispatch(type, payload);
  }

  dispatch(type, payload) {
    switch (type) {
      case MsgType.WELCOME: {
        const w = decodeWelcome(payload);
        this.selfId = w.selfId;
        this.resumeToken = w.resumeToken;
        this.mediaToken = w.mediaToken;
        this.hearingRadiusM = w.hearingRadiusM;
        this.welcomed = true;
        this.connected = true;
        this.attempt = 0;
        this.lastError = null;
        this.emit('welcome', w);
        this.emit('status', { connected: true, reconnectInMs: 0, error: null });
        this.startPings();
        return;
      }
      case MsgType.PEER_JOINED: return this.emit('peerJoined', decodePeerJoined(payload));
      case MsgType.PEER_LEFT: return this.emit('peerLeft', decodePeerLeft(payload));
      case MsgType.STATE: {
        const { senderId, payload: p } = decodeRelayed(payload);
        return this.emit('state', { id: senderId, ...decodeState(p) });
      }
      case MsgType.EXPRESSION: {
        const { senderId, payload: p } = decodeRelayed(payload);
        return this.emit('expression', { id: senderId, ...decodeExpression(p) });
      }
      case MsgType.MOUTH: {
        const { senderId, payload: p } = decodeRelayed(payload);
        return this.emit('mouth', { id: senderId, payload: p });
      }
      case MsgType.AUDIO: {
        const { senderId, payload: p } = decodeRelayed(payload);
        return this.emit('audio', { id: senderId, payload: p });
      }
      case MsgType.PRESENCE: {
        const { senderId, payload: p } = decodeRelayed(payload);
        return this.emit('presence', { id: senderId, ...decodePresence(p) });
      }
      case MsgType.CHAT: {
        const { senderId, payload: p } = decodeRelayed(payload);
        return this.emit('chat', { id: senderId, text: decodeChat(p) });
      }
      case MsgType.REACTION: {
        const { senderId, payload: p } = decodeRelayed(payload);
        return this.emit('reaction', { id: senderId, emoji: decodeReaction(p) });
      }
      case MsgType.ERROR: {
        const e = decodeError(payload);
        this.lastError = e;
        return this.emit('error', e);
      }
      case MsgType.PONG: {
        const { clientTimeMs, serverTimeMs } = decodePong(payload);
        const now = Date.now();
        const rtt = now - clientTimeMs;
        if (!(rtt >= this.rttMs)) {
          // Keep the offset from the fastest round trip: it has the least queueing in it.
          this.rttMs = rtt;
          this.clockOffsetMs = serverTimeMs - (clientTimeMs + rtt / 2);
        }
        return;
      }
      default:
        // Unknown types from a newer server are skipped, not fatal.
        return;
    }
  }

  startPings() {
    clearInterval(this.pingTimer);
    this.rttMs = NaN;
    const ping = () => this.sendMessages([encodeMessage(MsgType.PING, encodePing(Date.now()))]);
    ping();
    this.pingTimer = setInterval(ping, 5000);
  }

  socketOnClose(code, reason) {
    this.connected = false;
    clearInterval(this.pingTimer);
    const errorCode = ErrorCodeByStatus[code] ?? (reason || null);
    if (this.stopped) return;
    // A relay that cannot be reached: try the next one of the cluster.
    if (!this.welcomed && this.urls.length > 1) this.urlIndex = (this.urlIndex + 1) % this.urls.length;
    if (errorCode === 'ERR_PROFILE_PROOF') {
      // The relay would not let us wear the profile (deleted, or its store is elsewhere): join
      // again with the standard face rather than not at all.
      console.warn(`profile ${this.profileId} refused by the relay (${this.lastError?.message ?? errorCode}): joining with the standard face`);
      this.profileId = '';
      this.profileProof = '';
    }
    if (FATAL.has(errorCode)) {
      this.emit('status', { connected: false, reconnectInMs: -1, error: this.lastError?.message ?? errorCode, code: errorCode });
      return;
    }
    const base = Math.min(this.maxBackoffMs, this.minBackoffMs * 2 ** this.attempt);
    const delay = Math.round(base * (0.75 + Math.random() * 0.5));
    this.attempt++;
    this.emit('status', { connected: false, reconnectInMs: delay, error: this.lastError?.message ?? (errorCode ? String(errorCode) : code === 1006 ? 'the server stopped answering' : `connection closed (${code})`), code: errorCode });
    this.reconnectTimer = setTimeout(() => this.connect(), delay);
  }

  /** @param {Uint8Array[]} messages encoded messages, sent as one frame */
  sendMessages(messages) {
    if (!this.connected || this.ws.readyState !== 1) return false;
    this.ws.send(encodeFrame(messages));
    return true;
  }

  /** @param {{position:number[], heading:number}} s */
  sendState(s) {
    return this.sendMessages([encodeMessage(MsgType.STATE, encodeState(s))]);
  }

  /** @param {{emotion:string|number, intensity:number, aus?:object}} e */
  sendExpression(e) {
    return this.sendMessages([encodeMessage(MsgType.EXPRESSION, encodeExpression(toWireExpression(e)))]);
  }

  /** @param {{look: import('../../protocol/look.js').Look, muted: boolean}} p */
  sendPresence(p) {
    return this.sendMessages([encodeMessage(MsgType.PRESENCE, encodePresence(p))]);
  }

  /**
   * @param {string} text checked by protocol/wire.js checkChatText
   * @throws {RangeError} text that may not be sent (its message says why, in plain words)
   */
  sendChat(text) {
    return this.sendMessages([encodeMessage(MsgType.CHAT, encodeChat(text))]);
  }

  /** @param {string} emoji one of REACTIONS */
  sendReaction(emoji) {
    return this.sendMessages([encodeMessage(MsgType.REACTION, encodeReaction(emoji))]);
  }

  /** Closes for good (no reconnect). */
  close() {
    this.stopped = true;
    clearTimeout(this.reconnectTimer);
    clearInterval(this.pingTimer);
    this.connected = false;
    this.ws?.close(1000, 'bye');
  }
}

/**
 * App expression (emotion by name) to wire expression (emotion by id).
 * @param {{emotion:string|number, intensity?:number, aus?:object, balloon?:object|null, label?:string}} [e]
 */
export function toWireExpression(e = { emotion: 'neutral' }) {
  const emotion = typeof e.emotion === 'string' ? EmotionId[e.emotion] : e.emotion;
  if (!Number.isInteger(emotion)) throw new RangeError(`unknown emotion ${e.emotion}`);
  return { emotion, intensity: e.intensity ?? 1, aus: e.aus ?? {}, balloon: e.balloon ?? null, label: e.label ?? '' };
}
