import test from 'node:test';
import assert from 'node:assert/strict';
import { step, facing, WALK_SPEED, TURN_SPEED, wrapAngle } from '../../../web/world/movement.js';

const close = (a, b, eps = 1e-9) => assert.ok(Math.abs(a - b) < eps, `${a} != ${b}`);

test('forward walks along the heading (0 faces -z), back walks away', () => {
  const s = { position: [0, 0, 0], heading: 0 };
  const f = step(s, { forward: 1, turn: 0 }, 0.1);
  close(f.position[2], -WALK_SPEED * 0.1);
  close(f.position[0], 0);
  assert.equal(f.moved, true);
  const b = step(s, { forward: -1, turn: 0 }, 0.1);
  close(b.position[2], WALK_SPEED * 0.1);
});

test('turn left is counter-clockwise seen from above: from -z towards -x', () => {
  const t = step({ position: [0, 0, 0], heading: 0 }, { forward: 0, turn: 1 }, 0.1);
  close(t.heading, TURN_SPEED * 0.1);
  const [fx, fz] = facing(Math.PI / 2);
  close(fx, -1);
  close(fz, 0, 1e-12);
});

test('no intent, no movement; long stalls are clamped', () => {
  const s = { position: [1, 0, 1], heading: 1 };
  assert.equal(step(s, { forward: 0, turn: 0 }, 0.016).moved, false);
  const far = step(s, { forward: 1, turn: 0 }, 5);
  const d = Math.hypot(far.position[0] - 1, far.position[2] - 1);
  close(d, WALK_SPEED * 0.1, 1e-6);
});

test('wrapAngle keeps headings in [-PI, PI)', () => {
  close(wrapAngle(3 * Math.PI), -Math.PI);
  close(wrapAngle(-0.5), -0.5);
  close(wrapAngle(7), 7 - 2 * Math.PI);
});
