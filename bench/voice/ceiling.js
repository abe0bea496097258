#!/usr/bin/env node
/**
 * Diagnostic, not part of the product: how far the core's features can carry on the real test
 * recordings at all. Every classifier here is trained on labelled frames of the real voices
 * themselves (an oracle the product can never have), and scored on tokens it did not see:
 *
 * - per speaker, leave one token out: the speaker's own vowels in words (not the isolated
 *   enrolment vowels) as training data, for nearest class mean, a shared-covariance Gaussian
 *   (linear discriminant) and 5 nearest neighbours; a 20-64-5 network (five folds of
 *   consecutive tokens); and the linear discriminant on five frames of context (i-2 .. i+2,
 *   160 ms, which the product's single-frame network does not see);
 * - across speakers, leave one speaker out: every other real speaker's frames (each speaker's
 *   cepstral mean over its voiced frames subtracted), for the linear discriminant and for a
 *   20-20-5 network of the product's size (tanh hidden layer, softmax output);
 * - from the enrolment alone, as the product: the five enrolment vowels as templates
 *   (nearest, Euclidean) and as class means with the other speakers' shared covariance.
 *
 * The features are the core's own: 20 LPC cepstra of each 32 ms frame (hop 32 ms, onset frames
 * off), from the shipped wasm. Labels and tokens are those of `npm run eval:lipsync`
 * (bench/voice/corpora.js, bench/voice/eval.js frameLabels). Figures: docs/benchmarks-voice.md.
 * Usage: node bench/voice/ceiling.js [--features lpc|mfcc] (about 30 s)
 * @module bench/voice/ceiling
 */
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createCore } from '../../tools/lipsync/analysis.js';
import { KLETTRES_VOICES, REAL_DEV_VOICES, REAL_VOICES, VOWEL_ORDER, asteriskHeldOut, asteriskWords, klettresHeldOut } from './corpora.js';
import { frameLabels } from './eval.js';
import { mulberry32 } from './formant-synth.js';

const D = 20;
const K = VOWEL_ORDER.length;
/** `--features mfcc`: 20 mel-frequency cepstra (40 bands to 8 kHz) of the same 32 ms windows
 * instead of the core's LPC cepstra, to tell the features' share of the error from the labels'. */
const FEATURES = process.argv.includes('--features') ? process.argv[process.argv.indexOf('--features') + 1] : 'lpc';
if (!['lpc', 'mfcc'].includes(FEATURES)) throw new Error('--features takes lpc or mfcc');

/** In-place radix-2 FFT of (re, im), length a power of two. */
export function fft(re, im) {
  const n = re.length;
  for (let i = 1, j = 0; i < n; i++) {
    let bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      [re[i], re[j]] = [re[j], re[i]];
      [im[i], im[j]] = [im[j], im[i]];
    }
  }
  for (let len = 2; len <= n; len <<= 1) {
    const a = (-2 * Math.PI) / len;
    for (let i = 0; i < n; i += len) {
      for (let k = 0; k < len / 2; k++) {
        const wr = Math.cos(a * k);
        const wi = Math.sin(a * k);
        const xr = re[i + k + len / 2] * wr - im[i + k + len / 2] * wi;
        const xi = re[i + k + len / 2] * wi + im[i + k + len / 2] * wr;
        re[i + k + len / 2] = re[i + k] - xr;
        im[i + k + len / 2] = im[i + k] - xi;
        re[i + k] += xr;
        im[i + k] += xi;
      }
    }
  }
}

/** 20 MFCC (c1..c20) of the 32 ms window centred at `t` seconds of `x` (rate `rate`). */
export function mfcc(x, rate, t) {
  const len = Math.round(0.032 * rate);
  const start = Math.round(t * rate) - (len >> 1);
  let n = 1;
  while (n < len) n <<= 1;
  const re = new Float64Array(n);
  const im = new Float64Array(n);
  for (let i = 0; i < len; i++) {
    const j = start + i;
    const v = j >= 1 && j < x.length ? x[j] - 0.97 * x[j - 1] : 0;
    re[i] = v * (0.54 - 0.46 * Math.cos((2 * Math.PI * i) / (len - 1)));
  }
  fft(re, im);
  const mel = (f) => 2595 * Math.log10(1 + f / 700);
  const B = 40;
  const top = mel(Math.min(8000, rate / 2));
  const edges = Array.from({ length: B + 2 }, (_, i) => 700 * (10 ** ((top * i) / (B + 1) / 2595) - 1));
  const bands = new Float64Array(B);
  for (let k = 1; k < n / 2; k++) {
    const f = (k * rate) / n;
    const p = re[k] * re[k] + im[k] * im[k];
    for (let b = 0; b < B; b++) {
      if (f > edges[b] && f < edges[b + 2]) bands[b] += p * (f < edges[b + 1] ? (f - edges[b]) / (edges[b + 1] - edges[b]) : (edges[b + 2] - f) / (edges[b + 2] - edges[b + 1]));
    }
  }
  const lb = Array.from(bands, (v) => Math.log(v + 1e-10));
  return Array.from({ length: D }, (_, c) => lb.reduce((s, v, b) => s + v * Math.cos((Math.PI * (c + 1) * (b + 0.5)) / B), 0) * Math.sqrt(2 / B));
}

/** The feature vector of one core frame of `x`: its LPC cepstra, or (`--features mfcc`) the MFCC
 * of the same window. */
function feature(frame, x, rateHz) {
  return FEATURES === 'mfcc' ? mfcc(x, rateHz, frame.t) : Array.from(frame.cepstrum);
}

/** The core's frames of `x` (generic weights, onset frames off: every frame on the hop). */
function analyse(rateHz, x) {
  const core = createCore(rateHz, { onset: false });
  try {
    return core.push(x);
  } finally {
    core.destroy();
  }
}

/** Scored vowel frames of one item: features, class, token (span index), where in its vowel
 * span (fifths) and the features of frames i-2 .. i+2. */
function itemFrames(it) {
  const frames = analyse(it.rateHz, it.test);
  const labels = frameLabels(it.spans, frames, it.rateHz);
  const out = [];
  frames.forEach((f, i) => {
    const l = labels[i];
    if (!l || l === 'closed') return;
    const a = (f.t - 0.016) * it.rateHz;
    const token = it.spans.findIndex((s) => a >= s.start && a < s.end);
    const sp = it.spans[token];
    const pos = Math.min(4, Math.floor((5 * (f.t * it.rateHz - sp.start)) / (sp.end - sp.start)));
    // Frames i-2 .. i+2 of the item (clamped at its ends), for the context oracle.
    const ctx = [-2, -1, 0, 1, 2].flatMap((d) => feature(frames[Math.min(frames.length - 1, Math.max(0, i + d))], it.test, it.rateHz));
    out.push({ pos, ctx, x: feature(f, it.test, it.rateHz), y: VOWEL_ORDER.indexOf(l), token: `${it.name}/${token}` });
  });
  return out;
}

const zeros = (n) => new Array(n).fill(0);

/** Solves A x = b (A n x n, copied) by Gaussian elimination with partial pivoting. */
export function solve(A, b) {
  const n = b.length;
  const M = A.map((r, i) => [...r, b[i]]);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(M[r][c]) > Math.abs(M[p][c])) p = r;
    [M[c], M[p]] = [M[p], M[c]];
    for (let r = c + 1; r < n; r++) {
      const f = M[r][c] / M[c][c];
      for (let k = c; k <= n; k++) M[r][k] -= f * M[c][k];
    }
  }
  const x = zeros(n);
  for (let r = n - 1; r >= 0; r--) {
    let s = M[r][n];
    for (let k = r + 1; k < n; k++) s -= M[r][k] * x[k];
    x[r] = s / M[r][r];
  }
  return x;
}

/** Cepstra of the five enrolment vowels (the voiced runs of the enrolment recording), or null. */
function enrolmentRuns(it) {
  if (!it.enroll) return null;
  const frames = analyse(it.rateHz, it.enroll);
  const runs = [];
  let cur = null;
  for (const f of frames) {
    if (f.gate >= 0.5) {
      if (!cur) runs.push((cur = []));
      cur.push(feature(f, it.enroll, it.rateHz));
    } else cur = null;
  }
  return runs.length === 5 ? runs : null;
}

/** Class means (null for a class without frames). */
export function means(train) {
  const D = train[0].x.length;
  const m = Array.from({ length: K }, () => zeros(D));
  const n = zeros(K);
  for (const f of train) {
    n[f.y]++;
    for (let k = 0; k < D; k++) m[f.y][k] += f.x[k];
  }
  return m.map((v, c) => (n[c] ? v.map((s) => s / n[c]) : null));
}

export function nearestMean(train) {
  const m = means(train);
  return (x) => argmin(m.map((c) => (c ? dist2(c, x) : Infinity)));
}

/** Within-class covariance of `train` around its own class means, shrunk 10 % towards its diagonal. */
function sharedCovariance(train) {
  const D = train[0].x.length;
  const m = means(train);
  const S = Array.from({ length: D }, () => zeros(D));
  for (const f of train) {
    const d = f.x.map((v, k) => v - m[f.y][k]);
    for (let i = 0; i < D; i++) for (let j = 0; j < D; j++) S[i][j] += d[i] * d[j];
  }
  for (let i = 0; i < D; i++) for (let j = 0; j < D; j++) S[i][j] = (S[i][j] / train.length) * (i === j ? 1 : 0.9);
  for (let i = 0; i < D; i++) S[i][i] += 1e-6;
  return S;
}

/** Linear discriminant with equal priors: class means `m` (default those of `train`; null for a
 * class never seen) and the shared covariance of `train`. */
export function lda(train, m = means(train)) {
  const S = sharedCovariance(train);
  const w = m.map((c) => (c ? solve(S, c) : null));
  const b = m.map((c, i) => (c ? -0.5 * dot(c, w[i]) : 0));
  return (x) => argmin(w.map((wi, c) => (wi ? -(dot(wi, x) + b[c]) : Infinity)));
}

export function knn(train, k = 5) {
  return (x) => {
    const best = [];
    for (const f of train) {
      const d = dist2(f.x, x);
      if (best.length < k || d < best[best.length - 1][0]) {
        best.push([d, f.y]);
        best.sort((p, q) => p[0] - q[0]);
        if (best.length > k) best.pop();
      }
    }
    const votes = zeros(K);
    best.forEach(([, y], r) => (votes[y] += 1 + 1e-3 * (k - r)));
    return argmin(votes.map((v) => -v));
  };
}

/** A D-H-5 network (tanh, softmax), inputs standardised on the training frames; Adam. */
export function mlp(train, { H = 20, epochs = 40, seed = 1 } = {}) {
  const D = train[0].x.length;
  const rnd = mulberry32(seed);
  const mu = zeros(D);
  const sd = zeros(D);
  for (const f of train) f.x.forEach((v, k) => (mu[k] += v / train.length));
  for (const f of train) f.x.forEach((v, k) => (sd[k] += (v - mu[k]) ** 2 / train.length));
  sd.forEach((v, k) => (sd[k] = Math.sqrt(v) || 1));
  const P = [
    Array.from({ length: H * D }, () => (rnd() * 2 - 1) * Math.sqrt(3 / D)),
    zeros(H),
    Array.from({ length: K * H }, () => (rnd() * 2 - 1) * Math.sqrt(3 / H)),
    zeros(K),
  ];
  const Mo = P.map((p) => zeros(p.length));
  const Vo = P.map((p) => zeros(p.length));
  const norm = (x) => x.map((v, k) => (v - mu[k]) / sd[k]);
  const fwd = (z) => {
    const h = zeros(H);
    for (let j = 0; j < H; j++) {
      let s = P[1][j];
      for (let k = 0; k < D; k++) s += P[0][j * D + k] * z[k];
      h[j] = Math.tanh(s);
    }
    const o = zeros(K);
    for (let c = 0; c < K; c++) {
      let s = P[3][c];
      for (let j = 0; j < H; j++) s += P[2][c * H + j] * h[j];
      o[c] = s;
    }
    return { h, o };
  };
  const data = train.map((f) => ({ z: norm(f.x), y: f.y }));
  let t = 0;
  for (let ep = 0; ep < epochs; ep++) {
    for (let i = data.length - 1; i > 0; i--) {
      const j = Math.floor(rnd() * (i + 1));
      [data[i], data[j]] = [data[j], data[i]];
    }
    for (let s = 0; s < data.length; s += 32) {
      const G = P.map((p) => zeros(p.length));
      const batch = data.slice(s, s + 32);
      for (const { z, y } of batch) {
        const { h, o } = fwd(z);
        const mx = Math.max(...o);
        const e = o.map((v) => Math.exp(v - mx));
        const se = e.reduce((a, v) => a + v, 0);
        const go = e.map((v, c) => v / se - (c === y ? 1 : 0));
        const gh = zeros(H);
        for (let c = 0; c < K; c++) {
          G[3][c] += go[c];
          for (let j = 0; j < H; j++) {
            G[2][c * H + j] += go[c] * h[j];
            gh[j] += go[c] * P[2][c * H + j];
          }
        }
        for (let j = 0; j < H; j++) {
          const g = gh[j] * (1 - h[j] * h[j]);
          G[1][j] += g;
          for (let k = 0; k < D; k++) G[0][j * D + k] += g * z[k];
        }
      }
      t++;
      const lr = 3e-3;
      P.forEach((p, q) => {
        for (let i = 0; i < p.length; i++) {
          const g = G[q][i] / batch.length;
          Mo[q][i] = 0.9 * Mo[q][i] + 0.1 * g;
          Vo[q][i] = 0.999 * Vo[q][i] + 0.001 * g * g;
          p[i] -= (lr * (Mo[q][i] / (1 - 0.9 ** t))) / (Math.sqrt(Vo[q][i] / (1 - 0.999 ** t)) + 1e-8);
        }
      });
    }
  }
  return (x) => argmin(fwd(norm(x)).o.map((v) => -v));
}

function argmin(v) {
  let b = 0;
  for (let i = 1; i < v.length; i++) if (v[i] < v[b]) b = i;
  return b;
}
const dot = (a, b) => a.reduce((s, v, i) => s + v * b[i], 0);
const dist2 = (a, b) => a.reduce((s, v, i) => s + (v - b[i]) ** 2, 0);

/** Per speaker, five folds of consecutive tokens (not every fifth token: syllable lists run
 * ba be bi bo bu, so that would hold out one vowel per fold). Returns [correct, frames]. */
export function perSpeakerFolds(frames, make) {
  const tokens = [...new Set(frames.map((f) => f.token))];
  const fold = new Map(tokens.map((t, i) => [t, Math.floor((5 * i) / tokens.length)]));
  const r = [0, 0];
  for (let k = 0; k < 5; k++) {
    const test = frames.filter((f) => fold.get(f.token) === k);
    const train = frames.filter((f) => fold.get(f.token) !== k);
    if (!test.length || !train.length) continue;
    const cls = make(train);
    for (const f of test) {
      r[0] += cls(f.x) === f.y ? 1 : 0;
      r[1]++;
    }
  }
  return r;
}

/** Per speaker, leave one token out. Returns [correct, frames] per classifier. */
export function perSpeaker(frames, makers, byPos) {
  const tokens = [...new Set(frames.map((f) => f.token))];
  const res = Object.fromEntries(Object.keys(makers).map((k) => [k, [0, 0]]));
  for (const tok of tokens) {
    const test = frames.filter((f) => f.token === tok);
    const train = frames.filter((f) => f.token !== tok);
    for (const [k, make] of Object.entries(makers)) {
      const cls = make(train);
      for (const f of test) {
        const out = cls(f.x);
        const ok = out === f.y ? 1 : 0;
        res[k][0] += ok;
        res[k][1]++;
        if (k === 'lda' && byPos) {
          byPos[f.pos][0] += ok;
          byPos[f.pos][1]++;
          byPos.conf[f.y][out]++;
        }
      }
    }
  }
  return res;
}

function main() {
  const t0 = Date.now();
  const real = REAL_VOICES.map((v) => v.voice);
  const items = [...asteriskHeldOut(real), ...asteriskWords(real), ...klettresHeldOut(KLETTRES_VOICES.map((v) => v.voice))];
  const bySpeaker = new Map();
  const enrolOf = new Map();
  for (const it of items) {
    const sp = it.speaker ?? it.name;
    if (!enrolOf.has(sp)) enrolOf.set(sp, enrolmentRuns(it));
    if (!bySpeaker.has(sp)) bySpeaker.set(sp, []);
    bySpeaker.get(sp).push(...itemFrames(it));
  }
  // Each speaker's cepstral mean over its scored frames, for the across-speaker classifiers.
  const centred = new Map();
  for (const [sp, fr] of bySpeaker) {
    const m = zeros(D);
    for (const f of fr) f.x.forEach((v, k) => (m[k] += v / fr.length));
    centred.set(sp, fr.map((f) => ({ ...f, x: f.x.map((v, k) => v - m[k]) })));
  }
  const pct = ([a, n]) => (n ? `${((100 * a) / n).toFixed(1)} %` : '-');
  const rows = [];
  const pools = { held: {}, dev: {} };
  const newPos = () => Object.assign(Array.from({ length: 5 }, () => [0, 0]), { conf: Array.from({ length: K }, () => zeros(K)) });
  const posPools = { held: newPos(), dev: newPos() };
  const add = (pool, k, r) => {
    pool[k] ??= [0, 0];
    pool[k][0] += r[0];
    pool[k][1] += r[1];
  };
  for (const [sp, fr] of bySpeaker) {
    const own = perSpeaker(fr, { mean: nearestMean, lda, knn5: (t) => knn(t, 5) }, posPools[REAL_DEV_VOICES.includes(sp) ? 'dev' : 'held']);
    own.mlp64 = perSpeakerFolds(fr, (t) => mlp(t, { H: 64, epochs: 60 }));
    own.ldaCtx = perSpeaker(fr.map((f) => ({ ...f, x: f.ctx })), { lda }).lda;
    const others = [...centred].filter(([s]) => s !== sp).flatMap(([, f]) => f);
    const test = centred.get(sp);
    const across = {};
    for (const [k, make] of Object.entries({ ldaOthers: lda, mlpOthers: mlp })) {
      const cls = make(others);
      across[k] = [test.reduce((a, f) => a + (cls(f.x) === f.y ? 1 : 0), 0), test.length];
    }
    // Enrolment templates (means of the five enrolment vowels, minus their common mean; the test
    // frames minus the same mean): Euclidean, and with the other speakers' shared covariance.
    const runs = enrolOf.get(sp);
    if (runs) {
      const em = zeros(D);
      const n = runs.reduce((a, r) => a + r.length, 0);
      for (const r of runs) for (const x of r) x.forEach((v, k) => (em[k] += v / n));
      const cent = runs.map((r) => em.map((_, k) => r.reduce((a, x) => a + x[k] - em[k], 0) / r.length));
      // The runs are in enrolment order, a i u e o: VOWEL_ORDER.
      const eu = (x) => argmin(cent.map((c) => dist2(c, x)));
      const mh = lda(others, cent);
      const shifted = fr.map((f) => f.x.map((v, k) => v - em[k]));
      across.enrolEuclid = [fr.reduce((a, f, i) => a + (eu(shifted[i]) === f.y ? 1 : 0), 0), fr.length];
      across.enrolShared = [fr.reduce((a, f, i) => a + (mh(shifted[i]) === f.y ? 1 : 0), 0), fr.length];
    } else {
      across.enrolEuclid = [0, 0];
      across.enrolShared = [0, 0];
    }
    const all = { ...own, ...across };
    const pool = pools[REAL_DEV_VOICES.includes(sp) ? 'dev' : 'held'];
    for (const [k, r] of Object.entries(all)) add(pool, k, r);
    rows.push(`| ${sp} | ${fr.length} | ${new Set(fr.map((f) => f.token)).size} | ${Object.values(all).map(pct).join(' | ')} |`);
    process.stderr.write(`${sp} done (${((Date.now() - t0) / 1000).toFixed(0)} s)\n`);
  }
  const head = '| speaker | vowel frames | tokens | own tokens: nearest mean | own tokens: linear discriminant | own tokens: 5 nearest | own tokens: 20-64-5 network, 5 folds | own tokens, frames i-2..i+2: linear discriminant | other speakers: linear discriminant | other speakers: 20-20-5 network | enrolment templates | enrolment means, covariance of other speakers |\n|---|---|---|---|---|---|---|---|---|---|---|---|';
  const poolRow = (name, p) => `| **${name}** | ${p.mean?.[1] ?? 0} | | ${['mean', 'lda', 'knn5', 'mlp64', 'ldaCtx', 'ldaOthers', 'mlpOthers', 'enrolEuclid', 'enrolShared'].map((k) => `${pct(p[k] ?? [0, 0])} (${(p[k] ?? [0, 0])[1]})`).join(' | ')} |`;
  const posLine = (name, p) => `${name}: ${p.map(pct).join(' / ')}`;
  const confRows = (p) => VOWEL_ORDER.map((v, i) => `| ${v} | ${p.conf[i].join(' | ')} |`).join('\n');
  const tail = `\n\nOwn tokens, linear discriminant, by where the frame lies in its vowel span (first fifth to last):\n${posLine('held-out', posPools.held)}\n${posLine('development', posPools.dev)}\n\nHeld-out confusion (own tokens, linear discriminant):\n\n| true \\ out | ${VOWEL_ORDER.join(' | ')} |\n|---|${VOWEL_ORDER.map(() => '---').join('|')}|\n${confRows(posPools.held)}`;
  console.log(`# How far ${FEATURES === 'mfcc' ? '20 mel-frequency cepstra' : "the core's 20 LPC cepstra"} carry on the real test voices (oracle classifiers)\n\n${head}\n${rows.join('\n')}\n${poolRow('held-out voices pooled', pools.held)}\n${poolRow('development voices pooled', pools.dev)}${tail}\n\n(${((Date.now() - t0) / 1000).toFixed(1)} s)`);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === path.resolve(process.argv[1])) main();
