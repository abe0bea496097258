// An avatar's drawn gaze (issue 19): eyes aimed at a point through the balloon's pose, the eyes'
// reach, and the head (the balloon) turning by the rest.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import * as THREE from 'three';
import { ROOT } from '../../voice/helpers.js';
import { AvatarGaze, HEAD_TURN_LIMIT_DEG } from '../../../web/render/avatar-gaze.js';
import { placeFaceOnBalloon } from '../../../web/render/face/balloon-face.js';
import { EYE_LIMIT_DEG } from '../../../web/render/face/expression.js';

const model = JSON.parse(readFileSync(path.join(ROOT, 'static/models/face-model.json'), 'utf8'));

/** An avatar as AvatarView builds it: root (heading), body (pose), the face on the balloon's front. */
function avatar({ heading = 0, position = [0, 0, 0] } = {}) {
  const root = new THREE.Group();
  root.position.set(...position);
  root.rotation.y = heading;
  const body = new THREE.Group();
  root.add(body);
  const face = new THREE.Group();
  const mesh = new THREE.Object3D();
  mesh.scale.setScalar(0.001);
  face.add(mesh);
  body.add(face);
  placeFaceOnBalloon(face, { radiusM: 0.55, scale: [0.92, 1.08, 0.92], front: '-z', standardHeightMm: model.rig.standardSize.heightMm });
  const gaze = new AvatarGaze(1);
  gaze.attach(face, mesh, model.eyes);
  gaze.saccades = () => ({ yaw: 0, pitch: 0 }); // measured without them (they are tested in test/web/world/gaze.test.js)
  return { root, body, gaze, mesh, clockS: 100 };
}

/** Runs `seconds` of 60 Hz frames with the body's pose given by `pose` (radians, as AvatarView sets it). */
function run(a, frame, seconds = 2, pose = { pitch: 0, yaw: 0, roll: 0 }) {
  let eyes;
  for (let i = 0; i <= seconds * 60; i++) {
    a.body.position.set(0, 1.35, 0);
    a.body.rotation.set(-pose.pitch, pose.yaw, pose.roll, 'YXZ');
    eyes = a.gaze.update(a.root, a.body, frame, a.clockS);
    a.clockS += 1 / 60;
  }
  return eyes;
}

/** Degrees between where the drawn eyes point and the direction from the eyes to `point`. */
function offTarget(a, point) {
  const eye = a.gaze.eyeWorld(a.root, a.body, new THREE.Vector3());
  const to = new THREE.Vector3(...point).sub(eye).normalize();
  const dir = a.gaze.eyeDirectionWorld(a.root, a.body, new THREE.Vector3());
  return THREE.MathUtils.radToDeg(Math.acos(Math.min(1, dir.dot(to))));
}

test('the eye midpoint is where the face model puts it, on the balloon\'s front', () => {
  const a = avatar({ heading: 0.7, position: [3, 0, -2] });
  a.body.position.set(0, 1.35, 0);
  a.root.updateMatrixWorld(true);
  const fromThree = a.mesh.localToWorld(new THREE.Vector3(0, model.eyes[0].centre[1], model.eyes[0].centre[2]));
  const ours = a.gaze.eyeWorld(a.root, a.body, new THREE.Vector3());
  assert.ok(ours.distanceTo(fromThree) < 1e-9, `${ours.toArray()} vs ${fromThree.toArray()}`);
  assert.ok(Math.abs(a.gaze.eyeMid.z + 0.553) < 0.005, `eyes ${a.gaze.eyeMid.z} m in front of the centre (the face looks along -z)`);
});

test('eyes aim at a point within their reach, through the heading and a swaying pose; the head stays', () => {
  const a = avatar({ heading: 0.4, position: [1, 0, 1] });
  // a point 20 degrees to the avatar's left and a little up, 3 m off
  const h = 0.4 + THREE.MathUtils.degToRad(20);
  const point = [1 - Math.sin(h) * 3, 1.7, 1 - Math.cos(h) * 3];
  const eyes = run(a, { at: point }, 2, { pitch: 0.05, yaw: -0.03, roll: 0.04 });
  assert.ok(offTarget(a, point) < 0.1, `eyes ${offTarget(a, point).toFixed(3)} degrees off the point`);
  assert.ok(eyes.yawDeg > 15 && eyes.yawDeg < EYE_LIMIT_DEG.yaw, `eye yaw ${eyes.yawDeg} toward the subject's left`);
  assert.ok(Math.abs(a.gaze.head.yaw) < 1e-9 && Math.abs(a.gaze.head.pitch) < 1e-9, 'no head turn within reach');
});

test('past the eyes\' reach the head turns by the rest, eased, up to its limit', () => {
  const a = avatar();
  const point = [-Math.sin(THREE.MathUtils.degToRad(50)) * 3, 1.46, -Math.cos(THREE.MathUtils.degToRad(50)) * 3];
  run(a, null, 0.5);
  // after 0.1 s the head has begun to turn, not finished
  run(a, { at: point }, 0.1);
  assert.ok(a.gaze.head.yaw > 1 && a.gaze.head.yaw < 15, `head ${a.gaze.head.yaw} degrees after 0.1 s`);
  const eyes = run(a, { at: point }, 3);
  assert.ok(Math.abs(eyes.yawDeg - EYE_LIMIT_DEG.yaw) < 0.05, `eyes at their reach: ${eyes.yawDeg}`);
  assert.ok(a.gaze.head.yaw > 15 && a.gaze.head.yaw < 30, `head turned ${a.gaze.head.yaw} degrees`);
  assert.ok(offTarget(a, point) < 0.3, `eyes and head together on the point (${offTarget(a, point).toFixed(2)} degrees off)`);
  // the head turn shows in the body's rotation (the balloon turns)
  assert.ok(Math.abs(a.body.rotation.y - THREE.MathUtils.degToRad(a.gaze.head.yaw)) < 1e-9);
  // behind: eyes and head at their limits, no further
  run(a, { at: [0, 1.46, 5] }, 3);
  assert.ok(Math.abs(Math.abs(a.gaze.head.yaw) - HEAD_TURN_LIMIT_DEG.yaw) < 0.05, `head at its limit: ${a.gaze.head.yaw}`);
  // back to ahead: the head comes back
  run(a, null, 3);
  assert.ok(Math.abs(a.gaze.head.yaw) < 0.05 && Math.abs(a.gaze.eyes.yawDeg) < 0.05, 'ahead again');
});

test('without a point: the wire direction relative to the heading', () => {
  const a = avatar({ heading: 1.2 });
  const eyes = run(a, { at: null, yaw: -12, pitch: 5 });
  assert.ok(Math.abs(eyes.yawDeg + 12) < 0.05 && Math.abs(eyes.pitchDeg - 5) < 0.05, JSON.stringify(eyes));
  const ahead = run(a, null);
  assert.ok(Math.abs(ahead.yawDeg) < 0.05 && Math.abs(ahead.pitchDeg) < 0.05);
});

test('a still gaze settles: the drawn eye rotation stops changing (the face is not deformed again each frame)', () => {
  const a = avatar();
  run(a, { at: [-1, 1.5, -3] }, 1);
  const settled = { ...a.gaze.drawn };
  for (let i = 0; i < 30; i++) {
    const eyes = run(a, { at: [-1, 1.5, -3] }, 1 / 60);
    assert.deepEqual(eyes, settled, `frame ${i}`);
  }
  assert.ok(Math.abs(settled.yawDeg * 10 - Math.round(settled.yawDeg * 10)) < 1e-9, 'in 0.1 degree steps');
});
