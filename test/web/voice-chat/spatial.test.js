import test from 'node:test';
import assert from 'node:assert/strict';
import { distanceGain } from '../../../web/voice-chat/spatial.js';

test('volume by distance: full when near, inverse law, silent at the hearing radius, continuous', () => {
  const o = { refM: 1.5, hearingRadiusM: 25, fadeM: 5 };
  assert.equal(distanceGain(0, o), 1);
  assert.equal(distanceGain(1.5, o), 1);
  assert.ok(Math.abs(distanceGain(3, o) - 0.5) < 1e-9);
  assert.equal(distanceGain(25, o), 0);
  assert.equal(distanceGain(40, o), 0);
  assert.equal(distanceGain(NaN, o), 0);
  let prev = 1;
  for (let d = 0; d <= 26; d += 0.05) {
    const g = distanceGain(d, o);
    assert.ok(g <= prev + 1e-12, `monotone at ${d}`);
    assert.ok(prev - g < 0.04, `no jump at ${d.toFixed(2)} m`);
    prev = g;
  }
});
