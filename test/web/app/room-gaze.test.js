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

test('ownGaze: a speaker stays looked at for SPEAKER_HOLD_MS after the voice stops, chosen at the state rate', async () => {
  const { ownGaze, SPEAKER_HOLD_MS } = await import('../../../web/app/room-gaze.js');
  const { WorldState } = await import('../../../web/world/world-state.js');
  const world = new WorldState();
  const expression = { emotion: 0, intensity: 1 };
  world.applySnapshot(1, [{ id: 1, name: 'Me', position: [0, 0, 0], heading: 0, expression }, { id: 2, name: 'Bo', position: [-3, 0, -3], heading: 0, expression }], 0);
  // the renderer's part here is only which avatar is under the pointer: there is no pointer
  const ctx = { world, mode: 'walk', renderer: { pickAvatar: () => null } };
  const gaze = ownGaze(ctx, { at: () => null });
  const bo = (speaking) => [{ id: 2, position: [-3, 0, -3], speaking }];
  assert.equal(gaze.update(0, bo(false)).target, null, 'Bo is 45 degrees off and silent');
  assert.equal(gaze.update(100, bo(true)).target, 2, 'Bo speaks');
  assert.equal(gaze.update(120, bo(false)).target, 2, 'within the state interval: not chosen again');
  assert.equal(gaze.update(100 + SPEAKER_HOLD_MS - 100, bo(false)).target, 2, 'a pause between words');
  assert.equal(gaze.update(100 + SPEAKER_HOLD_MS + 100, bo(false)).target, null, 'stopped');
  assert.deepEqual(world.self.gaze, { target: null, yaw: 0, pitch: 0 }, 'kept in world.self.gaze');
});
