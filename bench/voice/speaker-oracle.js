#!/usr/bin/env node
/**
 * Diagnostic, not part of the product: where the speaker model's error on the MBROLA development
 * half comes from. For each development voice, vowel frames (the evaluation's labels) are split
 * into five contiguous folds and read with shared-covariance Gaussians whose means and covariance
 * come either from the voice's own in-word frames of the other folds (an oracle the product can
 * never have) or from what the product has: the enrolment vowels (shifted by the model's learned
 * sustained -> in-word shift) and the training speakers' pooled covariance. Features are the
 * model's (mel-warped LPC cepstra of the speaker-dev cache); the five vowels only, no gate.
 * Usage: node bench/voice/speaker-oracle.js (after `node bench/voice/speaker-dev.js` has built its
 * caches; about 1 minute). Findings: docs/research/2026-12-16-speaker-model.md, sixth pass.
 * @module bench/voice/speaker-oracle
 */
import { readFileSync } from 'node:fs';
import { deserialize } from 'node:v8';
import path from 'node:path';
import { DEFAULT_DIR } from '../../tools/lipsync/diphone-corpus.js';
import { PARAMS, enrol, featureMap, train } from '../../tools/lipsync/speaker-model.js';
import { segmentEnrolment } from '../../tools/lipsync/speaker-enrol.js';
import { Scatter, inverseSpd } from '../../tools/lipsync/linalg.js';
import { TRAINING } from '../../tools/lipsync/train-speaker.js';
import { frameLabelsFromPhones } from './mbrola.js';

const D = 20;
const V = ['a', 'i', 'u', 'e', 'o'];
const FOLDS = 5;
const cacheDir = path.join(DEFAULT_DIR, '..');
const items = deserialize(readFileSync(path.join(cacheDir, 'speaker-dev-cache.v8'))).items.filter((i) => i.kind === 'phones');
const model = train(deserialize(readFileSync(path.join(cacheDir, 'speaker-dev-train-1.v8'))), { ...TRAINING.train });
const feat = featureMap({ params: PARAMS });

/** Precision of the shrunk (0.2 towards the mean variance) pooled covariance of `scatters`. */
function pooledPrecision(scatters, d) {
  const within = new Float64Array(d * d);
  let n = 0;
  for (const s of scatters) {
    const c = s.centred();
    for (let i = 0; i < d * d; i++) within[i] += c[i];
    n += s.n;
  }
  let tr = 0;
  for (let i = 0; i < d; i++) tr += within[i * d + i] / n;
  const cov = within.map((v) => 0.8 * v / n);
  for (let i = 0; i < d; i++) cov[i * d + i] += 0.2 * tr / d;
  return inverseSpd(cov, d);
}
function nearest(x, means, prec, d) {
  let best = 0;
  let bq = Infinity;
  means.forEach((m, k) => {
    let q = 0;
    for (let a = 0; a < d; a++) {
      let s = 0;
      for (let b = 0; b < d; b++) s += prec[a * d + b] * (x[b] - m[b]);
      q += s * (x[a] - m[a]);
    }
    if (q < bq) { bq = q; best = k; }
  });
  return best;
}
// The training speakers' pooled within-class precision of the enrolment Gaussians: U^T U.
const U = model.chol;
const trainPrec = new Float64Array(D * D);
for (let i = 0; i < D; i++) for (let j = 0; j < D; j++) for (let k = 0; k < D; k++) trainPrec[i * D + j] += U[k * D + i] * U[k * D + j];

const SYSTEMS = ['own means, own covariance, +-2 frames', 'own means, own covariance', 'own means, training covariance', 'enrolment + shift, own covariance', 'enrolment + shift, training covariance', 'enrolment unshifted, training covariance'];
const tot = SYSTEMS.map(() => [0, 0]);
console.log(`${'voice'.padEnd(14)} ${SYSTEMS.map((_, i) => `(${i + 1})`.padStart(6)).join(' ')}`);
for (const it of items) {
  const fr = it.testFrames.map((f) => feat(f.cep));
  const labels = frameLabelsFromPhones(it.phones, it.testFrames.map((f) => f.t), it.rateHz);
  const em = enrol(model, segmentEnrolment(it.enrolFrames)).enrol.means;
  const enrolMeans = (shifted) => V.map((_, v) => Float64Array.from({ length: D }, (_, i) => em[v * D + i] + (shifted ? model.shift[v * D + i] : 0)));
  const ctx = (n) => {
    const o = new Float64Array(5 * D);
    for (let c = 0; c < 5; c++) o.set(fr[Math.min(fr.length - 1, Math.max(0, n + c - 2))], c * D);
    return o;
  };
  const idx = labels.flatMap((l, n) => (V.includes(l) ? [[V.indexOf(l), n]] : []));
  const ok = SYSTEMS.map(() => 0);
  for (let f = 0; f < FOLDS; f++) {
    const lo = Math.floor(f * idx.length / FOLDS);
    const hi = Math.floor((f + 1) * idx.length / FOLDS);
    const one = V.map(() => new Scatter(D));
    const five = V.map(() => new Scatter(5 * D));
    idx.forEach(([k, n], j) => { if (j < lo || j >= hi) { one[k].add(fr[n]); five[k].add(ctx(n)); } });
    const own1 = one.map((s) => s.mean());
    const own5 = five.map((s) => s.mean());
    const p1 = pooledPrecision(one, D);
    const p5 = pooledPrecision(five, 5 * D);
    for (let j = lo; j < hi; j++) {
      const [k, n] = idx[j];
      const x = fr[n];
      const reads = [
        nearest(ctx(n), own5, p5, 5 * D), nearest(x, own1, p1, D), nearest(x, own1, trainPrec, D),
        nearest(x, enrolMeans(true), p1, D), nearest(x, enrolMeans(true), trainPrec, D), nearest(x, enrolMeans(false), trainPrec, D),
      ];
      reads.forEach((r, s) => { ok[s] += r === k; });
    }
  }
  ok.forEach((o, s) => { tot[s][0] += o; tot[s][1] += idx.length; });
  console.log(`${it.name.padEnd(14)} ${ok.map((o) => (100 * o / idx.length).toFixed(1).padStart(6)).join(' ')}`);
}
console.log(`${'POOLED'.padEnd(14)} ${tot.map(([a, b]) => (100 * a / b).toFixed(1).padStart(6)).join(' ')}`);
SYSTEMS.forEach((s, i) => console.log(`(${i + 1}) ${s}`));
