import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { VoiceCore, VoiceCoreError } from '../../protocol/voice-core.js';
import { parseWav } from '../../tools/lipsync/wav.js';
import { voiceModule, weights, noise, ENROLL_WAV } from './helpers.js';

const module = voiceModule();

test('shipped weights: generic set first, then the 75 Pols & Van Nierop speakers', () => {
  const core = VoiceCore.fromModule(module);
  assert.equal(core.loadWeights(weights()), 76);
  const labels = core.labels();
  assert.equal(labels[0], 'generic');
  assert.equal(labels[1], 'pols-m-01');
  assert.equal(labels[75], 'pols-f-75');
  assert.equal(core.keys().length, 6);
  core.destroy();
});

test('malformed weights raise typed errors with stable codes', () => {
  const core = VoiceCore.fromModule(module);
  const good = weights();
  const cases = [
    [good.slice(0, 10), -10, 'ERR_WEIGHTS_TOO_SHORT'],
    [Object.assign(good.slice(), { 0: 0x58 }), -11, 'ERR_WEIGHTS_MAGIC'],
    [Object.assign(good.slice(), { 4: 9 }), -12, 'ERR_WEIGHTS_VERSION'],
    [Object.assign(good.slice(), { 8: 21 }), -13, 'ERR_WEIGHTS_SHAPE'],
    [good.slice(0, good.length - 1), -14, 'ERR_WEIGHTS_LENGTH'],
    [Object.assign(good.slice(), { 500: good[500] ^ 1 }), -15, 'ERR_WEIGHTS_CHECKSUM'],
  ];
  for (const [bytes, code, name] of cases) {
    assert.throws(() => core.loadWeights(bytes), (e) => e instanceof VoiceCoreError && e.code === code && e.errorName === name, name);
  }
  assert.throws(() => core.push(new Float32Array(1000)), (e) => e.errorName === 'ERR_NO_WEIGHTS');
  core.destroy();
});

test('unsupported rate and hop are refused', () => {
  assert.throws(() => VoiceCore.fromModule(module, { sampleRateHz: 44057 }), (e) => e.errorName === 'ERR_RATE_UNSUPPORTED');
  assert.throws(() => VoiceCore.fromModule(module, { sampleRateHz: 48000, hop: 300 }), (e) => e.errorName === 'ERR_HOP_UNSUPPORTED' && e.detail.got === 300);
});

for (const rate of [16000, 44100, 48000]) {
  test(`silence and low noise at ${rate} Hz give the closed mouth; frame count and times`, () => {
    const core = VoiceCore.fromModule(module, { sampleRateHz: rate });
    core.loadWeights(weights());
    const closed = core.keys()[5];
    const frames = [
      ...core.push(new Float32Array(rate)), // 1 s digital silence
      ...core.push(noise(rate, 0.0005, 7)), // 1 s of -69 dBFS noise
    ];
    // 2 s at 16 kHz = 32000 samples: floor((32000 - 512) / 512) + 1 = 62, minus the resampler lag.
    assert.ok(frames.length >= 60 && frames.length <= 62, `${frames.length} frames`);
    frames.forEach((f, i) => {
      assert.equal(f.vowel, 'closed', `frame ${i}`);
      assert.equal(f.index, i);
      assert.equal(f.t, (i * 512 + 256) / 16000);
    });
    assert.deepEqual(Array.from(frames[10].mouth), Array.from(closed, Math.fround));
    core.destroy();
  });
}

test('an onset frame comes within 4 ms of a vowel onset; t is each frame\'s own window centre', () => {
  // 48 kHz: 0.3 s of silence, then a 200 Hz buzz; the onset is at 16 kHz sample 4800 + 100.
  const rate = 48000;
  const x = new Float32Array(rate);
  const on = 3 * 4900;
  for (let i = on; i < x.length; i++) x[i] = 0.2 * (((i - on) * 200 / rate) % 1 - 0.5);
  const run = (onset) => {
    const core = VoiceCore.fromModule(module, { sampleRateHz: rate });
    core.loadWeights(weights());
    core.setOnset(onset);
    const frames = [];
    for (let i = 0; i < x.length; i += 128) frames.push(...core.push(x.subarray(i, i + 128)));
    core.destroy();
    return frames;
  };
  const frames = run(true);
  const end = (g) => Math.round((g.t + 0.016) * 16000);
  const k = frames.findIndex((f) => f.onset);
  assert.ok(k > 0, 'onset frame');
  const f = frames[k];
  // Window end = t + 16 ms: the first 64-sample (4 ms) boundary after the onset, 4928.
  assert.equal(end(f), 4928);
  assert.ok(f.gate >= 0.5);
  assert.equal(frames[k - 1].t, (9 * 512 - 256) / 16000, 'the scheduled frame before it');
  // The generic network shows this buzz as the closed mouth. Then onset frames go on every 4 ms,
  // between the scheduled ones (an onset frame that shows the closed mouth leaves the schedule
  // alone), for one hop after the first; then the schedule alone. (That a frame which opens the
  // mouth restarts the schedule is tested in wasm-dsp/voice/tests/onset.rs.)
  const onsets = frames.filter((g) => g.onset);
  assert.ok(onsets.length >= 2 && onsets.length <= 8, `${onsets.length} onset frames`);
  for (const g of onsets) {
    assert.equal(end(g) % 64, 0);
    assert.ok(end(g) >= 4928 && end(g) < 4928 + 512, `onset frame ending at ${end(g)}`);
    assert.equal(g.vowel, 'closed');
  }
  const scheduled = frames.filter((g) => !g.onset);
  scheduled.forEach((g, i) => assert.equal(g.t, (i * 512 + 256) / 16000, 'the schedule is unchanged'));
  frames.forEach((g, i) => assert.equal(g.index, i));
  // Without onset frames: every 32 ms, and the first open frame is the one ending at 5120.
  const plain = run(false);
  plain.forEach((g, i) => { assert.equal(g.t, (i * 512 + 256) / 16000); assert.equal(g.onset, false); });
  assert.equal(Math.round((plain.find((g) => g.gate >= 0.5).t + 0.016) * 16000), 5120);
});

test('pushing in many small blocks equals one big push (the worklet delivers 128 samples)', () => {
  const x = noise(48000, 0.3, 3);
  const a = VoiceCore.fromModule(module, { sampleRateHz: 48000 });
  const b = VoiceCore.fromModule(module, { sampleRateHz: 48000 });
  a.loadWeights(weights());
  b.loadWeights(weights());
  const big = a.push(x);
  const small = [];
  for (let i = 0; i < x.length; i += 128) small.push(...b.push(x.subarray(i, i + 128)));
  assert.equal(small.length, big.length);
  small.forEach((f, i) => assert.deepEqual(f, big[i]));
  a.destroy();
  b.destroy();
});

test('enrolment from a, i, u, e, o picks a stored set and recognises the enrolled vowels', () => {
  const wav = parseWav(new Uint8Array(readFileSync(ENROLL_WAV)));
  const core = VoiceCore.fromModule(module, { sampleRateHz: wav.sampleRateHz });
  core.loadWeights(weights());
  core.enrollBegin(-2);
  core.push(wav.samples);
  core.enrollBegin(-1);
  const r = core.enrollFinish(0);
  assert.ok(r.index >= 0 && r.index < 76);
  assert.equal(r.setRmsMm.length, 76);
  assert.equal(Math.min(...r.setRmsMm), r.rmsMm, 'chosen set has the smallest error');
  for (const p of r.perVowel) {
    assert.ok(p.frames >= 4, `${p.vowel}: ${p.frames} frames`);
  }
  // Export and reload into a fresh analyzer: the enrolled voice's vowels come out in order.
  const profile = core.exportActive();
  const b = VoiceCore.fromModule(module, { sampleRateHz: wav.sampleRateHz });
  assert.equal(b.loadWeights(profile), 1);
  const seq = b.push(wav.samples).map((f) => f.vowel).filter((v, i, a) => v !== 'closed' && v !== a[i - 1]);
  const runs = seq.filter((v, i) => v !== seq[i - 1]);
  for (const v of ['a', 'i', 'u', 'e', 'o']) assert.ok(runs.includes(v), `${v} recognised (${runs.join('')})`);
  core.destroy();
  b.destroy();
});

test('per-vowel enrolment (as the enrolment screen does it), with a retry', () => {
  const wav = parseWav(new Uint8Array(readFileSync(ENROLL_WAV)));
  // The fixture: 0.3 s silence, then each vowel 0.7 s followed by 0.3 s silence.
  const seg = (v) => wav.samples.subarray(Math.round((0.3 + v) * 16000), Math.round((1.3 + v) * 16000));
  const core = VoiceCore.fromModule(module, { sampleRateHz: 16000 });
  core.loadWeights(weights());
  core.push(wav.samples.subarray(0, 4800));
  for (let v = 0; v < 5; v++) {
    core.enrollBegin(v);
    core.push(seg(v));
    assert.ok(core.enrollCount(v) >= 15, `vowel ${v}: ${core.enrollCount(v)} frames`);
  }
  // Retry "u" with the "o" recording: the old "u" frames are replaced, not added to.
  const before = core.enrollCount(2);
  core.enrollBegin(2);
  assert.equal(core.enrollCount(2), 0);
  core.push(seg(2));
  assert.equal(core.enrollCount(2), before);
  core.enrollBegin(-1);
  const r = core.enrollFinish(10);
  assert.deepEqual(r.perVowel.map((p) => p.frames >= 4), [true, true, true, true, true]);
  assert.ok(r.rmsAfterFinetuneMm <= r.rmsMm + 1e-6, `${r.rmsMm} -> ${r.rmsAfterFinetuneMm}`);
  core.destroy();
});

test('the shipped weights were trained on the key shapes now in static/models/mouth.json', async () => {
  const { loadKeyShapes } = await import('../../tools/lipsync/analysis.js');
  const core = VoiceCore.fromModule(module);
  core.loadWeights(weights());
  const want = loadKeyShapes();
  // f32 storage of the mm values: 1e-4 mm. A failure here means: run `npm run train`.
  core.keys().forEach((k, i) => k.forEach((v, j) => assert.ok(Math.abs(v - want[i][j]) < 1e-4, `key ${i} param ${j}: weights ${v}, mouth.json ${want[i][j]} (retrain)`)));
  core.destroy();
});
