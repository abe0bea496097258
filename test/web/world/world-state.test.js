import test from 'node:test';
import assert from 'node:assert/strict';
import { WorldState } from '../../../web/world/world-state.js';
import { AVATAR_RADIUS_M, SOLID_CIRCLES } from '../../../web/world/scenery.js';
import { step } from '../../../web/world/movement.js';

test('the self avatar keeps out of the scenery and of every peer at its newest position', () => {
  const w = new WorldState();
  const expression = { emotion: 0, intensity: 1 };
  w.applySnapshot(1, [{ id: 1, name: 'Me', position: [0, 0, 10], heading: 0, expression }, { id: 2, name: 'Bo', position: [0, 0, 5], heading: 0, expression }], 0);
  let solids = w.solids();
  assert.equal(solids.length, SOLID_CIRCLES.length + 1, 'the scenery and one peer (not the self)');
  assert.deepEqual(solids.at(-1), { x: 0, z: 5, r: AVATAR_RADIUS_M });
  w.applyState({ id: 2, position: [0, 0, 7], heading: 0 }, 100);
  solids = w.solids();
  assert.deepEqual(solids.at(-1), { x: 0, z: 7, r: AVATAR_RADIUS_M }, 'the newest position, not the interpolated one');
  // Walking at the peer from z = 10 (heading 0 faces -z) stops 2 footprints from its centre.
  let s = { position: [0, 0, 10], heading: 0 };
  for (let i = 0; i < 40; i++) s = step(s, { forward: 1, turn: 0 }, 0.05, solids, AVATAR_RADIUS_M);
  assert.ok(Math.abs(s.position[2] - (7 + 2 * AVATAR_RADIUS_M)) < 1e-9, `${s.position[2]}`);
  w.removePeer(2);
  assert.equal(w.solids().length, SOLID_CIRCLES.length);
});

test('a peer\'s gaze comes with its STATE and is reported as received; ahead until the first', () => {
  const w = new WorldState();
  const expression = { emotion: 0, intensity: 1 };
  w.applySnapshot(1, [{ id: 1, name: 'Me', position: [0, 0, 0], heading: 0, expression }, { id: 2, name: 'Bo', position: [0, 0, -3], heading: 0, expression }], 0);
  assert.deepEqual(w.report(0).peers[0].gaze, { target: null, yaw: 0, pitch: 0 });
  assert.deepEqual(w.report(0).self.gaze, { target: null, yaw: 0, pitch: 0 });
  w.applyState({ id: 2, position: [0, 0, -3], heading: 0, gaze: { target: 1, yaw: -4, pitch: 2 } }, 50);
  assert.deepEqual(w.report(60).peers[0].gaze, { target: 1, yaw: -4, pitch: 2 });
  w.applyState({ id: 2, position: [0, 0, -3], heading: 0 }, 100);
  assert.deepEqual(w.report(110).peers[0].gaze, { target: 1, yaw: -4, pitch: 2 }, 'a state without a gaze leaves it');
  w.applyState({ id: 9, position: [0, 0, 0], heading: 0, gaze: { target: 1, yaw: 0, pitch: 0 } }, 120);
  assert.equal(w.report(130).peers.length, 1, 'an unknown sender adds nobody');
});
