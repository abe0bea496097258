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

test('a yaw (a finger looking round) turns by exactly that much at once, besides the turn rate', () => {
  const s = { position: [2, 0, 3], heading: 0.5 };
  const looked = step(s, { forward: 0, turn: 0, yaw: -0.3 }, 0.016);
  close(looked.heading, 0.2);
  assert.deepEqual(looked.position, [2, 0, 3], 'looking round does not walk');
  assert.equal(looked.moved, true);
  close(step(s, { forward: 0, turn: 1, yaw: 0.1 }, 0.1).heading, 0.6 + TURN_SPEED * 0.1);
  close(step({ position: [0, 0, 0], heading: 3 }, { forward: 0, turn: 0, yaw: 0.5 }, 0.016).heading, 3.5 - 2 * Math.PI, 1e-12);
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

test('walking into a solid circle stops on its edge and slides along it; standing still is never pushed', async () => {
  const { keepOutside } = await import('../../../web/world/movement.js');
  const other = [{ x: 0, z: -2, r: 0.5 }];
  // Straight at another avatar (0.5 m footprint each): the centres stay 1 m apart, never closer.
  let s = { position: [0, 0, 0], heading: 0 };
  let nearest = Infinity;
  for (let i = 0; i < 40; i++) {
    s = step(s, { forward: 1, turn: 0 }, 0.05, other, 0.5);
    nearest = Math.min(nearest, Math.hypot(s.position[0] - 0, s.position[2] + 2));
  }
  close(nearest, 1, 1e-9);
  // Off-centre, the walker slides round it and gets past.
  s = { position: [0.3, 0, 0], heading: 0 };
  for (let i = 0; i < 60; i++) s = step(s, { forward: 1, turn: 0 }, 0.05, other, 0.5);
  assert.ok(s.position[2] < -3, `got past: z = ${s.position[2]}`);
  // Without solids (or with none nearby) walking is unchanged.
  const free = step({ position: [10, 0, 10], heading: 0 }, { forward: 1, turn: 0 }, 0.1, other, 0.5);
  close(free.position[2], 10 - WALK_SPEED * 0.1);
  // Turning on the spot inside a circle (a spawn or a peer arriving on top of you) does not move you.
  const inside = step({ position: [0, 0, -2.2], heading: 0 }, { forward: 0, turn: 1 }, 0.1, other, 0.5);
  assert.deepEqual(inside.position, [0, 0, -2.2]);
  // A point exactly on a centre goes out deterministically; two overlapping circles both let go.
  assert.deepEqual(keepOutside([0, 1, -2], other, 0.5), [1, 1, -2]);
  const pair = [{ x: 0, z: 0, r: 1 }, { x: 1.5, z: 0, r: 1 }];
  const out = keepOutside([0.7, 0, 0.1], pair, 0.2);
  for (const c of pair) assert.ok(Math.hypot(out[0] - c.x, out[2] - c.z) >= c.r + 0.2 - 1e-9, JSON.stringify(out));
});

test('the scenery the renderer draws is the scenery movement keeps avatars out of', async () => {
  const { SOLID_CIRCLES, FOUNTAIN, PILLARS, TREES, TOWER, AVATAR_RADIUS_M } = await import('../../../web/world/scenery.js');
  const { BALLOON_RADIUS } = await import('../../../web/render/avatar-view.js');
  assert.equal(SOLID_CIRCLES.length, 1 + PILLARS.length + TREES.length + 1);
  assert.ok(Math.abs(AVATAR_RADIUS_M - BALLOON_RADIUS * 0.92) < 0.02, 'the footprint is the balloon\'s horizontal radius');
  // Walking from the meeting place straight at the fountain stops at its rim plus a footprint.
  let s = { position: [0, 0, 8], heading: 0 };
  for (let i = 0; i < 100; i++) s = step(s, { forward: 1, turn: 0 }, 0.05, SOLID_CIRCLES, AVATAR_RADIUS_M);
  close(s.position[2], FOUNTAIN.radiusM + AVATAR_RADIUS_M, 1e-9);
  assert.ok(TOWER.z < -40 && PILLARS.every((p) => Math.abs(Math.hypot(p.x, p.z) - 14) < 1e-9));
});
