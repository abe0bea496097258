// The expressions of an exported avatar (web/vrm/vrm-expressions.js): which ones, from what, and the
// baked morph targets against the room's own avatar deforming the same face on the CPU
// (web/render/face/face-avatar.js, an independent path: rest positions + sparse field sums).
import test from 'node:test';
import assert from 'node:assert/strict';
import * as THREE from 'three';
import { vrmExpressionDefs, bakeExpression, VRM_PRESET_NAMES, RELAXED_SHARE } from '../../../web/vrm/vrm-expressions.js';
import { standardSet } from '../../../web/world/emotion-set.js';
import { createFaceAvatar } from '../../../web/render/face/face-avatar.js';
import { model, mouth, fields, emotions } from '../../face/standard-face.js';

const set = standardSet(emotions);
const defs = vrmExpressionDefs({ emotionSet: set, mouth });
const byName = Object.fromEntries(defs.map((d) => [d.name, d]));
// every model vertex but the eyeballs, as the exported face mesh holds them
const vertices = model.parts.filter((p) => p.material !== 'eye').flatMap((p) => Array.from({ length: p.vertexCount }, (_, k) => p.vertexStart + k));

test('presets in order, then the other emotions as custom expressions', () => {
  assert.deepEqual(defs.map((d) => d.name), ['aa', 'ih', 'ou', 'ee', 'oh', 'blink', 'blinkLeft', 'blinkRight', 'happy', 'angry', 'sad', 'relaxed', 'surprised', 'neutral', 'disgust', 'fear']);
  assert.deepEqual(defs.filter((d) => !d.preset).map((d) => d.name), ['disgust', 'fear']);
  for (const d of defs.filter((x) => x.preset)) assert.ok(VRM_PRESET_NAMES.includes(d.name), d.name);
  assert.deepEqual(byName.happy.aus, emotions.emotions.happiness.aus);
  assert.deepEqual(byName.angry.aus, emotions.emotions.anger.aus);
  assert.deepEqual(byName.sad.aus, emotions.emotions.sadness.aus);
  assert.deepEqual(byName.surprised.aus, emotions.emotions.surprise.aus);
  // relaxed: happiness at 0.45 with the lips closed (AU25 left out)
  assert.deepEqual(byName.relaxed.aus, { AU6: 0.8 * RELAXED_SHARE, AU12: 1 * RELAXED_SHARE });
  assert.deepEqual(byName.blink.aus, { AU43: 1 });
  assert.equal(byName.neutral.empty, true);
  // /a/: the jaw parameter 13 mm down from the closed mouth
  assert.ok(Math.abs(byName.aa.mouthDeltaMm[12] - (mouth.keyShapes.a[12] - mouth.keyShapes.closed[12])) < 1e-9);
  assert.ok(byName.aa.mouthDeltaMm[12] < -12, `jaw ${byName.aa.mouthDeltaMm[12]} mm`);
});

test('a user\'s redefined and custom emotions; a custom name never takes a preset\'s', () => {
  const mine = { version: 1, emotions: { ...set.emotions, happiness: { key: 'F3', aus: { AU12: 0.5 }, balloon: {} }, happy: { key: 'F8', aus: { AU6: 1 }, balloon: {} }, wink: { key: 'F9', aus: { AU12: 0.6 }, balloon: {} } } };
  const d = vrmExpressionDefs({ emotionSet: mine, mouth });
  const named = Object.fromEntries(d.map((x) => [x.name, x]));
  assert.deepEqual(named.happy.aus, { AU12: 0.5 }, 'happy is the user\'s happiness');
  assert.equal(named.happy.preset, true);
  assert.deepEqual(named['happy (custom)'].aus, { AU6: 1 });
  assert.equal(named['happy (custom)'].preset, false);
  assert.deepEqual(named.wink, { name: 'wink', preset: false, aus: { AU12: 0.6 }, mouthDeltaMm: null, side: 'both', source: 'emotion wink' });
  assert.equal(new Set(d.map((x) => x.name)).size, d.length, 'names are unique');
});

test('baked targets equal the room avatar\'s CPU deformation (emotions, vowels)', () => {
  const avatar = createFaceAvatar({ model, fields, mouth, texture: new THREE.Texture(), deform: 'cpu' });
  const rest = Float32Array.from(avatar.mesh.geometry.attributes.position.array);
  const cases = [
    ['happy', { aus: emotions.emotions.happiness.aus, mouth: mouth.keyShapes.closed }],
    ['angry', { aus: emotions.emotions.anger.aus, mouth: mouth.keyShapes.closed }],
    ['aa', { aus: {}, mouth: mouth.keyShapes.a }],
    ['ou', { aus: {}, mouth: mouth.keyShapes.u }],
    ['blink', { aus: { AU43: 1 }, mouth: mouth.keyShapes.closed }],
  ];
  for (const [name, expression] of cases) {
    avatar.setExpression(expression);
    const moved = avatar.mesh.geometry.attributes.position.array;
    const baked = bakeExpression(byName[name], { fields, vertices, positions: model.positions });
    let worst = 0;
    let largest = 0;
    vertices.forEach((v, k) => {
      for (let a = 0; a < 3; a++) {
        const d = moved[v * 3 + a] - rest[v * 3 + a];
        worst = Math.max(worst, Math.abs(d - baked[k * 3 + a]));
        largest = Math.max(largest, Math.abs(d));
      }
    });
    // float32 sums in another order: 1e-4 mm is far below anything visible
    assert.ok(worst < 1e-4, `${name}: off by ${worst} mm`);
    assert.ok(largest > 2, `${name} moves the face (${largest} mm)`);
  }
  avatar.dispose();
});

test('blinkLeft and blinkRight close one eye each and add up to blink', () => {
  const both = bakeExpression(byName.blink, { fields, vertices, positions: model.positions });
  const left = bakeExpression(byName.blinkLeft, { fields, vertices, positions: model.positions });
  const right = bakeExpression(byName.blinkRight, { fields, vertices, positions: model.positions });
  let leftMoves = 0;
  vertices.forEach((v, k) => {
    const x = model.positions[v * 3];
    for (let a = 0; a < 3; a++) {
      assert.ok(Math.abs(left[k * 3 + a] + right[k * 3 + a] - both[k * 3 + a]) < 1e-6, `vertex ${v}`);
      if (x < -2) assert.equal(left[k * 3 + a], 0, 'the subject\'s right side stays for blinkLeft');
      if (x > 2) assert.equal(left[k * 3 + a], both[k * 3 + a], 'the left side closes fully');
      if (left[k * 3 + a] !== 0) leftMoves++;
    }
  });
  assert.ok(leftMoves > 10, `${leftMoves} components move`);
  assert.throws(() => bakeExpression({ name: 'x', aus: { AU99: 1 }, mouthDeltaMm: null, side: 'both' }, { fields, vertices, positions: model.positions }), /no field for AU99/);
});
