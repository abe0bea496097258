import test from 'node:test';
import assert from 'node:assert/strict';

// The AudioWorkletGlobalScope the processor expects, for one 16 kHz context.
let Processor;
globalThis.AudioWorkletProcessor = class {
  constructor() { this.port = { reports: [], postMessage(m) { this.reports.push(m); }, onmessage: null }; }
};
globalThis.registerProcessor = (name, cls) => { if (name === 'voice-playout') Processor = cls; };
globalThis.sampleRate = 16000;
globalThis.currentFrame = 0;
globalThis.currentTime = 0;
await import('../../../web/voice-chat/playout-worklet.js');

const PACKET = 320; // 20 ms at 16 kHz
// Sample value = BASE + capture index * STEP, so the output tells what was played; concealment
// scales by 0.6 or less, which takes values below BASE.
const BASE = 0.5;
const STEP = 1e-6;
const index = (v) => (v >= BASE ? Math.round((v - BASE) / STEP) : NaN);
/** Deterministic jitter in [0, 1). */
function* uniform(seed = 7) {
  let x = seed;
  for (;;) { x = (x * 1103515245 + 12345) % 2147483648; yield x / 2147483648; }
}

/**
 * Runs a processor for `packets` packets; packet k (capture samples [320k, 320k+320)) becomes
 * available at context frame 5000 + 320(k+1) + delay(k) (delay in frames; null = lost).
 * @returns {{proc, played:number[], raw:number[]}} the capture index heard at every output frame
 *   (NaN: silence or concealment), and the output itself
 */
function run(packets, delay) {
  currentFrame = 0;
  currentTime = 0;
  const proc = new Processor({ processorOptions: {} });
  const feed = { onmessage: null };
  proc.port.onmessage({ data: { port: feed } });
  const arrivals = [];
  for (let k = 0; k < packets; k++) {
    const d = delay(k);
    if (d === null) continue;
    const pcm = Float32Array.from({ length: PACKET }, (_, i) => BASE + (k * PACKET + i) * STEP);
    arrivals.push({ at: 5000 + PACKET * (k + 1) + d, msg: { captureSample: k * PACKET, pcm, sampleRate: 16000 } });
  }
  arrivals.sort((a, b) => a.at - b.at);
  const played = [];
  const raw = [];
  const out = new Float32Array(128);
  let next = 0;
  const end = 5000 + PACKET * (packets + 20);
  for (let f = 0; f < end; f += 128) {
    // Messages are handled between render quanta; currentFrame still reads the last quantum's.
    while (next < arrivals.length && arrivals[next].at <= f) feed.onmessage({ data: arrivals[next++].msg });
    currentFrame = f;
    currentTime = f / sampleRate;
    proc.process([], [[out]]);
    for (const v of out) {
      played.push(index(v));
      raw.push(v);
    }
  }
  return { proc, played, raw };
}

test('jittery arrivals play back in order without holes, delayed by about the spread', () => {
  const j = uniform();
  const { proc, played } = run(400, () => Math.floor(j.next().value * 480)); // 0-30 ms of jitter
  const heard = played.filter((x) => !Number.isNaN(x));
  // After the delay has settled (the first second), every capture sample once, in order.
  const tail = heard.slice(heard.indexOf(16000));
  assert.ok(tail.length > 100000, `${tail.length} samples heard after 1 s`);
  for (let i = 1; i < tail.length; i++) assert.equal(tail[i], tail[i - 1] + 1, `continuous at ${tail[i - 1]}`);
  assert.equal(proc.stats.late, 0);
  const bufferMs = proc.clock.bufferDelayS * 1000;
  assert.ok(bufferMs > 25 && bufferMs < 60, `buffer ${bufferMs.toFixed(1)} ms for 30 ms of jitter`);
});

test('a lost packet inside speech is concealed with a fading repeat, then playback goes on', () => {
  const clean = run(200, () => 0); // its only hole: after the last packet
  const { proc, played, raw } = run(200, (k) => (k === 120 ? null : 0));
  assert.equal(proc.stats.concealed, clean.proc.stats.concealed + 1, 'one more hole concealed');
  const before = played.indexOf(120 * PACKET - 1);
  const after = played.indexOf(121 * PACKET);
  assert.ok(before > 0 && after > before, 'the samples around the hole were played');
  const hole = raw.slice(before + 1, after);
  assert.equal(hole.length, PACKET, 'the hole lasts one packet');
  assert.ok(hole.every((v) => v > 0 && v < BASE), 'filled by concealment, not silent');
  assert.ok(hole[hole.length - 1] < hole[0] * 0.8, 'fading');
});

test('a packet that arrives after its time is counted late and not played out of place', () => {
  const { proc, played } = run(200, (k) => (k === 150 ? 4000 : 0));
  assert.equal(proc.stats.late, 1);
  const idx = played.filter((x) => !Number.isNaN(x));
  const first151 = idx.indexOf(151 * PACKET);
  assert.ok(first151 > 0);
  assert.ok(!idx.slice(first151).some((x) => x >= 150 * PACKET && x < 151 * PACKET), 'never played after the next packet');
});

test('reports its offset to the main thread', () => {
  const { proc } = run(50, () => 0);
  const last = proc.port.reports.at(-1);
  assert.ok(Number.isFinite(last.offsetS));
  assert.equal(last.offsetS, proc.clock.offsetS);
  assert.equal(last.received, 50);
});
