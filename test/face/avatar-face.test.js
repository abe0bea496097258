// AvatarFace: the per-avatar facade the room client uses (no WebGL needed).
import test from 'node:test';
import assert from 'node:assert/strict';
import * as THREE from 'three';
import { AvatarFace } from '../../web/render/face/avatar-face.js';

import { model, au, mouth, emotions, fields } from './standard-face.js';

const face = { model, au, mouth, emotions, fields };

test('emotion rises smoothly, holds, releases; speech mouth is sanitised; state reports it', () => {
  const f = new AvatarFace({ THREE, face, texture: new THREE.Texture(), seed: 3, balloon: { radiusM: 0.55, scale: [0.92, 1.08, 0.92] } });
  assert.ok(f.object.scale.x > 1, 'scaled onto the balloon');
  f.setEmotion('happiness', 10);
  assert.equal(f.update(10).aus.AU12, 0);
  const mid = f.update(10.1).aus.AU12;
  assert.ok(mid > 0 && mid < 1, `rising: ${mid}`);
  assert.equal(f.update(30).aus.AU12, 1, 'held');
  const wild = face.mouth.keyShapes.a.map((v, i) => (i === 12 ? -500 : v));
  const shown = f.update(30, { mouth: wild });
  assert.ok(shown.mouth[12] > -120, `jaw clamped: ${shown.mouth[12]}`);
  assert.ok(shown.aus.AU25 === undefined || shown.aus.AU25 === 0, 'happiness has no lip-opening AU left while talking');
  f.setEmotion('neutral', 31);
  assert.equal(f.update(33).aus.AU12, 0, 'released');
  f.setEmotion('wink', 40, { aus: { AU43: 1 }, intensity: 0.5 });
  // custom AUs from the wire, scaled by the intensity (a blink may add to AU43 at this instant)
  const w = f.update(45).aus.AU43;
  assert.ok(w >= 0.5 && w <= 1, `AU43 ${w}`);
  f.dispose();
});

test('an emotion change blinks; state reports the blink and the eyes\' rotation, clamped to their reach', () => {
  const f = new AvatarFace({ THREE, face, texture: new THREE.Texture(), seed: 5 });
  let t = 50;
  while (f.update(t).blink.weight > 0 || f.update(t + 0.3).blink.weight > 0) t += 0.5;
  const n = f.update(t).blink.count;
  f.setEmotion('surprise', t);
  const shown = f.update(t + 0.09);
  assert.equal(shown.blink.count, n + 1, 'one blink more');
  assert.equal(shown.blink.recentAtS.at(-1), t, 'it began with the change');
  assert.equal(shown.emotionAtS, t);
  assert.ok(shown.blink.weight > 0.9 && shown.aus.AU43 >= shown.blink.weight - 1e-9, `lids closing: ${shown.blink.weight}`);
  f.setEmotion('surprise', t + 0.5, {});
  assert.equal(f.update(t + 0.6).blink.count, n + 1, 'the same emotion again is no change');
  assert.deepEqual(f.update(t + 1, { gaze: { yawDeg: 45, pitchDeg: -5 } }).eyes, { yawDeg: 30, pitchDeg: -5 });
  f.dispose();
});

test('eye contact: the pupils turn toward the viewer', () => {
  const f = new AvatarFace({ THREE, face, texture: new THREE.Texture() });
  f.update(0, { viewerInHead: [0, 0, 1] });
  const eye = model.parts.find((p) => p.name === 'eyeball_l').vertexStart;
  const x0 = f.avatar.mesh.geometry.attributes.position.array[eye * 3];
  f.update(0, { viewerInHead: [1, 0, 2] });
  const x1 = f.avatar.mesh.geometry.attributes.position.array[eye * 3];
  assert.ok(x1 - x0 > 2, `pupil moved ${x1 - x0} mm toward +x`);
  f.dispose();
});
