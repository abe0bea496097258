/**
 * Who may connect, how often, and how many at once: the per-address and per-server limits of the
 * relay (docs/security.md lists them). One instance per server; every count is tied to the thing
 * it counts (a TCP socket, a WebSocket) and released when that closes, whatever path it closes by.
 * @module signaling-server/admission
 */
import { isIP } from 'node:net';
import { BucketMap, CountMap } from './rate-limiter.js';

/** `::ffff:1.2.3.4` -> `1.2.3.4`; other addresses unchanged. */
const unmapped = (a) => (typeof a === 'string' && /^::ffff:\d/i.test(a) ? a.slice(7) : a);

/**
 * The address of the client behind a request. Behind a reverse proxy (TLS in front) every socket
 * comes from the proxy, so per-address limits would lump all users together: when the socket's
 * peer is one of `trustedProxies`, the client is the rightmost X-Forwarded-For entry that is not a
 * trusted proxy itself (entries left of it could be written by anyone). Otherwise, and when that
 * header holds no valid address, the socket's peer.
 * @param {import('node:http').IncomingMessage} req
 * @param {string[]} [trustedProxies=[]] addresses of the proxies in front
 * @returns {string}
 */
export function clientAddress(req, trustedProxies = []) {
  const peer = unmapped(req.socket.remoteAddress) ?? '?';
  if (!trustedProxies.includes(peer)) return peer;
  const hops = String(req.headers['x-forwarded-for'] ?? '').split(',').map((h) => unmapped(h.trim()));
  for (let i = hops.length - 1; i >= 0; i--) {
    if (trustedProxies.includes(hops[i])) continue;
    return isIP(hops[i]) ? hops[i] : peer;
  }
  return peer;
}

/**
 * The key per-address limits count under: an IPv4 address (IPv4-mapped IPv6 included) as it is,
 * an IPv6 address by its /64 prefix (one subscriber usually holds a whole /64, so counting /128s
 * would let one machine take any number of slots).
 * @param {string|undefined} address `socket.remoteAddress`
 * @returns {string}
 */
export function addressKey(address) {
  if (!address) return '?';
  const mapped = /^::ffff:(\d{1,3}(?:\.\d{1,3}){3})$/i.exec(address);
  if (mapped) return mapped[1];
  if (!address.includes(':')) return address;
  const bare = address.split('%')[0].toLowerCase(); // zone id (fe80::1%eth0)
  const groupsOf = (s) => (s === '' ? [] : s.split(':').flatMap((g) => (g.includes('.') ? ['0', '0'] : [g])));
  const [head, tail] = bare.split('::');
  const h = groupsOf(head);
  const t = tail === undefined ? [] : groupsOf(tail);
  const groups = [...h, ...Array(Math.max(0, 8 - h.length - t.length)).fill('0'), ...t];
  return `${groups.slice(0, 4).map((g) => Number.parseInt(g, 16).toString(16)).join(':')}::/64`;
}

/**
 * Per-address and per-server admission of TCP sockets, WebSocket upgrades and passcode tries.
 */
export class Admission {
  /**
   * @param {typeof import('../protocol/wire.js').DEFAULT_LIMITS} limits
   * @param {{now?: () => number}} [o] clock in ms (injectable for tests)
   */
  constructor(limits, { now = () => performance.now() } = {}) {
    this.limits = limits;
    /** Open TCP sockets (HTTP and WebSocket) per address. */
    this.sockets = new CountMap();
    /** WebSocket upgrades admitted and not yet closed, per address. */
    this.webSockets = new CountMap();
    /** WebSocket upgrades admitted and not yet closed on this server. */
    this.webSocketsTotal = 0;
    /** New WebSocket connections per address; remembered until refilled, not until the last socket closes. */
    this.connectRate = new BucketMap(limits.maxConnectsPerMinute / 60, limits.maxConnectsPerMinute, { now });
    /** Failed passcodes: a few tries at once, then a few per minute, per address and per room. */
    this.passcodePerAddress = new BucketMap(limits.passcodeTriesPerMinutePerAddress / 60, limits.passcodeTriesBurstPerAddress, { now });
    this.passcodePerRoom = new BucketMap(limits.passcodeTriesPerMinutePerRoom / 60, limits.passcodeTriesBurstPerRoom, { now });
  }

  /**
   * A new TCP socket (the server's 'connection' event): refused (destroyed at once) when its
   * address already holds maxSocketsPerAddress. Otherwise counted until it closes.
   * @param {import('node:net').Socket} socket
   * @returns {boolean} whether it was admitted
   */
  admitSocket(socket) {
    // A trusted proxy carries everyone's sockets; its clients are counted at the upgrade.
    if (this.limits.trustedProxies.includes(unmapped(socket.remoteAddress))) return true;
    const key = addressKey(socket.remoteAddress);
    if (this.sockets.get(key) >= this.limits.maxSocketsPerAddress) {
      socket.destroy();
      return false;
    }
    return this.hold(socket, this.sockets, key);
  }

  /**
   * A WebSocket upgrade from `socket` (after the path and Origin checks).
   * @param {import('node:net').Socket} socket
   * @param {string} [address=socket.remoteAddress] the client's address (clientAddress)
   * @returns {{status: number, text: string}|null} the HTTP refusal, or null when admitted: the
   *   upgrade then counts against its address until the socket closes, whether or not the
   *   handshake completes (issue 16 item 6: an aborted handshake used to keep its slot forever)
   */
  admitUpgrade(socket, address = socket.remoteAddress) {
    const key = addressKey(address);
    if (this.webSockets.get(key) >= this.limits.maxConnectionsPerAddress) {
      return { status: 429, text: 'Too Many Requests: too many connections from this address' };
    }
    if (!this.connectRate.take(key)) return { status: 429, text: 'Too Many Requests: connecting too often from this address' };
    if (!this.hold(socket, this.webSockets, key)) return { status: 400, text: 'Bad Request: the connection closed during the upgrade' };
    this.webSocketsTotal++;
    socket.once('close', () => { this.webSocketsTotal--; });
    return null;
  }

  /** Counts `socket` under `key` in `counts` until it closes; false when it has already closed. */
  hold(socket, counts, key) {
    if (socket.destroyed) return false;
    counts.add(key);
    socket.once('close', () => counts.remove(key));
    return true;
  }

  /**
   * Milliseconds before `address` may try a passcode for `room` again (0: now).
   * @param {string|undefined} address the client's address (clientAddress)
   * @param {string} room
   */
  passcodeWaitMs(address, room) {
    return Math.max(this.passcodePerAddress.waitMs(addressKey(address)), this.passcodePerRoom.waitMs(room));
  }

  /** Records a wrong passcode from `address` for `room`. */
  passcodeFailed(address, room) {
    this.passcodePerAddress.take(addressKey(address));
    this.passcodePerRoom.take(room);
  }
}
