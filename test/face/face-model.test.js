// The standard face model and mouth.json: budget, integrity, and the shared mouth contract.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { checkModel } from '../../web/render/face/face-fields.js';
import { RINGS } from '../../protocol/face-topology.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const load = (f) => JSON.parse(readFileSync(join(ROOT, 'static/models', f), 'utf8'));
const model = load('face-model.json');
const mouth = load('mouth.json');
const P = (v) => model.positions.slice(v * 3, v * 3 + 3);

const MOUTH_NAMES = ['upper_outer_y', 'upper_outer_z', 'upper_inner_y', 'lower_inner_y', 'lower_outer_y', 'lower_outer_z',
  'corner_r_x', 'corner_r_y', 'corner_l_x', 'corner_l_y', 'upper_side_y', 'lower_side_y', 'jaw_y'];

test('files are reproduced exactly by the build script', () => {
  // exits 1 and names the stale file if the committed JSON differs from a fresh build
  execFileSync(process.execPath, [join(ROOT, 'scripts/face/build-face-model.js'), '--check'], { stdio: 'pipe' });
});

test('format tag and version are checked', () => {
  checkModel(model);
  assert.throws(() => checkModel({ ...model, version: 2 }), /face model version 2 not supported \(expected 1\)/);
  assert.throws(() => checkModel({ format: 'x' }), /not a face model: format x/);
});

test('within the paper budget: 480-700 vertices, 850-1200 triangles', () => {
  assert.equal(model.counts.vertices, model.positions.length / 3);
  assert.equal(model.counts.triangles, model.triangles.length / 3);
  assert.ok(model.counts.vertices >= 480 && model.counts.vertices <= 700, `${model.counts.vertices} vertices`);
  assert.ok(model.counts.triangles >= 850 && model.counts.triangles <= 1200, `${model.counts.triangles} triangles`);
  assert.equal(model.uvs.length, model.counts.vertices * 2);
  assert.equal(model.layer.length, model.counts.vertices);
  assert.ok(model.triangles.every((i) => Number.isInteger(i) && i >= 0 && i < model.counts.vertices));
});

test('parts: skin keeps MediaPipe indices 0..467, authored parts follow, groups tile the index buffer', () => {
  const names = model.parts.map((p) => p.name);
  assert.deepEqual(names, ['skin', 'eyeball_r', 'eyeball_l', 'teeth_upper', 'teeth_lower', 'tongue', 'cavity', 'socket_r', 'socket_l']);
  assert.equal(model.parts[0].vertexCount, 468);
  assert.equal(model.parts[0].triangleCount, 852);
  let v = 0;
  let t = 0;
  for (const p of model.parts) {
    assert.equal(p.vertexStart, v, p.name);
    assert.equal(p.triangleStart, t, p.name);
    v += p.vertexCount;
    t += p.triangleCount;
    for (let i = p.triangleStart * 3; i < (p.triangleStart + p.triangleCount) * 3; i++) {
      const x = model.triangles[i];
      assert.ok(x >= p.vertexStart && x < p.vertexStart + p.vertexCount, `${p.name} triangle uses vertex ${x}`);
    }
  }
  assert.equal(v, model.counts.vertices);
  assert.equal(t, model.counts.triangles);
});

test('regions cover every vertex exactly once and include the paper\'s areas', () => {
  const seen = new Array(model.counts.vertices).fill(0);
  for (const list of Object.values(model.regions)) for (const v of list) seen[v]++;
  assert.ok(seen.every((c) => c === 1), 'each vertex in exactly one region');
  for (const r of ['brow_r', 'brow_l', 'eye_r', 'eye_l', 'nose', 'lips', 'jaw', 'cheek', 'forehead']) assert.ok(model.regions[r]?.length > 0, r);
});

test('48 expression markers and 40 mouth markers on distinct skin vertices', () => {
  for (const [set, count] of [['expression', 48], ['mouth', 40]]) {
    const list = model.markers[set];
    assert.equal(list.length, count, set);
    assert.equal(new Set(list.map((m) => m.vertex)).size, count, `${set}: distinct vertices`);
    assert.equal(new Set(list.map((m) => m.name)).size, count, `${set}: distinct names`);
    assert.ok(list.every((m) => m.vertex < 468 && model.layer[m.vertex] !== 2), `${set}: on skin`);
  }
  assert.equal(model.mouthRules.displacements.length, 13);
  assert.ok(model.mouthRules.displacements.every((p) => p.length === 40 && p.every((d) => d.length === 3)));
});

test('rest pose has closed lips: inner rings meet, mouth slit separates upper and lower layers', () => {
  assert.deepEqual(P(13).slice(0, 2), P(14).slice(0, 2));
  assert.equal(model.layer[13], 0);
  assert.equal(model.layer[14], 1);
  assert.equal(model.layer[17], 1, 'lower lip');
  assert.equal(model.layer[152], 1, 'chin');
  assert.equal(model.layer[0], 0, 'upper lip');
  assert.equal(model.layer[1], 0, 'nose');
});

test('eyeballs sit behind the eye openings; lower teeth and tongue ride the jaw', () => {
  for (const [eye, lid] of [[model.eyes[0], 159], [model.eyes[1], 386]]) {
    assert.ok(eye.centre[2] + eye.radiusMm < P(lid)[2], `${eye.part} front behind the upper lid`);
    assert.ok(Math.abs(eye.centre[0] - P(lid)[0]) < 3, `${eye.part} centred under the lid`);
  }
  const part = (n) => model.parts.find((p) => p.name === n);
  const jw = (n) => model.jawWeight.slice(part(n).vertexStart, part(n).vertexStart + part(n).vertexCount);
  assert.ok(jw('teeth_lower').every((w) => w === 1));
  assert.ok(jw('tongue').every((w) => w === 1));
  assert.ok(jw('teeth_upper').every((w) => w === 0));
  assert.ok(jw('eyeball_r').every((w) => w === 0));
});

test('mouth.json: the 13 parameters in contract order, rest = closed = the model', () => {
  assert.equal(mouth.version, 1);
  assert.equal(mouth.units, 'mm');
  assert.deepEqual(mouth.parameters.map((p) => p.name), MOUTH_NAMES);
  assert.deepEqual(model.mouthControlPoints.map((p) => p.name), MOUTH_NAMES);
  const axis = { x: 0, y: 1, z: 2 };
  for (const p of mouth.parameters) {
    const verts = Array.isArray(p.vertex) ? p.vertex : [p.vertex];
    const v = verts.reduce((s, x) => s + P(x)[axis[p.axis]], 0) / verts.length;
    assert.ok(Math.abs(v - p.rest) < 0.006, `${p.name}: rest ${p.rest} vs model ${v}`);
  }
  assert.deepEqual(Object.keys(mouth.keyShapes), ['a', 'i', 'u', 'e', 'o', 'closed']);
  for (const k of Object.values(mouth.keyShapes)) assert.equal(k.length, 13);
  assert.deepEqual(mouth.keyShapes.closed, mouth.parameters.map((p) => p.rest));
});

test('mouth key shapes follow the phonetics', () => {
  const ks = mouth.keyShapes;
  const i = (n) => MOUTH_NAMES.indexOf(n);
  const d = (k, n) => ks[k][i(n)] - ks.closed[i(n)];
  const opening = (k) => ks[k][i('upper_inner_y')] - ks[k][i('lower_inner_y')];
  const width = (k) => ks[k][i('corner_l_x')] - ks[k][i('corner_r_x')];
  assert.ok(-d('a', 'jaw_y') >= 12 && -d('a', 'jaw_y') <= 15, '/a/ jaw drop 12-15 mm');
  assert.ok(opening('a') > opening('o') && opening('o') > opening('e') && opening('e') > opening('i'), 'a > o > e > i opening');
  assert.ok(width('i') > width('closed') + 5 && width('e') > width('closed'), '/i/ /e/ spread');
  assert.ok(width('u') < width('closed') - 10 && width('o') < width('closed'), '/u/ /o/ rounded');
  assert.ok(d('u', 'upper_outer_z') >= 4 && d('u', 'lower_outer_z') >= 4, '/u/ protruded');
  assert.equal(opening('closed'), 0);
});

test('extraction from the npm packages: 468 vertices, 898 closed and 852 open triangles', async () => {
  const { loadCanonicalMesh, loadOpenTriangles } = await import('../../scripts/face/canonical-mesh.js');
  const mesh = loadCanonicalMesh();
  assert.equal(mesh.vertexCount, 468);
  assert.equal(mesh.triangles.length / 3, 898);
  assert.equal(loadOpenTriangles().length / 3, 852);
  assert.deepEqual([mesh.source.start, mesh.source.end], [3737848, 3757224]);
  // MediaPipe cm vs our mm, before the lips are closed: the nose tip is unchanged
  assert.ok(Math.abs(mesh.positions[4 * 3 + 2] * 10 - P(4)[2]) < 0.006);
});

/**
 * The first triangle a ray meets (Moller-Trumbore over the whole model): its part and whether the
 * ray meets its front (the side its winding faces).
 */
function firstHit(m, origin, dir) {
  const p = m.positions;
  let best = Infinity;
  let hit = null;
  for (const part of m.parts) {
    for (let t = part.triangleStart; t < part.triangleStart + part.triangleCount; t++) {
      const [a, b, c] = [0, 1, 2].map((k) => m.triangles[t * 3 + k] * 3);
      const e1 = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
      const e2 = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
      const h = [dir[1] * e2[2] - dir[2] * e2[1], dir[2] * e2[0] - dir[0] * e2[2], dir[0] * e2[1] - dir[1] * e2[0]];
      const det = e1[0] * h[0] + e1[1] * h[1] + e1[2] * h[2];
      if (Math.abs(det) < 1e-9) continue;
      const s = [origin[0] - p[a], origin[1] - p[a + 1], origin[2] - p[a + 2]];
      const u = (s[0] * h[0] + s[1] * h[1] + s[2] * h[2]) / det;
      if (u < 0 || u > 1) continue;
      const q = [s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]];
      const v = (dir[0] * q[0] + dir[1] * q[1] + dir[2] * q[2]) / det;
      if (v < 0 || u + v > 1) continue;
      const dist = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
      if (dist > 1e-6 && dist < best) {
        best = dist;
        // n = e1 x e2; the ray meets the front when n . dir < 0, i.e. det (= e1 . (dir x e2)) > 0.
        hit = { part: part.name, front: det > 0 };
      }
    }
  }
  return hit;
}

/** Lines of sight through both eye openings from 20-70 degrees to either side: what does each meet first? */
function eyeSightLines(m) {
  const misses = [];
  let rays = 0;
  for (const [ringName, eye] of [['eyeR', m.eyes[0]], ['eyeL', m.eyes[1]]]) {
    const ring = RINGS[ringName].map((v) => m.positions.slice(v * 3, v * 3 + 3));
    const mid = [0, 1, 2].map((k) => ring.reduce((s, q) => s + q[k], 0) / ring.length);
    for (const yaw of [-70, -55, -40, -20, 20, 40, 55, 70]) {
      const a = (yaw * Math.PI) / 180;
      const eyePos = [eye.centre[0] + 400 * Math.sin(a), eye.centre[1], eye.centre[2] + 400 * Math.cos(a)];
      for (const q of ring) {
        for (const f of [0.05, 0.15, 0.3]) {
          const target = [0, 1, 2].map((k) => q[k] + (mid[k] - q[k]) * f);
          const d = target.map((x, k) => x - eyePos[k]);
          const len = Math.hypot(...d);
          const hit = firstHit(m, eyePos, d.map((x) => x / len));
          rays++;
          const ok = hit && (hit.part !== 'skin' || hit.front);
          if (!ok) misses.push({ yaw, ring: ringName, hit });
        }
      }
    }
  }
  return { rays, misses };
}

test('eye sockets: every line of sight through an eye opening, 20-70 degrees off to either side, meets the eyeball, the socket or the skin\'s outside', () => {
  const { rays, misses } = eyeSightLines(model);
  assert.ok(rays >= 700, `${rays} rays`);
  assert.deepEqual(misses, [], `${misses.length} of ${rays} lines of sight go through to what lies behind the face`);
  const noSockets = {
    ...model,
    parts: model.parts.filter((p) => !p.name.startsWith('socket')),
  };
  // The same lines of sight without the sockets: the test sees the gap they close.
  assert.ok(eyeSightLines(noSockets).misses.length > 0, 'without the sockets some lines of sight pass beside the eyeballs');
  const part = (n) => model.parts.find((p) => p.name === n);
  for (const n of ['socket_r', 'socket_l']) {
    assert.equal(part(n).material, 'mouth');
    const s = part(n);
    assert.ok(model.jawWeight.slice(s.vertexStart, s.vertexStart + s.vertexCount).every((w) => w === 0), `${n} fixed to the skull`);
  }
});
