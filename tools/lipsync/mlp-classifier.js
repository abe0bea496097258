/**
 * A one-hidden-layer classifier (tanh hidden units, softmax output) trained with mini-batch
 * Adam on cross-entropy. Inputs are standardised for training; the scaling is folded into the
 * first layer of the returned weights, so that it runs on raw features.
 * @module tools/lipsync/mlp-classifier
 */
import { seededRandom } from '../../web/world/seeded-random.js';

/**
 * @param {Float32Array} xs n x d features
 * @param {Int8Array} ys n classes
 * @param {number} d
 * @param {number} k classes
 * @param {object} [o]
 * @param {number} [o.hidden=64]
 * @param {number} [o.epochs=6]
 * @param {number} [o.batch=128]
 * @param {number} [o.lr=0.003]
 * @param {number} [o.l2=1e-5]
 * @param {number} [o.seed=1]
 * @param {(epoch:number, loss:number) => void} [o.onEpoch]
 * @returns {{d:number, h:number, k:number, w1:Float32Array, b1:Float32Array, w2:Float32Array, b2:Float32Array}}
 *   w1 h x d, w2 k x h (row-major); logits = w2 tanh(w1 x + b1) + b2
 */
export function trainMlp(xs, ys, d, k, { hidden: h = 64, epochs = 6, batch = 128, lr = 0.003, l2 = 1e-5, seed = 1, onEpoch } = {}) {
  const n = ys.length;
  const mu = new Float64Array(d);
  const sd = new Float64Array(d);
  for (let i = 0; i < n; i++) for (let j = 0; j < d; j++) mu[j] += xs[i * d + j] / n;
  for (let i = 0; i < n; i++) for (let j = 0; j < d; j++) sd[j] += (xs[i * d + j] - mu[j]) ** 2 / n;
  for (let j = 0; j < d; j++) sd[j] = Math.sqrt(sd[j]) || 1;
  const rand = seededRandom(seed);
  const gauss = () => Math.sqrt(-2 * Math.log(rand() + 1e-12)) * Math.cos(2 * Math.PI * rand());
  const P = {
    w1: Float64Array.from({ length: h * d }, () => gauss() / Math.sqrt(d)),
    b1: new Float64Array(h),
    w2: Float64Array.from({ length: k * h }, () => gauss() / Math.sqrt(h)),
    b2: new Float64Array(k),
  };
  const names = Object.keys(P);
  const G = Object.fromEntries(names.map((q) => [q, new Float64Array(P[q].length)]));
  const M = Object.fromEntries(names.map((q) => [q, new Float64Array(P[q].length)]));
  const V = Object.fromEntries(names.map((q) => [q, new Float64Array(P[q].length)]));
  const order = Int32Array.from({ length: n }, (_, i) => i);
  const z = new Float64Array(d); const a = new Float64Array(h); const dh = new Float64Array(h); const p = new Float64Array(k);
  let t = 0;
  for (let e = 0; e < epochs; e++) {
    for (let i = n - 1; i > 0; i--) { const j = Math.floor(rand() * (i + 1)); [order[i], order[j]] = [order[j], order[i]]; }
    let loss = 0;
    const rate = lr * (e < epochs - 2 ? 1 : 0.3);
    for (let s = 0; s < n; s += batch) {
      for (const q of names) G[q].fill(0);
      const end = Math.min(n, s + batch);
      for (let qi = s; qi < end; qi++) {
        const i = order[qi];
        for (let j = 0; j < d; j++) z[j] = (xs[i * d + j] - mu[j]) / sd[j];
        for (let u = 0; u < h; u++) {
          let v = P.b1[u];
          const row = u * d;
          for (let j = 0; j < d; j++) v += P.w1[row + j] * z[j];
          a[u] = Math.tanh(v);
        }
        let top = -Infinity;
        for (let c = 0; c < k; c++) {
          let v = P.b2[c];
          for (let u = 0; u < h; u++) v += P.w2[c * h + u] * a[u];
          p[c] = v; if (v > top) top = v;
        }
        let sum = 0;
        for (let c = 0; c < k; c++) { p[c] = Math.exp(p[c] - top); sum += p[c]; }
        const y = ys[i];
        loss -= Math.log(p[y] / sum + 1e-12);
        dh.fill(0);
        for (let c = 0; c < k; c++) {
          const g = p[c] / sum - (c === y ? 1 : 0);
          G.b2[c] += g;
          for (let u = 0; u < h; u++) { G.w2[c * h + u] += g * a[u]; dh[u] += g * P.w2[c * h + u]; }
        }
        for (let u = 0; u < h; u++) {
          const g = dh[u] * (1 - a[u] * a[u]);
          G.b1[u] += g;
          const row = u * d;
          for (let j = 0; j < d; j++) G.w1[row + j] += g * z[j];
        }
      }
      const m = end - s;
      t++;
      const c1 = 1 - 0.9 ** t; const c2 = 1 - 0.999 ** t;
      for (const q of names) {
        const w = P[q]; const g = G[q]; const mm = M[q]; const vv = V[q];
        const decay = q[0] === 'w' ? l2 : 0;
        for (let r = 0; r < w.length; r++) {
          const gr = g[r] / m + decay * w[r];
          mm[r] = 0.9 * mm[r] + 0.1 * gr; vv[r] = 0.999 * vv[r] + 0.001 * gr * gr;
          w[r] -= rate * (mm[r] / c1) / (Math.sqrt(vv[r] / c2) + 1e-8);
        }
      }
    }
    onEpoch?.(e, loss / n);
  }
  const w1 = new Float32Array(h * d);
  const b1 = new Float32Array(h);
  for (let u = 0; u < h; u++) {
    let off = P.b1[u];
    for (let j = 0; j < d; j++) { w1[u * d + j] = P.w1[u * d + j] / sd[j]; off -= P.w1[u * d + j] * mu[j] / sd[j]; }
    b1[u] = off;
  }
  return { d, h, k, w1, b1, w2: Float32Array.from(P.w2), b2: Float32Array.from(P.b2) };
}

/**
 * Logits of the classifier for one input.
 * @param {ReturnType<typeof trainMlp>} net
 * @param {ArrayLike<number>} x
 * @param {Float64Array} out k logits
 */
export function mlpLogits(net, x, out) {
  const { d, h, k, w1, b1, w2, b2 } = net;
  const a = new Float64Array(h);
  for (let u = 0; u < h; u++) {
    let v = b1[u];
    for (let j = 0; j < d; j++) v += w1[u * d + j] * x[j];
    a[u] = Math.tanh(v);
  }
  for (let c = 0; c < k; c++) {
    let v = b2[c];
    for (let u = 0; u < h; u++) v += w2[c * h + u] * a[u];
    out[c] = v;
  }
  return out;
}
