// Issue 16 item 10: a server-wide budget of outgoing bytes, a connection cap per server, and a
// lower EXPRESSION rate.
import test from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from '../../signaling-server/server.js';
import { overBudget } from '../../signaling-server/outgoing-budget.js';
import { ErrorCode, MsgType, encodeExpression, encodeState } from '../../protocol/wire.js';
import { clientFor } from '../helpers/wire-client.js';
import { waitUntil } from '../helpers/wait.js';

async function withServer(limits, fn) {
  const server = await createServer({ port: 0, host: '127.0.0.1', profileDbPath: ':memory:', limits, log: () => {} });
  try { await fn(server); } finally { await server.close(); }
}

const fake = (name, bufferedAmount) => ({ name, ws: { bufferedAmount } });

test('overBudget: nothing while the total fits; else the largest backlogs until the rest fits', () => {
  const a = fake('a', 100);
  const b = fake('b', 700);
  const c = fake('c', 300);
  const idle = fake('idle', 0);
  assert.deepEqual(overBudget([a, b, c, idle], 1100), { totalBytes: 1100, over: [] });
  assert.deepEqual(overBudget([a, b, c, idle], 1000).over.map((o) => o.session.name), ['b']);
  assert.deepEqual(overBudget([a, b, c, idle], 350).over.map((o) => o.session.name), ['b', 'c']);
  assert.deepEqual(overBudget([a, b, c, idle], 0).over.map((o) => [o.session.name, o.bufferedBytes]), [['b', 700], ['c', 300], ['a', 100]]);
});

test('clients that never read are closed once the server\'s outgoing total passes maxTotalBufferedBytes', { timeout: 20000 }, async (t) => {
  // each client alone may buffer 8 MiB; all together only 512 KiB
  const limits = { hardBufferedBytes: 8 << 20, softBufferedBytes: 8 << 20, maxTotalBufferedBytes: 512 << 10, maxMessagesPerSecond: 1e6, messageBurst: 1e6 };
  await withServer(limits, async (server) => {
    const sender = await clientFor(server);
    await sender.join('flood', 'Sender');
    const watcher = await clientFor(server);
    await watcher.join('flood', 'Watcher');
    const readers = [];
    for (let i = 0; i < 4; i++) {
      const r = await clientFor(server);
      readers.push({ client: r, id: (await r.join('flood', `Stuck${i}`)).selfId });
      r.ws._socket.pause(); // never reads again
    }
    let peakBytes = 0;
    const audio = new Uint8Array(1200);
    const deadline = performance.now() + 15000;
    while (readers.some((r) => !watcher.left().includes(r.id)) && performance.now() < deadline) {
      for (let i = 0; i < 20; i++) sender.send({ type: MsgType.AUDIO, payload: audio });
      await new Promise((res) => setTimeout(res, 5));
      let total = 0;
      for (const s of server.sessions) total += s.ws.bufferedAmount;
      peakBytes = Math.max(peakBytes, total);
      // the watcher reads: keep its view current
    }
    t.diagnostic(`peak outgoing total ${(peakBytes / 1024).toFixed(0)} KiB (budget 512 KiB); closed ${server.stats.closedForOutgoingBudget}`);
    assert.deepEqual(readers.filter((r) => !watcher.left().includes(r.id)).map((r) => r.id), [], 'every stuck reader was dropped');
    assert.ok(server.stats.closedForOutgoingBudget >= 4);
    assert.equal(server.stats.errors.ERR_SLOW_CLIENT, 4);
    // one flush interval's worth of sends may go over before the next check
    assert.ok(peakBytes < 2 * limits.maxTotalBufferedBytes, `peak ${peakBytes} bytes`);
    assert.equal(watcher.closeInfo, null, 'the reader that keeps up stays');
    const before = watcher.states().length;
    sender.send({ type: MsgType.STATE, payload: encodeState({ position: [1, 0, 1], heading: 0 }) });
    await watcher.waitFor(() => watcher.states().length > before, 2000, 'a relayed state');
  });
});

test('a server at maxConnections closes one more with ERR_SERVER_FULL; a freed connection makes room', async () => {
  await withServer({ maxConnections: 3 }, async (server) => {
    const open = [];
    for (let i = 0; i < 3; i++) open.push(await clientFor(server));
    const extra = await clientFor(server);
    const info = await extra.waitFor(() => extra.closeInfo, 2000, 'close');
    assert.deepEqual(info, { code: ErrorCode.ERR_SERVER_FULL.status, reason: 'ERR_SERVER_FULL' });
    assert.equal(extra.errors[0].code, 'ERR_SERVER_FULL');
    await open[0].close();
    await waitUntil(() => server.sessions.size === 2, { what: 'the closed connection gone' });
    const next = await clientFor(server);
    assert.equal((await next.join('room', 'Next')).users.length, 1);
  });
});

test('EXPRESSION has its own, lower rate: past its burst the client is closed with ERR_RATE_LIMITED', async () => {
  await withServer({ maxExpressionsPerSecond: 1, expressionBurst: 3 }, async (server) => {
    const c = await clientFor(server);
    await c.join('faces', 'Flicker');
    for (let i = 0; i < 4; i++) c.send({ type: MsgType.EXPRESSION, payload: encodeExpression({ emotion: 1 + (i % 6), intensity: 1 }) });
    const info = await c.waitFor(() => c.closeInfo, 2000, 'close');
    assert.equal(info.code, ErrorCode.ERR_RATE_LIMITED.status);
    assert.match(c.errors[0].message, /EXPRESSION limit 1\/s, burst 3/);
  });
});
