// Protocol fuzzer: random and mutated frames against a running server (loopback only, bounded in
// count and time). The server must never crash, must answer each violation with its code, and a
// well-behaved pair in the same room must keep relaying throughout.
import test from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from '../../signaling-server/server.js';
import {
  MsgType, ErrorCodeByStatus, encodeFrame, encodeMessage, encodeJoin, encodeState, encodeExpression,
  encodeMouth, encodeAudio, encodePing,
} from '../../protocol/wire.js';
import {
  ClusterKind, MAX_RELAY_ID, clusterSubjects, encodeHello, encodeClusterJoin, encodeClusterLeave, encodeBeat,
  encodeClusterRelay, encodeRoomSettings,
} from '../../protocol/cluster.js';
import { connect } from 'nats';
import { clientFor } from '../helpers/wire-client.js';
import { startNats } from '../helpers/nats.js';
import { waitUntil } from '../helpers/wait.js';
import { seededRandom as rng } from '../../protocol/seeded-random.js';

const ITERATIONS = Number(process.env.FUZZ_ITERATIONS ?? 400);
const TIME_BUDGET_MS = 25000;


function validMessages(rand) {
  const pick = Math.floor(rand() * 6);
  switch (pick) {
    case 0: return [MsgType.STATE, encodeState({ position: [rand() * 10, 0, rand() * 10], heading: rand() * 6 })];
    case 1: return [MsgType.EXPRESSION, encodeExpression({ emotion: Math.floor(rand() * 7), intensity: rand(), aus: { AU12: rand() } })];
    case 2: return [MsgType.MOUTH, encodeMouth({ captureSample: Math.floor(rand() * 1e6), values: new Uint8Array(13).map(() => rand() * 255), vowel: Math.floor(rand() * 6), level: 100 })];
    case 3: return [MsgType.AUDIO, encodeAudio({ captureSample: 320, opus: new Uint8Array(1 + Math.floor(rand() * 80)) })];
    case 4: return [MsgType.PING, encodePing(Date.now())];
    default: return [MsgType.JOIN, encodeJoin({ room: 'fuzz', name: 'again', position: [0, 0, 0], heading: 0 })];
  }
}

/** A frame: valid, mutated (bit flips, truncation, length lies, type swaps) or random bytes. */
function fuzzFrame(rand) {
  const mode = rand();
  if (mode < 0.15) return new Uint8Array(Math.floor(rand() * 64)).map(() => rand() * 256);
  const [type, payload] = validMessages(rand);
  const frame = encodeFrame([encodeMessage(type, payload)]);
  if (mode < 0.3) return frame; // valid
  const f = frame.slice();
  const kind = Math.floor(rand() * 5);
  if (kind === 0) for (let i = 0; i < 1 + rand() * 4; i++) f[Math.floor(rand() * f.length)] ^= 1 << Math.floor(rand() * 8);
  if (kind === 1) return f.subarray(0, Math.floor(rand() * f.length));
  if (kind === 2) { f[2] = rand() * 256; f[3] = rand() * 256; }
  if (kind === 3) f[1] = Math.floor(rand() * 256);
  if (kind === 4) return encodeFrame([encodeMessage(type, payload), new Uint8Array(Math.floor(rand() * 8)).map(() => rand() * 256)]);
  return f;
}

test('fuzzer: the server never crashes, answers each violation with its code, the room carries on', { timeout: 60000 }, async () => {
  const seed = Number(process.env.FUZZ_SEED ?? 20261213);
  const rand = rng(seed);
  const server = await createServer({
    port: 0, host: '127.0.0.1', log: () => {},
    limits: { maxConnectionsPerAddress: 10000, maxConnectsPerMinute: 1e6, maxFrameBytes: 4096, resumeGraceMs: 0 },
  });
  try {
    const a = await clientFor(server);
    await a.join('fuzz', 'Steady A');
    const b = await clientFor(server);
    await b.join('fuzz', 'Steady B');
    const t0 = Date.now();
    let violations = 0;
    let accepted = 0;
    let iterations = 0;
    const codes = {};
    for (; iterations < ITERATIONS && Date.now() - t0 < TIME_BUDGET_MS; iterations++) {
      const c = await clientFor(server);
      if (rand() < 0.7) await c.join('fuzz', `F${iterations}`, { position: [rand() * 20, 0, rand() * 20], heading: 0 });
      c.sendRaw(fuzzFrame(rand));
      // Either the server closes with a known code, or the connection stays open and working.
      const closed = await c.waitFor(() => c.closeInfo, 150, 'close').catch(() => null);
      if (closed) {
        const name = ErrorCodeByStatus[closed.code];
        assert.ok(name, `seed ${seed} iteration ${iterations}: unknown close status ${closed.code}`);
        if (closed.code !== 1009) {
          assert.equal(closed.reason, name, `close reason names the code (iteration ${iterations})`);
          assert.equal(c.errors.at(-1)?.code, name, `ERROR message before the close (iteration ${iterations})`);
        }
        codes[name] = (codes[name] ?? 0) + 1;
        violations++;
      } else {
        accepted++;
        c.ws.close();
      }
      if (iterations % 25 === 0) {
        const before = b.states().length;
        a.send({ type: MsgType.STATE, payload: encodeState({ position: [1, 0, iterations / 100], heading: 0 }) });
        await b.waitFor(() => b.states().length > before, 2000, `steady relay at iteration ${iterations}`);
      }
    }
    console.log(`fuzz: seed ${seed}, ${iterations} frames in ${Date.now() - t0} ms: ${violations} violations ${JSON.stringify(codes)}, ${accepted} accepted`);
    assert.ok(iterations >= 100, `ran ${iterations} iterations`);
    assert.ok(violations > 0 && accepted > 0, 'both kinds were exercised');
    assert.equal(a.closeInfo, null);
    assert.equal(b.closeInfo, null);
    const res = await fetch(`${server.url}/healthz`);
    assert.equal(res.status, 200, 'the server still answers HTTP');
  } finally {
    await server.close();
  }
});

// Cluster fuzzer (issue 16 item 3): random and mutated relay-to-relay messages published straight on
// NATS while a pair on two relays keeps seeing each other. Forgeries use relay ids other than the
// two real relays': whoever can speak as a real relay can remove its members (a BEAT that lists
// none), which is what NATS credentials are for (docs/security.md). For the same reason ROOM
// settings are only sent valid and younger than the room's (they lose): older forged settings would
// make the room private and refuse its members.
test('cluster fuzzer: relays drop what does not decode, apply what does, and the cross-relay pair carries on', { timeout: 60000 }, async (t) => {
  const seed = Number(process.env.FUZZ_SEED ?? 20261213);
  const rand = rng(seed);
  const nats = await startNats();
  const relays = [];
  let raw = null;
  t.after(async () => {
    await raw?.close();
    for (const r of relays) await r.close();
    await nats.stop();
  });
  for (let i = 0; i < 2; i++) relays.push(await createServer({ port: 0, host: '127.0.0.1', nats: nats.url, natsAuth: {}, log: () => {}, profileDbPath: ':memory:' }));
  const [r1, r2] = relays;
  const a = await clientFor(r1);
  const wa = await a.join('fuzz', 'Steady A', { position: [0, 0, 0], heading: 0 });
  const b = await clientFor(r2);
  const wb = await b.join('fuzz', 'Steady B', { position: [3, 0, 0], heading: 0 });
  await a.waitFor(() => a.joined().some((u) => u.id === wb.selfId), 3000, 'B seen on relay 1');
  raw = await connect({ servers: nats.url });

  const real = new Set([r1.relayId, r2.relayId]);
  const fakeRelay = () => { for (;;) { const id = 1 + Math.floor(rand() * MAX_RELAY_ID); if (!real.has(id)) return id; } };
  const anyId = () => [wa.selfId, wb.selfId, Math.floor(rand() * 2 ** 32)][Math.floor(rand() * 3)];
  const pos = () => [(rand() - 0.5) * 40, 0, (rand() - 0.5) * 40];
  const user = (relay) => ({ id: (relay << 20) + 1 + Math.floor(rand() * 50), name: `Fake${Math.floor(rand() * 99)}`, position: pos(), heading: rand() * 6, expression: { emotion: Math.floor(rand() * 7), intensity: rand() }, profileId: '' });
  function validMessage() {
    const relay = fakeRelay();
    switch (Math.floor(rand() * 6)) {
      case 0: return encodeHello(relay);
      case 1: return encodeClusterJoin(relay, user(relay));
      case 2: return encodeClusterLeave(relay, anyId());
      case 3: return encodeBeat(relay, [user(relay).id]);
      case 4: {
        const [type, payload] = validMessages(rand);
        if (![MsgType.STATE, MsgType.EXPRESSION, MsgType.MOUTH, MsgType.AUDIO].includes(type)) return encodeHello(relay);
        return encodeClusterRelay(relay, type, rand() < 0.5 ? user(relay).id : anyId(), pos(), payload);
      }
      default: return encodeClusterRelay(relay, MsgType.MOUTH, anyId(), [1e18 * (rand() - 0.5), 0, 0], encodeMouth({ captureSample: 1, values: new Uint8Array(13), vowel: 0, level: 1 }));
    }
  }
  function fuzzMessage() {
    const mode = rand();
    if (mode < 0.05) return encodeRoomSettings(fakeRelay(), { createdAtMs: Date.now() + 1e9, passcodeHash: rand() < 0.5 ? null : new Uint8Array(32).map(() => rand() * 256) });
    if (mode < 0.2) return new Uint8Array(Math.floor(rand() * 48)).map(() => rand() * 256);
    const m = validMessage();
    if (mode < 0.4) return m;
    const f = m.slice();
    const kind = Math.floor(rand() * 4);
    let out = f;
    if (kind === 0) for (let i = 0; i < 1 + rand() * 4; i++) f[Math.floor(rand() * f.length)] ^= 1 << Math.floor(rand() * 8);
    if (kind === 1) out = f.subarray(0, Math.floor(rand() * f.length));
    if (kind === 2) f[Math.floor(rand() * Math.min(2, f.length))] = rand() * 256; // version or kind
    if (kind === 3) out = Uint8Array.from([...f, ...new Uint8Array(1 + Math.floor(rand() * 8)).map(() => rand() * 256)]);
    // Never as a real relay, and never as ROOM settings (see above).
    if (out.length >= 6) {
      const v = new DataView(out.buffer, out.byteOffset, out.byteLength);
      if (real.has(v.getUint32(2, true))) v.setUint32(2, fakeRelay(), true);
      if (out[1] === ClusterKind.ROOM) out[1] = ClusterKind.HELLO;
    }
    return out;
  }

  const subjects = [clusterSubjects.room('fuzz'), clusterSubjects.audio('fuzz', 0, 0), clusterSubjects.audio('fuzz', -1, 0)];
  const t0 = Date.now();
  let published = 0;
  for (; published < ITERATIONS && Date.now() - t0 < TIME_BUDGET_MS; published++) {
    raw.publish(subjects[Math.floor(rand() * subjects.length)], fuzzMessage());
    if (published % 25 === 0) {
      await raw.flush();
      const x = 1 + published / 1000;
      a.send({ type: MsgType.STATE, payload: encodeState({ position: [x, 0, 0], heading: 0 }) });
      await b.waitFor(() => b.states().some((s) => s.senderId === wa.selfId && s.position[0] === Math.fround(x)), 2000, `A seen on relay 2 after ${published} messages`);
      b.send({ type: MsgType.STATE, payload: encodeState({ position: [3, 0, x], heading: 0 }) });
      await a.waitFor(() => a.states().some((s) => s.senderId === wb.selfId && s.position[2] === Math.fround(x)), 2000, `B seen on relay 1 after ${published} messages`);
    }
  }
  await raw.flush();
  await waitUntil(() => r1.stats.cluster.received + r1.stats.cluster.dropped >= published && r2.stats.cluster.received + r2.stats.cluster.dropped >= published, { timeoutMs: 5000, what: 'every message read' }).catch(() => {});
  for (const r of relays) {
    const c = r.stats.cluster;
    t.diagnostic(`relay ${r.relayId}: ${published} published, ${c.received} applied or ignored, ${c.dropped} dropped ${JSON.stringify(c.droppedBy)}`);
    assert.ok(c.dropped > 0 && c.received > 0, 'both kinds were exercised');
    assert.ok(!('internal' in c.droppedBy), `no internal errors: ${JSON.stringify(c.droppedBy)}`);
  }
  assert.ok(published >= 100, `published ${published}`);
  assert.equal(a.closeInfo, null);
  assert.equal(b.closeInfo, null);
  assert.ok(!a.left().includes(wb.selfId) && !b.left().includes(wa.selfId), 'neither saw the other leave');
  for (const r of relays) assert.equal((await fetch(`${r.url}/healthz`)).status, 200, 'the relay still answers HTTP');
});
