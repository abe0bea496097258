#!/usr/bin/env node
/**
 * Builds the standard face model from MediaPipe's canonical face mesh (Apache-2.0, npm
 * @mediapipe/face_mesh) plus authored eyeballs, teeth, tongue and mouth cavity, and writes
 *   static/models/face-model.json  (format documented in docs/face-model.md)
 *   static/models/mouth.json       (the 13 mouth parameters + vowel key shapes; a shared contract)
 * Usage: node scripts/face/build-face-model.js [--check]   (--check: fail if the files would change)
 * @module scripts/face/build-face-model
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { loadCanonicalMesh, loadOpenTriangles } from './canonical-mesh.js';
import { eyeball, eyeSocket, dentalArch, tongue, mouthCavity } from './face-parts.js';
import { EXPRESSION_MARKERS, MOUTH_MARKERS, mouthRules } from './markers.js';
import { MOUTH_PARAMETERS, buildMouthJson } from './mouth-params.js';
import { formatJson } from './json-format.js';
import { RINGS, ringAt, closeLips } from '../../protocol/face-topology.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
/** Version of the face-model.json format this script writes. */
export const FACE_MODEL_VERSION = 1;

const round2 = (v) => Math.round(v * 100) / 100;
const GAP_TAPER_MM = 10;
/** The eye socket cup's radius beyond the eyeball's (mm): behind the lids, clear of the eyeball as it turns. */
const SOCKET_MARGIN_MM = 1;
const round4 = (v) => Math.round(v * 1e4) / 1e4;

/** Cylinder (vertical axis) through the cheeks' outline and the upper lip, in the x-z plane. */
function fitCylinder(P) {
  const [xs, zs] = [Math.abs(P[234 * 3]), P[234 * 3 + 2]];
  const zf = P[0 * 3 + 2];
  const cz = (zf * zf - xs * xs - zs * zs) / (2 * (zf - zs));
  return { cx: 0, cz: round2(cz), radius: round2(zf - cz) };
}

function skinRegions(P, n, lips, layer) {
  const region = new Array(n).fill('cheek');
  const eyeEllipse = (ring) => {
    const xs = ring.map((v) => P[v * 3]); const ys = ring.map((v) => P[v * 3 + 1]);
    const cx = (Math.min(...xs) + Math.max(...xs)) / 2; const cy = (Math.min(...ys) + Math.max(...ys)) / 2;
    return { cx, cy, rx: (Math.max(...xs) - Math.min(...xs)) / 2, ry: (Math.max(...ys) - Math.min(...ys)) / 2 };
  };
  const eyes = { eye_r: eyeEllipse(RINGS.eyeR), eye_l: eyeEllipse(RINGS.eyeL) };
  for (let v = 0; v < n; v++) {
    const [x, y, z] = [P[v * 3], P[v * 3 + 1], P[v * 3 + 2]];
    if (y > 38) region[v] = 'forehead';
    else if (layer[v] === 1) region[v] = 'jaw';
    if (Math.abs(x) < 17 && y > -24 && y < 30 && z > 47) region[v] = 'nose';
    for (const [name, e] of Object.entries(eyes)) {
      const d = ((x - e.cx) / (e.rx * 1.35)) ** 2 + ((y - e.cy) / (e.ry * 2.2)) ** 2;
      if (d < 1) region[v] = name;
    }
  }
  for (const v of RINGS.browR) region[v] = 'brow_r';
  for (const v of RINGS.browL) region[v] = 'brow_l';
  for (const v of [...lips.upper, ...lips.lower, 61, 291, 78, 308]) region[v] = 'lips';
  return region;
}

/**
 * Builds the model in memory.
 * @returns {{model: object, mouth: object}}
 */
export function buildFaceModel() {
  const mesh = loadCanonicalMesh();
  const n = mesh.vertexCount;
  const P = Float64Array.from(mesh.positions, (v) => v * 10);
  const lips = closeLips(P, n);
  const pos = (v) => [P[v * 3], P[v * 3 + 1], P[v * 3 + 2]];

  // layer: 0 = above the mouth slit (skull), 1 = below it (lower lip, chin, jaw)
  const cornerX = Math.abs(P[291 * 3]);
  const cornerY = P[291 * 3 + 1];
  const lowerLip = new Set(lips.lower);
  const upperLip = new Set(lips.upper);
  const layer = new Array(n).fill(0);
  for (let v = 0; v < n; v++) {
    const [x, y] = pos(v);
    const ax = Math.abs(x);
    let lineY;
    if (ax <= cornerX) lineY = ringAt(P, RINGS.innerUpper, x, 1);
    else lineY = cornerY - 0.3 * (ax - cornerX);
    if (lowerLip.has(v) || (!upperLip.has(v) && y < lineY - 0.01)) layer[v] = 1;
  }
  for (const c of [61, 291, 78, 308]) layer[c] = 0;

  // authored parts
  const eyeCentre = (ring, lid) => {
    const xs = ring.map((v) => P[v * 3]); const ys = ring.map((v) => P[v * 3 + 1]);
    const cx = (Math.min(...xs) + Math.max(...xs)) / 2; const cy = (Math.min(...ys) + Math.max(...ys)) / 2;
    const R = 12;
    const rho = Math.hypot(P[lid * 3] - cx, P[lid * 3 + 1] - cy);
    return { c: [cx, cy, P[lid * 3 + 2] - 1.2 - Math.sqrt(R * R - rho * rho)], R };
  };
  const er = eyeCentre(RINGS.eyeR, 159);
  const el = eyeCentre(RINGS.eyeL, 386);
  const contactY = P[13 * 3 + 1];
  const parts = [
    eyeball('eyeball_r', er.c, er.R),
    eyeball('eyeball_l', el.c, el.R),
    dentalArch({ name: 'teeth_upper', zFront: P[13 * 3 + 2] - 3.5, yRoot: contactY + 9, yEdge: contactY - 0.6, edgeRise: 0.006, jawWeight: 0 }),
    dentalArch({ name: 'teeth_lower', zFront: P[13 * 3 + 2] - 5.2, yRoot: contactY - 9, yEdge: contactY + 1.6, edgeRise: 0.006, jawWeight: 1 }),
    tongue(contactY - 3, P[13 * 3 + 2] - 10),
    mouthCavity(contactY),
    eyeSocket('socket_r', er.c, er.R + SOCKET_MARGIN_MM, RINGS.eyeR.map(pos)),
    eyeSocket('socket_l', el.c, el.R + SOCKET_MARGIN_MM, RINGS.eyeL.map(pos)),
  ];

  // skin triangles, wound counter-clockwise seen from outside (normal away from the head axis)
  const cyl = fitCylinder(P);
  const open = loadOpenTriangles();
  const skinTris = [];
  for (let t = 0; t < open.length; t += 3) {
    let [a, b, c] = [open[t], open[t + 1], open[t + 2]];
    const A = pos(a), B = pos(b), C = pos(c);
    const u = [B[0] - A[0], B[1] - A[1], B[2] - A[2]];
    const w = [C[0] - A[0], C[1] - A[1], C[2] - A[2]];
    const nrm = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
    const out = [(A[0] + B[0] + C[0]) / 3 - cyl.cx, 0, (A[2] + B[2] + C[2]) / 3 - cyl.cz];
    if (nrm[0] * out[0] + nrm[2] * out[2] + nrm[1] * 0.0 < 0) [b, c] = [c, b];
    skinTris.push(a, b, c);
  }

  const positions = Array.from(P);
  const uvs = [];
  for (let v = 0; v < n; v++) uvs.push(mesh.uvs[v * 2], 1 - mesh.uvs[v * 2 + 1]);
  const colors = new Array(n * 3).fill(1);
  const jawWeight = new Array(n).fill(0);
  const layers = layer.slice();
  const triangles = skinTris.slice();
  const partTable = [{ name: 'skin', material: 'face', vertexStart: 0, vertexCount: n, triangleStart: 0, triangleCount: skinTris.length / 3 }];
  const regions = {};
  skinRegions(P, n, lips, layer).forEach((r, v) => { (regions[r] ||= []).push(v); });
  for (const part of parts) {
    const vs = positions.length / 3;
    const ts = triangles.length / 3;
    positions.push(...part.positions);
    colors.push(...part.colors);
    jawWeight.push(...part.jawWeight);
    const count = part.positions.length / 3;
    for (let i = 0; i < count; i++) { uvs.push(0, 0); layers.push(2); }
    for (const i of part.triangles) triangles.push(i + vs);
    const material = part.name.startsWith('eyeball') ? 'eye' : part.name.startsWith('teeth') ? 'teeth' : 'mouth';
    partTable.push({ name: part.name, material, vertexStart: vs, vertexCount: count, triangleStart: ts, triangleCount: part.triangles.length / 3 });
    regions[part.name] = Array.from({ length: count }, (_, i) => vs + i);
  }

  // rig parameters
  const uOf = (x, z) => cyl.radius * Math.atan2(x - cyl.cx, z - cyl.cz);
  const hingeY = -15;
  const chin = pos(152);
  const hingeZ = chin[2] - Math.abs(chin[1] - hingeY) / 0.45; // chin moves back 0.45 mm per mm of drop
  const jawOpenField = (p) => {
    const s = 1 / (chin[2] - hingeZ);
    return [0, -(p[2] - hingeZ) * s, (p[1] - hingeY) * s];
  };
  const rig = {
    cylinder: cyl,
    mouthGapMm: 20,
    // the lower layer's shift is full across the middle of the mouth and fades to zero at the outer
    // corners, where the lips meet: the corner region then moves with the corner markers instead of
    // being split between the lips (which folded its thin triangles over in smiles)
    cornerHalfWidthMm: round2(Math.abs(uOf(P[291 * 3], P[291 * 3 + 2])) - GAP_TAPER_MM),
    gapTaperMm: GAP_TAPER_MM,
    falloffMm: 22,
    jawHinge: { y: hingeY, z: round2(hingeZ) },
    chinVertex: 152,
    sizeLandmarks: { right: 234, left: 454, top: 10, bottom: 152 },
    standardSize: { widthMm: round2(P[454 * 3] - P[234 * 3]), heightMm: round2(P[10 * 3 + 1] - P[152 * 3 + 1]) },
  };

  const model = {
    format: 'cyberspace.face-model',
    version: FACE_MODEL_VERSION,
    units: 'mm',
    frame: 'x right, y up, z toward the viewer; origin = MediaPipe canonical face origin (cm scaled to mm)',
    source: {
      mesh: `${mesh.source.package}@${mesh.source.version} ${mesh.source.file} bytes ${mesh.source.start}..${mesh.source.end}`,
      openTriangles: '@tensorflow-models/face-landmarks-detection@1.0.6 dist/constants.js MEDIAPIPE_FACE_MESH_CONNECTED_KEYPOINTS_PAIRS',
      license: 'MediaPipe canonical face mesh: Apache-2.0 (Google LLC). Authored parts, markers and rules: this project.',
      generator: 'node scripts/face/build-face-model.js',
    },
    counts: { vertices: positions.length / 3, triangles: triangles.length / 3, expressionMarkers: EXPRESSION_MARKERS.length, mouthMarkers: MOUTH_MARKERS.length },
    parts: partTable,
    positions: positions.map(round2),
    uvs: uvs.map(round4),
    colors: colors.map((c) => Math.round(c * 1000) / 1000),
    layer: layers,
    jawWeight: jawWeight.map(round4),
    triangles,
    regions,
    rig,
    eyes: [
      { part: 'eyeball_r', centre: er.c.map(round2), radiusMm: er.R },
      { part: 'eyeball_l', centre: el.c.map(round2), radiusMm: el.R },
    ],
    mouthControlPoints: MOUTH_PARAMETERS.map(({ name, vertex, axis }) => ({ name, vertex, axis })),
    markers: {
      expression: EXPRESSION_MARKERS.map(([name, vertex]) => ({ name, vertex })),
      mouth: MOUTH_MARKERS.map(([name, vertex]) => ({ name, vertex })),
    },
    mouthRules: {
      units: 'mm of marker displacement per mm of mouth parameter',
      displacements: mouthRules(pos, jawOpenField),
    },
  };
  const rounded = model.positions;
  return { model, mouth: buildMouthJson(rounded) };
}

function main() {
  const check = process.argv.includes('--check');
  const { model, mouth } = buildFaceModel();
  const outputs = [
    ['static/models/face-model.json', formatJson(model) + '\n'],
    ['static/models/mouth.json', formatJson(mouth) + '\n'],
  ];
  let stale = 0;
  for (const [rel, text] of outputs) {
    const file = join(ROOT, rel);
    let old = null;
    try { old = readFileSync(file, 'utf8'); } catch { /* first build */ }
    if (check) {
      if (old !== text) { console.error(`[face] ${rel} is out of date`); stale++; }
    } else if (old !== text) {
      writeFileSync(file, text);
      console.log(`[face] wrote ${rel} (${text.length} bytes)`);
    } else {
      console.log(`[face] ${rel} unchanged`);
    }
  }
  console.log(`[face] ${model.counts.vertices} vertices, ${model.counts.triangles} triangles`);
  if (stale) process.exit(1);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) main();
