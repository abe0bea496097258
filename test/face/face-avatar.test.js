// The three.js face avatar (no WebGL needed): morph target layout, influences from setExpression,
// and the CPU deformation path giving the same positions as summing the fields.
import test from 'node:test';
import assert from 'node:assert/strict';
import * as THREE from 'three';
import { createFaceAvatar } from '../../web/render/face/face-avatar.js';

import { model, mouth, fields } from './standard-face.js';

const make = (deform) => createFaceAvatar({ model, fields, mouth, texture: new THREE.Texture(), deform });

test('morph targets: 20 AUs, 13 mouth parameters, 2 gaze, in that order', () => {
  const a = make('gpu');
  const names = a.mesh.geometry.morphAttributes.position.map((x) => x.name);
  assert.equal(names.length, 35);
  assert.deepEqual(names.slice(0, 3), ['AU1', 'AU2', 'AU4']);
  assert.equal(names[20], 'mouth:upper_outer_y');
  assert.equal(names[32], 'mouth:jaw_y');
  assert.deepEqual(names.slice(33), ['gaze:yaw', 'gaze:pitch']);
  assert.equal(a.object.children[0].scale.x, 0.001, 'mm to metres');
  a.dispose();
});

test('setExpression: AU weights, mouth values relative to rest, unknown keys ignored, state reported', () => {
  const a = make('gpu');
  const inf = a.mesh.morphTargetInfluences;
  a.setExpression({ aus: { AU12: 0.8, AU6: 0.5, AU99: 1 }, mouth: mouth.keyShapes.a });
  assert.equal(inf[fields.auNames.indexOf('AU12')], 0.8);
  assert.equal(inf[fields.auNames.indexOf('AU6')], 0.5);
  assert.ok(Math.abs(inf[32] - (mouth.keyShapes.a[12] - mouth.parameters[12].rest)) < 1e-9, 'jaw influence = value - rest (mm)');
  assert.deepEqual(a.getExpression().aus, { AU12: 0.8, AU6: 0.5 });
  assert.deepEqual(a.getExpression().mouth, mouth.keyShapes.a);
  a.setExpression({ aus: {} });
  assert.equal(inf[fields.auNames.indexOf('AU12')], 0, 'absent AUs are 0');
  assert.deepEqual(a.getExpression().mouth, mouth.keyShapes.a, 'mouth kept when absent');
  a.dispose();
});

test('CPU deformation equals rest + sum of weighted fields', () => {
  const a = make('cpu');
  assert.equal(a.mesh.geometry.morphAttributes.position, undefined);
  const aus = { AU1: 0.7, AU12: 1, AU26: 0.4 };
  a.setExpression({ aus, mouth: mouth.keyShapes.o, gaze: { yawDeg: 10, pitchDeg: -5 } });
  const got = a.mesh.geometry.attributes.position.array;
  const expect = Float64Array.from(model.positions);
  for (const [k, w] of Object.entries(aus)) { const f = fields.au[fields.auNames.indexOf(k)]; for (let i = 0; i < f.length; i++) expect[i] += w * f[i]; }
  mouth.parameters.forEach((p, c) => { const w = mouth.keyShapes.o[c] - p.rest; for (let i = 0; i < expect.length; i++) expect[i] += w * fields.mouth[c][i]; });
  let worst = 0;
  for (let i = 0; i < got.length; i++) if (model.layer[Math.floor(i / 3)] !== 2) worst = Math.max(worst, Math.abs(got[i] - expect[i]));
  // f32 accumulation of ~20 terms of up to 20 mm
  assert.ok(worst < 1e-3, `skin differs by ${worst} mm`);
  const eye = model.parts.find((p) => p.name === 'eyeball_r').vertexStart;
  assert.ok(Math.abs(got[eye * 3] - model.positions[eye * 3] - 12 * Math.sin(Math.PI / 18)) < 0.2, 'pupil turned ~10 deg');
  assert.equal(a.mesh.geometry.attributes.position.version > 0, true, 'marked for upload');
  a.setExpression({ aus: {}, mouth: mouth.keyShapes.closed, gaze: { yawDeg: 0, pitchDeg: 0 } });
  assert.ok(Array.from(a.mesh.geometry.attributes.position.array).every((v, i) => Math.abs(v - Math.fround(model.positions[i])) < 1e-6), 'back to rest exactly');
  a.dispose();
});

test('placeFaceOnBalloon: face height is the share of the balloon, the chosen depth lands on its front', async () => {
  const { placeFaceOnBalloon } = await import('../../web/render/face/balloon-face.js');
  const a = make('gpu');
  const { metresPerMm } = placeFaceOnBalloon(a.object, { radiusM: 0.55, scale: [0.92, 1.08, 0.92], heightShare: 0.5, standardHeightMm: model.rig.standardSize.heightMm });
  assert.ok(Math.abs(metresPerMm * model.rig.standardSize.heightMm - 0.594) < 1e-9, 'face height = half the balloon height');
  a.object.updateMatrixWorld(true);
  const p = new THREE.Vector3(0, 0, 12).applyMatrix4(a.mesh.matrixWorld);
  assert.ok(Math.abs(p.z + 0.55 * 0.92) < 1e-9, `model z 12 mm lands on the -z front, got ${p.z}`);
  const nose = new THREE.Vector3(...model.positions.slice(4 * 3, 4 * 3 + 3)).applyMatrix4(a.mesh.matrixWorld);
  assert.ok(nose.z < -0.506 - 0.1, 'nose stands out in front of the balloon');
  a.setTint([1, 0, 0], 0.5);
  assert.deepEqual(a.mesh.material[0].color.toArray(), [1, 0.5, 0.5]);
  a.dispose();
});
