import http from 'node:http';
import { WebSocketServer } from 'ws';
import { DEFAULT_LIMITS } from '../protocol/wire.js';
import { ClientSession } from './client-session.js';
import { Admission, clientAddress } from './admission.js';
import { overBudget } from './outgoing-budget.js';
import { createNatsBridge } from './cluster/nats-bridge.js';
import { randomInt } from 'node:crypto';
import { RoomRegistry } from './room.js';
import { serveStatic, sendText, webSocketOrigins, ROOT } from './static-files.js';
import { createApi } from './profiles/api.js';
import { parseRequestTarget } from './request-target.js';
import { natsAuthFromEnv } from './config.js';
import path from 'node:path';

/** WebSocket endpoint path. */
export const WS_PATH = '/ws';

/**
 * Whether a WebSocket upgrade's Origin may connect. Browsers always send Origin; other clients
 * (tools, relays) may omit it and are let through.
 * @param {string|undefined} origin
 * @param {string|undefined} host the Host header
 * @param {string[]|null} allowed explicit list, or null for the page's own origin
 * @param {string[]|null} [siblings] origins of the other relays of a cluster (with allowed = null)
 */
export function originAllowed(origin, host, allowed, siblings = null) {
  if (!origin) return true;
  if (allowed) return allowed.includes(origin);
  if (siblings?.includes(origin)) return true;
  try {
    return new URL(origin).host === host;
  } catch {
    return false;
  }
}

/**
 * Starts the cyberspace server: static files of web/ and static/, and the relay on WS_PATH, on one
 * port.
 * @param {object} [opts]
 * @param {number} [opts.port=8080] 0 picks a free port
 * @param {string} [opts.host='0.0.0.0']
 * @param {Partial<typeof DEFAULT_LIMITS>} [opts.limits] overrides of DEFAULT_LIMITS
 * @param {(msg: string) => void} [opts.log=console.log]
 * @param {string} [opts.profileDbPath] SQLite file of the profile store (default $CYBERSPACE_DB or var/profiles.sqlite)
 * @param {object} [opts.profileLimits] overrides of DEFAULT_PROFILE_LIMITS (protocol/profile-format.js)
 * @param {string} [opts.nats] NATS server URL: join a cluster of relays (default $CYBERSPACE_NATS; none = one process)
 * @param {{user?:string, pass?:string, token?:string}} [opts.natsAuth] NATS credentials (default from
 *   $CYBERSPACE_NATS_USER / $CYBERSPACE_NATS_PASSWORD or $CYBERSPACE_NATS_TOKEN, config.js natsAuthFromEnv)
 * @param {string[]} [opts.clusterUrls] WebSocket URLs of every relay, served at /cluster.json so that
 *   browsers can move to another relay when theirs is gone (default $CYBERSPACE_CLUSTER_URLS, comma-separated)
 * @param {() => number} [opts.now=performance.now] clock in ms of the rate limits (messages, connections,
 *   passcode tries) and of interest management's reduced rates (injectable for tests); the timers
 *   (bundling, pings, join timeout, resume grace) run on real time
 * @returns {Promise<{port:number, url:string, close:() => Promise<void>, rooms:RoomRegistry, stats:object, limits:object}>}
 */
export async function createServer({
  port = 8080, host = '0.0.0.0', limits = {}, log = (m) => console.log(`[server] ${m}`),
  profileDbPath = process.env.CYBERSPACE_DB ?? path.join(ROOT, 'var/profiles.sqlite'), profileLimits = {},
  nats = process.env.CYBERSPACE_NATS || null, natsAuth = natsAuthFromEnv(process.env),
  clusterUrls = (process.env.CYBERSPACE_CLUSTER_URLS ?? '').split(',').filter(Boolean),
  now = () => performance.now(),
} = {}) {
  const lim = Object.freeze({ ...DEFAULT_LIMITS, ...limits });
  // Sent in every WELCOME and the size of the cluster's audio grid cells: refuse a bad one at start, not at each join.
  if (!(Number.isFinite(lim.hearingRadiusM) && lim.hearingRadiusM > 0)) throw new RangeError(`limits.hearingRadiusM must be a finite number of metres > 0, got ${lim.hearingRadiusM}`);
  const rooms = new RoomRegistry(lim.nearRadiusM);
  const stats = { refusedUpgrades: {}, refusedSockets: 0, pingsSent: 0, pingTimeouts: 0, closedForOutgoingBudget: 0, connections: 0, framesOut: 0, messagesOut: 0, messagesIn: 0, droppedStream: 0, filteredByInterest: 0, audioDroppedByTest: 0, errors: {} };
  const sessions = new Set();
  // In a cluster, ids carry the relay id in their top 12 bits, so they are unique across relays.
  const relayId = nats ? randomInt(1, 4096) : 0;
  let nextId = ((relayId << 20) >>> 0) + 1;
  const bridge = nats ? await createNatsBridge({ servers: nats, relayId, rooms, limits: lim, stats, log, auth: natsAuth }) : null;

  const api = createApi({ dbPath: profileDbPath, log, limits: profileLimits });
  // The other relays of the cluster: their pages may connect here when their relay is gone (Origin
  // check), and our pages may connect to them (the CSP's connect-src).
  const relayOrigins = webSocketOrigins(clusterUrls);

  function onRequest(req, res) {
    const url = parseRequestTarget(req.url);
    if (!url) return sendText(res, 400, 'bad request target');
    if (url.pathname.startsWith('/api/')) {
      api.handle(req, res, url, clientAddress(req, lim.trustedProxies)).catch((err) => {
        log(`api error ${req.method} ${req.url}: ${err.stack ?? err}`);
        if (!res.headersSent) {
          res.writeHead(500, { 'Content-Type': 'application/json; charset=utf-8' });
          res.end(JSON.stringify({ error: 'ERR_INTERNAL', message: 'internal error' }));
        } else res.destroy();
      });
      return;
    }
    if (req.method !== 'GET' && req.method !== 'HEAD') return sendText(res, 405, 'method not allowed');
    if (url.pathname === '/cluster.json') {
      res.writeHead(200, { 'Content-Type': 'application/json', 'Cache-Control': 'no-cache' });
      return res.end(JSON.stringify({ relayId, relays: clusterUrls }));
    }
    if (url.pathname === '/healthz') {
      res.writeHead(200, { 'Content-Type': 'application/json' });
      return res.end(JSON.stringify({ ok: true, rooms: rooms.rooms.size, connections: sessions.size, stats }));
    }
    serveStatic(req, res, url, { connectOrigins: relayOrigins }).catch((err) => {
      log(`http error ${req.url}: ${err.message}`);
      if (!res.headersSent) sendText(res, 500, 'internal error');
      else res.destroy();
    });
  }

  const httpServer = http.createServer({
    // Slow or stalled requests are closed (issue 16 item 11: a body trickled at 1 byte/s stayed
    // open). Node checks these timeouts every connectionsCheckingInterval, so that follows them.
    headersTimeout: lim.headersTimeoutMs,
    requestTimeout: lim.requestTimeoutMs,
    connectionsCheckingInterval: Math.max(50, Math.min(1000, Math.floor(Math.min(lim.headersTimeoutMs, lim.requestTimeoutMs) / 4))),
  }, (req, res) => {
    // A throw here would end the process: answer 500 and log it instead.
    try {
      onRequest(req, res);
    } catch (err) {
      log(`http error ${req.method} ${JSON.stringify(req.url).slice(0, 200)}: ${err.stack ?? err}`);
      if (!res.headersSent) sendText(res, 500, 'internal error');
      else res.destroy();
    }
  });

  const wss = new WebSocketServer({ noServer: true, maxPayload: lim.maxFrameBytes, perMessageDeflate: false });

  // Pages served by the other relays of the cluster may connect here when their relay is gone.
  const siblingOrigins = relayOrigins.length ? relayOrigins.map((o) => o.replace(/^ws/, 'http')) : null;
  const admission = new Admission(lim, { now });
  httpServer.on('connection', (socket) => {
    if (!admission.admitSocket(socket)) stats.refusedSockets++;
  });
  const refuse = (socket, status, text) => {
    stats.refusedUpgrades[status] = (stats.refusedUpgrades[status] ?? 0) + 1;
    socket.end(`HTTP/1.1 ${status} ${text}\r\nContent-Type: text/plain\r\nConnection: close\r\n\r\n${text}`);
  };

  function onUpgrade(req, socket, head) {
    const url = parseRequestTarget(req.url);
    if (!url) return refuse(socket, 400, 'Bad Request: bad request target');
    if (url.pathname !== WS_PATH) return refuse(socket, 404, 'Not Found');
    if (!originAllowed(req.headers.origin, req.headers.host, lim.allowedOrigins, siblingOrigins)) return refuse(socket, 403, 'Forbidden: origin not allowed');
    const refusal = admission.admitUpgrade(socket, clientAddress(req, lim.trustedProxies));
    if (refusal) return refuse(socket, refusal.status, refusal.text);
    // A bad handshake (say, no Sec-WebSocket-Key) is answered 400 by ws and never calls back; the
    // slot taken above goes with the socket.
    wss.handleUpgrade(req, socket, head, (ws) => wss.emit('connection', ws, req));
  }

  httpServer.on('upgrade', (req, socket, head) => {
    // A throw here would end the process (issue 16 item 1): refuse the upgrade and log it instead.
    try {
      onUpgrade(req, socket, head);
    } catch (err) {
      log(`upgrade error ${JSON.stringify(req.url).slice(0, 200)}: ${err.stack ?? err}`);
      if (socket.writable) refuse(socket, 500, 'Internal Server Error');
      else socket.destroy();
    }
  });

  wss.on('connection', (ws, req) => {
    const session = new ClientSession({
      ws, id: nextId++, limits: lim, rooms, stats, log, admission, address: clientAddress(req, lim.trustedProxies), now,
      profileProofMatches: (profileId, proof) => api.store.joinProofMatches(profileId, proof),
    });
    if (sessions.size >= lim.maxConnections) {
      // Refused after the handshake, so that a browser learns why (an HTTP status of a failed
      // upgrade is hidden from pages).
      session.fail('ERR_SERVER_FULL', `${sessions.size} of ${lim.maxConnections} connections`);
      return;
    }
    sessions.add(session);
    stats.connections++;
    ws.on('pong', () => { session.awaitingPong = false; });
    ws.on('message', (data, isBinary) => session.onFrame(data, isBinary));
    ws.on('error', (err) => {
      // ws closes by itself after a protocol error (e.g. 1009 for an oversized frame).
      const code = err.code === 'WS_ERR_UNSUPPORTED_MESSAGE_LENGTH' ? 'ERR_FRAME_TOO_LARGE' : err.code;
      stats.errors[code] = (stats.errors[code] ?? 0) + 1;
      log(`session ${session.id}: ${code} (${err.message})`);
      session.leave(); // a protocol violation gives up the seat: no resume

    });
    ws.on('close', (code) => {
      // 1006: lost without a close frame (network, crash): the seat is held for a resume.
      session.leave({ hold: code === 1006 });
      sessions.delete(session);
    });
  });

  // One timer bundles every recipient's queue into one frame per interval.
  // bundleIntervalMs = 0 sends every message in its own frame (kept for comparison benchmarks).
  const flushTimer = lim.bundleIntervalMs > 0 ? setInterval(() => {
    // The total is kept up to date while flushing: once over the budget, the rest of this round
    // carries no droppable traffic (joins, leaves and expressions still go).
    let total = 0;
    for (const s of sessions) total += s.ws.bufferedAmount;
    for (const s of sessions) {
      const before = s.ws.bufferedAmount;
      s.flush({ serverOverBudget: total > lim.maxTotalBufferedBytes });
      total += s.ws.bufferedAmount - before;
    }
    const { totalBytes, over } = overBudget(sessions, lim.maxTotalBufferedBytes);
    for (const { session, bufferedBytes } of over) {
      stats.closedForOutgoingBudget++;
      if (session.closed) session.ws.terminate(); // closing already, its backlog still held
      else session.fail('ERR_SLOW_CLIENT', `${bufferedBytes} bytes buffered while the server held ${totalBytes}, over maxTotalBufferedBytes ${lim.maxTotalBufferedBytes}`);
    }
  }, lim.bundleIntervalMs) : null;
  // Media connections carry only voice and mouths: flushed more often, so they wait less here.
  const mediaTimer = lim.bundleIntervalMs > 0 && lim.mediaBundleIntervalMs > 0 && lim.mediaBundleIntervalMs < lim.bundleIntervalMs ? setInterval(() => {
    for (const s of sessions) if (s.owner) s.flush();
  }, lim.mediaBundleIntervalMs) : null;

  // Joined connections are pinged; one that did not answer the last ping is gone without a close
  // (a half-open TCP connection): terminating it holds its seat for a resume like any 1006.
  const pingTimer = lim.pingIntervalMs > 0 ? setInterval(() => {
    for (const s of sessions) {
      if (s.closed || (!s.room && !s.owner)) continue;
      if (s.awaitingPong) {
        stats.pingTimeouts++;
        log(`session ${s.id}: no pong within ${lim.pingIntervalMs} ms, closing`);
        s.ws.terminate();
        continue;
      }
      s.awaitingPong = true;
      s.ws.ping();
      stats.pingsSent++;
    }
  }, lim.pingIntervalMs) : null;

  await new Promise((resolve, reject) => {
    httpServer.once('error', reject);
    httpServer.listen(port, host, resolve);
  });
  const actualPort = httpServer.address().port;

  return {
    port: actualPort,
    url: `http://localhost:${actualPort}`,
    rooms,
    api,
    admission,
    relayId,
    stats,
    limits: lim,
    sessions,
    async close() {
      if (flushTimer) clearInterval(flushTimer);
      if (mediaTimer) clearInterval(mediaTimer);
      if (pingTimer) clearInterval(pingTimer);
      for (const s of sessions) s.ws.terminate();
      await new Promise((resolve) => wss.close(() => resolve()));
      await new Promise((resolve) => httpServer.close(() => resolve()));
      api.close();
      await bridge?.close();
    },
  };
}
