// The mouth layout (protocol/mouth-layout.js) is the one list of the 13 mouth parameters; these
// checks fail when the model files, the build script or the Rust core disagree with it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { ROOT } from '../voice/helpers.js';
import { MOUTH_PARAM_NAMES, MOUTH_INDEX, mouthWidthMm, mouthOpeningMm } from '../../protocol/mouth-layout.js';
import { MOUTH_LEN } from '../../protocol/voice-constants.js';
import { MOUTH_BYTES } from '../../protocol/wire.js';
import { MOUTH_PARAMETERS } from '../../scripts/face/mouth-params.js';

const json = (f) => JSON.parse(readFileSync(path.join(ROOT, f), 'utf8'));
const mouthJson = json('static/models/mouth.json');

test('the layout has MOUTH_LEN names, each once, and MOUTH_INDEX is their position', () => {
  assert.equal(MOUTH_PARAM_NAMES.length, MOUTH_LEN);
  assert.equal(new Set(MOUTH_PARAM_NAMES).size, MOUTH_LEN, 'no name twice');
  assert.ok(Object.isFrozen(MOUTH_PARAM_NAMES) && Object.isFrozen(MOUTH_INDEX));
  assert.deepEqual(Object.keys(MOUTH_INDEX), [...MOUTH_PARAM_NAMES]);
  MOUTH_PARAM_NAMES.forEach((name, i) => assert.equal(MOUTH_INDEX[name], i, name));
  // The indices the painted face used to write as numbers (web/render/avatar-view.js, before issue 17 §2).
  assert.deepEqual([MOUTH_INDEX.upper_inner_y, MOUTH_INDEX.lower_inner_y, MOUTH_INDEX.corner_r_x, MOUTH_INDEX.corner_l_x, MOUTH_INDEX.jaw_y], [2, 3, 6, 8, 12]);
  // MOUTH carries captureSample u32, one byte per parameter, vowel u8, level u8, pitch u8.
  assert.equal(MOUTH_BYTES, 4 + MOUTH_LEN + 3);
});

test('static/models/mouth.json lists the same parameters in the same order, with rest values and key shapes of that length', () => {
  assert.equal(mouthJson.version, 1);
  assert.deepEqual(mouthJson.parameters.map((p) => p.name), [...MOUTH_PARAM_NAMES]);
  for (const p of mouthJson.parameters) assert.ok(Number.isFinite(p.rest), `${p.name} has a rest value`);
  for (const [k, shape] of Object.entries(mouthJson.keyShapes)) assert.equal(shape.length, MOUTH_LEN, `key shape ${k}`);
});

test('the face model and the build script agree (face-model.json mouthControlPoints, scripts/face/mouth-params.js)', () => {
  assert.deepEqual(json('static/models/face-model.json').mouthControlPoints.map((p) => p.name), [...MOUTH_PARAM_NAMES]);
  assert.deepEqual(MOUTH_PARAMETERS.map((p) => p.name), [...MOUTH_PARAM_NAMES]);
});

test('the Rust core and the JS constants have MOUTH_LEN = the layout\'s length', () => {
  const rs = readFileSync(path.join(ROOT, 'wasm-dsp/voice/src/consts.rs'), 'utf8');
  const m = rs.match(/^pub const MOUTH_LEN: usize = (\d+);$/m);
  assert.ok(m, 'wasm-dsp/voice/src/consts.rs declares `pub const MOUTH_LEN: usize = N;`');
  assert.equal(Number(m[1]), MOUTH_PARAM_NAMES.length);
  assert.equal(MOUTH_LEN, MOUTH_PARAM_NAMES.length);
});

test('width and opening read the named parameters (rest of the standard face: 49.12 mm wide, closed)', () => {
  const rest = mouthJson.parameters.map((p) => p.rest);
  // corner_l_x 24.56 - corner_r_x -24.56; the painted face had 49.1 written as a number.
  assert.ok(Math.abs(mouthWidthMm(rest) - 49.12) < 1e-9, `${mouthWidthMm(rest)}`);
  assert.equal(mouthOpeningMm(rest), 0, 'upper and lower inner edges meet at rest');
  const a = mouthJson.keyShapes.a;
  assert.ok(Math.abs(mouthOpeningMm(a) - (a[2] - a[3])) < 1e-12);
  assert.ok(mouthOpeningMm(a) > 12, '/a/ is open');
});
