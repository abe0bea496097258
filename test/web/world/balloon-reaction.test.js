// Balloon reactions: anger swells slowly and reddens, surprise bounces, happiness sways; all fade with the level.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { balloonPose, hexToRgb } from '../../../web/world/balloon-reaction.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..', '..');
const { emotions } = JSON.parse(readFileSync(join(ROOT, 'static/models/emotions.json'), 'utf8'));

test('anger swells slowly and turns red', () => {
  const p = emotions.anger.balloon;
  const early = balloonPose(p, 0.3, 1);
  const late = balloonPose(p, 10, 1);
  assert.ok(early.scale < 1.05, `early ${early.scale}`);
  assert.ok(late.scale > 1.35, `late ${late.scale}`);
  assert.ok(late.tint[0] > 0.8 && late.tint[1] < 0.2, 'red');
  assert.ok(late.tintAmount > 0.8);
});

test('surprise bounces violently, happiness sways both ways', () => {
  const ys = Array.from({ length: 200 }, (_, i) => balloonPose(emotions.surprise.balloon, i / 100, 1).offsetY);
  assert.ok(Math.max(...ys) - Math.min(...ys) > 0.3);
  const h = Array.from({ length: 200 }, (_, i) => balloonPose(emotions.happiness.balloon, i / 100, 1));
  assert.ok(Math.max(...h.map((x) => x.pitchRad)) > 0.1 && Math.min(...h.map((x) => x.pitchRad)) < -0.1, 'back and forth');
  assert.ok(Math.max(...h.map((x) => x.rollRad)) > 0.1 && Math.min(...h.map((x) => x.rollRad)) < -0.1, 'left and right');
});

test('level 0 is the rest pose; poses are continuous in time', () => {
  for (const e of Object.values(emotions)) {
    const r = balloonPose(e.balloon, 3, 0);
    assert.deepEqual([r.scale, r.offsetY, r.offsetX, r.pitchRad, r.rollRad, r.yawRad, r.tintAmount].map((x) => x + 0), [1, 0, 0, 0, 0, 0, 0]);
    let prev = balloonPose(e.balloon, 0, 1);
    for (let t = 1 / 120; t < 3; t += 1 / 120) {
      const cur = balloonPose(e.balloon, t, 1);
      // the fastest motion is the surprise bounce, 0.35 m at 2.6 Hz: at most 2.9 m/s, 2.4 cm per 1/120 s
      assert.ok(Math.abs(cur.offsetY - prev.offsetY) < 0.03 && Math.abs(cur.scale - prev.scale) < 0.02, `jump at ${t}`);
      prev = cur;
    }
  }
  assert.deepEqual(hexToRgb('#ff0000'), [1, 0, 0]);
  assert.throws(() => hexToRgb('red'), /tint must be #rrggbb, got "red"/);
});
