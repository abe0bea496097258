// A VRM avatar in the room (web/render/vrm/vrm-avatar.js VrmBody), without a browser: it takes the
// balloon body's pose about the balloon's centre, the balloon's tint and glow, and its spring bones
// start from where the avatar stands.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import * as THREE from 'three';
import { VRMSpringBoneJoint, VRMSpringBoneManager } from '@pixiv/three-vrm';
import { ROOT } from '../../voice/helpers.js';
import { VrmBody } from '../../../web/render/vrm/vrm-avatar.js';

const mouthJson = JSON.parse(readFileSync(path.join(ROOT, 'static/models/mouth.json'), 'utf8'));
const emotionSet = JSON.parse(readFileSync(path.join(ROOT, 'static/models/emotions.json'), 'utf8'));
const CENTRE_Y = 1.35;

/** A VRM-like avatar: a balloon-coloured body, a white textured face, a strand of two spring joints. */
function fakeVrm() {
  const scene = new THREE.Group();
  const balloon = new THREE.Mesh(new THREE.SphereGeometry(0.5), new THREE.MeshLambertMaterial({ name: 'body', color: 0x3366cc }));
  balloon.position.y = CENTRE_Y;
  const face = new THREE.Mesh(new THREE.PlaneGeometry(0.3, 0.3), new THREE.MeshLambertMaterial({ name: 'face', color: 0xffffff }));
  face.position.set(0, CENTRE_Y, 0.5);
  const root = new THREE.Object3D();
  root.position.set(0, 2, 0);
  const tip = new THREE.Object3D();
  tip.position.set(0, -0.3, 0);
  root.add(tip);
  scene.add(balloon, face, root);
  const springBoneManager = new VRMSpringBoneManager();
  scene.updateWorldMatrix(true, true);
  springBoneManager.addJoint(new VRMSpringBoneJoint(root, tip, { stiffness: 1, gravityPower: 1, dragForce: 0.4 }));
  springBoneManager.setInitState();
  const vrm = { scene, expressionManager: null, lookAt: null, springBoneManager, update(dt) { springBoneManager.update(dt); } };
  return { vrm, scene, balloon, face, root, tip };
}

/** The strand's tip in world space. */
const tipAt = (f) => { f.scene.updateWorldMatrix(true, true); return new THREE.Vector3().setFromMatrixPosition(f.tip.matrixWorld); };

test('a VRM avatar takes the balloon\'s pose about the balloon\'s centre', () => {
  const f = fakeVrm();
  const body = new VrmBody(f, { mouthJson, emotionSet });
  const balloonBody = new THREE.Group();
  // at rest: the VRM stands on the feet as the file has it, turned to the avatar's front (-z)
  balloonBody.position.set(0, CENTRE_Y, 0);
  body.setPose(balloonBody, CENTRE_Y);
  body.object.updateWorldMatrix(true, true);
  const at = (o) => new THREE.Vector3().setFromMatrixPosition(o.matrixWorld);
  assert.ok(at(f.balloon).distanceTo(new THREE.Vector3(0, CENTRE_Y, 0)) < 1e-9);
  assert.ok(at(f.face).distanceTo(new THREE.Vector3(0, CENTRE_Y, -0.5)) < 1e-9, 'the face looks along -z');
  // swollen by 1.2, lifted 0.1 m and leaning forward (the top toward -z) 10 degrees, as AvatarView sets the balloon
  balloonBody.position.set(0, CENTRE_Y + 0.1, 0);
  balloonBody.scale.setScalar(1.2);
  balloonBody.rotation.set(-10 * Math.PI / 180, 0, 0, 'YXZ');
  body.setPose(balloonBody, CENTRE_Y);
  body.object.updateWorldMatrix(true, true);
  assert.ok(at(f.balloon).distanceTo(new THREE.Vector3(0, CENTRE_Y + 0.1, 0)) < 1e-9, 'the balloon\'s centre moves with the offset only');
  const face = at(f.face);
  assert.ok(Math.abs(face.distanceTo(at(f.balloon)) - 0.6) < 1e-9, 'swollen about the centre');
  assert.ok(face.y < CENTRE_Y + 0.1 && face.z < -0.5, `leaning forward: the face goes down and out (${face.toArray()})`);
});

test('a VRM avatar takes the balloon\'s tint (its body as the balloon, the rest as the face) and glow', () => {
  const f = fakeVrm();
  const body = new VrmBody(f, { mouthJson, emotionSet });
  const blue = f.balloon.material.color.clone();
  body.setTint([1, 0, 0], 0.5);
  assert.deepEqual(f.balloon.material.color.toArray(), blue.clone().lerp(new THREE.Color(1, 0, 0), 0.5).toArray());
  assert.deepEqual(f.face.material.color.toArray(), [1, 0.7, 0.7], 'the face: white toward the tint by 0.6 x');
  body.setTint([1, 0, 0], 0);
  assert.deepEqual(f.balloon.material.color.toArray(), blue.toArray(), 'back to the file\'s colours');
  assert.deepEqual(f.face.material.color.toArray(), [1, 1, 1]);
  body.setGlow(new THREE.Color(0x1f6b3a));
  assert.equal(f.balloon.material.emissive.getHex(), 0x1f6b3a, 'the balloon glows while speaking');
  assert.equal(f.face.material.emissive.getHex(), 0, 'the face does not');
});

test('spring bones start from where the avatar stands, and swing when it moves', () => {
  const f = fakeVrm();
  const body = new VrmBody(f, { mouthJson, emotionSet });
  assert.equal(body.springJoints, 1);
  const room = new THREE.Group();
  room.add(body.object);
  room.position.set(5, 0, -3); // the avatar stands away from where the file was parsed
  const balloonBody = new THREE.Group();
  balloonBody.position.set(0, CENTRE_Y, 0);
  body.setPose(balloonBody, CENTRE_Y);
  const rest = () => new THREE.Vector3(5, 2 - 0.3, -3);
  for (let k = 0; k < 10; k++) body.update({}, { nowS: k / 30 });
  assert.ok(tipAt(f).distanceTo(rest()) < 1e-3, `the strand hangs still where the avatar stands (${tipAt(f).toArray()})`);
  // the avatar moves 0.5 m sideways in one frame: the strand trails, then settles back
  room.position.x += 0.5;
  body.update({}, { nowS: 11 / 30 });
  const moved = rest().add(new THREE.Vector3(0.5, 0, 0));
  const swung = tipAt(f).distanceTo(moved);
  assert.ok(swung > 0.05, `the strand trails the move (${swung} m)`);
  for (let k = 12; k < 200; k++) body.update({}, { nowS: k / 30 });
  assert.ok(tipAt(f).distanceTo(moved) < 0.01, `and settles (${tipAt(f).distanceTo(moved)} m)`);
});
