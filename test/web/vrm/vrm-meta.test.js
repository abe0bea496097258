// The VRMC_vrm extension (web/vrm/vrm-meta.js): meta and licences, bones and expressions resolved
// against the glTF JSON by name, refusals with codes.
import test from 'node:test';
import assert from 'node:assert/strict';
import { vrmMeta, buildVrmExtension, LICENCES, DEFAULT_LICENCE, HUMAN_BONES, VRM_LICENSE_URL } from '../../../web/vrm/vrm-meta.js';

test('meta: personal use only by default; the real person\'s face is never for violent, sexual or hateful use', () => {
  assert.equal(DEFAULT_LICENCE, 'personal');
  const m = vrmMeta({ name: '  Aiko ', thumbnailImage: 3 });
  assert.equal(m.name, 'Aiko');
  assert.deepEqual(m.authors, ['Aiko']);
  assert.equal(m.licenseUrl, VRM_LICENSE_URL);
  assert.equal(m.thumbnailImage, 3);
  assert.deepEqual([m.avatarPermission, m.commercialUsage, m.allowRedistribution, m.modification], ['onlyAuthor', 'personalNonProfit', false, 'prohibited']);
  for (const key of Object.keys(LICENCES)) {
    const x = vrmMeta({ name: 'A', licence: key });
    assert.deepEqual([x.allowExcessivelyViolentUsage, x.allowExcessivelySexualUsage, x.allowPoliticalOrReligiousUsage, x.allowAntisocialOrHateUsage], [false, false, false, false], key);
  }
  assert.equal(vrmMeta({ name: 'A', licence: 'others-commercial' }).commercialUsage, 'corporation');
  assert.equal(vrmMeta({ name: 'A' }).thumbnailImage, undefined);
  assert.throws(() => vrmMeta({ name: ' ' }), { code: 'ERR_VRM_NAME' });
  assert.throws(() => vrmMeta({ name: 'A', licence: 'cc0' }), { code: 'ERR_VRM_LICENCE', message: /unknown licence "cc0": one of personal, others-noncommercial, others-commercial/ });
});

const json = {
  nodes: [...HUMAN_BONES.map((name) => ({ name })), { name: 'face', mesh: 0 }, { name: 'body', mesh: 1 }],
  meshes: [{ extras: { targetNames: ['aa', 'blink', 'wink'] } }, {}],
};
const bones = Object.fromEntries(HUMAN_BONES.map((b) => [b, b]));
const lookAt = { offsetFromHeadBone: [0, 0.1, 0.05], maxYawDeg: 30, maxPitchDeg: 20 };
const expressions = [{ name: 'aa', preset: true }, { name: 'blink', preset: true }, { name: 'neutral', preset: true, empty: true }, { name: 'wink', preset: false }];

test('bones, expressions and first person resolve to node and morph target indices', () => {
  const ext = buildVrmExtension({ json, meta: vrmMeta({ name: 'A' }), bones, faceNode: 'face', headMeshNodes: ['face', 'body'], expressions, lookAt });
  assert.equal(ext.specVersion, '1.0');
  assert.deepEqual(ext.humanoid.humanBones.head, { node: HUMAN_BONES.indexOf('head') });
  assert.equal(Object.keys(ext.humanoid.humanBones).length, HUMAN_BONES.length);
  const face = HUMAN_BONES.length;
  assert.deepEqual(ext.expressions.preset.blink.morphTargetBinds, [{ node: face, index: 1, weight: 1 }]);
  assert.deepEqual(ext.expressions.custom.wink.morphTargetBinds, [{ node: face, index: 2, weight: 1 }]);
  assert.equal(ext.expressions.preset.neutral.morphTargetBinds, undefined);
  assert.deepEqual(ext.firstPerson.meshAnnotations, [{ node: face, type: 'thirdPersonOnly' }, { node: face + 1, type: 'thirdPersonOnly' }]);
  assert.equal(ext.lookAt.type, 'bone');
  assert.deepEqual(ext.lookAt.rangeMapHorizontalOuter, { inputMaxValue: 90, outputScale: 30 });
  assert.deepEqual(ext.lookAt.rangeMapVerticalUp, { inputMaxValue: 90, outputScale: 20 });
});

test('a missing bone node or morph target is refused with its code', () => {
  const args = { json, meta: vrmMeta({ name: 'A' }), bones, faceNode: 'face', headMeshNodes: [], expressions, lookAt };
  assert.throws(() => buildVrmExtension({ ...args, bones: { ...bones, leftFoot: undefined } }), { code: 'ERR_VRM_NODE', message: 'no node for the humanoid bone leftFoot' });
  assert.throws(() => buildVrmExtension({ ...args, faceNode: 'head-mesh' }), { code: 'ERR_VRM_NODE', message: 'the exported file has no node "head-mesh"' });
  assert.throws(() => buildVrmExtension({ ...args, expressions: [{ name: 'oh', preset: true }] }), { code: 'ERR_VRM_EXPRESSION' });
});
