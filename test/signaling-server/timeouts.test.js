// Issue 16 item 11: slow and half-open connections are closed, and one address cannot hold every
// socket. Small configured timeouts keep the group fast.
import test from 'node:test';
import assert from 'node:assert/strict';
import net from 'node:net';
import { createServer } from '../../signaling-server/server.js';
import { clientFor } from '../helpers/wire-client.js';
import { rawRequest } from '../helpers/raw-http.js';
import { waitUntil } from '../helpers/wait.js';

async function withServer(limits, fn) {
  const server = await createServer({ port: 0, host: '127.0.0.1', profileDbPath: ':memory:', limits, log: () => {} });
  try { await fn(server); } finally { await server.close(); }
}

/**
 * Opens a socket, writes `head`, then one byte of `trickle` every `everyMs` until the server
 * closes the connection; resolves with what came back and when.
 */
function trickle(port, head, trickleText, everyMs) {
  return new Promise((resolve) => {
    const t0 = performance.now();
    let got = '';
    let i = 0;
    const s = net.connect(port, '127.0.0.1', () => s.write(head));
    const timer = setInterval(() => { if (!s.destroyed && i < trickleText.length) s.write(trickleText[i++]); }, everyMs);
    s.on('data', (d) => { got += d; });
    s.on('error', () => {});
    s.on('close', () => {
      clearInterval(timer);
      resolve({ text: got, closedAfterMs: performance.now() - t0, bytesSent: i });
    });
  });
}

test('a request body trickled at one byte per 50 ms is answered 408 and closed at requestTimeoutMs', { timeout: 10000 }, async (t) => {
  await withServer({ headersTimeoutMs: 300, requestTimeoutMs: 600 }, async (server) => {
    const body = JSON.stringify({ name: 'x'.repeat(200) });
    const head = `POST /api/profiles HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: ${body.length}\r\n\r\n`;
    const r = await trickle(server.port, head, body, 50);
    t.diagnostic(`closed after ${r.closedAfterMs.toFixed(0)} ms, ${r.bytesSent} of ${body.length} body bytes sent`);
    assert.match(r.text, /^HTTP\/1\.1 408 /);
    // The upper bound is loose on purpose (a loaded machine answers late); the body alone would
    // take seconds more, and bytesSent below shows it was cut short.
    assert.ok(r.closedAfterMs >= 550 && r.closedAfterMs < 600 + 3000, `closed after ${r.closedAfterMs.toFixed(0)} ms (request timeout 600 ms, checked every 150 ms)`);
    assert.ok(r.bytesSent < body.length, 'closed before the body was complete');
  });
});

test('headers trickled at one byte per 50 ms are answered 408 and closed at headersTimeoutMs', { timeout: 10000 }, async (t) => {
  await withServer({ headersTimeoutMs: 300, requestTimeoutMs: 5000 }, async (server) => {
    const r = await trickle(server.port, 'GET / HTTP/1.1\r\n', `X-Slow: ${'a'.repeat(400)}\r\n\r\n`, 50);
    t.diagnostic(`closed after ${r.closedAfterMs.toFixed(0)} ms`);
    assert.match(r.text, /^HTTP\/1\.1 408 /);
    assert.ok(r.closedAfterMs < 300 + 3000, `closed after ${r.closedAfterMs.toFixed(0)} ms (headers timeout 300 ms; the headers alone would take 20 s)`);
  });
});

test('sockets per address are capped at the connection event; a freed socket makes room', { timeout: 10000 }, async () => {
  await withServer({ maxSocketsPerAddress: 5 }, async (server) => {
    const idle = [];
    for (let i = 0; i < 5; i++) {
      idle.push(await new Promise((resolve) => { const s = net.connect(server.port, '127.0.0.1', () => resolve(s)); s.on('error', () => {}); }));
    }
    await waitUntil(() => server.admission.sockets.get('127.0.0.1') === 5, { what: 'five sockets counted' });
    const refused = await rawRequest(server.port, 'GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n');
    assert.equal(refused.status, null, 'the sixth socket is closed without an answer');
    assert.ok(refused.closedByServer);
    assert.equal(server.stats.refusedSockets, 1);
    idle[0].destroy();
    await waitUntil(() => server.admission.sockets.get('127.0.0.1') === 4, { what: 'the freed socket uncounted' });
    const ok = await rawRequest(server.port, 'GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n');
    assert.equal(ok.status, 200);
    for (const s of idle) s.destroy();
  });
});

test('a joined WebSocket that stops answering pings is closed; a healthy one stays', { timeout: 10000 }, async () => {
  await withServer({ pingIntervalMs: 100, resumeGraceMs: 0 }, async (server) => {
    const healthy = await clientFor(server);
    await healthy.join('pings', 'Healthy');
    const halfOpen = await clientFor(server);
    const w = await halfOpen.join('pings', 'HalfOpen');
    // stop reading: pings are no longer seen, so no pong goes back (as with a vanished peer)
    halfOpen.ws._socket.pause();
    await healthy.waitFor(() => healthy.left().includes(w.selfId), 6000, 'PEER_LEFT of the half-open client');
    assert.equal(server.stats.pingTimeouts, 1);
    const sent = server.stats.pingsSent;
    await waitUntil(() => server.stats.pingsSent >= sent + 3, { what: 'three more ping rounds' });
    assert.equal(healthy.closeInfo, null, 'the healthy client is still connected');
    assert.equal(server.stats.pingTimeouts, 1);
  });
});
