#!/usr/bin/env node
/**
 * A/B of two builds of the voice core: `node bench/voice/speed-ab.js OLD.wasm [NEW.wasm]`
 * (NEW defaults to static/wasm/voice.wasm). First checks that both give the same frames, bit for
 * bit (every record float of every frame: rms, gate, vowel, level, mouth, cepstrum), on the speed
 * bench's input at 16, 44.1 and 48 kHz, for the speaker model (without and with an enrolment) and
 * the paper network, plus any WAV files given in AB_WAVS (colon-separated); then times the speaker
 * model per 32 ms of audio in alternating runs (old, new, old, new, ...) on the same input and
 * blocks as `speed.bench.js`, so that the load of a shared machine hits both alike, each run
 * timed in short chunks whose least time over all runs is kept (see {@link timedRun}). Prints
 * one line per rate and a JSON line. AB_ROUNDS x AB_REPS runs per build and rate (8 x 5);
 * AB_CHECK_ONLY=1 stops after the check, AB_SKIP_CHECK=1 skips it; AB_RATES=48000,... picks the
 * rates timed.
 * @module bench/voice/speed-ab
 */
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { DEFAULTS } from '../../tools/lipsync/analysis.js';
import { VoiceCore } from '../../protocol/voice-core.js';
import { SPEAKER_HOP } from '../../protocol/voice-constants.js';
import { parseWav } from '../../tools/lipsync/wav.js';
import { benchBlocks, benchSignal } from './speed.bench.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const ENROL = path.join(ROOT, 'test/voice/fixtures/enroll-ja-espeak.wav');
const ROUNDS = Number(process.env.AB_ROUNDS ?? 8);
const REPS = Number(process.env.AB_REPS ?? 5);
const SECONDS = 20;

/** One compiled module per build, kept for the whole run: V8 tiers hot functions up per module,
 * so a module compiled afresh for each run would be timed on its baseline code. */
const modules = new Map();

/** A core of the build at `wasmPath` with `weights` (default the shipped speaker model). */
function createCore(rate, { wasmPath, model = 'speaker', hop = SPEAKER_HOP, weights, onset = true }) {
  if (!modules.has(wasmPath)) modules.set(wasmPath, new WebAssembly.Module(readFileSync(wasmPath)));
  const bytes = weights ?? readFileSync(model === 'paper' ? DEFAULTS.weights : DEFAULTS.speaker);
  const core = VoiceCore.fromModule(modules.get(wasmPath), { sampleRateHz: rate, hop });
  core.loadWeights(bytes);
  if (!onset) core.setOnset(false);
  return core;
}

/** Every frame's vowel and record floats from `wasmPath` on `samples`. */
function frameBits(wasmPath, rate, samples, opts) {
  const core = createCore(rate, { ...opts, wasmPath, onset: false });
  const bits = [];
  try {
    core.push(samples, (f) => {
      bits.push({ vowel: f.vowel, v: new Float32Array([f.rms, f.gate, f.levelDb, ...f.mouth, ...f.cepstrum]) });
    });
  } finally {
    core.destroy();
  }
  return bits;
}

/** Compares the two builds' frames: cases and frames checked, frames that differ in any bit,
 * frames whose vowel differs, and the largest difference of any record float; throws on a
 * different frame count. */
/** The enrolled speaker model that `wasmPath` makes from the enrolment take. */
function enrolledProfile(wasmPath, wav) {
  const core = createCore(wav.sampleRateHz, { wasmPath });
  try {
    core.enrollBegin(-2);
    core.push(wav.samples);
    core.enrollBegin(-1);
    core.enrollFinish(0);
    return core.exportActive();
  } finally {
    core.destroy();
  }
}

function checkSame(oldWasm, newWasm) {
  const enrolWav = parseWav(readFileSync(ENROL));
  const profile = enrolledProfile(oldWasm, enrolWav);
  if (Buffer.compare(Buffer.from(profile), Buffer.from(enrolledProfile(newWasm, enrolWav))) !== 0) {
    throw new Error('the enrolled profiles differ');
  }
  const cases = [];
  for (const rate of [16000, 44100, 48000]) {
    const x = benchSignal(rate, 10);
    cases.push({ name: `bench ${rate} speaker`, rate, x, opts: { model: 'speaker' } });
    cases.push({ name: `bench ${rate} speaker enrolled`, rate, x, opts: { weights: profile } });
    cases.push({ name: `bench ${rate} paper`, rate, x, opts: { model: 'paper', hop: 256 } });
  }
  cases.push({ name: 'enrolment take, enrolled', rate: enrolWav.sampleRateHz, x: enrolWav.samples, opts: { weights: profile } });
  for (const f of (process.env.AB_WAVS ?? '').split(':').filter(Boolean)) {
    const w = parseWav(readFileSync(f));
    cases.push({ name: f, rate: w.sampleRateHz, x: w.samples, opts: { model: 'speaker' } });
    cases.push({ name: `${f} enrolled`, rate: w.sampleRateHz, x: w.samples, opts: { weights: profile } });
  }
  let frames = 0;
  let differ = 0;
  let vowels = 0;
  let maxDiff = 0;
  for (const c of cases) {
    const a = frameBits(oldWasm, c.rate, c.x, c.opts);
    const b = frameBits(newWasm, c.rate, c.x, c.opts);
    if (a.length !== b.length) throw new Error(`${c.name}: ${a.length} frames vs ${b.length}`);
    a.forEach((fa, k) => {
      const fb = b[k];
      let same = fa.vowel === fb.vowel;
      if (!same) vowels++;
      fa.v.forEach((x, i) => {
        if (!Object.is(x, fb.v[i])) {
          same = false;
          maxDiff = Math.max(maxDiff, Math.abs(x - fb.v[i]));
        }
      });
      if (!same) differ++;
    });
    frames += a.length;
  }
  return { cases: cases.length, frames, differ, vowels, maxDiff };
}

/** Blocks per timed chunk (two frames per block of four render quanta: about 0.2-0.5 ms). */
const CHUNK_BLOCKS = 16;

/**
 * One run of a build over the input, timed per chunk of {@link CHUNK_BLOCKS} blocks: the time of
 * each chunk is folded into `best` (the least seen per chunk). On a loaded machine whole runs
 * are seldom uninterrupted, but short chunks often are, and the sum of per-chunk minima is the
 * cost of an undisturbed run. Returns the frames of the run.
 */
function timedRun(wasmPath, rate, blocks, weights, best) {
  const core = createCore(rate, { wasmPath, weights, onset: false });
  const ex = core.x;
  let frames = 0;
  let buffer = null;
  let view = null;
  for (let c = 0; c * CHUNK_BLOCKS < blocks.length; c++) {
    const t = process.hrtime.bigint();
    for (const b of blocks.slice(c * CHUNK_BLOCKS, (c + 1) * CHUNK_BLOCKS)) {
      if (ex.memory.buffer !== buffer) {
        buffer = ex.memory.buffer;
        view = new Float32Array(buffer, ex.voice_input_ptr(core.handle), 8192);
      }
      view.set(b);
      frames += ex.voice_push(core.handle, b.length);
    }
    best[c] = Math.min(best[c] ?? Infinity, Number(process.hrtime.bigint() - t) / 1000);
  }
  core.destroy();
  return frames;
}

const [oldWasm, newWasm = DEFAULTS.wasm] = process.argv.slice(2);
if (!oldWasm) {
  console.error('usage: node bench/voice/speed-ab.js OLD.wasm [NEW.wasm]');
  process.exit(2);
}
// AB_SKIP_CHECK=1 times builds whose output is expected to differ (experiments that stub a stage).
const same = process.env.AB_SKIP_CHECK ? { cases: 0, frames: 0, differ: 0, vowels: 0, maxDiff: 0 } : checkSame(oldWasm, newWasm);
if (process.env.AB_SKIP_CHECK) console.log('output check skipped (AB_SKIP_CHECK)');
else console.log(same.differ === 0
  ? `identical output, bit for bit: ${same.frames} frames in ${same.cases} cases`
  : `output differs: ${same.differ} of ${same.frames} frames (${same.vowels} vowels), largest difference ${same.maxDiff}`);
if (process.env.AB_CHECK_ONLY) process.exit(0);
const rows = [];
const speaker = readFileSync(DEFAULTS.speaker);
for (const rate of (process.env.AB_RATES ?? '48000,44100,16000').split(',').map(Number)) {
  const blocks = benchBlocks(rate, SECONDS);
  const bestOld = [];
  const bestNew = [];
  let frames = 0;
  for (let r = 0; r < ROUNDS * REPS; r++) {
    frames = timedRun(oldWasm, rate, blocks, speaker, bestOld);
    timedRun(newWasm, rate, blocks, speaker, bestNew);
  }
  const sum = (a) => a.reduce((x, y) => x + y, 0);
  const o = sum(bestOld) / frames;
  const n = sum(bestNew) / frames;
  rows.push({ rate, oldUsPer32ms: 2 * o, newUsPer32ms: 2 * n, speedup: o / n });
  console.log(`${rate} Hz speaker model, us per 32 ms: old ${(2 * o).toFixed(2)}, new ${(2 * n).toFixed(2)} (x${(o / n).toFixed(2)})`);
}
console.log(JSON.stringify({ bench: 'voice-speed-ab', old: oldWasm, new: newWasm, same, rows }));
