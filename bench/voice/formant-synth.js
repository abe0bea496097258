/**
 * Evaluation-only formant synthesiser, deliberately different from the trainer's (which is a
 * cascade Klatt model with a Rosenberg pulse): a *parallel* formant bank excited by an
 * LF-like glottal derivative (exponentially growing sinusoid + return phase), with its own
 * bandwidth rule and random per-token drift. Used to voice Peterson & Barney speakers that the
 * networks never saw.
 * @module bench/voice/formant-synth
 */

/** Seeded PRNG (mulberry32), shared with the app. */
export { seededRandom as mulberry32 } from '../../protocol/seeded-random.js';

/**
 * Synthesises one sustained vowel.
 * @param {object} p
 * @param {number} p.rateHz output rate
 * @param {number} p.seconds duration
 * @param {number|((tS: number) => number)} p.f0 fundamental, Hz, or its contour over the vowel's time
 * @param {number[]} p.formants F1, F2, F3 in Hz (F4, F5 derived)
 * @param {() => number} p.rand PRNG
 * @param {number} [p.amp=0.3] peak amplitude
 * @returns {Float32Array}
 */
export function vowel({ rateHz, seconds, f0, formants, rand, amp = 0.3 }) {
  const n = Math.round(rateHz * seconds);
  const f = [...formants, Math.max(formants[2] + 700, 3300), Math.max(formants[2] + 1500, 4200)];
  const bw = f.map((x, k) => [50 + 0.06 * x, 60 + 0.03 * x, 100 + 0.02 * x, 200, 250][k] * (0.8 + 0.4 * rand()));
  const gains = [1, 0.6, 0.3, 0.15, 0.08].map((g) => g * (0.8 + 0.4 * rand()));
  const res = f.map((fr, k) => {
    const r = Math.exp(-Math.PI * bw[k] / rateHz);
    return { b: 2 * r * Math.cos(2 * Math.PI * Math.min(fr, rateHz * 0.45) / rateHz), c: -r * r, y1: 0, y2: 0 };
  });
  const out = new Float32Array(n);
  const f0At = typeof f0 === 'function' ? f0 : () => f0;
  let phase = 0;
  let period = 1 / f0At(0);
  const oq = 0.5 + 0.2 * rand();
  let peak = 0;
  for (let i = 0; i < n; i++) {
    const t = i / rateHz;
    const vib = 1 + 0.01 * Math.sin(2 * Math.PI * 5 * t);
    phase += 1 / rateHz;
    if (phase >= period) {
      phase -= period;
      period = 1 / (f0At(t) * vib * (1 + 0.01 * (rand() - 0.5)));
    }
    const u = phase / period;
    // LF-like derivative: growing sinusoid in the open phase, exponential return after closure.
    const e = u < oq ? Math.exp(3 * u / oq) * Math.sin(Math.PI * u / oq * 1.1) : -Math.exp(-(u - oq) * 40) * 2;
    const src = e + 0.05 * (rand() - 0.5);
    let y = 0;
    for (let k = 0; k < 5; k++) {
      const r = res[k];
      const v = src + r.b * r.y1 + r.c * r.y2;
      r.y2 = r.y1;
      r.y1 = v;
      // Parallel branches with alternating signs, as in Holmes' parallel synthesiser.
      y += (k % 2 ? -1 : 1) * gains[k] * v * (1 - r.b - r.c);
    }
    out[i] = y;
    peak = Math.max(peak, Math.abs(y));
  }
  // 20 ms raised-cosine fades.
  const fade = Math.round(0.02 * rateHz);
  for (let i = 0; i < fade && i < n; i++) {
    const w = 0.5 - 0.5 * Math.cos(Math.PI * i / fade);
    out[i] *= w;
    out[n - 1 - i] *= w;
  }
  for (let i = 0; i < n; i++) out[i] *= amp / (peak || 1);
  return out;
}
