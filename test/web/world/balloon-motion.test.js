import test from 'node:test';
import assert from 'node:assert/strict';
import { BalloonAnimator, DEFAULT_BALLOON_REACTIONS as R, reactionPose } from '../../../web/world/balloon-motion.js';

test('anger swells slowly and turns red', () => {
  const early = reactionPose(R.anger, 0.3);
  const late = reactionPose(R.anger, 3);
  assert.ok(early.scale[1] < 1.05, `early scale ${early.scale[1]}`);
  assert.ok(Math.abs(late.scale[1] - 1.35) < 1e-9, `full scale ${late.scale[1]}`);
  assert.ok(late.tintAmount > 0.7 && late.tint[0] > 0.9 && late.tint[1] < 0.2, 'red tint');
});

test('surprise bounces violently up and down', () => {
  const ys = [];
  for (let t = 0.2; t < 2; t += 0.02) ys.push(reactionPose(R.surprise, t).offset[1]);
  assert.ok(Math.max(...ys) > 0.45, `peak ${Math.max(...ys)}`);
  assert.ok(Math.min(...ys) < 0.05, 'comes back to the ground');
});

test('happiness sways back/forth and left/right', () => {
  const p = [];
  for (let t = 0.5; t < 3; t += 0.02) p.push(reactionPose(R.happiness, t));
  const range = (f) => Math.max(...p.map(f)) - Math.min(...p.map(f));
  assert.ok(range((x) => x.pitch) > 0.3, 'back/forth');
  assert.ok(range((x) => x.roll) > 0.3, 'left/right');
});

test('sadness sinks and bows, disgust recoils and turns away, fear shrinks and shivers', () => {
  const s = reactionPose(R.sadness, 3);
  assert.ok(s.offset[1] < -0.2 && s.pitch > 0.25);
  const d = reactionPose(R.disgust, 3);
  assert.ok(d.pitch < -0.15 && d.yaw > 0.4);
  const f = reactionPose(R.fear, 3);
  assert.ok(f.scale[0] < 0.85);
  const xs = [];
  for (let t = 1; t < 1.5; t += 0.01) xs.push(reactionPose(R.fear, t).offset[0]);
  assert.ok(Math.max(...xs) - Math.min(...xs) > 0.05, 'shiver');
});

test('changes blend without pops', () => {
  const a = new BalloonAnimator();
  a.set('anger', 1, 0);
  const before = a.pose(3.0);
  a.set('neutral', 1, 3.0);
  let prev = before;
  for (let t = 3.0; t <= 3.6; t += 1 / 60) {
    const p = a.pose(t);
    assert.ok(Math.abs(p.scale[1] - prev.scale[1]) < 0.05, `scale jump at ${t.toFixed(3)}`);
    prev = p;
  }
  assert.ok(Math.abs(a.pose(4).scale[1] - 1) < 1e-9, 'back at rest');
});
