/**
 * Research front ends for the speaker model's development loop (bench/voice/speaker-dev.js with
 * FRONTEND=...): each replaces a frame's LPC cepstrum from the core with another spectral
 * description of the same 32 ms of audio (same frame times, gates and levels), computed here in
 * JavaScript at the recording's own rate (bands above 8 kHz ignored, as the core's 16 kHz
 * analysis does).
 *  - `lpc`: the core's recipe (pre-emphasis 0.97, Hamming, autocorrelation, order 16, cepstrum
 *    c1..c20): the sanity check that analysis at the native rate changes nothing.
 *  - `wlpc:LAMBDA[:ORDER]`: warped LPC (Strube 1980): the autocorrelation taken through a chain of
 *    first-order all-pass sections of coefficient LAMBDA, so the predictor's resolution is spent
 *    on the low frequencies; its cepstrum c1..c20.
 *  - `lpcmel:ORDER[:ALPHA]`: LPC of another order, its cepstrum extended to 64 terms and warped
 *    by the all-pass ALPHA (default 0.42), as the core's mel cepstrum does for order 16.
 *  - `mfcc[:BANDS]`: log mel filterbank energies (power spectrum, triangular bands 60-8000 Hz),
 *    DCT-II c1..c20.
 * @module bench/voice/frontend-alt
 */
import { MEL_TERMS, analyse, melWarpMatrix } from '../../tools/lipsync/speaker-model.js';

const D = 20;

function frameAt(samples, rateHz, t) {
  const n = Math.round(0.032 * rateHz);
  const c = Math.round(t * rateHz);
  const start = c - (n >> 1);
  const x = new Float64Array(n);
  const win = (i) => 0.54 - 0.46 * Math.cos(2 * Math.PI * i / (n - 1));
  for (let i = 0; i < n; i++) {
    const j = start + i;
    const cur = j >= 0 && j < samples.length ? samples[j] : 0;
    const prev = j - 1 >= 0 && j - 1 < samples.length ? samples[j - 1] : 0;
    x[i] = (cur - 0.97 * prev) * win(i);
  }
  return x;
}

function levinson(r, p) {
  const a = new Float64Array(p + 1);
  a[0] = 1;
  let e = r[0];
  for (let i = 1; i <= p; i++) {
    let acc = r[i];
    for (let j = 1; j < i; j++) acc += a[j] * r[i - j];
    const k = e > 0 ? -acc / e : 0;
    const prev = a.slice();
    for (let j = 1; j < i; j++) a[j] = prev[j] + k * prev[i - j];
    a[i] = k;
    e *= 1 - k * k;
  }
  return a;
}

/** c1..cD of 1/A(z) (sign convention of the core: c_n = -a_n - sum k/n c_k a_{n-k}). */
function lpcCepstrum(a, p, len = D) {
  const c = new Float64Array(len + 1);
  for (let n = 1; n <= len; n++) {
    let s = 0;
    for (let k = Math.max(1, n - p); k < n; k++) s += k * c[k] * a[n - k];
    c[n] = -(n <= p ? a[n] : 0) - s / n;
  }
  return Float32Array.from(c.subarray(1));
}

function lpcFeatures(x, order, lambda, len = D) {
  const r = new Float64Array(order + 1);
  if (!lambda) {
    for (let k = 0; k <= order; k++) { let s = 0; for (let i = k; i < x.length; i++) s += x[i] * x[i - k]; r[k] = s; }
  } else {
    // Warped autocorrelation: r[k] = sum_n x[n] y_k[n], y_k = x through k all-pass sections.
    let y = x;
    r[0] = x.reduce((s, v) => s + v * v, 0);
    for (let k = 1; k <= order; k++) {
      const z = new Float64Array(x.length);
      let prevIn = 0; let prevOut = 0;
      for (let n = 0; n < x.length; n++) {
        const out = -lambda * y[n] + prevIn + lambda * prevOut;
        prevIn = y[n]; prevOut = out; z[n] = out;
      }
      y = z;
      let s = 0;
      for (let n = 0; n < x.length; n++) s += x[n] * y[n];
      r[k] = s;
    }
  }
  r[0] *= 1 + 1e-4;
  if (r[0] <= 0) return new Float32Array(len);
  return lpcCepstrum(levinson(r, order), order, len);
}

const fftCache = new Map();
function powerSpectrum(x, nfft) {
  let tw = fftCache.get(nfft);
  if (!tw) { tw = { cos: Float64Array.from({ length: nfft / 2 }, (_, i) => Math.cos(2 * Math.PI * i / nfft)), sin: Float64Array.from({ length: nfft / 2 }, (_, i) => -Math.sin(2 * Math.PI * i / nfft)) }; fftCache.set(nfft, tw); }
  const re = new Float64Array(nfft); const im = new Float64Array(nfft);
  re.set(x.subarray(0, nfft));
  for (let i = 1, j = 0; i < nfft; i++) {
    let bit = nfft >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) { [re[i], re[j]] = [re[j], re[i]]; }
  }
  for (let len = 2; len <= nfft; len <<= 1) {
    const step = nfft / len;
    for (let i = 0; i < nfft; i += len) {
      for (let k = 0; k < len / 2; k++) {
        const wr = tw.cos[k * step]; const wi = tw.sin[k * step];
        const a = i + k; const b = a + len / 2;
        const tr = re[b] * wr - im[b] * wi; const ti = re[b] * wi + im[b] * wr;
        re[b] = re[a] - tr; im[b] = im[a] - ti; re[a] += tr; im[a] += ti;
      }
    }
  }
  const p = new Float64Array(nfft / 2 + 1);
  for (let i = 0; i <= nfft / 2; i++) p[i] = re[i] * re[i] + im[i] * im[i];
  return p;
}

const mel = (f) => 2595 * Math.log10(1 + f / 700);
const imel = (m) => 700 * (10 ** (m / 2595) - 1);

function mfccFeatures(x, rateHz, bands) {
  const nfft = 1024;
  const p = powerSpectrum(x, nfft);
  const lo = mel(60); const hi = mel(8000);
  const edges = Array.from({ length: bands + 2 }, (_, i) => imel(lo + (hi - lo) * i / (bands + 1)));
  const e = new Float64Array(bands);
  let total = 0;
  for (let i = 0; i < p.length; i++) total += p[i];
  const floor = 1e-9 * total / p.length + 1e-20;
  for (let b = 0; b < bands; b++) {
    const [f0, f1, f2] = [edges[b], edges[b + 1], edges[b + 2]];
    let s = 0;
    for (let i = 0; i < p.length; i++) {
      const f = i * rateHz / nfft;
      if (f <= f0 || f >= f2) continue;
      s += p[i] * (f < f1 ? (f - f0) / (f1 - f0) : (f2 - f) / (f2 - f1));
    }
    e[b] = Math.log(s + floor);
  }
  const c = new Float32Array(D);
  for (let k = 1; k <= D; k++) {
    let s = 0;
    for (let b = 0; b < bands; b++) s += e[b] * Math.cos(Math.PI * k * (b + 0.5) / bands);
    c[k - 1] = s * Math.sqrt(2 / bands) * 0.5;
  }
  return c;
}

/**
 * A front end from its name (see the module comment).
 * @param {string} spec
 * @returns {(samples: Float32Array, rateHz: number, t: number) => Float32Array}
 */
export function frontEnd(spec) {
  const [kind, a, b] = spec.split(':');
  if (kind === 'lpc') return (s, r, t) => lpcFeatures(frameAt(s, r, t), 16, 0);
  if (kind === 'wlpc') return (s, r, t) => lpcFeatures(frameAt(s, r, t), Number(b ?? 16), Number(a));
  if (kind === 'lpcmel') {
    const w = melWarpMatrix(Number(b ?? 0.42));
    return (s, r, t) => {
      const c = lpcFeatures(frameAt(s, r, t), Number(a), 0, MEL_TERMS);
      const out = new Float32Array(D);
      for (let u = 0; u < MEL_TERMS; u++) for (let j = 0; j < D; j++) out[j] += w[u * D + j] * c[u];
      return out;
    };
  }
  if (kind === 'mfcc') return (s, r, t) => mfccFeatures(frameAt(s, r, t), r, Number(a ?? 40));
  throw new Error(`unknown front end ${spec}`);
}

/**
 * `samples` at `rateHz` resampled to 16 kHz (windowed sinc, 32 taps each side, Blackman window,
 * cut off at 0.95 of the lower Nyquist frequency; zero delay).
 */
export function to16k(samples, rateHz) {
  if (rateHz === 16000) return samples;
  const ratio = rateHz / 16000;
  const fc = 0.95 * Math.min(1, 1 / ratio);
  const taps = 32;
  const out = new Float32Array(Math.floor(samples.length / ratio));
  for (let n = 0; n < out.length; n++) {
    const p = n * ratio;
    const j0 = Math.floor(p);
    let s = 0;
    for (let j = j0 - taps * Math.ceil(ratio) + 1; j <= j0 + taps * Math.ceil(ratio); j++) {
      if (j < 0 || j >= samples.length) continue;
      const d = (p - j) * fc;
      const u = d / (taps + 1) / 2 + 0.5;
      if (u <= 0 || u >= 1) continue;
      const w = 0.42 - 0.5 * Math.cos(2 * Math.PI * u) + 0.08 * Math.cos(4 * Math.PI * u);
      s += samples[j] * (d === 0 ? 1 : Math.sin(Math.PI * d) / (Math.PI * d)) * w;
    }
    out[n] = s * fc;
  }
  return out;
}

/** The core's frames of a recording with their cepstra replaced by `fe` (on its 16 kHz copy). */
export function analyseWith(fe, samples, rateHz) {
  const x = to16k(samples, rateHz);
  return analyse(samples, rateHz).map((f) => ({ ...f, cep: fe(x, 16000, f.t) }));
}
