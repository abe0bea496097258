// Where each avatar's eyes aim in this view (issue 19): the eyes of the person looked at, or the
// wire direction when that person is nobody or unknown here.
import test from 'node:test';
import assert from 'node:assert/strict';
import { gazeFrame } from '../../../web/app/room-gaze.js';
import { EYE_HEIGHT } from '../../../web/render/avatar-view.js';

const where = new Map([[1, [0, 0, 0]], [2, [3, 0.5, -4]]]);
const positionOf = (id) => where.get(id) ?? null;

test('gazeFrame: at the target\'s eyes (this user\'s own, i.e. its Walk Mode camera, when it is the one looked at)', () => {
  assert.deepEqual(gazeFrame({ target: 2, yaw: 10, pitch: 0 }, positionOf), { at: [3, 0.5 + EYE_HEIGHT, -4], yaw: 10, pitch: 0 });
  assert.deepEqual(gazeFrame({ target: 1, yaw: -5, pitch: 2 }, positionOf).at, [0, EYE_HEIGHT, 0]);
});

test('gazeFrame: nobody, an unknown target or no gaze yet: the direction, no point', () => {
  assert.deepEqual(gazeFrame({ target: null, yaw: -12, pitch: 3 }, positionOf), { at: null, yaw: -12, pitch: 3 });
  assert.deepEqual(gazeFrame({ target: 99, yaw: 7, pitch: 0 }, positionOf), { at: null, yaw: 7, pitch: 0 }, 'someone who left or is not known here');
  assert.deepEqual(gazeFrame(undefined, positionOf), { at: null, yaw: 0, pitch: 0 });
});
