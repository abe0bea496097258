/**
 * Driving a VRM avatar from what drives the built-in face (issue 21, import): the 13 mouth values
 * (static/models/mouth.json order, mm) and the AU intensities the face shows now (the emotion's
 * envelope and the blinks included: web/render/face/avatar-face.js `update()` gives both) become
 * VRM expression weights. Same inputs at the same moments, so a VRM avatar keeps the built-in
 * face's timing.
 *
 * - Vowels: the mouth's offset from the closed mouth is split into the five key shapes by
 *   non-negative least squares: a mouth made as Σ p_k key_k (the voice network's posteriors
 *   weighting the key shapes) gives back aa..oh = p_a..p_o.
 * - Emotions: the AUs (all but AU43) are split the same way into the four preset emotions'
 *   AU vectors (happy, angry, sad, surprised, from the user's emotion set): anger at intensity e
 *   gives angry = e; disgust, fear and custom emotions land on the presets their AUs resemble.
 * - Blink: AU43 beyond what the emotions already close (sadness lowers the lids a little).
 *
 * Plain data, no DOM, no three.js.
 * @module web/vrm/vrm-drive
 */
import { VOWEL_PRESETS, EMOTION_PRESETS, BLINK_AU } from './vrm-expressions.js';

/** Solves the square system A x = b by Gaussian elimination with partial pivoting; null if singular. */
function solve(A, b) {
  const n = b.length;
  const M = A.map((row, i) => [...row, b[i]]);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(M[r][c]) > Math.abs(M[p][c])) p = r;
    if (Math.abs(M[p][c]) < 1e-12) return null;
    [M[c], M[p]] = [M[p], M[c]];
    for (let r = c + 1; r < n; r++) {
      const f = M[r][c] / M[c][c];
      for (let k = c; k <= n; k++) M[r][k] -= f * M[c][k];
    }
  }
  const x = new Array(n).fill(0);
  for (let r = n - 1; r >= 0; r--) {
    let v = M[r][n];
    for (let k = r + 1; k < n; k++) v -= M[r][k] * x[k];
    x[r] = v / M[r][r];
  }
  return x;
}

/** Inverts a small symmetric matrix (Gauss-Jordan); null if singular. */
function invert(A) {
  const n = A.length;
  const M = A.map((row, i) => [...row, ...row.map((_, j) => (i === j ? 1 : 0))]);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(M[r][c]) > Math.abs(M[p][c])) p = r;
    if (Math.abs(M[p][c]) < 1e-12) return null;
    [M[c], M[p]] = [M[p], M[c]];
    const d = M[c][c];
    for (let k = 0; k < 2 * n; k++) M[c][k] /= d;
    for (let r = 0; r < n; r++) {
      if (r === c) continue;
      const f = M[r][c];
      if (f) for (let k = 0; k < 2 * n; k++) M[r][k] -= f * M[c][k];
    }
  }
  return M.map((row) => row.slice(n));
}

/**
 * A solver of the non-negative least squares problem min |Σ w_k c_k − t|² over w ≥ 0 for fixed
 * columns, exact: with 4-5 columns every subset's normal equations are inverted once here, and a
 * solve tries each subset (x = G⁻¹ Cᵀt; the best feasible one has the least |t|² − x·Cᵀt). The
 * key shapes are too alike for a coordinate descent to settle in a few hundred sweeps.
 * @param {number[][]} columns at most 10
 * @returns {(target: ArrayLike<number>) => number[]} w for a target
 */
export function nnlsSolver(columns) {
  const n = columns.length;
  if (n > 10) throw new Error(`nnls: ${n} columns, at most 10`);
  const dot = (a, b) => a.reduce((s, x, i) => s + x * b[i], 0);
  const G = columns.map((a) => columns.map((b) => dot(a, b)));
  const subsets = [];
  for (let mask = 1; mask < 1 << n; mask++) {
    const idx = [];
    for (let k = 0; k < n; k++) if (mask & (1 << k)) idx.push(k);
    const inv = invert(idx.map((i) => idx.map((j) => G[i][j])));
    if (inv) subsets.push({ idx, inv });
  }
  const h = new Float64Array(n);
  return (target) => {
    for (let k = 0; k < n; k++) {
      const c = columns[k];
      let v = 0;
      for (let i = 0; i < c.length; i++) v += c[i] * target[i];
      h[k] = v;
    }
    let best = null;
    let bestGain = 1e-12; // |t|² − cost: the empty subset gains 0
    let bestX = null;
    for (const { idx, inv } of subsets) {
      let gain = 0;
      let feasible = true;
      const x = new Array(idx.length);
      for (let a = 0; a < idx.length; a++) {
        let v = 0;
        for (let b = 0; b < idx.length; b++) v += inv[a][b] * h[idx[b]];
        if (v < 0) { feasible = false; break; }
        x[a] = v;
        gain += v * h[idx[a]];
      }
      if (feasible && gain > bestGain) { bestGain = gain; best = idx; bestX = x; }
    }
    const w = new Array(n).fill(0);
    if (best) best.forEach((k, a) => { w[k] = bestX[a]; });
    return w;
  };
}

/**
 * Non-negative least squares for one target (see nnlsSolver).
 * @param {number[][]} columns
 * @param {number[]} target
 * @returns {number[]}
 */
export function nnls(columns, target) {
  return nnlsSolver(columns)(target);
}

const clamp01 = (x) => Math.min(1, Math.max(0, x));

const VOWELS = Object.keys(VOWEL_PRESETS);
const vowelSolvers = new WeakMap();

/**
 * The five vowel weights of a mouth (the solver is made once per mouth.json).
 * @param {ArrayLike<number>} mouth 13 values, mm
 * @param {object} mouthJson static/models/mouth.json
 * @returns {{aa: number, ih: number, ou: number, ee: number, oh: number}} each 0..1
 */
export function vowelWeights(mouth, mouthJson) {
  const closed = mouthJson.keyShapes.closed;
  let solve = vowelSolvers.get(mouthJson);
  if (!solve) {
    solve = nnlsSolver(VOWELS.map((n) => mouthJson.keyShapes[VOWEL_PRESETS[n]].map((v, i) => v - closed[i])));
    vowelSolvers.set(mouthJson, solve);
  }
  const w = solve(closed.map((c, i) => (Number.isFinite(mouth[i]) ? mouth[i] : c) - c));
  return { aa: clamp01(w[0]), ih: clamp01(w[1]), ou: clamp01(w[2]), ee: clamp01(w[3]), oh: clamp01(w[4]) };
}

const PRESETS = Object.keys(EMOTION_PRESETS);
const emotionSolvers = new WeakMap();

/**
 * The emotion presets' weights and the blink for the AUs shown now (the solver is made once per
 * emotion set object: pass the same object every frame).
 * @param {Record<string, number>} aus
 * @param {{emotions: Record<string, {aus: Record<string, number>}>}} emotionSet
 * @returns {{happy: number, angry: number, sad: number, surprised: number, blink: number}}
 */
export function emotionWeights(aus, emotionSet) {
  let solver = emotionSolvers.get(emotionSet);
  if (!solver) {
    const defs = PRESETS.map((p) => emotionSet.emotions[EMOTION_PRESETS[p]]?.aus ?? {});
    // AUs no preset uses add the same to every candidate's error: they cannot change the weights
    const names = [...new Set(defs.flatMap((d) => Object.keys(d)))].filter((a) => a !== BLINK_AU).sort();
    solver = { defs, names, solve: nnlsSolver(defs.map((d) => names.map((a) => d[a] ?? 0))) };
    emotionSolvers.set(emotionSet, solver);
  }
  const { defs, names, solve } = solver;
  const presets = PRESETS;
  const w = solve(names.map((a) => aus[a] ?? 0)).map(clamp01);
  const out = Object.fromEntries(presets.map((p, k) => [p, w[k]]));
  const closedByEmotions = defs.reduce((s, d, k) => s + w[k] * (d[BLINK_AU] ?? 0), 0);
  out.blink = clamp01((aus[BLINK_AU] ?? 0) - closedByEmotions);
  return out;
}

/**
 * Every weight to set on a VRM avatar this frame.
 * @param {{aus?: Record<string, number>, mouth?: ArrayLike<number>}} shown what the built-in face
 *   would show (AvatarFace.update's result)
 * @param {{mouthJson: object, emotionSet: object}} o
 * @returns {Record<string, number>} aa ih ou ee oh happy angry sad surprised blink
 */
export function vrmExpressionWeights({ aus = {}, mouth } = {}, { mouthJson, emotionSet }) {
  return { ...vowelWeights(mouth ?? mouthJson.keyShapes.closed, mouthJson), ...emotionWeights(aus, emotionSet) };
}
