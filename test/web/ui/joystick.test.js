import test from 'node:test';
import assert from 'node:assert/strict';
import { stickVector, JOYSTICK_DEAD_ZONE } from '../../../web/ui/joystick.js';

const close = (a, b, eps = 1e-12) => assert.ok(Math.abs(a - b) < eps, `${a} != ${b}`);

test('pushed up to the rim: full speed forward and no turn; down: back', () => {
  assert.deepEqual(stickVector(0, -40, 40), { x: 0, y: 1 });
  assert.deepEqual(stickVector(0, 40, 40), { x: 0, y: -1 });
  assert.deepEqual(stickVector(0, -400, 40), { x: 0, y: 1 }, 'beyond the rim is the rim');
});

test('sideways turns: right is +x, left is -x', () => {
  assert.deepEqual(stickVector(40, 0, 40), { x: 1, y: 0 });
  assert.deepEqual(stickVector(-40, 0, 40), { x: -1, y: 0 });
});

test('in proportion beyond the dead zone, zero inside it', () => {
  const half = stickVector(0, -20, 40).y;
  close(half, (0.5 - JOYSTICK_DEAD_ZONE) / (1 - JOYSTICK_DEAD_ZONE));
  assert.deepEqual(stickVector(0.9 * JOYSTICK_DEAD_ZONE * 40, -30, 40).x, 0, 'a push a little off straight up does not turn');
  assert.deepEqual(stickVector(2, 3, 40), { x: 0, y: 0 });
});

test('a diagonal push beyond the rim is clamped to the rim, keeping its direction', () => {
  const v = stickVector(300, -300, 40);
  const a = Math.SQRT1_2;
  close(v.x, (a - JOYSTICK_DEAD_ZONE) / (1 - JOYSTICK_DEAD_ZONE), 1e-9);
  close(v.y, v.x, 1e-9);
});
