/**
 * Small dense linear algebra for the speaker-model trainer (Float64Array, row-major n x n):
 * accumulating means and covariances, Cholesky factorisation and inversion of a symmetric
 * positive-definite matrix.
 * @module tools/lipsync/linalg
 */

/**
 * Cholesky factor L (lower triangular, row-major) of a symmetric positive-definite matrix.
 * @param {Float64Array} a n x n
 * @param {number} n
 * @returns {Float64Array} L with a = L L^T
 * @throws {Error} when `a` is not positive definite
 */
export function cholesky(a, n) {
  const l = new Float64Array(n * n);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j <= i; j++) {
      let s = a[i * n + j];
      for (let k = 0; k < j; k++) s -= l[i * n + k] * l[j * n + k];
      if (i === j) {
        if (!(s > 0)) throw new Error(`matrix is not positive definite (pivot ${i}: ${s})`);
        l[i * n + i] = Math.sqrt(s);
      } else {
        l[i * n + j] = s / l[j * n + j];
      }
    }
  }
  return l;
}

/**
 * Inverse of a symmetric positive-definite matrix through its Cholesky factor.
 * @param {Float64Array} a n x n
 * @param {number} n
 * @returns {Float64Array} a^-1 (symmetric)
 */
export function inverseSpd(a, n) {
  const l = cholesky(a, n);
  // inv(L) by forward substitution, then inv(a) = inv(L)^T inv(L).
  const li = new Float64Array(n * n);
  for (let j = 0; j < n; j++) {
    li[j * n + j] = 1 / l[j * n + j];
    for (let i = j + 1; i < n; i++) {
      let s = 0;
      for (let k = j; k < i; k++) s -= l[i * n + k] * li[k * n + j];
      li[i * n + j] = s / l[i * n + i];
    }
  }
  const out = new Float64Array(n * n);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j <= i; j++) {
      let s = 0;
      for (let k = i; k < n; k++) s += li[k * n + i] * li[k * n + j];
      out[i * n + j] = s;
      out[j * n + i] = s;
    }
  }
  return out;
}

/** Running sums for a mean and a scatter matrix of d-dimensional vectors. */
export class Scatter {
  /** @param {number} d dimension */
  constructor(d) {
    this.d = d;
    this.n = 0;
    this.sum = new Float64Array(d);
    this.outer = new Float64Array(d * d);
  }

  /**
   * Adds one vector (optionally weighted).
   * @param {ArrayLike<number>} x
   * @param {number} [w=1]
   */
  add(x, w = 1) {
    const { d, sum, outer } = this;
    this.n += w;
    for (let i = 0; i < d; i++) {
      const xi = w * x[i];
      sum[i] += xi;
      const row = i * d;
      for (let j = 0; j <= i; j++) outer[row + j] += xi * x[j];
    }
  }

  /** @returns {Float64Array} the mean */
  mean() {
    return this.sum.map((s) => s / this.n);
  }

  /**
   * Scatter about the mean, sum (x - m)(x - m)^T, full symmetric.
   * @returns {Float64Array}
   */
  centred() {
    const { d } = this;
    const m = this.mean();
    const c = new Float64Array(d * d);
    for (let i = 0; i < d; i++) {
      for (let j = 0; j <= i; j++) {
        const v = this.outer[i * d + j] - this.n * m[i] * m[j];
        c[i * d + j] = v;
        c[j * d + i] = v;
      }
    }
    return c;
  }
}
