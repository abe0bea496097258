/**
 * Multinomial logistic (softmax) regression trained with mini-batch Adam, for the speaker
 * model's classifiers. Features are standardised for training and the scaling is folded back
 * into the returned weights, so that scores are `w · x + b` on raw features.
 * @module tools/lipsync/softmax-regression
 */
import { seededRandom } from '../../web/world/seeded-random.js';

/**
 * @param {Float32Array} xs n x d features, row-major
 * @param {Int8Array|number[]} ys n class indices (0..k-1)
 * @param {number} d
 * @param {number} k
 * @param {object} [o]
 * @param {number} [o.epochs=8]
 * @param {number} [o.batch=256]
 * @param {number} [o.lr=0.01]
 * @param {number} [o.l2=1e-4] weight decay (on standardised features)
 * @param {number[]} [o.classWeight] per-class loss weight (default 1)
 * @param {number} [o.seed=1]
 * @param {(epoch:number, loss:number) => void} [o.onEpoch]
 * @returns {{w: Float32Array, b: Float32Array}} k x d weights and k biases on raw features
 */
export function trainSoftmax(xs, ys, d, k, { epochs = 8, batch = 256, lr = 0.01, l2 = 1e-4, classWeight, seed = 1, onEpoch } = {}) {
  const n = ys.length;
  const mu = new Float64Array(d);
  const sd = new Float64Array(d);
  for (let i = 0; i < n; i++) for (let j = 0; j < d; j++) mu[j] += xs[i * d + j] / n;
  for (let i = 0; i < n; i++) for (let j = 0; j < d; j++) sd[j] += (xs[i * d + j] - mu[j]) ** 2 / n;
  for (let j = 0; j < d; j++) sd[j] = Math.sqrt(sd[j]) || 1;
  const w = new Float64Array(k * d);
  const b = new Float64Array(k);
  const mw = new Float64Array(k * d); const vw = new Float64Array(k * d);
  const mb = new Float64Array(k); const vb = new Float64Array(k);
  const gw = new Float64Array(k * d); const gb = new Float64Array(k);
  const order = Int32Array.from({ length: n }, (_, i) => i);
  const rand = seededRandom(seed);
  const z = new Float64Array(d);
  const p = new Float64Array(k);
  let t = 0;
  const b1 = 0.9; const b2 = 0.999;
  for (let e = 0; e < epochs; e++) {
    for (let i = n - 1; i > 0; i--) { const j = Math.floor(rand() * (i + 1)); [order[i], order[j]] = [order[j], order[i]]; }
    let loss = 0;
    const rate = lr * (e < epochs - 2 ? 1 : 0.3);
    for (let s = 0; s < n; s += batch) {
      gw.fill(0); gb.fill(0);
      const end = Math.min(n, s + batch);
      for (let q = s; q < end; q++) {
        const i = order[q];
        for (let j = 0; j < d; j++) z[j] = (xs[i * d + j] - mu[j]) / sd[j];
        let top = -Infinity;
        for (let c = 0; c < k; c++) {
          let v = b[c];
          const row = c * d;
          for (let j = 0; j < d; j++) v += w[row + j] * z[j];
          p[c] = v;
          if (v > top) top = v;
        }
        let sum = 0;
        for (let c = 0; c < k; c++) { p[c] = Math.exp(p[c] - top); sum += p[c]; }
        const y = ys[i];
        const cw = classWeight ? classWeight[y] : 1;
        loss -= cw * Math.log(p[y] / sum + 1e-12);
        for (let c = 0; c < k; c++) {
          const g = cw * (p[c] / sum - (c === y ? 1 : 0));
          gb[c] += g;
          const row = c * d;
          for (let j = 0; j < d; j++) gw[row + j] += g * z[j];
        }
      }
      const m = end - s;
      t++;
      const c1 = 1 - b1 ** t; const c2 = 1 - b2 ** t;
      for (let q = 0; q < k * d; q++) {
        const g = gw[q] / m + l2 * w[q];
        mw[q] = b1 * mw[q] + (1 - b1) * g; vw[q] = b2 * vw[q] + (1 - b2) * g * g;
        w[q] -= rate * (mw[q] / c1) / (Math.sqrt(vw[q] / c2) + 1e-8);
      }
      for (let c = 0; c < k; c++) {
        const g = gb[c] / m;
        mb[c] = b1 * mb[c] + (1 - b1) * g; vb[c] = b2 * vb[c] + (1 - b2) * g * g;
        b[c] -= rate * (mb[c] / c1) / (Math.sqrt(vb[c] / c2) + 1e-8);
      }
    }
    onEpoch?.(e, loss / n);
  }
  // Fold the standardisation in: w' = w / sd, b' = b - sum(w * mu / sd).
  const W = new Float32Array(k * d);
  const B = new Float32Array(k);
  for (let c = 0; c < k; c++) {
    let off = b[c];
    for (let j = 0; j < d; j++) { W[c * d + j] = w[c * d + j] / sd[j]; off -= w[c * d + j] * mu[j] / sd[j]; }
    B[c] = off;
  }
  return { w: W, b: B };
}
