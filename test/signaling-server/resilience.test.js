import test from 'node:test';
import assert from 'node:assert/strict';
import WebSocket from 'ws';
import { createServer } from '../../signaling-server/server.js';
import { MsgType, ErrorCode, encodeJoin, encodeState } from '../../protocol/wire.js';
import { WireClient, clientFor } from '../helpers/wire-client.js';
import { waitUntil } from '../helpers/wait.js';

async function withServer(limits, fn) {
  const server = await createServer({ port: 0, host: '127.0.0.1', limits, log: () => {} });
  try { await fn(server); } finally { await server.close(); }
}

const joinPayload = (room, name, extra = {}) => encodeJoin({ room, name, position: [1, 0, 2], heading: 0.5, expression: { emotion: 1, intensity: 1 }, ...extra });

test('a connection lost without a close frame resumes its seat: same id, no leave/join seen by others', async () => {
  await withServer({ resumeGraceMs: 3000 }, async (server) => {
    const watcher = await clientFor(server);
    await watcher.join('seat', 'W');
    const a = await clientFor(server);
    const wa = await a.join('seat', 'A', { position: [1, 0, 2], heading: 0 }, { emotion: 1, intensity: 1 });
    assert.ok(wa.resumeToken.length >= 16);
    a.ws._socket.destroy(); // the network drops: no close frame
    await waitUntil(() => server.rooms.held.size === 1, { what: 'the server holding the lost seat' });
    const a2 = await clientFor(server);
    a2.send({ type: MsgType.JOIN, payload: joinPayload('seat', 'A', { position: [4, 0, 4], resumeToken: wa.resumeToken }) });
    const w2 = await a2.waitFor(() => a2.welcome, 2000, 'WELCOME');
    assert.equal(w2.selfId, wa.selfId, 'same id');
    assert.equal(w2.users.length, 2);
    await watcher.waitFor(() => watcher.states().some((s) => s.senderId === wa.selfId && s.position[0] === 4), 2000, 'resumed position');
    assert.equal(watcher.left().length, 0, 'the watcher never saw A leave');
    assert.equal(watcher.joined().filter((u) => u.id === wa.selfId).length, 1, 'nor join twice');
  });
});

test('an unclaimed seat is released after the grace period; a clean close leaves at once', async () => {
  await withServer({ resumeGraceMs: 1000 }, async (server) => {
    const watcher = await clientFor(server);
    await watcher.join('seat', 'W');
    const a = await clientFor(server);
    const wa = await a.join('seat', 'A');
    a.ws._socket.destroy();
    await waitUntil(() => server.rooms.held.size === 1, { what: 'the server holding the lost seat' });
    // B joins while the seat is held: the watcher's PEER_JOINED for B comes behind any PEER_LEFT
    // for A on its ordered control queue, so once it is there, A's leave has not been sent.
    const b = await clientFor(server);
    const wb = await b.join('seat', 'B');
    await watcher.waitFor(() => watcher.joined().some((u) => u.id === wb.selfId), 2000, 'PEER_JOINED of B');
    assert.equal(watcher.left().length, 0, 'still held');
    await watcher.waitFor(() => watcher.left().includes(wa.selfId), 3000, 'PEER_LEFT after grace');
    const t0 = Date.now();
    await b.close();
    await watcher.waitFor(() => watcher.left().includes(wb.selfId), 1000, 'PEER_LEFT at once');
    assert.ok(Date.now() - t0 < 250);
    // A stale token (expired) gives a new seat, not an error.
    const c = await clientFor(server);
    c.send({ type: MsgType.JOIN, payload: joinPayload('seat', 'A', { resumeToken: wa.resumeToken }) });
    const wc = await c.waitFor(() => c.welcome, 2000, 'WELCOME');
    assert.notEqual(wc.selfId, wa.selfId);
  });
});

test('private rooms: the first member sets the passcode; a wrong one gets ERR_PASSCODE', async () => {
  await withServer({}, async (server) => {
    const owner = await clientFor(server);
    owner.send({ type: MsgType.JOIN, payload: joinPayload('secret', 'Owner', { passcode: 'open sesame' }) });
    await owner.waitFor(() => owner.welcome, 2000, 'owner WELCOME');
    const intruder = await clientFor(server);
    intruder.send({ type: MsgType.JOIN, payload: joinPayload('secret', 'Intruder', { passcode: 'guess' }) });
    const info = await intruder.waitFor(() => intruder.closeInfo, 2000, 'close');
    assert.equal(info.code, ErrorCode.ERR_PASSCODE.status);
    assert.equal(intruder.errors[0].code, 'ERR_PASSCODE');
    const none = await clientFor(server);
    none.send({ type: MsgType.JOIN, payload: joinPayload('secret', 'NoCode') });
    assert.equal((await none.waitFor(() => none.closeInfo, 2000, 'close')).code, ErrorCode.ERR_PASSCODE.status);
    const friend = await clientFor(server);
    friend.send({ type: MsgType.JOIN, payload: joinPayload('secret', 'Friend', { passcode: 'open sesame' }) });
    const wf = await friend.waitFor(() => friend.welcome, 2000, 'friend WELCOME');
    assert.equal(wf.users.length, 2);
    // PEER_JOINED of a refused one would have come before the friend's on the ordered control queue.
    await owner.waitFor(() => owner.joined().some((u) => u.id === wf.selfId), 2000, 'the friend arriving');
    assert.deepEqual(owner.joined().map((u) => u.name), ['Friend'], 'the owner saw only the friend arrive');
  });
});

test('the default lobby stays public: a JOIN with a passcode gets ERR_ROOM_PUBLIC (issue 16 item 9)', async () => {
  await withServer({ publicRooms: ['lobby', 'hall'] }, async (server) => {
    // Before the fix the first joiner's passcode locked everyone else out of the lobby.
    for (const room of ['lobby', 'hall']) {
      const squatter = await clientFor(server);
      squatter.send({ type: MsgType.JOIN, payload: joinPayload(room, 'Squatter', { passcode: '1234' }) });
      const info = await squatter.waitFor(() => squatter.closeInfo, 2000, 'close');
      assert.equal(info.code, ErrorCode.ERR_ROOM_PUBLIC.status);
      assert.equal(info.reason, 'ERR_ROOM_PUBLIC');
      assert.equal(squatter.errors[0].code, 'ERR_ROOM_PUBLIC');
      const visitor = await clientFor(server);
      assert.equal((await visitor.join(room, 'Visitor')).users.length, 1, `${room} is open to anyone`);
      // Not even once someone is inside.
      const late = await clientFor(server);
      late.send({ type: MsgType.JOIN, payload: joinPayload(room, 'Late', { passcode: '1234' }) });
      assert.equal((await late.waitFor(() => late.closeInfo, 2000, 'close')).code, ErrorCode.ERR_ROOM_PUBLIC.status);
    }
    // Any other name: the first member may make it private.
    const owner = await clientFor(server);
    owner.send({ type: MsgType.JOIN, payload: joinPayload('lobby2', 'Owner', { passcode: '1234' }) });
    await owner.waitFor(() => owner.welcome, 2000, 'WELCOME in lobby2');
    assert.ok(server.rooms.rooms.get('lobby2').passcodeHash);
  });
});

const upgrade = (port, headers) => new Promise((resolve) => {
  const ws = new WebSocket(`ws://127.0.0.1:${port}/ws`, { headers });
  ws.on('open', () => { ws.close(); resolve('open'); });
  ws.on('unexpected-response', (req, res) => resolve(res.statusCode));
  ws.on('error', () => {});
});

test('origin check: a foreign page cannot open the WebSocket; our own page and tools can', async () => {
  await withServer({}, async (server) => {
    assert.equal(await upgrade(server.port, { Origin: 'http://evil.example' }), 403);
    assert.equal(await upgrade(server.port, { Origin: `http://127.0.0.1:${server.port}` }), 'open');
    assert.equal(await upgrade(server.port, {}), 'open');
  });
  await withServer({ allowedOrigins: ['https://cyberspace.example'] }, async (server) => {
    assert.equal(await upgrade(server.port, { Origin: 'https://cyberspace.example' }), 'open');
    assert.equal(await upgrade(server.port, { Origin: `http://127.0.0.1:${server.port}` }), 403);
  });
});

test('per-address limits: concurrent connections and connection rate get HTTP 429', async () => {
  await withServer({ maxConnectionsPerAddress: 3, maxConnectsPerMinute: 1000 }, async (server) => {
    const open = [];
    for (let i = 0; i < 3; i++) open.push(await new WireClient(`ws://127.0.0.1:${server.port}/ws`).open());
    assert.equal(await upgrade(server.port, {}), 429);
    await open[0].close();
    await waitUntil(() => server.admission.webSocketsTotal === 2, { what: 'the server seeing the closed connection gone' });
    assert.equal(await upgrade(server.port, {}), 'open');
  });
  await withServer({ maxConnectsPerMinute: 5 }, async (server) => {
    const results = [];
    for (let i = 0; i < 8; i++) results.push(await upgrade(server.port, {}));
    assert.deepEqual(results.slice(0, 5), Array(5).fill('open'));
    assert.ok(results.slice(5).every((r) => r === 429), JSON.stringify(results));
  });
});

test('after a server restart everyone is back in the room by reconnecting (state kept client-side)', async () => {
  // The browser part of this is in e2e/room.test.js; here: a stale resume token after restart is harmless.
  let server = await createServer({ port: 0, host: '127.0.0.1', log: () => {} });
  const port = server.port;
  const a = await clientFor(server);
  const wa = await a.join('restart', 'A');
  await server.close();
  server = await createServer({ port, host: '127.0.0.1', log: () => {} });
  const a2 = await clientFor(server);
  a2.send({ type: MsgType.JOIN, payload: joinPayload('restart', 'A', { resumeToken: wa.resumeToken }) });
  const w = await a2.waitFor(() => a2.welcome, 2000, 'WELCOME');
  assert.equal(w.users.length, 1);
  a2.send({ type: MsgType.STATE, payload: encodeState({ position: [0, 0, 0], heading: 0 }) });
  await server.close();
});
