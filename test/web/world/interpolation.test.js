import test from 'node:test';
import assert from 'node:assert/strict';
import { SnapshotBuffer, angleDelta } from '../../../web/world/interpolation.js';

test('interpolates between snapshots, delayMs behind', () => {
  const b = new SnapshotBuffer({ delayMs: 100 });
  b.push(0, [0, 0, 0], 0);
  b.push(100, [10, 0, 0], 1);
  const mid = b.sample(150); // t = 50: halfway
  assert.deepEqual(mid.position, [5, 0, 0]);
  assert.equal(mid.heading, 0.5);
  assert.deepEqual(b.sample(50).position, [0, 0, 0], 'before the first snapshot: hold the first');
  assert.deepEqual(b.sample(500).position, [10, 0, 0], 'past the newest: hold still, no overshoot');
});

test('motion is continuous: no jump larger than the movement between frames', () => {
  const b = new SnapshotBuffer({ delayMs: 100 });
  // 15 Hz updates of an avatar walking at 3 m/s with arrival jitter.
  let maxStep = 0;
  let prev = null;
  for (let i = 0; i < 30; i++) b.push(i * 66.7 + (i % 3) * 7, [i * 0.2, 0, 0], 0);
  for (let t = 100; t < 2000; t += 16.7) {
    const x = b.sample(t).position[0];
    if (prev !== null) maxStep = Math.max(maxStep, Math.abs(x - prev));
    prev = x;
  }
  // 3 m/s over a 16.7 ms frame is 0.05 m; jitter may stretch a segment a little.
  assert.ok(maxStep < 0.08, `largest per-frame step ${maxStep.toFixed(3)} m`);
});

test('heading takes the short way round across +-PI', () => {
  assert.ok(Math.abs(angleDelta(3.1, -3.1) - (2 * Math.PI - 6.2)) < 1e-9);
  const b = new SnapshotBuffer({ delayMs: 0 });
  b.push(0, [0, 0, 0], 3.1);
  b.push(100, [0, 0, 0], -3.1);
  const h = b.sample(50).heading;
  assert.ok(Math.abs(h - (3.1 + (2 * Math.PI - 6.2) / 2)) < 1e-6, `heading ${h}`);
});
