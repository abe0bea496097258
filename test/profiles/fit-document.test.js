import { test } from 'node:test';
import assert from 'node:assert/strict';
import { FitDocument, mirrorPairs, skinEdges, FIT_REGIONS, SCALE_GAIN_PER_PX, ROTATE_GAIN_PER_PX } from '../../web/fit/fit-document.js';
import { placeFromEyes, buildProfileFace, personalModel, fitSimilarityMatrix, standard2d, EYE_CORNERS } from '../../web/fit/profile-face.js';
import { validateFace } from '../../protocol/profile-format.js';
import { model } from './fixtures.js';

const start = () => placeFromEyes(model, [200, 200], [300, 200]);
const doc = () => { const d = new FitDocument(model); d.setPoints(start(), { resetHistory: true }); return d; };
const pt = (d, i) => [d.points[i * 2], d.points[i * 2 + 1]];
const close = (a, b, tol, msg) => assert.ok(Math.abs(a - b) <= tol, `${msg}: ${a} vs ${b} (tol ${tol})`);

test('two-click placement puts the eye centres on the clicks', () => {
  const p = start();
  const centre = (ids) => ids.reduce((s, i) => [s[0] + p[i][0] / 2, s[1] + p[i][1] / 2], [0, 0]);
  const r = centre(EYE_CORNERS.right);
  const l = centre(EYE_CORNERS.left);
  close(r[0], 200, 1e-9, 'right eye x'); close(r[1], 200, 1e-9, 'right eye y');
  close(l[0], 300, 1e-9, 'left eye x'); close(l[1], 200, 1e-9, 'left eye y');
  assert.ok(p[10][1] < 200 && p[152][1] > 200, 'forehead above, chin below the eyes (y down)');
});

test('mirror pairs are an involution across x; the midline pairs with itself', () => {
  const pairs = mirrorPairs(model);
  for (let i = 0; i < 468; i++) assert.equal(pairs[pairs[i]], i, `pair of pair of ${i}`);
  for (const mid of [0, 1, 4, 10, 13, 14, 17, 152]) assert.equal(pairs[mid], mid);
  assert.equal(pairs[61], 291);
  assert.equal(pairs[33], 263);
  assert.ok(skinEdges(model).length > 1200);
});

test('whole-mesh move, scale and rotate are exact; a drag is one undo step', () => {
  const d = doc();
  const before = d.vertices();
  d.beginDrag('move', [0, 0]); d.dragTo([5, 1]); d.dragTo([10, -4]); assert.equal(d.endDrag(), true);
  for (let i = 0; i < 468; i += 37) { close(pt(d, i)[0], before[i][0] + 10, 1e-9, 'x'); close(pt(d, i)[1], before[i][1] - 4, 1e-9, 'y'); }
  assert.equal(d.undoStack.length, 1);
  const c = d.pose().centre;
  d.beginDrag('scale', [c[0] + 50, c[1]]); d.dragTo([c[0] + 75, c[1]]); d.endDrag();
  close(d.pose().scale, fitSimilarityMatrix(standard2d(model), before).scale * Math.exp(25 * SCALE_GAIN_PER_PX), 1e-9, 'scale: 25 px out');
  d.beginDrag('rotate', [c[0] + 50, c[1]]); d.dragTo([c[0] + 50, c[1] + 50]); d.endDrag();
  close(d.pose().rotation, 50 * ROTATE_GAIN_PER_PX, 1e-9, 'rotated: 50 px around, clockwise on screen');
  assert.equal(d.undo(), true); assert.equal(d.undo(), true); assert.equal(d.undo(), true); assert.equal(d.undo(), false);
  assert.deepEqual(d.vertices(), before);
  assert.equal(d.redo(), true);
  close(pt(d, 0)[0], before[0][0] + 10, 1e-9, 'redo move');
});

test('scale and rotate follow the drag in screen pixels, not where it starts: 20 px is a few percent or degrees', () => {
  const deg = (r) => (r * 180) / Math.PI;
  const drag = (mode, from, by, o) => {
    const d = doc();
    const p0 = d.pose();
    d.beginDrag(mode, from(p0.centre), o);
    const a = d.drag.at;
    const seen = [];
    for (let k = 1; k <= 5; k++) { d.dragTo([a[0] + (by[0] * k) / 5, a[1] + (by[1] * k) / 5]); seen.push(d.pose()); }
    d.endDrag();
    return { ratio: d.pose().scale / p0.scale, turn: d.pose().rotation - p0.rotation, seen, p0, d };
  };
  // 20 px out from the centre, grabbed far out or right beside it: the same x1.030
  for (const r of [120, 30, 2]) {
    const { ratio, turn, seen, p0 } = drag('scale', (c) => [c[0] + r, c[1]], [20, 0]);
    close(ratio, Math.exp(20 * SCALE_GAIN_PER_PX), 1e-9, `scale grabbed ${r} px out`);
    assert.ok(ratio > 1.02 && ratio < 1.04, `20 px: x${ratio}`);
    close(turn, 0, 1e-9, 'a scale drag does not turn');
    // smooth: every 4 px step grows it by the same factor
    seen.forEach((p, k) => close(p.scale / p0.scale, Math.exp(4 * (k + 1) * SCALE_GAIN_PER_PX), 1e-9, `step ${k}`));
  }
  close(drag('scale', (c) => [c[0] - 80, c[1]], [20, 0]).ratio, Math.exp(-20 * SCALE_GAIN_PER_PX), 1e-9, 'towards the centre shrinks');
  close(drag('scale', (c) => [c[0], c[1] - 80], [0, -20]).ratio, Math.exp(20 * SCALE_GAIN_PER_PX), 1e-9, 'up from above the centre grows');
  // 20 px around the centre: 2 degrees clockwise, wherever it is grabbed
  for (const r of [120, 30, 2]) {
    const { ratio, turn } = drag('rotate', (c) => [c[0] + r, c[1]], [0, 20]);
    close(deg(turn), 2, 1e-9, `rotate grabbed ${r} px out`);
    close(ratio, 1, 1e-9, 'a rotate drag does not scale');
  }
  close(deg(drag('rotate', (c) => [c[0], c[1] - 80], [20, 0]).turn), 2, 1e-9, 'right along the top is clockwise');
  // the gains are per screen pixel: zoomed in 2x, 10 image px are the same 20 px of hand movement
  close(drag('scale', (c) => [c[0] + 60, c[1]], [10, 0], { screenPxPerImagePx: 2 }).ratio, Math.exp(20 * SCALE_GAIN_PER_PX), 1e-9, 'zoomed scale');
  close(deg(drag('rotate', (c) => [c[0] + 60, c[1]], [0, 10], { screenPxPerImagePx: 2 }).turn), 2, 1e-9, 'zoomed rotate');
  // back where it started: back to the start exactly
  const d = doc();
  const before = d.vertices();
  const c = d.pose().centre;
  d.beginDrag('scale', [c[0] + 50, c[1]]); d.dragTo([c[0] + 90, c[1] + 7]); d.dragTo([c[0] + 50, c[1]]); d.endDrag();
  d.vertices().forEach((p, i) => { close(p[0], before[i][0], 1e-9, `x ${i}`); close(p[1], before[i][1], 1e-9, `y ${i}`); });
  // a cancelled drag (a second finger came down to pinch) leaves no trace
  const undo = d.undoStack.length;
  const kept = d.vertices();
  d.beginDrag('move', [0, 0]); d.dragTo([30, 5]); d.cancelDrag();
  assert.deepEqual(d.vertices(), kept);
  assert.equal(d.endDrag(), false);
  assert.equal(d.undoStack.length, undo);
});

test('vertex drag moves one vertex; region drag moves the region fully and fades with distance', () => {
  let d = doc();
  const before = d.vertices();
  d.beginDrag('vertex', pt(d, 13), { vertex: 13 }); d.dragTo([pt(d, 13)[0], pt(d, 13)[1] + 6]); d.endDrag();
  const moved = d.vertices().map((p, i) => (p[0] !== before[i][0] || p[1] !== before[i][1] ? i : -1)).filter((i) => i >= 0);
  assert.deepEqual(moved, [13]);
  close(d.vertices()[13][1], before[13][1] + 6, 1e-9, 'lip vertex');

  d = doc();
  const lips = d.regions.lips;
  d.beginDrag('region', pt(d, 0), { vertex: 0, falloffPx: 20 }); d.dragTo([pt(d, 0)[0], pt(d, 0)[1] + 4]); d.endDrag();
  const after = d.vertices();
  for (const v of lips) close(after[v][1] - before[v][1], 4, 1e-9, `lip member ${v}`);
  const forehead = d.regions.forehead[0];
  assert.equal(after[forehead][1], before[forehead][1], 'far vertex stays');
  const partial = after.filter((p, i) => !lips.includes(i) && p[1] - before[i][1] > 0.01 && p[1] - before[i][1] < 3.99);
  assert.ok(partial.length > 5, `soft fall-off moved ${partial.length} neighbours partly`);
  assert.ok(FIT_REGIONS.every((r) => d.regions[r].length > 0));
});

test('mirror symmetry: dragging the right mouth corner out moves the left one out too', () => {
  const d = doc();
  d.mirror = true;
  const before = d.vertices();
  d.beginDrag('vertex', pt(d, 61), { vertex: 61 }); d.dragTo([pt(d, 61)[0] - 5, pt(d, 61)[1] + 2]); d.endDrag();
  const a = d.vertices();
  close(a[61][0] - before[61][0], -5, 1e-9, 'right corner x'); close(a[61][1] - before[61][1], 2, 1e-9, 'right corner y');
  close(a[291][0] - before[291][0], 5, 1e-9, 'left corner mirrored x'); close(a[291][1] - before[291][1], 2, 1e-9, 'left corner y');
  d.beginDrag('vertex', pt(d, 13), { vertex: 13 }); d.dragTo([pt(d, 13)[0] + 3, pt(d, 13)[1] + 3]); d.endDrag();
  close(d.vertices()[13][0], a[13][0], 1e-9, 'a midline vertex only moves along the axis');
});

test('profile face from a fit: roll and scale removed, size normalised, rigid parts follow', () => {
  const rot = 0.2;
  const T = { a: 2 * Math.cos(rot), b: 2 * Math.sin(rot), tx: 300, ty: 260 };
  const std = standard2d(model);
  // a face 10 % wider than the standard
  const pts = std.map(([x, y]) => [T.a * x * 1.1 - T.b * y + T.tx, T.b * x * 1.1 + T.a * y + T.ty]);
  const face = buildProfileFace({ model, points: pts, texture: { width: 600, height: 600 } });
  validateFace(face);
  close(face.normalisation.rollRad, rot, 2e-3, 'roll');
  const [sx, sy] = face.normalisation.scale;
  close(sx / sy, 1.1, 1e-3, 'width/height ratio of the fitted face vs the standard');
  const { positions, uvs } = personalModel(model, face);
  assert.equal(positions.length, model.counts.vertices * 3);
  close(uvs[61 * 2], pts[61][0] / 600, 1e-6, 'u'); close(uvs[61 * 2 + 1], 1 - pts[61][1] / 600, 1e-6, 'v up');
  const eye = model.parts.find((p) => p.name === 'eyeball_l');
  const v = eye.vertexStart;
  assert.ok(Math.abs(positions[v * 3] - model.positions[v * 3] * sx) < 3, 'the left eyeball moved out with the wider face');
});

test('a photo with parted lips gives a closed-mouth rest pose; the texture points keep the photo', () => {
  const pts = start().map((p) => p.slice());
  const lowerInner = [95, 88, 178, 87, 14, 317, 402, 318, 324];
  for (const v of lowerInner) pts[v][1] += 8; // open the mouth 8 px (a smile with teeth)
  const face = buildProfileFace({ model, points: pts, texture: { width: 500, height: 500 } });
  validateFace(face);
  close(face.positions[13][1], face.positions[14][1], 1e-3, 'inner lips meet in the stored positions');
  close(face.points[14][1], pts[14][1], 1e-4, 'the texture point stays where the photo has it');
});
