import WebSocket from 'ws';
import {
  MsgType, decodeFrame, decodeWelcome, decodeError, decodeRelayed, decodeState, decodePeerJoined, decodePeerLeft,
  encodeFrame, encodeMessage, encodeJoin,
} from '../../protocol/wire.js';

/**
 * A scripted client speaking the real protocol over a real WebSocket, for unit tests and benchmarks.
 */
export class WireClient {
  /**
   * @param {string} url ws://127.0.0.1:port/ws
   * @param {{headers?: object}} [o] extra upgrade headers (e.g. X-Forwarded-For behind a trusted proxy)
   */
  constructor(url, { headers } = {}) {
    this.url = url;
    this.headers = headers;
    this.messages = [];
    this.waiters = [];
    this.closeInfo = null;
    this.welcome = null;
    this.errors = [];
  }

  /** Opens the socket. */
  async open() {
    this.ws = new WebSocket(this.url, this.headers ? { headers: this.headers } : undefined);
    this.ws.binaryType = 'nodebuffer';
    this.ws.on('message', (data) => this.onData(new Uint8Array(data)));
    this.closed = new Promise((resolve) => {
      this.ws.on('close', (code, reason) => {
        this.closeInfo = { code, reason: reason.toString() };
        resolve(this.closeInfo);
        this.check();
      });
    });
    this.ws.on('error', () => {});
    await new Promise((resolve, reject) => {
      this.ws.once('open', resolve);
      this.ws.once('error', reject);
    });
    return this;
  }

  onData(frame) {
    for (const m of decodeFrame(frame)) {
      const entry = { type: m.type, payload: m.payload, atMs: performance.now() };
      if (m.type === MsgType.WELCOME) this.welcome = decodeWelcome(m.payload);
      if (m.type === MsgType.ERROR) this.errors.push(decodeError(m.payload));
      this.messages.push(entry);
    }
    this.check();
  }

  check() {
    this.waiters = this.waiters.filter((w) => {
      const v = w.predicate();
      if (v) w.resolve(v);
      return !v;
    });
  }

  /** Resolves when predicate() is truthy (checked on every message and on close). */
  waitFor(predicate, timeoutMs = 5000, what = 'condition') {
    const v = predicate();
    if (v) return Promise.resolve(v);
    return new Promise((resolve, reject) => {
      const w = { predicate, resolve };
      this.waiters.push(w);
      setTimeout(() => {
        this.waiters = this.waiters.filter((x) => x !== w);
        reject(new Error(`timed out after ${timeoutMs} ms waiting for ${what}`));
      }, timeoutMs).unref();
    });
  }

  /** Sends raw bytes as one binary frame. */
  sendRaw(bytes, opts = { binary: true }) { this.ws.send(bytes, opts); }
  /** Sends messages [{type, payload}] as one frame. */
  send(...messages) { this.ws.send(encodeFrame(messages.map((m) => encodeMessage(m.type, m.payload)))); }

  /** Joins and waits for WELCOME. */
  async join(room, name, state = { position: [0, 0, 0], heading: 0 }, expression = { emotion: 0, intensity: 0 }) {
    this.send({ type: MsgType.JOIN, payload: encodeJoin({ room, name, ...state, expression }) });
    await this.waitFor(() => this.welcome, 5000, 'WELCOME');
    return this.welcome;
  }

  /** Relayed states received: [{senderId, position, heading}] */
  states() {
    return this.messages.filter((m) => m.type === MsgType.STATE).map((m) => {
      const { senderId, payload } = decodeRelayed(m.payload);
      return { senderId, ...decodeState(payload) };
    });
  }
  joined() { return this.messages.filter((m) => m.type === MsgType.PEER_JOINED).map((m) => decodePeerJoined(m.payload)); }
  left() { return this.messages.filter((m) => m.type === MsgType.PEER_LEFT).map((m) => decodePeerLeft(m.payload)); }
  ofType(type) { return this.messages.filter((m) => m.type === type); }

  close() { this.ws.close(); return this.closed; }
}

/**
 * Opens a client against a server object from createServer.
 * @param {object} server
 * @param {{headers?: object}} [o] extra upgrade headers
 */
export function clientFor(server, o) {
  return new WireClient(`ws://127.0.0.1:${server.port}/ws`, o).open();
}
