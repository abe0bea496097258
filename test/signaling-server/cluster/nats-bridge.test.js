import test from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from '../../../signaling-server/server.js';
import { MsgType, encodeState, encodeExpression, encodeAudio, decodeRelayed, decodeExpression } from '../../../protocol/wire.js';
import { clientFor } from '../../helpers/wire-client.js';
import { startNats } from '../../helpers/nats.js';

const fromSender = (c, type, id) => c.ofType(type).filter((m) => decodeRelayed(m.payload).senderId === id);

test('two relays through NATS: users on different relays see, hear and lose each other as on one', { timeout: 30000 }, async (t) => {
  const nats = await startNats();
  const r1 = await createServer({ port: 0, host: '127.0.0.1', nats: nats.url, log: () => {} });
  const r2 = await createServer({ port: 0, host: '127.0.0.1', nats: nats.url, log: () => {} });
  t.after(async () => {
    await r1.close().catch(() => {});
    await r2.close();
    await nats.stop();
  });
  assert.notEqual(r1.relayId, r2.relayId);

  const a = await clientFor(r1);
  const wa = await a.join('shared', 'A', { position: [0, 0, 0], heading: 0 });
  const b = await clientFor(r2);
  await b.join('shared', 'B', { position: [3, 0, 0], heading: 0 });
  // B joined after A: B learns of A through the bridge (HELLO/JOIN), A of B by B's JOIN.
  await b.waitFor(() => b.joined().some((u) => u.id === wa.selfId) || b.welcome.users.some((u) => u.id === wa.selfId), 3000, 'A seen on relay 2');
  await a.waitFor(() => a.joined().some((u) => u.name === 'B'), 3000, 'B seen on relay 1');

  a.send({ type: MsgType.STATE, payload: encodeState({ position: [1, 0, 1], heading: 0.5 }) });
  await b.waitFor(() => b.states().some((s) => s.senderId === wa.selfId && s.position[0] === 1), 3000, 'state across relays');
  a.send({ type: MsgType.EXPRESSION, payload: encodeExpression({ emotion: 1, intensity: 1 }) });
  await b.waitFor(() => fromSender(b, MsgType.EXPRESSION, wa.selfId).length === 1, 3000, 'expression across relays');
  assert.equal(decodeExpression(decodeRelayed(fromSender(b, MsgType.EXPRESSION, wa.selfId)[0].payload).payload).emotion, 1);
  a.send({ type: MsgType.AUDIO, payload: encodeAudio({ captureSample: 1, opus: new Uint8Array(40) }) });
  await b.waitFor(() => fromSender(b, MsgType.AUDIO, wa.selfId).length === 1, 3000, 'audio across relays');

  // Out of hearing range, relay 2 is not even subscribed to A's audio cell.
  const c = await clientFor(r1);
  const wc = await c.join('shared', 'C', { position: [200, 0, 200], heading: 0 });
  await b.waitFor(() => b.joined().some((u) => u.id === wc.selfId), 3000, 'C seen');
  c.send({ type: MsgType.AUDIO, payload: encodeAudio({ captureSample: 1, opus: new Uint8Array(40) }) });
  c.send({ type: MsgType.STATE, payload: encodeState({ position: [200, 0, 200], heading: 0 }) });
  await b.waitFor(() => b.states().some((s) => s.senderId === wc.selfId), 3000, 'far state (crowd rate) still arrives');
  assert.equal(fromSender(b, MsgType.AUDIO, wc.selfId).length, 0, 'no audio from beyond the hearing radius');

  await c.close();
  await b.waitFor(() => b.left().includes(wc.selfId), 3000, 'leave across relays');

  // Relay 1 dies without a word: its users leave relay 2's room within the timeout.
  const t0 = Date.now();
  await r1.close();
  await b.waitFor(() => b.left().includes(wa.selfId), 6000, 'A gone after relay 1 died');
  assert.ok(Date.now() - t0 < 5000, `gone after ${Date.now() - t0} ms`);
});
