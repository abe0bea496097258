import test from 'node:test';
import assert from 'node:assert/strict';
import { arrivalPoint, goToAt, headingTowards, planGoTo, GO_TO_DISTANCE_M } from '../../../web/world/go-to.js';
import { facing } from '../../../web/world/movement.js';
import { AVATAR_RADIUS_M, SOLID_CIRCLES } from '../../../web/world/scenery.js';

const flat = (a, b) => Math.hypot(a[0] - b[0], a[2] - b[2]);
const close = (a, b, eps = 1e-9) => assert.ok(Math.abs(a - b) < eps, `${a} != ${b}`);

test('headingTowards faces the target', () => {
  for (const to of [[0, 0, -5], [3, 0, 0], [-2, 0, 7], [4, 0, 4]]) {
    const [fx, fz] = facing(headingTowards([0, 0, 0], to));
    const d = Math.hypot(to[0], to[2]);
    close(fx, to[0] / d, 1e-12);
    close(fz, to[2] / d, 1e-12);
  }
});

test('the arrival point is GO_TO_DISTANCE_M from the target, on the side we come from, facing it', () => {
  const target = [20, 0, 20];
  const from = [30, 0, 20];
  const solids = [...SOLID_CIRCLES, { x: target[0], z: target[2], r: AVATAR_RADIUS_M }];
  const a = arrivalPoint(from, target, solids);
  close(flat(a.position, target), GO_TO_DISTANCE_M, 1e-9);
  assert.ok(a.position[0] > target[0], 'on our side');
  close(a.heading, headingTowards(a.position, target));
});

test('next to a pillar the arrival point is moved out of it and stays outside the target footprint', () => {
  const pillar = SOLID_CIRCLES.find((c) => c.r === 0.4 && Math.abs(c.x - 14) < 1e-9);
  // The target stands 1.2 m east of the pillar's centre; we come from the west, through the pillar.
  const target = [pillar.x + 1.2, 0, pillar.z];
  const solids = [...SOLID_CIRCLES, { x: target[0], z: target[2], r: AVATAR_RADIUS_M }];
  const a = arrivalPoint([pillar.x - 10, 0, pillar.z + 0.01], target, solids);
  assert.ok(flat(a.position, [pillar.x, 0, pillar.z]) >= pillar.r + AVATAR_RADIUS_M - 1e-9, 'outside the pillar');
  const d = flat(a.position, target);
  assert.ok(d >= 2 * AVATAR_RADIUS_M - 1e-9 && d <= 3, `outside the target's footprint, near it: ${d}`);
});

test('the glide eases from the start to the arrival, hops over a long way, and lands on the ground', () => {
  const self = { position: [0, 0, 30], heading: 0 };
  const target = [0, 0, -30 + 0.001];
  const plan = planGoTo(self, 7, target, 1000);
  assert.ok(plan.hopM > 0, 'a long way hops');
  assert.ok(plan.durationMs >= 500 && plan.durationMs <= 2500);
  const start = goToAt(plan, target, [], 1000);
  close(start.position[2], 30);
  const mid = goToAt(plan, target, [], 1000 + plan.durationMs / 2);
  close(mid.position[1], plan.hopM, 1e-9);
  assert.equal(mid.done, false);
  const end = goToAt(plan, target, [], 1000 + plan.durationMs);
  assert.equal(end.done, true);
  assert.equal(end.position[1], 0);
  close(flat(end.position, target), GO_TO_DISTANCE_M, 1e-9);
  // A short way glides along the ground.
  assert.equal(planGoTo({ position: [0, 0, 0], heading: 0 }, 7, [3, 0, 0], 0).hopM, 0);
});

test('the glide follows a target that moves', () => {
  const plan = planGoTo({ position: [0, 0, 0], heading: 0 }, 7, [10, 0, 0], 0);
  const end = goToAt(plan, [10, 0, 6], [], plan.durationMs);
  close(flat(end.position, [10, 0, 6]), GO_TO_DISTANCE_M, 1e-9);
});
