import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { BalloonAnimator, reactionPose } from '../../../web/world/balloon-motion.js';

const { emotions } = JSON.parse(readFileSync(new URL('../../../static/models/emotions.json', import.meta.url)));
const R = Object.fromEntries(Object.entries(emotions).map(([k, e]) => [k, e.balloon]));

test('anger swells slowly and turns red', () => {
  const early = reactionPose(R.anger, 0.3);
  const late = reactionPose(R.anger, 12);
  assert.ok(early.scale[1] < 1.1, `early scale ${early.scale[1]}`);
  assert.ok(late.scale[1] > 1.3, `full scale ${late.scale[1]}`);
  assert.ok(late.tintAmount > 0.7 && late.tint[0] > 0.8 && late.tint[1] < 0.2, `red tint ${late.tint}`);
});

test('surprise bounces violently up and down', () => {
  const ys = [];
  for (let t = 0.2; t < 2; t += 0.02) ys.push(reactionPose(R.surprise, t).offset[1]);
  assert.ok(Math.max(...ys) > 0.2, `peak ${Math.max(...ys)}`);
  assert.ok(Math.min(...ys) < 0.05, 'comes back down');
});

test('happiness sways back/forth and left/right', () => {
  const p = [];
  for (let t = 0.5; t < 3; t += 0.02) p.push(reactionPose(R.happiness, t));
  const range = (f) => Math.max(...p.map(f)) - Math.min(...p.map(f));
  assert.ok(range((x) => x.pitch) > 0.1, `back/forth ${range((x) => x.pitch)}`);
  assert.ok(range((x) => x.roll) > 0.1, `left/right ${range((x) => x.roll)}`);
});

test('changes blend without pops; neutral returns to rest; a custom reaction replaces the standard', () => {
  const a = new BalloonAnimator(() => R);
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
  a.set('anger', 1, 5, { ...R.anger, scale: 2, scaleTimeS: 0.1 });
  assert.ok(a.pose(8).scale[1] > 1.9, 'the custom swell');
});
