import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { ROOT, ENROLL_WAV } from './helpers.js';
import { cholesky, inverseSpd, Scatter } from '../../tools/lipsync/linalg.js';
import { K, PARAMS, SM_CLASSES, SpeakerDecoder, analyse, decodeFrames, enrol, featureMap, melCepstrum, melWarpMatrix, toBytes, train } from '../../tools/lipsync/speaker-model.js';
import { segmentEnrolment } from '../../tools/lipsync/speaker-enrol.js';
import { createCore, loadKeyShapes } from '../../tools/lipsync/analysis.js';
import { parseWav } from '../../tools/lipsync/wav.js';
import { seededRandom } from '../../protocol/seeded-random.js';

const SPEAKER_VXW = path.join(ROOT, 'static/models/voice/speaker.vxw');

test('Cholesky and SPD inverse against hand-computed values', () => {
  // a = L L^T with L = [[2,0,0],[1,3,0],[0.5,-1,1]].
  const a = Float64Array.from([4, 2, 1, 2, 10, -2.5, 1, -2.5, 2.25]);
  const l = cholesky(a, 3);
  assert.deepEqual(Array.from(l, (v) => Number(v.toFixed(12))), [2, 0, 0, 1, 3, 0, 0.5, -1, 1]);
  const inv = inverseSpd(a, 3);
  // a * inv = I within rounding (1e-12: three-term sums of doubles).
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) {
      let s = 0;
      for (let k = 0; k < 3; k++) s += a[i * 3 + k] * inv[k * 3 + j];
      assert.ok(Math.abs(s - (i === j ? 1 : 0)) < 1e-12, `${i},${j}: ${s}`);
    }
  }
  assert.throws(() => cholesky(Float64Array.from([1, 2, 2, 1]), 2), /not positive definite/);
  const sc = new Scatter(2);
  sc.add([1, 2]); sc.add([3, 6]);
  assert.deepEqual(Array.from(sc.mean()), [2, 4]);
  assert.deepEqual(Array.from(sc.centred()), [2, 4, 4, 8]);
});

/** Speakers whose classes are clusters in cepstrum space, each speaker shifted by its own offset. */
function syntheticSpeakers(n, seed) {
  const r = seededRandom(seed);
  const centre = (k) => Float32Array.from({ length: 20 }, (_, i) => (i === k ? 2 : 0) + (i === 10 + k ? -1 : 0));
  return Array.from({ length: n }, (_, s) => {
    const offset = Float32Array.from({ length: 20 }, () => r() - 0.5);
    const frameOf = (k, i, spread) => ({ t: i * 0.016, gate: 1, cep: centre(k).map((v, j) => v + offset[j] + spread * (r() - 0.5)) });
    const words = Array.from({ length: 20 }, () => {
      const classes = [];
      const frames = [];
      for (let i = 0; i < 40; i++) {
        const k = Math.floor(i / 5) % K;
        classes.push(k);
        frames.push(frameOf(k, i, 0.6));
      }
      return { frames, classes };
    });
    const enrolFrames = [0, 1, 2, 3, 4].map((v) => Array.from({ length: 12 }, (_, i) => frameOf(v, i, 0.3).cep));
    return { name: `synthetic-${s}`, words, enrol: enrolFrames };
  });
}

test('train() learns classes that a new speaker\'s frames are decided into, with and without enrolment', () => {
  // The synthetic clusters are points in cepstrum space, not the cepstra of all-pole filters:
  // features are taken as they are (melAlpha 0), not mel-warped through an LPC model.
  const model = train(syntheticSpeakers(6, 1), { params: { melAlpha: 0 } });
  assert.equal(model.w.length, K * 100);
  const [test1] = syntheticSpeakers(1, 99);
  const keys = loadKeyShapes();
  const enrolled = enrol(model, test1.enrol);
  for (const m of [model, enrolled]) {
    let ok = 0;
    let n = 0;
    const frames = test1.words.flatMap((w) => w.frames);
    const classes = test1.words.flatMap((w) => w.classes);
    const out = decodeFrames(m, frames, { keys });
    out.forEach((o, i) => {
      const k = classes[i];
      if (k >= 5 || i % 5 === 0 || i % 5 === 4) return; // vowels, away from class edges
      n++;
      ok += o.vowel === SM_CLASSES[k];
    });
    assert.ok(ok / n > 0.95, `${m.enrol ? 'enrolled' : 'no enrolment'}: ${ok}/${n}`);
  }
});

test('mel-warped cepstrum: a one-pole filter warps exactly, alpha 0 is the identity', () => {
  // 1 / (1 - p z^-1) with z^-1 -> (z^-1 + a) / (1 + a z^-1): c~n = (q^n - (-a)^n) / n, q = (p - a) / (1 - p a).
  const p = 0.5;
  const a = 0.42;
  const cep = Float32Array.from({ length: 20 }, (_, i) => p ** (i + 1) / (i + 1));
  const got = melCepstrum(cep, melWarpMatrix(a));
  const q = (p - a) / (1 - p * a);
  got.forEach((v, i) => assert.ok(Math.abs(v - (q ** (i + 1) - (-a) ** (i + 1)) / (i + 1)) < 1e-6, `c~${i + 1}: ${v}`));
  assert.deepEqual(melCepstrum(cep, melWarpMatrix(0)), cep);
  assert.equal(featureMap({ params: { melAlpha: 0 } })(cep), cep);
});

test('the wasm core decides exactly as the reference decoder, with and without enrolment', () => {
  const wav = parseWav(new Uint8Array(readFileSync(ENROLL_WAV)));
  const bytes = new Uint8Array(readFileSync(SPEAKER_VXW));
  const keys = loadKeyShapes();
  // The shipped model through the core (enrolled: the core's own segmentation) ...
  const core = createCore(wav.sampleRateHz);
  assert.equal(core.modelVersion(), 2);
  assert.equal(core.hop, 256);
  const plain = core.push(wav.samples);
  core.reset();
  core.enrollBegin(-2);
  core.push(wav.samples);
  core.enrollBegin(-1);
  const result = core.enrollFinish();
  assert.equal(result.model, 'speaker');
  const profile = core.exportActive();
  core.destroy();
  const enrolledCore = createCore(wav.sampleRateHz, { weights: profile });
  assert.equal(enrolledCore.enrolled(), true);
  const withEnrol = enrolledCore.push(wav.samples);
  enrolledCore.destroy();
  // ... and the reference decoder on the same file's model, read back from JavaScript.
  const model = readModel(bytes);
  const frames = analyse(wav.samples, wav.sampleRateHz);
  const vf = segmentEnrolment(frames);
  for (const [name, got, m] of [['no enrolment', plain, model], ['enrolled', withEnrol, enrol(model, vf)]]) {
    const want = decodeFrames(m, frames, { keys });
    assert.equal(got.length, want.length, name);
    let maxMm = 0;
    got.forEach((g, i) => {
      assert.equal(g.vowel, want[i].vowel, `${name}: frame ${i}`);
      assert.equal(g.t, want[i].t);
      for (let j = 0; j < 13; j++) maxMm = Math.max(maxMm, Math.abs(g.mouth[j] - want[i].mouth[j]));
    });
    // f32 (core) against f64 (reference) arithmetic over 8 x 100 weights: well under 0.01 mm.
    assert.ok(maxMm < 0.01, `${name}: ${maxMm} mm`);
  }
});

/** Reads a v2 file back into the reference's model object (the inverse of toBytes). */
function readModel(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let p = 20 + 6 * 13 * 4;
  const label = String.fromCharCode(...bytes.subarray(p, p + 16)).replace(/\0+$/, '');
  p += 16;
  const take = (n) => { const a = new Float32Array(n); for (let i = 0; i < n; i++) a[i] = dv.getFloat32(p + 4 * i, true); p += 4 * n; return a; };
  const scalars = take(16);
  const names = Object.keys(PARAMS);
  assert.equal(names.length, 16);
  const params = Object.fromEntries(names.map((n, i) => [n, scalars[i]]));
  const m = { label, params, priorMean: take(20), speechOffset: take(20), w: take(800), b: take(8), bias: take(8), chol: take(400), shift: take(100), siMeans: take(100), otherMeans: take(60), mapQ: null, vowelMeans: null, enrol: null };
  const flags = dv.getUint16(18, true);
  assert.equal(flags, 2, 'an un-enrolled model file with the adaptation section');
  m.mapQ = take(100 * 20);
  m.vowelMeans = take(5 * 100);
  assert.equal(p + 4, bytes.length);
  // Round trip: the same bytes again.
  assert.deepEqual(toBytes(m, loadKeyShapes()), bytes);
  return m;
}

test('weights files: a corrupt or future speaker model gets its error, a version-1 file still loads as the paper network', () => {
  const good = new Uint8Array(readFileSync(SPEAKER_VXW));
  const core = createCore(16000);
  try {
    const bad = good.slice();
    bad[600] ^= 1;
    assert.throws(() => core.loadWeights(bad), { errorName: 'ERR_WEIGHTS_CHECKSUM' });
    const future = good.slice();
    future[4] = 3;
    assert.throws(() => core.loadWeights(future), (e) => e.errorName === 'ERR_WEIGHTS_VERSION' && /versions 1 \(paper network\) and 2/.test(e.message));
    const shape = good.slice();
    shape[10] = 7;
    assert.throws(() => core.loadWeights(shape), (e) => e.errorName === 'ERR_SPEAKER_SHAPE' && e.detail.expected === 5 && e.detail.got === 7);
    assert.throws(() => core.loadWeights(good.slice(0, 1000)), { errorName: 'ERR_WEIGHTS_LENGTH' });
    assert.equal(core.modelVersion(), 2, 'a failed load keeps the model in use');
    core.loadWeights(new Uint8Array(readFileSync(path.join(ROOT, 'static/models/voice/voices.vxw'))));
    assert.equal(core.modelVersion(), 1);
    assert.equal(core.labels().length, 76);
  } finally {
    core.destroy();
  }
});

test('SpeakerDecoder: silence stays closed and the first decision waits for two frames of look-ahead', () => {
  const model = train(syntheticSpeakers(3, 5), { params: { melAlpha: 0 } });
  const dec = new SpeakerDecoder(model, { keys: loadKeyShapes() });
  const quiet = { t: 0, cep: new Float32Array(20), gate: 0, levelDb: -90, rms: 0 };
  assert.equal(dec.push({ ...quiet, t: 0.016 }), null);
  assert.equal(dec.push({ ...quiet, t: 0.032 }), null);
  const d = dec.push({ ...quiet, t: 0.048 });
  assert.equal(d.t, 0.016);
  assert.equal(d.vowel, 'closed');
  assert.deepEqual(d.mouth, loadKeyShapes()[5]);
});
