// Issue 16 item 3: every message from NATS is untrusted input. Relays run as their own processes
// here, so that one that hangs (the forged x = 1e18) fails the test instead of hanging the runner.
import test from 'node:test';
import assert from 'node:assert/strict';
import { connect } from 'nats';
import { MsgType, ByteWriter, encodeState, encodeMouth } from '../../../protocol/wire.js';
import {
  CLUSTER_VERSION, ClusterKind, clusterSubjects, encodeClusterRelay, encodeClusterJoin, encodeClusterLeave,
} from '../../../protocol/cluster.js';
import { WireClient } from '../../helpers/wire-client.js';
import { startNats, freePort } from '../../helpers/nats.js';
import { startRelayProcess } from '../../helpers/relay-process.js';

/** Polls `fn` (async) until it returns something truthy. */
async function poll(fn, { timeoutMs = 5000, what = 'condition' } = {}) {
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    const v = await fn().catch(() => null);
    if (v) return v;
    if (Date.now() > deadline) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 25));
  }
}

const health = async (relay) => (await fetch(`${relay.url}/healthz`, { signal: AbortSignal.timeout(1000) })).json();
const relayIdOf = async (relay) => (await (await fetch(`${relay.url}/cluster.json`)).json()).relayId;
const mouth = encodeMouth({ captureSample: 1, values: new Uint8Array(13), vowel: 0, level: 9 });

test('relay-to-relay messages: junk, a 1-byte message and a forged MOUTH at x = 1e18 are dropped and counted; the relays carry on', { timeout: 40000 }, async (t) => {
  const nats = await startNats();
  const relays = [];
  const clients = [];
  let raw = null;
  t.after(async () => {
    for (const c of clients) c.ws.terminate();
    await raw?.close();
    for (const r of relays) await r.stop();
    await nats.stop();
  });
  for (let i = 0; i < 2; i++) relays.push(await startRelayProcess({ port: await freePort(), env: { CYBERSPACE_NATS: nats.url } }));
  const [r1, r2] = relays;
  const id1 = await relayIdOf(r1);

  const a = await new WireClient(`ws://127.0.0.1:${r1.port}/ws`).open();
  clients.push(a);
  const wa = await a.join('shared', 'A', { position: [0, 0, 0], heading: 0 });
  const b = await new WireClient(`ws://127.0.0.1:${r2.port}/ws`).open();
  clients.push(b);
  const wb = await b.join('shared', 'B', { position: [3, 0, 0], heading: 0 });
  await a.waitFor(() => a.joined().some((u) => u.id === wb.selfId), 5000, 'B seen on relay 1');

  // A fake relay id (4095 is never drawn twice here: the relays' ids are random in 1..4095).
  const fake = id1 === 4095 ? 4094 : 4095;
  const head = (kind, relayId = fake, version = CLUSTER_VERSION) => new ByteWriter(32).u8(version).u8(kind).u32(relayId);
  const junk = [
    ['one byte', clusterSubjects.room('shared'), new Uint8Array([0]), 'ERR_MALFORMED_FRAME'],
    ['one byte on an audio cell', clusterSubjects.audio('shared', 0, 0), new Uint8Array([7]), 'ERR_MALFORMED_FRAME'],
    ['empty', clusterSubjects.room('shared'), new Uint8Array(0), 'ERR_MALFORMED_FRAME'],
    ['version 2', clusterSubjects.room('shared'), head(ClusterKind.HELLO, fake, 2).finish(), 'ERR_UNSUPPORTED_VERSION'],
    ['unknown kind', clusterSubjects.room('shared'), head(99).finish(), 'ERR_UNKNOWN_TYPE'],
    ['relay id 0', clusterSubjects.room('shared'), head(ClusterKind.HELLO, 0).finish(), 'ERR_BAD_VALUE'],
    ['JOIN relayed as a member message', clusterSubjects.room('shared'), head(ClusterKind.RELAY).u8(MsgType.JOIN).u32(1).f32(0).f32(0).finish(), 'ERR_UNKNOWN_TYPE'],
    // The attack of the issue: relay 2 looped for ever in InterestGrid.forEachNear.
    ['MOUTH of A at x = 1e18, from A\'s relay', clusterSubjects.room('shared'), encodeClusterRelay(id1, MsgType.MOUTH, wa.selfId, [1e18, 0, 0], mouth), 'ERR_BAD_VALUE'],
    ['STATE of A at NaN', clusterSubjects.room('shared'), encodeClusterRelay(id1, MsgType.STATE, wa.selfId, [0, 0, 0], encodeState({ position: [NaN, 0, 0], heading: 0 })), 'ERR_BAD_VALUE'],
    // issue 19: a relayed gaze is checked like a client's
    ['STATE of A looking at A', clusterSubjects.room('shared'), encodeClusterRelay(id1, MsgType.STATE, wa.selfId, [0, 0, 0], encodeState({ position: [0, 0, 0], heading: 0, gaze: { target: wa.selfId, yaw: 0, pitch: 0 } })), 'ERR_BAD_VALUE'],
    ['STATE of A without its gaze (version 4)', clusterSubjects.room('shared'), encodeClusterRelay(id1, MsgType.STATE, wa.selfId, [0, 0, 0], encodeState({ position: [0, 0, 0], heading: 0 }).subarray(0, 16)), 'ERR_BAD_PAYLOAD'],
    ['a member far outside the world', clusterSubjects.room('shared'), encodeClusterJoin(fake, { id: (fake << 20) + 1, name: 'Far', position: [0, 0, -1e18], heading: 0, expression: { emotion: 0, intensity: 0 }, profileId: '' }), 'ERR_BAD_VALUE'],
    ['truncated LEAVE', clusterSubjects.room('shared'), encodeClusterLeave(fake, 5).subarray(0, 8), 'ERR_BAD_PAYLOAD'],
    ['LEAVE of A from another relay', clusterSubjects.room('shared'), encodeClusterLeave(fake, wa.selfId), 'ERR_BAD_VALUE'],
    ['a 3-byte MOUTH', clusterSubjects.room('shared'), encodeClusterRelay(id1, MsgType.MOUTH, wa.selfId, [0, 0, 0], new Uint8Array(3)), 'ERR_BAD_PAYLOAD'],
  ];
  raw = await connect({ servers: nats.url });
  for (const [, subject, bytes] of junk) raw.publish(subject, bytes);
  await raw.flush();

  const expected = {};
  for (const [, , , code] of junk) expected[code] = (expected[code] ?? 0) + 1;
  // Each relay reads the room subject and audio cell (0, 0): each drops every one of them.
  // ("LEAVE of A from another relay" is dropped by relay 2, where A is remote; relay 1 holds A
  // itself and has no remote A to protect, so it ignores that LEAVE.)
  const expect2 = expected;
  const expect1 = { ...expected, ERR_BAD_VALUE: expected.ERR_BAD_VALUE - 1 };
  for (const [relay, want] of [[r1, expect1], [r2, expect2]]) {
    const total = Object.values(want).reduce((x, y) => x + y, 0);
    const h = await poll(async () => { const s = await health(relay); return s.stats.cluster.dropped >= total && s; }, { what: `relay on ${relay.port} to drop ${total} messages` });
    assert.deepEqual(h.stats.cluster.droppedBy, want, `relay on ${relay.port}: drops by code`);
    assert.equal(h.stats.cluster.dropped, total);
    assert.match(relay.log(), /cluster: dropped a message from NATS: ERR_/);
  }
  // Nobody was removed or moved by the forgeries, and both readers still work, both ways.
  assert.equal(b.left().length, 0, 'B never saw A leave');
  a.send({ type: MsgType.STATE, payload: encodeState({ position: [1, 0, 1], heading: 0.5 }) });
  await b.waitFor(() => b.states().some((s) => s.senderId === wa.selfId && s.position[0] === 1), 3000, 'A\'s state on relay 2 after the junk');
  b.send({ type: MsgType.STATE, payload: encodeState({ position: [2, 0, 1], heading: 0 }) });
  await a.waitFor(() => a.states().some((s) => s.senderId === wb.selfId && s.position[0] === 2), 3000, 'B\'s state on relay 1 after the junk');
  for (const r of relays) assert.equal(r.proc.exitCode, null, 'relay still running');
});
