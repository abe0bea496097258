import test from 'node:test';
import assert from 'node:assert/strict';
import WebSocket from 'ws';
import { createServer } from '../../../signaling-server/server.js';
import { RoomConnection } from '../../../web/net/room-connection.js';
import { distanceGain } from '../../../web/voice-chat/spatial.js';
import { HEARING_RADIUS_M } from '../../../protocol/wire.js';

const until = (pred, ms = 5000) => new Promise((resolve, reject) => {
  const t0 = Date.now();
  const tick = () => (pred() ? resolve() : Date.now() - t0 > ms ? reject(new Error('timeout')) : setTimeout(tick, 10));
  tick();
});

test('the browser connection joins, relays, and re-joins with its last state after a server restart', async () => {
  let server = await createServer({ port: 0, host: '127.0.0.1', log: () => {} });
  const port = server.port;
  const mk = (name, position, emotion = 'neutral') => {
    const st = { position, heading: 0, expression: { emotion, intensity: 1 } };
    const c = new RoomConnection({ url: `ws://127.0.0.1:${port}/ws`, room: 'rc', name, currentState: () => st, WebSocketImpl: WebSocket, minBackoffMs: 50, maxBackoffMs: 200 });
    c.peers = new Map();
    c.statuses = [];
    c.on('welcome', (w) => { c.peers = new Map(w.users.filter((u) => u.id !== w.selfId).map((u) => [u.id, u])); });
    c.on('peerJoined', (u) => c.peers.set(u.id, u));
    c.on('peerLeft', (id) => c.peers.delete(id));
    c.on('state', (s) => Object.assign(c.peers.get(s.id) ?? {}, s));
    c.on('status', (s) => c.statuses.push(s));
    c.st = st;
    c.connect();
    return c;
  };
  const a = mk('A', [1, 0, 1], 'fear');
  const b = mk('B', [2, 0, 2]);
  await until(() => a.peers.size === 1 && b.peers.size === 1);
  a.st.position = [5, 0, 5];
  a.sendState(a.st);
  await until(() => [...b.peers.values()][0].position[0] === 5);

  await server.close();
  await until(() => a.statuses.some((s) => !s.connected && s.reconnectInMs > 0));
  a.st.position = [7, 0, 7];
  server = await createServer({ port, host: '127.0.0.1', log: () => {} });
  await until(() => a.connected && b.connected && a.peers.size === 1 && b.peers.size === 1, 8000);
  const aSeenByB = [...b.peers.values()][0];
  assert.equal(aSeenByB.name, 'A');
  assert.deepEqual(aSeenByB.position, [7, 0, 7], 'A re-joined where it was, not where it started');
  assert.equal(aSeenByB.expression.emotion, 6, 'and with its emotion (fear)');
  a.close();
  b.close();
  await server.close();
});

test('the hearing radius comes from the server\'s WELCOME, the protocol default until then', async () => {
  const server = await createServer({ port: 0, host: '127.0.0.1', log: () => {}, limits: { hearingRadiusM: 12.5 } });
  const st = { position: [0, 0, 0], heading: 0, expression: { emotion: 'neutral', intensity: 1 } };
  const c = new RoomConnection({ url: `ws://127.0.0.1:${server.port}/ws`, room: 'radius', name: 'R', currentState: () => st, WebSocketImpl: WebSocket });
  assert.equal(c.hearingRadiusM, HEARING_RADIUS_M, 'before any WELCOME');
  let welcome = null;
  c.on('welcome', (w) => { welcome = w; });
  c.connect();
  await until(() => welcome);
  assert.equal(welcome.hearingRadiusM, 12.5);
  assert.equal(c.hearingRadiusM, 12.5);
  // What the voice session fades by (VoiceSession.hearingRadiusM reads the connection's).
  assert.equal(distanceGain(12.5, { hearingRadiusM: c.hearingRadiusM }), 0);
  assert.ok(distanceGain(5, { hearingRadiusM: c.hearingRadiusM }) > 0);
  c.close();
  await server.close();
});

test('a server refuses a hearing radius it could not send in WELCOME', async () => {
  for (const bad of [0, -5, NaN, Infinity]) {
    await assert.rejects(createServer({ port: 0, host: '127.0.0.1', log: () => {}, limits: { hearingRadiusM: bad } }),
      { name: 'RangeError', message: `limits.hearingRadiusM must be a finite number of metres > 0, got ${bad}` });
  }
});
