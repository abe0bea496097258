// Personal model from photo landmarks: a photo of the standard face itself (rotated, scaled, shifted)
// gives back the standard face; a wider face gets wider displacement fields; parted lips are closed.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { fitPersonalModel, umeyama2d, photoMouth } from '../../web/render/face/personal-model.js';
import { loadFaceWasm } from '../../web/render/face/face-wasm.js';
import { computeFaceFields } from '../../web/render/face/face-fields.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const load = (f) => JSON.parse(readFileSync(join(ROOT, 'static/models', f), 'utf8'));
const model = load('face-model.json');
const au = load('au.json');

/** Pixels of the standard face photographed at `ppm` px/mm, rolled by `deg`, centred at (cx, cy). */
function photograph({ ppm = 2.2, deg = 8, cx = 300, cy = 260, stretchX = 1 } = {}) {
  const r = (deg * Math.PI) / 180;
  return Array.from({ length: 468 }, (_, i) => {
    const x = model.positions[i * 3] * stretchX;
    const y = model.positions[i * 3 + 1];
    return [cx + ppm * (Math.cos(r) * x - Math.sin(r) * y), cy - ppm * (Math.sin(r) * x + Math.cos(r) * y)];
  });
}

test('similarity fit recovers scale, rotation and translation exactly', () => {
  const a = [[0, 0], [1, 0], [0, 2], [3, 1]];
  const b = a.map(([x, y]) => [2 * (Math.cos(0.3) * x - Math.sin(0.3) * y) + 5, 2 * (Math.sin(0.3) * x + Math.cos(0.3) * y) - 1]);
  const s = umeyama2d(a, b);
  assert.ok(Math.abs(s.scale - 2) < 1e-12 && Math.abs(Math.atan2(s.sin, s.cos) - 0.3) < 1e-12);
  s.apply(a[3]).forEach((v, k) => assert.ok(Math.abs(v - b[3][k]) < 1e-12));
});

test('a photo of the standard face fits back onto the standard face', () => {
  const fit = fitPersonalModel(model, photograph(), { imageWidth: 600, imageHeight: 520 });
  assert.ok(Math.abs(fit.pixelsPerMm - 2.2) < 1e-9);
  assert.ok(Math.abs(fit.rollDeg + 8) < 1e-9, `roll ${fit.rollDeg}`);
  let worst = 0;
  for (let i = 0; i < model.positions.length; i++) worst = Math.max(worst, Math.abs(fit.positions[i] - model.positions[i]));
  // the lip-closing rule re-applied to closed lips moves a few lip vertices by < 0.1 mm (the upper
  // and lower inner rings are sampled at different x); everything else is exact to the 0.01 mm rounding
  assert.ok(worst < 0.1, `max deviation ${worst} mm`);
  const lm = photograph();
  assert.ok(Math.abs(fit.uvs[1 * 2] - lm[1][0] / 600) < 1e-6 && Math.abs(fit.uvs[1 * 2 + 1] - (1 - lm[1][1] / 520)) < 1e-6);
});

test('a wider face: wider fields, parted lips closed, teeth widened with the mouth', async () => {
  const lm = photograph({ stretchX: 1.15 });
  // part the lips in the photo by 6 px
  for (const v of [13, 82, 312]) lm[v][1] -= 3;
  for (const v of [14, 87, 317]) lm[v][1] += 3;
  const fit = fitPersonalModel(model, lm, { imageWidth: 600, imageHeight: 520 });
  // the photo is rolled 8 deg, so the parting has a small x component; closed to within 0.05 mm
  assert.ok(Math.abs(fit.positions[13 * 3 + 1] - fit.positions[14 * 3 + 1]) < 0.05, 'lips closed at rest');
  const wasm = await loadFaceWasm(readFileSync(join(ROOT, 'static/wasm/face.wasm')));
  const std = computeFaceFields({ wasm, model, au });
  const wide = computeFaceFields({ wasm, model, au, positions: fit.positions });
  const c = std.auNames.indexOf('AU12');
  const ratio = wide.au[c][291 * 3] / std.au[c][291 * 3];
  assert.ok(ratio > 1.05 && ratio < 1.2, `AU12 corner dx ratio ${ratio}`);
  const t = model.parts.find((p) => p.name === 'teeth_upper');
  const span = (P) => P[(t.vertexStart + 32) * 3] - P[t.vertexStart * 3];
  assert.ok(span(fit.positions) > span(model.positions) * 1.04, 'teeth follow the mouth width');
  assert.throws(() => fitPersonalModel(model, lm.slice(0, 10), { imageWidth: 1, imageHeight: 1 }), /need 468 landmarks, got 10/);
});

/** The standard face photographed with a broad, open smile: corners raised, lips parted. */
function smilingPhoto({ deg = 8 } = {}) {
  const ppm = 2.2;
  const lm = photograph({ ppm, deg });
  const r = (deg * Math.PI) / 180;
  const half = (model.positions[291 * 3] - model.positions[61 * 3]) / 2;
  const cx = (model.positions[291 * 3] + model.positions[61 * 3]) / 2;
  // Move in the face's own frame (mm, y up), then back into the rolled photo.
  const move = (i, dx, dy) => {
    lm[i][0] += ppm * (Math.cos(r) * dx - Math.sin(r) * dy);
    lm[i][1] -= ppm * (Math.sin(r) * dx + Math.cos(r) * dy);
  };
  for (let i = 0; i < 468; i++) {
    const x = model.positions[i * 3] - cx;
    const y = model.positions[i * 3 + 1] - model.positions[13 * 3 + 1];
    if (Math.abs(x) > 1.4 * half || Math.abs(y) > 1.2 * half) continue;
    // corners up by 0.3 x the half-width (the smile), the mouth wider by 8 %
    move(i, 0.08 * x, 0.3 * half * Math.min(1, (x / half) ** 2) * Math.max(0, 1 - Math.abs(y) / (1.2 * half)));
  }
  for (const v of [13, 82, 312, 81, 311]) move(v, 0, 4);
  for (const v of [14, 87, 317, 178, 402]) move(v, 0, -4);
  return lm;
}

test('a photo\'s own smile and open mouth are noticed; the standard face\'s is not', () => {
  const plain = photoMouth(photograph());
  assert.equal(plain.open, false);
  assert.equal(plain.smiling, false);
  const smile = photoMouth(smilingPhoto());
  assert.equal(smile.open, true, `open ratio ${smile.openRatio}`);
  assert.equal(smile.smiling, true, `smile ratio ${smile.smileRatio}`);
  // Tilt does not change what is read.
  const tilted = photoMouth(smilingPhoto({ deg: -25 }));
  assert.ok(Math.abs(tilted.smileRatio - smile.smileRatio) < 0.01 && Math.abs(tilted.openRatio - smile.openRatio) < 0.01);
});

test('a smiling, open-mouthed photo gets a neutral closed mouth of its own size', () => {
  const fit = fitPersonalModel(model, smilingPhoto(), { imageWidth: 600, imageHeight: 520 });
  assert.equal(fit.mouth.smiling, true);
  const P = fit.positions;
  const at = (i) => [P[i * 3], P[i * 3 + 1]];
  const rest = photoMouth(Array.from({ length: 468 }, (_, i) => [at(i)[0], -at(i)[1]]));
  const standard = photoMouth(photograph({ deg: 0 }));
  assert.ok(Math.abs(rest.smileRatio - standard.smileRatio) < 0.02, `corners as the standard face's: ${rest.smileRatio} vs ${standard.smileRatio}`);
  assert.ok(Math.abs(P[13 * 3 + 1] - P[14 * 3 + 1]) < 0.05, 'lips closed at rest');
  const width = (Q) => Q[291 * 3] - Q[61 * 3];
  const ratio = width(P) / width(model.positions);
  assert.ok(ratio > 1.03 && ratio < 1.12, `the mouth keeps (most of) its own width: x${ratio.toFixed(3)}`);
  // Far from the mouth nothing moved beyond what the overall fit of the changed photo moves
  // (its 468-point similarity sees a wider, curved mouth: about 0.5 mm): the eyes and forehead.
  const plain = fitPersonalModel(model, photograph(), { imageWidth: 600, imageHeight: 520 });
  for (const i of [33, 263, 10]) assert.ok(Math.hypot(P[i * 3] - plain.positions[i * 3], P[i * 3 + 1] - plain.positions[i * 3 + 1]) < 1, `landmark ${i}: ${Math.hypot(P[i * 3] - plain.positions[i * 3], P[i * 3 + 1] - plain.positions[i * 3 + 1])} mm`);
  // The texture still comes from the photo's own lips.
  const lm = smilingPhoto();
  assert.ok(Math.abs(fit.uvs[61 * 2] - lm[61][0] / 600) < 1e-6);
});
