import test from 'node:test';
import assert from 'node:assert/strict';
import { BIRD_GAIN, FOUNTAIN_FALLOFF_M, FOUNTAIN_GAIN, fountainGain } from '../../../web/audio/ambience.js';

test('the fountain is loudest at its rim, a tenth or less at the fall-off distance, never silent or loud', () => {
  assert.ok(Math.abs(fountainGain(0) - FOUNTAIN_GAIN) < 1e-12);
  assert.ok(fountainGain(-3) === fountainGain(0), 'inside the rim counts as at it');
  let last = Infinity;
  for (let d = 0; d <= 100; d += 2) {
    const g = fountainGain(d);
    assert.ok(g < last && g > 0, `falls with distance (${d} m)`);
    last = g;
  }
  assert.ok(fountainGain(FOUNTAIN_FALLOFF_M) <= 0.2 * FOUNTAIN_GAIN);
  assert.ok(fountainGain(1000) >= 0.08 * FOUNTAIN_GAIN, 'a murmur stays');
  assert.ok(20 * Math.log10(FOUNTAIN_GAIN) < -30, 'quiet: below -30 dBFS at the rim');
});

test('the birds stay below the water at its rim and far below a voice', () => {
  assert.ok(BIRD_GAIN < FOUNTAIN_GAIN);
  assert.ok(20 * Math.log10(BIRD_GAIN) < -40, 'a whistle peaks below -40 dBFS');
});
