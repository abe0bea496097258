// Issue 16 item 4: a private room's passcode is the cluster's, enforced on every relay.
import test from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from '../../../signaling-server/server.js';
import { MsgType, ErrorCode, encodeJoin } from '../../../protocol/wire.js';
import { clientFor } from '../../helpers/wire-client.js';
import { startNats } from '../../helpers/nats.js';
import { waitUntil } from '../../helpers/wait.js';

const joinPayload = (room, name, passcode = '') => encodeJoin({ room, name, position: [1, 0, 1], heading: 0, passcode });

async function twoRelays(t) {
  const nats = await startNats();
  const relays = [];
  for (let i = 0; i < 2; i++) relays.push(await createServer({ port: 0, host: '127.0.0.1', nats: nats.url, natsAuth: {}, log: () => {}, profileDbPath: ':memory:' }));
  t.after(async () => {
    for (const r of relays) await r.close();
    await nats.stop();
  });
  return relays;
}

/** Sends JOIN and resolves with the WELCOME or the close. */
async function tryJoin(server, room, name, passcode) {
  const c = await clientFor(server);
  c.send({ type: MsgType.JOIN, payload: joinPayload(room, name, passcode) });
  await c.waitFor(() => c.welcome || c.closeInfo, 15000, `${name}: WELCOME or close`);
  return c;
}

test('a private room made on relay 1 asks the same passcode on relay 2', { timeout: 30000 }, async (t) => {
  const [r1, r2] = await twoRelays(t);
  const owner = await tryJoin(r1, 'secret', 'Owner', 'open sesame');
  assert.ok(owner.welcome, 'the owner is in');
  // Before the fix relay 2 had never heard of the room: a JOIN without the passcode got in.
  for (const [name, passcode] of [['NoCode', ''], ['Guess', 'guess']]) {
    const intruder = await tryJoin(r2, 'secret', name, passcode);
    assert.equal(intruder.welcome, null, `${name} was let in`);
    assert.equal(intruder.closeInfo.code, ErrorCode.ERR_PASSCODE.status);
    assert.equal(intruder.closeInfo.reason, 'ERR_PASSCODE');
    assert.equal(intruder.errors[0].code, 'ERR_PASSCODE');
  }
  const friend = await tryJoin(r2, 'secret', 'Friend', 'open sesame');
  assert.ok(friend.welcome, 'the right passcode opens it on relay 2');
  await owner.waitFor(() => owner.joined().some((u) => u.name === 'Friend'), 3000, 'the owner sees the friend');
  assert.deepEqual(owner.joined().map((u) => u.name), ['Friend'], 'and nobody else');
  assert.ok(r2.rooms.rooms.get('secret').passcodeHash.equals(r1.rooms.rooms.get('secret').passcodeHash));
  // Once relay 2 holds the room it answers for it too: a third user on relay 2 needs the passcode.
  const late = await tryJoin(r2, 'secret', 'Late', '');
  assert.equal(late.closeInfo?.code, ErrorCode.ERR_PASSCODE.status);
  // A public room stays public across relays.
  const p1 = await tryJoin(r1, 'open', 'P1', '');
  const p2 = await tryJoin(r2, 'open', 'P2', '');
  assert.ok(p1.welcome && p2.welcome);
});

test('two relays that create the same room at once settle on one passcode; the other member is refused', { timeout: 30000 }, async (t) => {
  const [r1, r2] = await twoRelays(t);
  const [a, b] = await Promise.all([tryJoin(r1, 'race', 'A', 'alpha'), tryJoin(r2, 'race', 'B', 'bravo')]);
  // Whichever way the race went, exactly one of them stays, and the other is closed with ERR_PASSCODE.
  // Polled, not a.waitFor: that re-checks only on a's own messages, and when B is the one refused
  // before A ever heard of B, A gets none.
  await waitUntil(() => a.closeInfo || b.closeInfo, { timeoutMs: 15000, everyMs: 20, what: 'one of them refused' });
  // Settled: the winner's relay holds the room; the loser's holds none (its member left) or the same.
  await waitUntil(() => {
    const [h1, h2] = [r1, r2].map((r) => r.rooms.rooms.get('race')?.passcodeHash ?? null);
    return (h1 === null) !== (h2 === null) || (h1 && h2 && h1.equals(h2));
  }, { what: 'the relays to agree' });
  t.diagnostic(`race: ${r1.stats.cluster.settingsConflicts + r2.stats.cluster.settingsConflicts} settings conflicts seen`);
  const closed = [a, b].filter((c) => c.closeInfo);
  assert.equal(closed.length, 1, `closed: ${closed.map((c) => c.closeInfo.reason)}`);
  assert.equal(closed[0].closeInfo.code, ErrorCode.ERR_PASSCODE.status);
  const winner = closed[0] === a ? b : a;
  assert.equal(winner.closeInfo, null);
  const [h1, h2] = [r1, r2].map((r) => r.rooms.rooms.get('race')?.passcodeHash ?? null);
  if (h1 && h2) assert.ok(h1.equals(h2), 'both relays hold the same passcode');
});
