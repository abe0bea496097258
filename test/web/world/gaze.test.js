// The own gaze's choice (issue 19): the pointer, the person turned towards, the speaker, nobody;
// and the saccades each viewer adds.
import test from 'node:test';
import assert from 'node:assert/strict';
import {
  chooseGaze, directionFrom, angleBetween, sameGaze, wrapDeg, createSaccades,
  GAZE_CONE_DEG, GAZE_RANGE_M, SPEAKER_GAZE_RANGE_M, SACCADES,
} from '../../../web/world/gaze.js';
import { GAZE_MAX_YAW_DEG } from '../../../protocol/wire.js';

const EYE = 1.55;
const DEG = Math.PI / 180;
/** Someone `distanceM` away at `bearingDeg` to the left of a self facing -z from the origin. */
const at = (id, bearingDeg, distanceM, extra = {}) => ({ id, position: [-Math.sin(bearingDeg * DEG) * distanceM, 0, -Math.cos(bearingDeg * DEG) * distanceM], ...extra });
const self = { position: [0, 0, 0], heading: 0 };

test('directionFrom: yaw grows to the left as heading does, pitch up; wrapped to [-180, 180)', () => {
  const close = (a, b) => Math.abs(a - b) < 1e-9;
  assert.ok(close(directionFrom([0, 0, 0], [0, 0, -1], 0).yaw, 0), 'ahead');
  assert.ok(close(directionFrom([0, 0, 0], [-1, 0, -1], 0).yaw, 45), 'ahead-left is +45');
  assert.ok(close(directionFrom([0, 0, 0], [1, 0, 0], 0).yaw, -90), 'right is -90');
  // facing +x (heading -90 degrees: turned right), something at +x is ahead
  assert.ok(close(directionFrom([0, 0, 0], [2, 0, 0], -Math.PI / 2).yaw, 0));
  assert.equal(directionFrom([0, 0, 0], [0, 0, 1], 0).yaw, -180, 'behind: wrapped');
  const up = directionFrom([0, 1, 0], [0, 2, -1], 0);
  assert.ok(close(up.pitch, 45) && close(up.distance, Math.SQRT2));
  assert.equal(wrapDeg(190), -170);
  assert.equal(wrapDeg(-190), 170);
});

test('angleBetween: great-circle angle of two yaw/pitch directions', () => {
  assert.ok(Math.abs(angleBetween({ yaw: 0, pitch: 0 }, { yaw: 30, pitch: 0 }) - 30) < 1e-9);
  assert.ok(Math.abs(angleBetween({ yaw: 0, pitch: 0 }, { yaw: 0, pitch: -20 }) - 20) < 1e-9);
  assert.ok(Math.abs(angleBetween({ yaw: 170, pitch: 0 }, { yaw: -170, pitch: 0 }) - 20) < 1e-9, 'across the wrap');
});

test('chooseGaze: the person turned towards, closest to the view axis, within the cone and range', () => {
  const people = [at(2, 15, 3), at(3, -8, 4), at(4, 40, 2)];
  assert.deepEqual(chooseGaze({ self, people, eyeHeightM: EYE }), { target: 3, yaw: -8, pitch: 0 }, 'the one 8 degrees off beats 15; 40 is outside the cone');
  // just inside and just outside the cone
  assert.equal(chooseGaze({ self, people: [at(5, GAZE_CONE_DEG - 0.5, 3)], eyeHeightM: EYE }).target, 5);
  assert.deepEqual(chooseGaze({ self, people: [at(5, GAZE_CONE_DEG + 0.5, 3)], eyeHeightM: EYE }), { target: null, yaw: 0, pitch: 0 });
  // too far to be looked at
  assert.equal(chooseGaze({ self, people: [at(6, 0, GAZE_RANGE_M + 1)], eyeHeightM: EYE }).target, null);
  // the view axis decides, not the heading: looking 25 degrees to the left picks nobody ahead
  assert.deepEqual(chooseGaze({ self, people: [at(7, 0, 3)], view: { yaw: 25, pitch: 0 }, eyeHeightM: EYE }), { target: null, yaw: 25, pitch: 0 });
  // a taller position is looked up at
  const up = chooseGaze({ self, people: [{ id: 8, position: [0, 0.5, -3] }], eyeHeightM: EYE });
  assert.deepEqual(up, { target: 8, yaw: 0, pitch: Math.round(Math.atan2(0.5, 3) / DEG) });
  assert.equal(chooseGaze({ self, people: [{ id: 9, position: [0, 1, -2] }], eyeHeightM: EYE }).target, null, '27 degrees up: outside the cone');
});

test('chooseGaze: the pointer resting on someone wins, even outside the cone; an unknown id is ignored', () => {
  const people = [at(2, 0, 3), at(3, 50, 2)];
  assert.deepEqual(chooseGaze({ self, people, pointerTarget: 3, eyeHeightM: EYE }), { target: 3, yaw: 50, pitch: 0 });
  assert.equal(chooseGaze({ self, people, pointerTarget: 99, eyeHeightM: EYE }).target, 2);
});

test('chooseGaze: otherwise the nearest speaker in front and near; never one behind', () => {
  const people = [at(2, 60, 5, { speaking: true }), at(3, -70, 3, { speaking: true }), at(4, 45, 2)];
  assert.deepEqual(chooseGaze({ self, people, eyeHeightM: EYE }), { target: 3, yaw: -70, pitch: 0 }, 'the nearer of two speakers; the silent one is ignored');
  assert.equal(chooseGaze({ self, people: [at(5, 150, 2, { speaking: true })], eyeHeightM: EYE }).target, null, 'behind');
  assert.equal(chooseGaze({ self, people: [at(6, 50, SPEAKER_GAZE_RANGE_M + 0.5, { speaking: true })], eyeHeightM: EYE }).target, null, 'too far');
  // someone turned towards beats a speaker
  assert.equal(chooseGaze({ self, people: [at(7, 50, 2, { speaking: true }), at(8, 5, 6)], eyeHeightM: EYE }).target, 8);
});

test('chooseGaze: yaw and pitch in whole degrees within the wire limits', () => {
  const g = chooseGaze({ self, people: [at(2, 100, 2)], pointerTarget: 2, eyeHeightM: EYE });
  assert.deepEqual(g, { target: 2, yaw: GAZE_MAX_YAW_DEG, pitch: 0 });
  const v = chooseGaze({ self, people: [], view: { yaw: -12.6, pitch: -2.86 }, eyeHeightM: EYE });
  assert.deepEqual(v, { target: null, yaw: -13, pitch: -3 });
  assert.ok(Object.is(chooseGaze({ self, people: [], view: { yaw: -0.2, pitch: 0 }, eyeHeightM: EYE }).yaw, 0), 'no -0');
});

test('sameGaze: a new STATE only for a new target, or new whole degrees while looking at nobody', () => {
  assert.equal(sameGaze({ target: null, yaw: 0, pitch: 0 }, { target: null, yaw: 0.4, pitch: -0.4 }), true);
  assert.equal(sameGaze({ target: 3, yaw: 0, pitch: 0 }, { target: null, yaw: 0, pitch: 0 }), false);
  assert.equal(sameGaze({ target: 3, yaw: 0, pitch: 0 }, { target: 4, yaw: 0, pitch: 0 }), false);
  assert.equal(sameGaze({ target: null, yaw: 1, pitch: 0 }, { target: null, yaw: 2, pitch: 0 }), false);
  assert.equal(sameGaze({ target: 3, yaw: 10, pitch: 0 }, { target: 3, yaw: 14, pitch: 2 }), true, 'the target walks: viewers follow it themselves');
});

test('saccades: fixations of 0.3-1.5 s, small hops on a face, larger ones at nothing, reproducible', () => {
  const a = createSaccades({ seed: 9 });
  const b = createSaccades({ seed: 9 });
  const dt = 1 / 100;
  let jumps = 0; let prev = null; let longest = 0; let since = 0; let maxFree = 0;
  for (let t = 0; t < 60; t += dt) {
    const s = a(t, false);
    assert.deepEqual(s, b(t, false), 'same seed, same saccades');
    maxFree = Math.max(maxFree, Math.hypot(s.yaw, s.pitch));
    if (prev && (s.yaw !== prev.yaw || s.pitch !== prev.pitch)) { jumps++; longest = Math.max(longest, since); since = 0; }
    since += dt;
    prev = s;
  }
  assert.ok(jumps >= 60 / SACCADES.maxFixationS - 1 && jumps <= 60 / SACCADES.minFixationS, `${jumps} saccades in 60 s`);
  assert.ok(longest <= SACCADES.maxFixationS + dt, `longest fixation ${longest} s`);
  assert.ok(maxFree <= SACCADES.freeDeg + 1e-9 && maxFree > SACCADES.freeDeg / 2, `largest free saccade ${maxFree}`);
  const c = createSaccades({ seed: 9 });
  for (let t = 0; t < 20; t += dt) {
    const s = c(t, true);
    assert.ok(Math.hypot(s.yaw, s.pitch) <= SACCADES.onFaceDeg + 1e-9, 'small on a face');
  }
});
