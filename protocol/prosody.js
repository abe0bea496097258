/**
 * Prosody of a voice (issue 19, "expression from the voice"): how loud, how high and how varied in
 * pitch, and how fast it speaks. Measurable quantities only, no emotion: nothing here knows what
 * a voice feels.
 *
 * Two parts, both plain JavaScript with no dependencies, shared by the voice AudioWorklet, the
 * page, the tools and the benches (so it lives in protocol/, like voice-take.js):
 *
 * - {@link PitchTracker}: the fundamental frequency (F0) of the microphone signal, by YIN
 *   (de Cheveigné & Kawahara 2002: the cumulative-mean-normalised difference function, absolute
 *   threshold, parabolic interpolation) on the signal low-passed at 900 Hz and decimated to about
 *   4 kHz, over a 32 ms window centred on each frame of the voice core. It runs in the voice
 *   worklet beside the wasm core (web/audio/voice-worklet.js), which gives every frame an `f0Hz`.
 * - {@link ProsodyTracker}: fed one record per frame, `{t, levelDb, f0Hz}` (what the MOUTH
 *   message carries, so a receiver computes the same from the wire), it keeps the level, the
 *   pitch and its range (10th to 90th percentile, semitones), the speaking rate (syllable nuclei,
 *   i.e. level peaks that are voiced and stand out from the dips on both sides, per second of
 *   speech) and marks stressed syllables (a nucleus whose pitch and level both stand above the
 *   speaker's recent ones). From these, `liveliness` 0..1, which web/world/voice-liveliness.js
 *   turns into the balloon's sway and bounce and a small brow raise.
 *
 * docs/prosody.md: what is measured, how, and how well (bench/voice/prosody.bench.js).
 * @module protocol/prosody
 */

/** Every constant of the estimators, in one place. */
export const PROSODY = Object.freeze({
  /** Lowest and highest F0 looked for, Hz (deep male to high child voice). */
  f0MinHz: 60,
  f0MaxHz: 500,
  /** The pitch estimator works at about this rate (the input low-passed and decimated). */
  pitchRateHz: 4000,
  /** Low-pass corner before decimation (4th-order Butterworth), Hz: keeps F0 and its first harmonics. */
  lowpassHz: 900,
  /** YIN integration window, s. */
  yinWindowS: 0.032,
  /** YIN absolute threshold on the normalised difference (the first dip under it is the period). */
  yinThreshold: 0.15,
  /** A frame is voiced when its best normalised difference is under this (aperiodicity). */
  voicedMaxAperiodicity: 0.3,
  /** Windows quieter than this (dBFS) have no pitch. */
  minLevelDb: -60,
  /** Pitch range, speaking rate and the baselines look at this much of the recent past, s. */
  windowS: 4,
  /** Voiced frames needed in the window before pitch statistics are given. */
  minVoicedFrames: 15,
  /** A syllable nucleus: a level peak at least this far above the dips before and after it, dB. */
  dipDb: 3,
  /** Unvoiced frames count this much quieter in the nuclei's level envelope, dB. */
  unvoicedDropDb: 20,
  /** Frames further apart than this (s) have silence between them (a sender sends few quiet frames). */
  gapS: 0.05,
  /** Speaking time: the time within this long after a voiced frame, s. */
  speechHangS: 0.3,
  /** A stressed syllable: its pitch this far above the recent median (semitones)… */
  stressPitchSt: 2,
  /** …and its peak level this far above the median of the recent nuclei (dB). */
  stressLevelDb: 1,
  /** Frames this far (semitones) from the recent median are taken as octave errors and left out. */
  octaveSt: 9,
  /** Liveliness: full after this long without a voiced frame (s), then falls to 0 over releaseS. */
  holdS: 0.4,
  releaseS: 1,
});

/** Semitones of `hz` above 100 Hz. */
export const semitones = (hz) => 12 * Math.log2(hz / 100);
/** Hz of `st` semitones above 100 Hz. */
export const fromSemitones = (st) => 100 * 2 ** (st / 12);

/** What an unvoiced or silent window gives. */
const UNVOICED = Object.freeze({ f0Hz: 0, aperiodicity: 1 });

/**
 * YIN on one buffer: `x` holds at least `w + tauMax + 2` samples at `fs`.
 * @param {Float32Array} x
 * @param {number} w integration window, samples
 * @param {number} tauMin shortest period looked for, samples (>= 2)
 * @param {number} tauMax longest period, samples
 * @param {number} fs sample rate of `x`, Hz
 * @param {Float64Array} [d] scratch of tauMax + 2 values
 * @returns {{f0Hz: number, aperiodicity: number}} f0Hz 0: unvoiced (aperiodicity: the best
 *   normalised difference, 0 = perfectly periodic)
 */
export function yinPitch(x, w, tauMin, tauMax, fs, d = new Float64Array(tauMax + 2)) {
  const n = w + tauMax + 1;
  let e = 0;
  for (let j = 0; j < n; j++) e += x[j] * x[j];
  if (10 * Math.log10(e / n + 1e-20) < PROSODY.minLevelDb) return UNVOICED;
  // d(tau) = sum (x[j] - x[j+tau])^2 = e0 + e(tau) - 2 r(tau), the energies sliding.
  let e0 = 0;
  for (let j = 0; j < w; j++) e0 += x[j] * x[j];
  let et = e0;
  for (let tau = 1; tau <= tauMax + 1; tau++) {
    const a = x[tau - 1];
    const b = x[tau + w - 1];
    et += b * b - a * a;
    let r = 0;
    for (let j = 0; j < w; j++) r += x[j] * x[j + tau];
    const v = e0 + et - 2 * r;
    d[tau] = v > 0 ? v : 0;
  }
  // Cumulative mean normalisation, in place.
  let sum = 0;
  for (let tau = 1; tau <= tauMax + 1; tau++) {
    sum += d[tau];
    d[tau] = sum > 0 ? (d[tau] * tau) / sum : 1;
  }
  // The first local minimum whose parabola through its neighbours dips under the threshold. (At
  // about 4 kHz a period falls between two lags: the lags either side of a high voice's true
  // period may both stand above the threshold where twice the period, nearer a whole number of
  // samples, does not; the interpolated dip does not miss it.)
  const dip = (t) => {
    const a = d[t - 1];
    const b = d[t];
    const c = d[t + 1];
    const den = a - 2 * b + c;
    return den > 0 ? Math.max(0, b - ((a - c) * (a - c)) / (8 * den)) : b;
  };
  let tau = -1;
  for (let t = tauMin; t <= tauMax; t++) {
    if (d[t] <= d[t - 1] && d[t] <= d[t + 1] && dip(t) < PROSODY.yinThreshold) {
      tau = t;
      break;
    }
  }
  if (tau < 0) {
    tau = tauMin;
    for (let t = tauMin + 1; t <= tauMax; t++) if (d[t] < d[tau]) tau = t;
  }
  const ap = dip(tau);
  if (!(ap <= PROSODY.voicedMaxAperiodicity)) return { f0Hz: 0, aperiodicity: Math.min(1, ap) };
  const a = d[tau - 1];
  const b = d[tau];
  const c = d[tau + 1];
  const den = a - 2 * b + c;
  const shift = den > 0 ? Math.max(-0.5, Math.min(0.5, (0.5 * (a - c)) / den)) : 0;
  return { f0Hz: fs / (tau + shift), aperiodicity: ap };
}

/**
 * Streaming pitch of a signal: push samples as they come, ask for the pitch at a time. Keeps half
 * a second of the low-passed, decimated signal; constant work per sample (10 multiplies) and per
 * estimate (about 9,000 multiply-adds at 4 kHz).
 */
export class PitchTracker {
  /**
   * @param {number} rateHz input sample rate
   * @param {{minHz?: number, maxHz?: number}} [o]
   */
  constructor(rateHz, { minHz = PROSODY.f0MinHz, maxHz = PROSODY.f0MaxHz } = {}) {
    this.rateHz = rateHz;
    this.decim = Math.max(1, Math.round(rateHz / PROSODY.pitchRateHz));
    this.fs = rateHz / this.decim;
    // 4th-order Butterworth low-pass at the input rate: two RBJ-cookbook biquads (Q 0.541, 1.307).
    const w0 = (2 * Math.PI * Math.min(PROSODY.lowpassHz, 0.4 * rateHz)) / rateHz;
    this.sections = [0.5411961, 1.3065630].map((q) => {
      const alpha = Math.sin(w0) / (2 * q);
      const cw = Math.cos(w0);
      const a0 = 1 + alpha;
      return { b0: (1 - cw) / 2 / a0, b1: (1 - cw) / a0, b2: (1 - cw) / 2 / a0, a1: (-2 * cw) / a0, a2: (1 - alpha) / a0 };
    });
    this.state = new Float64Array(8);
    this.tauMin = Math.max(2, Math.floor(this.fs / maxHz));
    this.tauMax = Math.ceil(this.fs / minHz);
    this.w = Math.round(PROSODY.yinWindowS * this.fs);
    this.span = this.w + this.tauMax + 2;
    let size = 1;
    while (size < Math.max(4 * this.span, 0.5 * this.fs)) size *= 2;
    this.ring = new Float32Array(size);
    this.mask = size - 1;
    this.buf = new Float32Array(this.span);
    this.d = new Float64Array(this.tauMax + 2);
    this.reset();
  }

  /** Forgets the signal (the voice core's reset: times start again from 0). */
  reset() {
    this.state.fill(0);
    this.phase = 0;
    this.written = 0;
    this.ring.fill(0);
  }

  /** @param {ArrayLike<number>} x the next input samples */
  push(x) {
    const [s1, s2] = this.sections;
    const st = this.state;
    const { decim, ring, mask } = this;
    let [x1, x2, y1, y2, u1, u2, z1, z2] = st;
    let { phase, written } = this;
    for (let i = 0; i < x.length; i++) {
      const v = x[i];
      const y = s1.b0 * v + s1.b1 * x1 + s1.b2 * x2 - s1.a1 * y1 - s1.a2 * y2;
      x2 = x1; x1 = v; y2 = y1; y1 = y;
      const z = s2.b0 * y + s2.b1 * u1 + s2.b2 * u2 - s2.a1 * z1 - s2.a2 * z2;
      u2 = u1; u1 = y; z2 = z1; z1 = z;
      if (++phase >= decim) {
        phase = 0;
        ring[written & mask] = z;
        written++;
      }
    }
    // A silent input: let the filters' state reach zero instead of denormals.
    if (Math.abs(y1) + Math.abs(y2) + Math.abs(z1) + Math.abs(z2) < 1e-25) { y1 = 0; y2 = 0; z1 = 0; z2 = 0; }
    st[0] = x1; st[1] = x2; st[2] = y1; st[3] = y2; st[4] = u1; st[5] = u2; st[6] = z1; st[7] = z2;
    this.phase = phase;
    this.written = written;
  }

  /**
   * The pitch of the window centred `tS` seconds after the first sample pushed (or, when the
   * samples after it have not come yet, of the newest window).
   * @param {number} tS
   * @returns {{f0Hz: number, aperiodicity: number}} f0Hz 0: unvoiced, silent, or too old to tell
   */
  at(tS) {
    const centre = Math.round(tS * this.fs);
    let start = centre - (this.span >> 1);
    if (start + this.span > this.written) start = this.written - this.span;
    if (start < 0 || start < this.written - this.ring.length) return UNVOICED;
    for (let j = 0; j < this.span; j++) this.buf[j] = this.ring[(start + j) & this.mask];
    return yinPitch(this.buf, this.w, this.tauMin, this.tauMax, this.fs, this.d);
  }
}

/**
 * Pitch of a whole buffer at one time (for tests and benches).
 * @param {Float32Array} samples
 * @param {number} rateHz
 * @param {number} tS window centre, s from the buffer's start
 */
export function pitchAt(samples, rateHz, tS) {
  const p = new PitchTracker(rateHz);
  // as in the worklet: the samples up to a little after the window (the tracker keeps half a second)
  p.push(samples.subarray(0, Math.min(samples.length, Math.ceil((tS + 0.1) * rateHz))));
  return p.at(tS);
}

/** `key` of each item, sorted (a typed array: sorted natively, no comparator calls). */
function sortedOf(items, key) {
  const a = new Float64Array(items.length);
  for (let i = 0; i < items.length; i++) a[i] = items[i][key];
  return a.sort();
}

/** Sorted copy's `q` quantile (0..1), linear between neighbours. */
function quantile(sorted, q) {
  if (!sorted.length) return NaN;
  const x = q * (sorted.length - 1);
  const i = Math.floor(x);
  const f = x - i;
  return i + 1 < sorted.length ? sorted[i] + (sorted[i + 1] - sorted[i]) * f : sorted[i];
}

const clamp01 = (v) => (v < 0 ? 0 : v > 1 ? 1 : v);

/**
 * A syllable nucleus as found by {@link ProsodyTracker}.
 * @typedef {object} Nucleus
 * @property {number} t when it was found (the frame that confirmed it: the level had fallen
 *   `dipDb` below the peak), s
 * @property {number} peakT the level peak, s
 * @property {number} levelDb the peak's (smoothed) level, dBFS
 * @property {number} st the syllable's pitch (75th percentile of its voiced frames), semitones re 100 Hz
 * @property {boolean} stressed pitch and level both above the recent ones
 */

/**
 * What {@link ProsodyTracker#summary} gives.
 * @typedef {object} ProsodySummary
 * @property {number} levelDb median level of the recent voiced frames, dBFS (-Infinity: none)
 * @property {number} f0Hz pitch of the latest frame (0: unvoiced)
 * @property {number} medianF0Hz median pitch of the recent voiced frames (0: too few)
 * @property {number} rangeSt 90th minus 10th percentile of the recent pitch, semitones (0: too few)
 * @property {number} rateHz syllable nuclei per second of speech over the recent past (0: too little speech)
 * @property {number} stressRateHz stressed nuclei per second of speech
 * @property {number} speechS seconds of speech in the recent past
 * @property {number} nuclei nuclei found since the start
 * @property {number} stresses stressed nuclei since the start
 * @property {number} activity 1 while speaking, falling to 0 within holdS + releaseS of silence
 * @property {number} liveliness 0..1: activity x (0.15 + 0.55 range + 0.2 stress rate + 0.1 rate)
 */

/**
 * Prosody from per-frame records. Frames must come in time order (a late one is dropped).
 */
export class ProsodyTracker {
  /** @param {Partial<typeof PROSODY>} [o] constants to change (tests) */
  constructor(o = {}) {
    this.o = { ...PROSODY, ...o };
    this.reset();
  }

  reset() {
    this.lastT = -Infinity;
    this.hist = [];
    this.pend = [];
    /** Recent voiced frames ({t, st, levelDb}), oldest first. */
    this.voiced = [];
    /** Recent speaking time ({t, dt}). */
    this.speech = [];
    /** Recent nuclei, oldest first. @type {Nucleus[]} */
    this.recent = [];
    /** Nuclei found since the last takeNuclei(). @type {Nucleus[]} */
    this.fresh = [];
    this.nuclei = 0;
    this.stresses = 0;
    this.low = Infinity;
    this.peak = null;
    this.sylSt = [];
    this.lastVoicedT = -Infinity;
    this.lastF0Hz = 0;
    this.baseline = null;
    this.baselineAge = 0;
    this.rejected = 0;
    this.cache = null;
    this.cacheAge = 0;
  }

  /**
   * One frame.
   * @param {{t: number, levelDb: number, f0Hz: number}} f time (s, any clock that only goes
   *   forward), level (dBFS) and pitch (Hz, 0 = unvoiced)
   */
  push({ t, levelDb, f0Hz }) {
    if (!(t > this.lastT)) return;
    // Frames that did not come (a sender sends quiet frames twice a second at most): silence.
    if (t - this.lastT > this.o.gapS && Number.isFinite(this.lastT)) this.step(this.lastT + Math.min(0.02, (t - this.lastT) / 2), -120, 0);
    this.step(t, levelDb, f0Hz);
  }

  step(t, levelDb, f0Hz) {
    const o = this.o;
    // Speaking time: the part of the time since the last frame that lies within speechHangS of a
    // voiced frame (the same whether the silent frames between came or not).
    const dt = Number.isFinite(this.lastT) ? Math.max(0, Math.min(t, this.lastVoicedT + o.speechHangS) - this.lastT) : 0;
    this.lastT = t;
    // The statistics are sorted lists: recomputed every fourth frame at most (64 ms at the speaker model's hop).
    if (++this.cacheAge >= 4) this.cache = null;
    const lv = Number.isFinite(levelDb) ? Math.max(levelDb, -120) : -120;
    const voiced = f0Hz > 0 && lv > o.minLevelDb;
    this.lastF0Hz = voiced ? f0Hz : 0;
    let st = null;
    if (voiced) {
      this.lastVoicedT = t;
      st = semitones(f0Hz);
      if (this.baseline !== null && Math.abs(st - this.baseline) > o.octaveSt) {
        st = null;
        // Many in a row: the baseline itself was wrong (it began on an octave error); start again.
        if (++this.rejected > 12) { this.voiced = []; this.baseline = null; this.rejected = 0; }
      }
      if (st !== null) {
        this.rejected = 0;
        this.voiced.push({ t, st, levelDb: lv });
        if (++this.baselineAge >= 8 || this.baseline === null) this.updateBaseline();
      }
    }
    if (dt > 0) this.speech.push({ t, dt });
    const from = t - o.windowS;
    while (this.voiced.length && this.voiced[0].t < from) this.voiced.shift();
    while (this.speech.length && this.speech[0].t < from) this.speech.shift();
    while (this.recent.length && this.recent[0].t < from) this.recent.shift();
    if (!this.voiced.length) this.baseline = null;

    // The nucleus envelope, one frame behind: the level of voiced frames (and of an unvoiced one
    // between two voiced ones: a dropout of the pitch tracker), unvoicedDropDb lower for the others,
    // so that a fricative as loud as the vowels beside it (telephone speech: /s/) still parts them.
    const pend = this.pend;
    pend.push({ t, lv, voiced, st });
    if (pend.length > 3) pend.shift();
    if (pend.length >= 2) {
      const k = pend.length - 2;
      const f = pend[k];
      const v = f.voiced || (k > 0 && pend[k - 1].voiced && pend[k + 1].voiced);
      this.nucleusStep(f.t, v ? f.lv : f.lv - o.unvoicedDropDb, f.st);
    }
  }

  /** Syllable nuclei: a peak of the smoothed envelope between two dips at least dipDb deep. */
  nucleusStep(t, level, st) {
    const o = this.o;
    this.hist.push(level);
    if (this.hist.length > 3) this.hist.shift();
    const s = this.hist.reduce((a, b) => a + b, 0) / this.hist.length;
    if (s < this.low) {
      this.low = s;
      this.peak = null;
      this.sylSt = [];
    } else if (!this.peak || s > this.peak.s) {
      this.peak = { t, s };
    }
    if (st !== null) this.sylSt.push(st);
    if (this.peak && this.peak.s - this.low >= o.dipDb && this.peak.s - s >= o.dipDb) {
      if (this.sylSt.length >= 2 && this.peak.s > o.minLevelDb) this.found(t);
      this.low = s;
      this.peak = null;
      this.sylSt = [];
    }
  }

  updateBaseline() {
    this.baselineAge = 0;
    this.baseline = this.voiced.length >= 3 ? quantile(sortedOf(this.voiced, 'st'), 0.5) : null;
  }

  found(t) {
    const o = this.o;
    const syl = Float64Array.from(this.sylSt).sort();
    const st = quantile(syl, 0.75);
    const levels = sortedOf(this.recent, 'levelDb');
    const enough = this.voiced.length >= o.minVoicedFrames && levels.length >= 2;
    const stressed = enough && this.baseline !== null && st >= this.baseline + o.stressPitchSt && this.peak.s >= quantile(levels, 0.5) + o.stressLevelDb;
    /** @type {Nucleus} */
    const n = { t, peakT: this.peak.t, levelDb: this.peak.s, st, stressed };
    this.recent.push(n);
    this.fresh.push(n);
    this.nuclei++;
    if (stressed) this.stresses++;
  }

  /** The nuclei found since the last call, oldest first. @returns {Nucleus[]} */
  takeNuclei() {
    const f = this.fresh;
    this.fresh = [];
    return f;
  }

  /**
   * The prosody now.
   * @param {number} [t] now, on the frames' clock (default: the last frame's time); only
   *   `activity` and `liveliness` depend on it
   * @returns {ProsodySummary}
   */
  summary(t = this.lastT) {
    const o = this.o;
    if (!this.cache) {
      this.cacheAge = 0;
      const sts = sortedOf(this.voiced, 'st');
      const enough = sts.length >= o.minVoicedFrames;
      const lv = sortedOf(this.voiced, 'levelDb');
      let speechS = 0;
      for (const x of this.speech) speechS += x.dt;
      const talk = speechS >= 0.5;
      let stressed = 0;
      for (const n of this.recent) if (n.stressed) stressed++;
      const rangeSt = enough ? quantile(sts, 0.9) - quantile(sts, 0.1) : 0;
      const rateHz = talk ? this.recent.length / speechS : 0;
      const stressRateHz = talk ? stressed / speechS : 0;
      const target = 0.15 + 0.55 * clamp01((rangeSt - 2) / 6) + 0.2 * clamp01(stressRateHz / 1) + 0.1 * clamp01((rateHz - 2) / 4);
      this.cache = {
        levelDb: lv.length ? quantile(lv, 0.5) : -Infinity,
        medianF0Hz: enough ? fromSemitones(quantile(sts, 0.5)) : 0,
        rangeSt, rateHz, stressRateHz, speechS, target: Math.min(1, target),
      };
    }
    const since = t - this.lastVoicedT;
    const activity = since <= o.holdS ? (Number.isFinite(since) ? 1 : 0) : clamp01(1 - (since - o.holdS) / o.releaseS);
    const c = this.cache;
    return {
      levelDb: c.levelDb, f0Hz: this.lastF0Hz, medianF0Hz: c.medianF0Hz, rangeSt: c.rangeSt, rateHz: c.rateHz, stressRateHz: c.stressRateHz,
      speechS: c.speechS, nuclei: this.nuclei, stresses: this.stresses, activity, liveliness: activity * c.target,
    };
  }
}
