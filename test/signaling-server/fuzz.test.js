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
import { clientFor } from '../helpers/wire-client.js';
import { seededRandom as rng } from '../../web/world/seeded-random.js';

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
