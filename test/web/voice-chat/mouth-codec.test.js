import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { quantiseMouth, dequantiseMouth, quantiseLevel, dequantiseLevel, nearestVowel, vowelIndex, MOUTH_STEP_MM } from '../../../web/voice-chat/mouth-codec.js';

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
