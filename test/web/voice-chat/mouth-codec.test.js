import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { quantiseMouth, dequantiseMouth, quantiseLevel, dequantiseLevel, quantisePitch, dequantisePitch, nearestVowel, vowelIndex, MOUTH_STEP_MM } from '../../../web/voice-chat/mouth-codec.js';
import { MOUTH_PITCH } from '../../../protocol/wire.js';

const mouthJson = JSON.parse(readFileSync(new URL('../../../static/models/mouth.json', import.meta.url)));
const rest = mouthJson.parameters.map((p) => p.rest);

test('every key shape survives the wire within half a step and stays its own nearest vowel', () => {
  for (const [name, shape] of Object.entries(mouthJson.keyShapes)) {
    const back = dequantiseMouth(quantiseMouth(shape, rest), rest);
    for (let i = 0; i < shape.length; i++) assert.ok(Math.abs(back[i] - shape[i]) <= MOUTH_STEP_MM / 2 + 1e-6, `${name}[${i}]`);
    assert.equal(nearestVowel(back, mouthJson.keyShapes), name);
  }
});

test('values beyond the range clamp instead of wrapping', () => {
  const wild = rest.map((r) => r + 100);
  assert.ok(quantiseMouth(wild, rest).every((q) => q === 255));
  assert.ok(quantiseMouth(rest.map((r) => r - 100), rest).every((q) => q === 0));
});

test('levels and vowel indices', () => {
  assert.equal(quantiseLevel(0), 255);
  assert.equal(quantiseLevel(-200), 0);
  assert.ok(Math.abs(dequantiseLevel(quantiseLevel(-33)) - -33) < 0.2);
  assert.equal(vowelIndex('o'), 4);
  assert.equal(vowelIndex('nonsense'), 5);
});

test('pitch: off, unvoiced, and 50-1900 Hz within an eighth of a semitone', () => {
  assert.equal(quantisePitch(120, false), MOUTH_PITCH.OFF);
  assert.deepEqual(dequantisePitch(MOUTH_PITCH.OFF), { on: false, f0Hz: 0 });
  assert.equal(quantisePitch(0), MOUTH_PITCH.UNVOICED);
  assert.equal(quantisePitch(NaN), MOUTH_PITCH.UNVOICED);
  assert.deepEqual(dequantisePitch(MOUTH_PITCH.UNVOICED), { on: true, f0Hz: 0 });
  for (const hz of [50, 61.7, 100, 123.4, 220, 440, 987, 1900]) {
    const back = dequantisePitch(quantisePitch(hz));
    assert.ok(back.on);
    assert.ok(Math.abs(12 * Math.log2(back.f0Hz / hz)) <= 0.125 + 1e-9, `${hz} Hz came back as ${back.f0Hz}`);
  }
  // out of range: clamped to the ends, never OFF or UNVOICED
  assert.equal(quantisePitch(20), 2);
  assert.equal(quantisePitch(5000), 255);
});
