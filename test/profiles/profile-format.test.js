import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  validateFace, validateName, validateAvatar, validateCustom, ProfileError, PROFILE_ERRORS, SKIN_VERTICES,
} from '../../protocol/profile-format.js';
import { model, makeFace } from './fixtures.js';

const code = (c) => (e) => e instanceof ProfileError && e.code === c && e.status === PROFILE_ERRORS[c].status;
const clone = (o) => JSON.parse(JSON.stringify(o));

test('a fitted face passes, and the defaults match the standard model size', () => {
  assert.deepEqual(model.rig.standardSize, { widthMm: 153.28, heightMm: 176.65 });
  const face = makeFace();
  assert.equal(validateFace(face), face);
  assert.equal(face.points.length, SKIN_VERTICES);
});

test('schema errors name the broken rule', () => {
  const f = makeFace();
  const cases = [
    [null, /must be a JSON object/],
    [{ ...f, format: 'x' }, /format must be "cyberspace.profile-face"/],
    [{ ...f, version: 2 }, /version must be 1, got 2/],
    [{ ...f, texture: { width: 1.5, height: 3 } }, /texture must be \{width, height\}/],
    [{ ...f, points: f.points.slice(1) }, /points must be an array of 468 entries, got 467/],
    [{ ...f, positions: f.positions.map((p, i) => (i === 9 ? [p[0], p[1]] : p)) }, /positions\[9\] must be \[x, y, z\]/],
    [{ ...f, points: f.points.map((p, i) => (i === 3 ? [p[0], null] : p)) }, /points\[3\] must be/],
    [{ ...f, normalisation: { ...f.normalisation, scale: [1, 1] } }, /normalisation must be/],
  ];
  for (const [face, re] of cases) {
    assert.throws(() => validateFace(face), (e) => code('ERR_FACE_SCHEMA')(e) && re.test(e.message), String(re));
  }
});

test('range errors: points far outside the texture, positions outside the face box, mirrored or collapsed fits, dishonest normalisation', () => {
  const f = makeFace();
  let g = clone(f); g.points[61] = [999, 10];
  assert.throws(() => validateFace(g), (e) => code('ERR_FACE_RANGE')(e) && /points\[61\]/.test(e.message));
  g = clone(f); g.positions[5][2] = 500;
  assert.throws(() => validateFace(g), (e) => code('ERR_FACE_RANGE')(e) && /positions\[5\]/.test(e.message));
  g = clone(f); for (const p of g.positions) p[0] = -p[0]; // mirrored: negative width
  assert.throws(() => validateFace(g), (e) => code('ERR_FACE_RANGE')(e) && /not within 0.5..2x/.test(e.message));
  g = clone(f); g.normalisation.widthMm *= 1.05;
  assert.throws(() => validateFace(g), (e) => code('ERR_FACE_RANGE')(e) && /does not match the positions/.test(e.message));
});

test('names, avatars and customisations', () => {
  assert.equal(validateName('  Aiko '), 'Aiko');
  assert.equal(validateName('名前'.repeat(16)), '名前'.repeat(16));
  for (const bad of ['', '   ', 'a'.repeat(33), 'a\u0007b', 42]) assert.throws(() => validateName(bad), code('ERR_NAME'));
  // The room's rule (protocol/wire.js normaliseName): C1 controls refused, NFC form kept.
  assert.throws(() => validateName('a\u0085b'), code('ERR_NAME'));
  assert.equal(validateName('Cafe\u0301'), 'Caf\u00e9');
  assert.deepEqual(validateAvatar({ kind: 'photo' }), { kind: 'photo' });
  assert.deepEqual(validateAvatar({ kind: 'cartoon', style: 'cartoon-blue' }), { kind: 'cartoon', style: 'cartoon-blue' });
  for (const bad of [null, { kind: 'cartoon', style: 'nope' }, { kind: 'photo', x: 1 }, 'photo']) assert.throws(() => validateAvatar(bad), code('ERR_AVATAR'));
  assert.equal(validateCustom('balloon', { anger: { scale: 1.4 } }), '{"anger":{"scale":1.4}}');
  assert.throws(() => validateCustom('speaker', [1]), (e) => code('ERR_CUSTOM')(e) && /speaker must be a JSON object/.test(e.message));
  assert.throws(() => validateCustom('speaker', { s: 'x'.repeat(40000) }), (e) => code('ERR_CUSTOM')(e) && /over 32768/.test(e.message));
  let deep = {}; const root = deep; for (let i = 0; i < 10; i++) { deep.a = {}; deep = deep.a; }
  assert.throws(() => validateCustom('expressions', root), (e) => code('ERR_CUSTOM')(e) && /nested deeper than 8/.test(e.message));
});

test('docs/profiles.md lists every profile API error with its HTTP status', async () => {
  const { readFile } = await import('node:fs/promises');
  const doc = await readFile(new URL('../../docs/profiles.md', import.meta.url), 'utf8');
  for (const [name, e] of Object.entries(PROFILE_ERRORS)) {
    assert.match(doc, new RegExp(`^\\| \`${name}\` \\| ${e.status} \\|`, 'm'), `${name} row in the error table`);
  }
});
