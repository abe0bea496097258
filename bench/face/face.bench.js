#!/usr/bin/env node
// Face benchmarks (Node, CPU): morph set-up per face model (wasm rig + fields, and the three.js
// geometry with its morph targets), and the per-frame CPU cost of animating one avatar (timeline +
// speech blend + setting every morph influence). Prints what it measured.
// Usage: node bench/face/face.bench.js [--json]
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import * as THREE from 'three';
import { loadFaceWasm } from '../../web/render/face/face-wasm.js';
import { computeFaceFields } from '../../web/render/face/face-fields.js';
import { createFaceAvatar, buildFaceGeometry } from '../../web/render/face/face-avatar.js';
import { ExpressionTimeline, blendWithSpeech, mouthFromKeyShapes, mouthOpenness } from '../../web/render/face/expression.js';
import { AvatarFace } from '../../web/render/face/avatar-face.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const load = (f) => JSON.parse(readFileSync(join(ROOT, 'static/models', f), 'utf8'));
const model = load('face-model.json');
const au = load('au.json');
const mouth = load('mouth.json');
const emotions = load('emotions.json');

function stats(samples) {
  const s = [...samples].sort((a, b) => a - b);
  const q = (p) => s[Math.min(s.length - 1, Math.floor(p * s.length))];
  return { median: q(0.5), p90: q(0.9), min: s[0], n: s.length };
}

function time(fn, n) {
  const out = [];
  for (let i = 0; i < n; i++) {
    const t0 = performance.now();
    fn(i);
    out.push(performance.now() - t0);
  }
  return stats(out);
}

const t0 = performance.now();
const wasm = await loadFaceWasm(readFileSync(join(ROOT, 'static/wasm/face.wasm')));
const instantiateMs = performance.now() - t0;
const first = time(() => computeFaceFields({ wasm, model, au }), 1);
const fieldsMs = time(() => computeFaceFields({ wasm, model, au }), 30);
// a "personal" model: the standard face widened and shortened, as a fitted photo model would be
const personal = model.positions.map((v, i) => (i % 3 === 0 ? v * 1.08 : i % 3 === 1 ? v * 0.96 : v));
const personalMs = time(() => computeFaceFields({ wasm, model, au, positions: personal }), 30);
const fields = computeFaceFields({ wasm, model, au });
const geometryMs = time(() => buildFaceGeometry(model, fields).geometry.dispose(), 30);

const names = Object.keys(emotions.emotions);
const FRAMES = 20000;
let sink = 0;
function perFrame(deform) {
  const avatar = createFaceAvatar({ model, fields, mouth, texture: new THREE.Texture(), deform });
  const timeline = new ExpressionTimeline(emotions.timing);
  const r = time((i) => {
    const now = i / 60;
    if (i % 120 === 0) timeline.trigger(emotions.emotions[names[(i / 120) % names.length]].aus, now);
    // the mouth as the voice network would drive it: a vowel mixture changing every frame
    const m = mouthFromKeyShapes({ a: 0.5 + 0.5 * Math.sin(i * 0.3), o: 0.3 }, mouth);
    const aus = blendWithSpeech(timeline.sample(now), mouthOpenness(m, mouth));
    avatar.setExpression({ aus, mouth: m, gaze: { yawDeg: 5 * Math.sin(i * 0.01), pitchDeg: 0 } });
    sink += avatar.mesh.morphTargetInfluences[0];
  }, FRAMES);
  const targets = avatar.mesh.morphTargetInfluences.length;
  avatar.dispose();
  return { r, targets };
}
const gpu = perFrame('gpu');
const cpu = perFrame('cpu');
// the facade the room uses: timeline + blink + speech blend + sanitise + gaze + CPU deformation
const facade = new AvatarFace({ THREE, face: { model, mouth, emotions, fields }, texture: new THREE.Texture(), deform: 'cpu' });
const facadeFrame = time((i) => {
  const now = i / 60;
  if (i % 120 === 0) facade.setEmotion(i % 360 === 240 ? 'neutral' : names[(i / 120) % names.length], now);
  facade.update(now, { mouth: mouthFromKeyShapes({ a: 0.5 + 0.5 * Math.sin(i * 0.3), o: 0.3 }, mouth), viewerInHead: [0.2, 0, 1] });
}, FRAMES);
facade.dispose();
const frame = gpu.r;

const result = {
  machine: `${process.platform} ${process.arch}, node ${process.version}`,
  model: { vertices: model.counts.vertices, triangles: model.counts.triangles, morphTargets: gpu.targets },
  wasmInstantiateMs: +instantiateMs.toFixed(2),
  fieldsFirstMs: +first.median.toFixed(3),
  fieldsStandardMs: { median: +fieldsMs.median.toFixed(3), p90: +fieldsMs.p90.toFixed(3) },
  fieldsPersonalMs: { median: +personalMs.median.toFixed(3), p90: +personalMs.p90.toFixed(3) },
  geometryWithMorphsMs: { median: +geometryMs.median.toFixed(3), p90: +geometryMs.p90.toFixed(3) },
  perFrameCpuMsPerAvatar: { median: +frame.median.toFixed(5), p90: +frame.p90.toFixed(5), frames: FRAMES, targetMs: 0.1 },
  perFrameCpuMsPerAvatarCpuDeform: { median: +cpu.r.median.toFixed(5), p90: +cpu.r.p90.toFixed(5), frames: FRAMES },
  perFrameCpuMsAvatarFace: { median: +facadeFrame.median.toFixed(5), p90: +facadeFrame.p90.toFixed(5), frames: FRAMES },
};
if (process.argv.includes('--json')) console.log(JSON.stringify(result));
else {
  console.log(`face bench on ${result.machine}`);
  console.log(`  model: ${result.model.vertices} vertices, ${result.model.triangles} triangles, ${result.model.morphTargets} morph targets`);
  console.log(`  wasm instantiate: ${result.wasmInstantiateMs} ms`);
  console.log(`  morph set-up, fields (20 AUs + 13 mouth, wasm): first ${result.fieldsFirstMs} ms, standard median ${fieldsMs.median.toFixed(2)} ms (p90 ${fieldsMs.p90.toFixed(2)}), personal median ${personalMs.median.toFixed(2)} ms`);
  console.log(`  morph set-up, three.js geometry + morph attributes: median ${geometryMs.median.toFixed(2)} ms (p90 ${geometryMs.p90.toFixed(2)})`);
  console.log(`  per-frame CPU per avatar, deform 'gpu' (timeline + speech blend + ${result.model.morphTargets} influences): median ${(frame.median * 1000).toFixed(2)} us, p90 ${(frame.p90 * 1000).toFixed(2)} us (target <= 100 us)`);
  console.log(`  per-frame CPU per avatar, deform 'cpu' (the same + sparse sum of fields into positions): median ${(cpu.r.median * 1000).toFixed(2)} us, p90 ${(cpu.r.p90 * 1000).toFixed(2)} us`);
  console.log(`  per-frame CPU per avatar, AvatarFace.update (+ blink, sanitise, gaze; 'cpu'): median ${(facadeFrame.median * 1000).toFixed(2)} us, p90 ${(facadeFrame.p90 * 1000).toFixed(2)} us`);
}
if (!Number.isFinite(sink)) process.exit(1);
