// Fields computed through the JS API and the wasm: AU and mouth fields on the standard face, key
// shapes reproduced at the control points, personal models normalised by face size.
import test from 'node:test';
import assert from 'node:assert/strict';
import { computeFaceFields } from '../../web/render/face/face-fields.js';
import { buildRigBlob, RIG_HEADER_BYTES } from '../../protocol/rig-blob.js';

import { model, au, mouth, wasm, fields, loadModelFile as load } from './standard-face.js';

const N = model.counts.vertices;

function deform({ aus = {}, mouthValues = mouth.keyShapes.closed }) {
  const out = Float64Array.from(model.positions);
  fields.auNames.forEach((name, c) => { const w = aus[name] ?? 0; if (w) for (let i = 0; i < N * 3; i++) out[i] += w * fields.au[c][i]; });
  mouth.parameters.forEach((p, c) => { const w = mouthValues[c] - p.rest; if (w) for (let i = 0; i < N * 3; i++) out[i] += w * fields.mouth[c][i]; });
  return out;
}

test('blob header: magic, version, counts', () => {
  const blob = buildRigBlob({ model, markerVertices: [0, 1, 2], displacements: new Float32Array(9) });
  const u = new Uint32Array(blob, 0, 6);
  assert.deepEqual(Array.from(u), [0x47495246, 1, N, 3, 1, 152]);
  assert.equal(blob.byteLength, RIG_HEADER_BYTES + 4 * (5 * N + 3 + 9));
  assert.throws(() => buildRigBlob({ model, positions: [1, 2], markerVertices: [0], displacements: [] }), new RegExp(`positions must hold ${model.counts.vertices * 3} numbers, got 2`));
});

test('every mouth key shape is reproduced exactly at the 13 control points', () => {
  const axis = { x: 0, y: 1, z: 2 };
  for (const [k, shape] of Object.entries(mouth.keyShapes)) {
    const pos = deform({ mouthValues: shape });
    mouth.parameters.forEach((p, i) => {
      const verts = Array.isArray(p.vertex) ? p.vertex : [p.vertex];
      const got = verts.reduce((s, v) => s + pos[v * 3 + axis[p.axis]], 0) / verts.length;
      // parameters sharing a vertex (x and y of a corner) are orthogonal, so the sum is exact up to f32
      assert.ok(Math.abs(got - shape[i]) < 1e-3, `/${k}/ ${p.name}: ${got} vs ${shape[i]}`);
    });
  }
});

test('/a/ opens the mouth: lower teeth follow the jaw down, upper teeth stay', () => {
  const pos = deform({ mouthValues: mouth.keyShapes.a });
  const part = (n) => model.parts.find((p) => p.name === n);
  const dy = (v) => pos[v * 3 + 1] - model.positions[v * 3 + 1];
  const lo = part('teeth_lower');
  const up = part('teeth_upper');
  assert.ok(dy(lo.vertexStart) < -10, `lower teeth drop ${dy(lo.vertexStart)}`);
  assert.ok(Math.abs(dy(up.vertexStart)) < 1e-6);
  assert.ok(dy(152) < -12.9 && dy(152) > -13.1, 'chin drops 13 mm');
});

test('AU fields move each marker vertex by exactly its au.json displacement', () => {
  model.markers.expression.forEach((mk) => {
    for (const [c, name] of fields.auNames.entries()) {
      const d = au.actionUnits[name].markers[mk.name] ?? [0, 0, 0];
      for (let k = 0; k < 3; k++) assert.ok(Math.abs(fields.au[c][mk.vertex * 3 + k] - d[k]) < 1e-5, `${name} ${mk.name}`);
    }
  });
});

test('a personal face twice as wide gets x displacements twice as large', () => {
  const wide = model.positions.map((v, i) => (i % 3 === 0 ? v * 2 : v));
  const f2 = computeFaceFields({ wasm, model, au, positions: wide });
  const c = f2.auNames.indexOf('AU12');
  const v = 291;
  assert.ok(Math.abs(f2.au[c][v * 3] - 2 * fields.au[c][v * 3]) < 1e-4);
  assert.ok(Math.abs(f2.au[c][v * 3 + 1] - fields.au[c][v * 3 + 1]) < 1e-4);
});

test('no skin triangle turns inside out: every AU at 1, the six emotions, the key shapes, emotions while saying /a/', () => {
  const emotions = load('emotions.json').emotions;
  const normal = (P, a, b, c) => {
    const u = [0, 1, 2].map((k) => P[b * 3 + k] - P[a * 3 + k]);
    const v = [0, 1, 2].map((k) => P[c * 3 + k] - P[a * 3 + k]);
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  };
  const cases = [
    ...Object.keys(au.actionUnits).map((k) => [k, { [k]: 1 }, mouth.keyShapes.closed]),
    ...Object.entries(emotions).map(([k, e]) => [k, e.aus, mouth.keyShapes.closed]),
    ...Object.entries(mouth.keyShapes).map(([k, s]) => [`/${k}/`, {}, s]),
    ...Object.entries(emotions).map(([k, e]) => [`${k} + /a/`, e.aus, mouth.keyShapes.a]),
  ];
  const skin = model.parts[0].triangleCount;
  for (const [name, aus, m] of cases) {
    const pos = deform({ aus, mouthValues: m });
    for (let t = 0; t < skin; t++) {
      const [a, b, c] = model.triangles.slice(t * 3, t * 3 + 3);
      const n0 = normal(model.positions, a, b, c);
      const n1 = normal(pos, a, b, c);
      assert.ok(n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2] > 0, `${name}: triangle ${a} ${b} ${c} flipped`);
    }
  }
});

test('no flips for wild sanitised mouths, nor for vowel mixtures under every emotion', async () => {
  const { sanitizeMouth, mouthFromKeyShapes } = await import('../../web/render/face/expression.js');
  const emotions = load('emotions.json').emotions;
  let seed = 12345;
  const rand = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const skin = model.parts[0].triangleCount;
  const normal = (P, a, b, c) => {
    const u = [0, 1, 2].map((k) => P[b * 3 + k] - P[a * 3 + k]);
    const v = [0, 1, 2].map((k) => P[c * 3 + k] - P[a * 3 + k]);
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  };
  const flipped = (pos) => {
    let n = 0;
    for (let t = 0; t < skin; t++) {
      const [a, b, c] = model.triangles.slice(t * 3, t * 3 + 3);
      const n0 = normal(model.positions, a, b, c);
      const n1 = normal(pos, a, b, c);
      if (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2] <= 0) n++;
    }
    return n;
  };
  for (const shape of Object.values(mouth.keyShapes)) assert.deepEqual(sanitizeMouth(shape, mouth), shape, 'key shapes pass unchanged');
  assert.deepEqual(sanitizeMouth([NaN, ...mouth.keyShapes.closed.slice(1)], mouth), mouth.keyShapes.closed);
  assert.equal(sanitizeMouth(mouth.keyShapes.a.map((v, i) => (i === 12 ? -200 : v)), mouth)[12], Math.min(...Object.values(mouth.keyShapes).map((s) => s[12])) - 2);
  // (a) any values at all, e.g. a diverging network: sanitised, they draw without flips
  for (let n = 0; n < 80; n++) {
    const m = sanitizeMouth(mouth.parameters.map((p, i) => mouth.keyShapes.closed[i] + (rand() - 0.5) * 60), mouth);
    assert.equal(flipped(deform({ mouthValues: m })), 0, `sample ${n}: mouth ${m.map((x) => x.toFixed(1))}`);
  }
  // (b) what speech produces: vowel mixtures (weights up to 1.2 in total), under each emotion
  const vowels = ['a', 'i', 'u', 'e', 'o'];
  for (let n = 0; n < 60; n++) {
    const w = vowels.map(() => rand());
    const total = w.reduce((x, y) => x + y, 0);
    const k = (1.2 * rand()) / total;
    const m = mouthFromKeyShapes(Object.fromEntries(vowels.map((v, i) => [v, w[i] * k])), mouth);
    const e = Object.values(emotions)[n % 6];
    assert.equal(flipped(deform({ aus: e.aus, mouthValues: m })), 0, `mixture ${n}`);
  }
});

test('teeth and tongue stay behind the lips: every AU at 1, the six emotions, the key shapes', () => {
  const emotions = load('emotions.json').emotions;
  const ring = [78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308, 95, 88, 178, 87, 14, 317, 402, 318, 324];
  const parts = ['teeth_upper', 'teeth_lower', 'tongue'].map((n) => model.parts.find((p) => p.name === n));
  const cases = [
    ...Object.keys(au.actionUnits).map((k) => [k, { [k]: 1 }, mouth.keyShapes.closed]),
    ...Object.entries(emotions).map(([k, e]) => [k, e.aus, mouth.keyShapes.closed]),
    ...Object.entries(mouth.keyShapes).map(([k, s]) => [`/${k}/`, {}, s]),
  ];
  for (const [name, aus, m] of cases) {
    const P = deform({ aus, mouthValues: m });
    for (const part of parts) {
      for (let v = part.vertexStart; v < part.vertexStart + part.vertexCount; v++) {
        // the inner-lip vertex nearest in x must be in front (larger z)
        let near = ring[0];
        for (const r of ring) if (Math.abs(P[r * 3] - P[v * 3]) < Math.abs(P[near * 3] - P[v * 3])) near = r;
        assert.ok(P[near * 3 + 2] - P[v * 3 + 2] > 0.3, `${name}: ${part.name} vertex ${v} is not behind lip vertex ${near}`);
      }
    }
  }
});
