/**
 * The speaker model (weights format v2): how a frame becomes a vowel and a mouth by default.
 *
 *  - A speaker-independent linear Gaussian classifier (shared covariance) over five frames of
 *    context (+-2 at a 16 ms hop) of mel-warped LPC cepstra (PARAMS.melAlpha) minus the speaker's mean, trained on real
 *    speakers' labelled words (Festival's diphone voices, tools/lipsync/diphone-corpus.js).
 *  - After enrolment, the speaker's own five vowels as Gaussians on the centre frame: each the
 *    enrolment vowel's mean shifted by the average difference, over the training speakers,
 *    between a sustained vowel and the same vowel inside words, with a covariance pooled from
 *    the training speakers. Its log-likelihood is added to the classifier's (a product of the two).
 *  - The mouth is the posterior-weighted blend of the key shapes, gated to closed by the
 *    voice-activity gate; `vowel` is the most probable class.
 *
 * This module trains the model (`npm run train:speaker`), serialises it, and holds the reference
 * decoder that the Rust core (wasm-dsp/voice/src/speaker.rs) must match.
 * @module tools/lipsync/speaker-model
 */
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import path from 'node:path';
import { Scatter, cholesky, inverseSpd } from './linalg.js';
import { createCore } from './analysis.js';
import { CEPSTRUM_LEN as D, ENROL_VOWELS, FRAME_LEN, LPC_ORDER, SAMPLE_RATE_HZ, SPEAKER_HOP, VOWELS } from '../../protocol/voice-constants.js';

/** Classes of the model, in output order: our five vowels, lip closure (m b p), other consonants, silence. */
export const SM_CLASSES = Object.freeze([...ENROL_VOWELS, 'lab', 'cons', 'sil']);
/** Class count. */
export const K = SM_CLASSES.length;
/** Frames of context: the centre frame and two on each side. */
export const CONTEXT = 5;
/** Hop of the speaker model at 16 kHz (16 ms). */
export const SM_HOP = SPEAKER_HOP;
const HALF = (CONTEXT - 1) / 2;
const X = CONTEXT * D;
/**
 * Run-time parameters stored with the model (weights v2 scalars, in this order), with their
 * defaults; each was chosen on the development voices (bench/voice/speaker-dev.js).
 */
export const PARAMS = Object.freeze({
  alpha: 1, // weight of the classifier's log-score
  beta: 1, // weight of the enrolment Gaussians
  betaNone: 0, // the same without enrolment (the classifier's own vowel means)
  smoothing: 0.8, // one-pole coefficient of the mouth
  vowelGate: 0.5, // below this gate openness `vowel` is closed
  meanRate: 1 / 300, // floor of the running mean's rate per voiced frame
  priorWeight: 50, // frames the stored prior mean stands for
  enrolWeight: 300, // frames an enrolment mean stands for
  minSeparation: 1, // smallest separation of two enrolment vowels, pooled standard deviations
  enrolFrames: 5, // frames around the centre whose enrolment log-likelihoods are averaged (1, 3, 5)
  melAlpha: 0.42, // the features: 0 = LPC cepstrum, else its mel-warped cepstrum (all-pass coefficient)
  mapLambda: 0.4, // how far the enrolment moves the classifier's vowel means (0 = not at all, 1 = onto the enrolment)
  reserved12: 0,
  reserved13: 0,
  reserved14: 0,
  reserved15: 0,
});
const LAB = 5;
const CONS = 6;
const SIL = 7;
/** Linear cepstra (extended from the LPC model) behind the mel-warped cepstrum. */
export const MEL_TERMS = 64;

/**
 * The matrix taking linear cepstra c1..c64 to the cepstra c~1..c~20 of the same log spectrum on a
 * frequency axis warped by the first-order all-pass of coefficient `alpha` (Oppenheim and Johnson
 * 1972; 0.42 at 16 kHz is close to the mel scale), in f64, rounded to f32; stored by input term
 * (`w[u * 20 + j]` takes c_{u+1} to c~_{j+1}). Mirrors wasm-dsp/voice/src/frontend.rs
 * `mel_warp_matrix`.
 * @param {number} alpha
 */
export function melWarpMatrix(alpha) {
  const w = new Float32Array(D * MEL_TERMS);
  const b = 1 - alpha * alpha;
  for (let u = 0; u < MEL_TERMS; u++) {
    let d = new Float64Array(D + 1);
    for (let i = MEL_TERMS; i >= 0; i--) {
      const g = d;
      d = new Float64Array(D + 1);
      d[0] = (i === u + 1 ? 1 : 0) + alpha * g[0];
      d[1] = b * g[0] + alpha * g[1];
      for (let j = 2; j <= D; j++) d[j] = g[j - 1] + alpha * (g[j] - d[j - 1]);
    }
    for (let j = 0; j < D; j++) w[u * D + j] = d[j + 1];
  }
  return w;
}

/**
 * The mel-warped cepstrum of a frame from its LPC cepstrum c1..c20: the predictor recovered from
 * c1..c16 and the cepstrum extended to c64 in f64, then warped by `w` in f32, one input term at a
 * time (f32 multiply, then f32 add): the operations of the Rust core's `mel_cepstrum`, in its
 * order (the recursions on d_n = n c_n, the predictor negated, each sum's newest term last and
 * the extension's older terms in four partial sums by j mod 4), so that both give the same values.
 * @param {ArrayLike<number>} cep
 * @param {Float32Array} w from {@link melWarpMatrix}
 */
export function melCepstrum(cep, w) {
  const d = new Float64Array(MEL_TERMS + 1);
  const na = new Float64Array(LPC_ORDER + 1);
  const c = new Float32Array(MEL_TERMS);
  for (let n = 1; n <= D; n++) {
    d[n] = n * cep[n - 1];
    c[n - 1] = cep[n - 1];
  }
  for (let n = 1; n <= LPC_ORDER; n++) {
    let s = d[n];
    for (let j = 1; j < n; j++) s -= d[n - j] * na[j];
    na[n] = s * (1 / n);
  }
  for (let n = D + 1; n <= MEL_TERMS; n++) {
    const t = (j) => na[j] * d[n - j];
    const s0 = ((t(16) + t(12)) + t(8)) + t(4);
    const s1 = ((t(15) + t(11)) + t(7)) + t(3);
    const s2 = ((t(14) + t(10)) + t(6)) + t(2);
    const s3 = (t(13) + t(9)) + t(5);
    d[n] = ((s0 + s1) + (s2 + s3)) + t(1);
    c[n - 1] = d[n] / n;
  }
  const out = new Float32Array(D);
  for (let u = 0; u < MEL_TERMS; u++) {
    const cu = c[u];
    for (let j = 0; j < D; j++) out[j] += Math.fround(w[u * D + j] * cu);
  }
  return out;
}

/**
 * The function from a raw LPC cepstrum to the model's features (its `melAlpha`, as stored: f32).
 * @param {{params: {melAlpha: number}}} model
 * @returns {(cep: ArrayLike<number>) => ArrayLike<number>}
 */
export function featureMap(model) {
  const alpha = Math.fround(model.params.melAlpha ?? 0);
  if (alpha === 0) return (cep) => cep;
  const w = melWarpMatrix(alpha);
  return (cep) => melCepstrum(cep, w);
}

/**
 * Analyses a 16 kHz (or any rate) recording into frames at the speaker model's hop: cepstra,
 * levels and gates exactly as the core computes them.
 * @param {Float32Array} samples
 * @param {number} rateHz
 * @returns {{t:number, cep:Float32Array, levelDb:number, gate:number, rms:number}[]}
 */
export function analyse(samples, rateHz) {
  const core = createCore(rateHz, { model: 'paper', hop: SM_HOP, onset: false });
  try {
    return core.push(samples).map((f) => ({ t: f.t, cep: f.cepstrum, levelDb: f.levelDb, gate: f.gate, rms: f.rms }));
  } finally {
    core.destroy();
  }
}

function readLab(file) {
  return readFileSync(file, 'utf8').trim().split('\n').map((l) => {
    const [start, end, cls, phone] = l.split(' ');
    return { start: +start, end: +end, cls, phone };
  });
}

/**
 * Class index of each frame from phone labels (seconds): the phone under the frame centre, at
 * least `marginS` from its edges; -1 otherwise.
 * @param {{start:number,end:number,cls:string}[]} lab
 * @param {{t:number}[]} frames
 * @param {number} [marginS=0.008]
 */
export function frameClasses(lab, frames, marginS = 0.008) {
  return frames.map((f) => {
    const p = lab.find((x) => f.t >= x.start + marginS && f.t <= x.end - marginS);
    return p ? SM_CLASSES.indexOf(p.cls) : -1;
  });
}

function readF32(file) {
  const b = readFileSync(file);
  return new Float32Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.length));
}

/**
 * Loads a training speaker: its words (frames + classes) and its enrolment vowels' frames.
 * With `warp` r the 16 kHz recordings are read as if sampled at r x 16 kHz: every frequency,
 * formants and pitch, scales by r (a shorter or longer vocal tract), times by 1/r.
 * @param {string} wordDir directory of NNN.f32 + NNN.lab (16 kHz)
 * @param {string} [enrolDir] directory of the sustained vowels a i u e o (000..004)
 * @param {number} [warp=1] frequency scale; r x 16000 must be a rate the core accepts
 * @param {typeof analyse} [analyseFn] the analysis (research front ends: bench/voice/frontend-alt.js)
 */
export function loadSpeaker(wordDir, enrolDir, warp = 1, analyseFn = analyse) {
  const rate = Math.round(SAMPLE_RATE_HZ * warp);
  const lab = (file) => readLab(file).map((x) => ({ ...x, start: x.start / warp, end: x.end / warp }));
  const ids = readdirSync(wordDir).filter((f) => f.endsWith('.f32')).map((f) => f.slice(0, -4)).sort();
  const words = ids.map((id) => {
    const frames = analyseFn(readF32(path.join(wordDir, `${id}.f32`)), rate);
    return { frames, classes: frameClasses(lab(path.join(wordDir, `${id}.lab`)), frames) };
  });
  let enrol = null;
  if (enrolDir && existsSync(enrolDir)) {
    enrol = [0, 1, 2, 3, 4].map((v) => {
      const id = String(v).padStart(3, '0');
      const frames = analyseFn(readF32(path.join(enrolDir, `${id}.f32`)), rate);
      const classes = frameClasses(lab(path.join(enrolDir, `${id}.lab`)), frames, 0.03);
      return frames.filter((f, i) => classes[i] === v && f.gate >= 0.9).map((f) => f.cep);
    });
  }
  return { name: `${path.basename(wordDir)}${warp === 1 ? '' : `@${warp}`}`, words, enrol };
}

/**
 * Ambient noise without speech, as silence-class training frames: white, pink, brown noise and
 * mains hum at several levels (3 s each, from the gate's starting state, so that the seconds
 * before its floor has climbed to the noise, when the gate is still open, are in them).
 * Deterministic.
 * @param {typeof analyse} [analyseFn] the analysis (research front ends: bench/voice/frontend-alt.js)
 * @returns {{frames: ReturnType<typeof analyse>, classes: number[]}[]}
 */
export function noiseWords(analyseFn = analyse) {
  const rate = SAMPLE_RATE_HZ;
  let seed = 12345;
  const rand = () => { seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0; return seed / 4294967296 * 2 - 1; };
  const kinds = {
    white: () => rand(),
    pink: (() => { let b0 = 0; let b1 = 0; return () => { const w = rand(); b0 = 0.99765 * b0 + w * 0.099; b1 = 0.963 * b1 + w * 0.2965; return (b0 + b1 + w * 0.1848) / 2; }; })(),
    brown: (() => { let b = 0; return () => (b = 0.99 * b + rand() * 0.1); })(),
    hum: (i) => Math.sin(2 * Math.PI * 50 * i / rate) + 0.3 * Math.sin(2 * Math.PI * 150 * i / rate) + 0.05 * rand(),
  };
  const out = [];
  for (const [, gen] of Object.entries(kinds)) {
    for (const db of [-55, -45, -35, -25]) {
      const x = new Float32Array(3 * rate);
      let peak = 0;
      for (let i = 0; i < x.length; i++) { x[i] = gen(i); peak = Math.max(peak, Math.abs(x[i])); }
      const g = 10 ** (db / 20) / (peak || 1);
      for (let i = 0; i < x.length; i++) x[i] *= g;
      const frames = analyseFn(x, rate);
      out.push({ frames, classes: frames.map(() => SIL) });
    }
  }
  return out;
}

function meanOf(vectors) {
  const m = new Float64Array(D);
  for (const v of vectors) for (let i = 0; i < D; i++) m[i] += v[i] / vectors.length;
  return m;
}

/** Speech mean of a speaker's words: voiced (gate >= 0.5) frames that are not silence. */
function speechMean(words) {
  const v = [];
  for (const w of words) w.frames.forEach((f, i) => { if (f.gate >= 0.5 && w.classes[i] !== SIL) v.push(f.cep); });
  return meanOf(v);
}

/**
 * Stacks frames n-2..n+2 of features minus `mean` (edges repeat the first/last frame).
 * @param {{cep:ArrayLike<number>}[]} frames
 * @param {number} n
 * @param {ArrayLike<number>} mean
 * @param {Float64Array} [out]
 */
export function stack(frames, n, mean, out = new Float64Array(X)) {
  for (let c = 0; c < CONTEXT; c++) {
    const f = frames[Math.min(frames.length - 1, Math.max(0, n + c - HALF))].cep;
    for (let i = 0; i < D; i++) out[c * D + i] = f[i] - mean[i];
  }
  return out;
}

function shrink(cov, d, lambda) {
  let tr = 0;
  for (let i = 0; i < d; i++) tr += cov[i * d + i];
  const out = cov.map((v) => (1 - lambda) * v);
  for (let i = 0; i < d; i++) out[i * d + i] += lambda * tr / d;
  return out;
}

/**
 * Trains the model on speakers from {@link loadSpeaker}.
 * @param {ReturnType<typeof loadSpeaker>[]} speakers
 * @param {object} [o]
 * @param {ReturnType<typeof noiseWords>|null} [o.noise] ambient-noise frames added to every speaker's silence class
 * @param {number} [o.shrinkSi=0.05] shrinkage of the classifier's covariance towards its mean variance
 * @param {number} [o.shrinkEnrol=0.05] the same for the enrolment Gaussians' covariance
 * @param {number} [o.minGate=0.1] frames below this gate openness are not trained on (closed anyway)
 * @param {number} [o.beta=1] weight of the enrolment log-likelihood
 * @param {number[]} [o.bias] per-class bias added to the log-score (default 0)
 * @param {string} [o.label='speaker-model']
 * @returns {SpeakerModel}
 */
export function train(speakers, { noise = null, shrinkSi = 0.05, shrinkEnrol = 0.05, minGate = 0.1, bias = new Array(K).fill(0), label = 'speaker-model', params = {} } = {}) {
  // Every frame in the model's features, once.
  const feat = featureMap({ params: { ...PARAMS, ...params } });
  const words = (ws) => ws.map((w) => ({ ...w, frames: w.frames.map((f) => ({ ...f, cep: feat(f.cep) })) }));
  speakers = speakers.map((sp) => ({ ...sp, words: words(sp.words), enrol: sp.enrol && sp.enrol.map((fs) => fs.map(feat)) }));
  if (noise) noise = words(noise);
  const classScatter = Array.from({ length: K }, () => new Scatter(X));
  const within = new Float64Array(X * X);
  let nAll = 0;
  const enrolWithin = new Float64Array(D * D);
  let nEnrol = 0;
  const shiftSum = Array.from({ length: 5 }, () => new Float64Array(D));
  const shiftN = new Array(5).fill(0);
  const offSum = new Float64Array(D);
  let offN = 0;
  const priorSum = new Float64Array(D);
  const x = new Float64Array(X);
  for (const sp of speakers) {
    const m = speechMean(sp.words);
    for (let i = 0; i < D; i++) priorSum[i] += m[i] / speakers.length;
    // Per-speaker per-class centre-frame scatter, for the enrolment covariance (within speaker).
    const centre = Array.from({ length: 5 }, () => new Scatter(D));
    for (const w of noise ? [...sp.words, ...noise] : sp.words) {
      w.frames.forEach((f, n) => {
        const k = w.classes[n];
        if (k < 0 || f.gate < minGate) return;
        classScatter[k].add(stack(w.frames, n, m, x));
        if (k < 5) centre[k].add(f.cep);
      });
    }
    for (let v = 0; v < 5; v++) {
      if (centre[v].n < 2) continue;
      const c = centre[v].centred();
      for (let i = 0; i < D * D; i++) enrolWithin[i] += c[i];
      nEnrol += centre[v].n;
    }
    if (sp.enrol && sp.enrol.every((e) => e.length >= 4)) {
      const em = sp.enrol.map(meanOf);
      const enrolMean = new Float64Array(D);
      for (let v = 0; v < 5; v++) for (let i = 0; i < D; i++) enrolMean[i] += em[v][i] / 5;
      for (let i = 0; i < D; i++) offSum[i] += m[i] - enrolMean[i];
      offN++;
      for (let v = 0; v < 5; v++) {
        if (centre[v].n < 4) continue;
        const wm = centre[v].mean();
        for (let i = 0; i < D; i++) shiftSum[v][i] += wm[i] - em[v][i];
        shiftN[v]++;
      }
    }
  }
  const means = classScatter.map((s) => s.mean());
  for (const s of classScatter) {
    const c = s.centred();
    for (let i = 0; i < X * X; i++) within[i] += c[i];
    nAll += s.n;
  }
  const prec = inverseSpd(shrink(within.map((v) => v / nAll), X, shrinkSi), X);
  const w = new Float32Array(K * X);
  const b = new Float32Array(K);
  for (let k = 0; k < K; k++) {
    let q = 0;
    for (let i = 0; i < X; i++) {
      let s = 0;
      for (let j = 0; j < X; j++) s += prec[i * X + j] * means[k][j];
      w[k * X + i] = s;
      q += s * means[k][i];
    }
    b[k] = -0.5 * q;
  }
  // The adaptation section: Q = the precision's column blocks summed (X x D), so that moving a
  // vowel's mean by d in every context frame moves its weights by Q d; and the vowels' full means.
  const mapQ = new Float32Array(X * D);
  for (let i = 0; i < X; i++) {
    for (let j = 0; j < D; j++) {
      let q = 0;
      for (let c = 0; c < CONTEXT; c++) q += prec[i * X + c * D + j];
      mapQ[i * D + j] = q;
    }
  }
  const vowelMeans = new Float32Array(5 * X);
  for (let k = 0; k < 5; k++) vowelMeans.set(means[k], k * X);
  // U with precision = U^T U (U = L^T of its Cholesky factor): ||U d||^2 is the Mahalanobis form.
  const l = cholesky(inverseSpd(shrink(enrolWithin.map((v) => v / nEnrol), D, shrinkEnrol), D), D);
  const chol = new Float32Array(D * D);
  for (let i = 0; i < D; i++) for (let j = i; j < D; j++) chol[i * D + j] = l[j * D + i];
  const shift = new Float32Array(5 * D);
  for (let v = 0; v < 5; v++) for (let i = 0; i < D; i++) shift[v * D + i] = shiftN[v] ? shiftSum[v][i] / shiftN[v] : 0;
  // Centre-frame means of the classes an enrolment does not record, relative to the speech mean.
  const otherMeans = new Float32Array((K - 5) * D);
  for (let k = 5; k < K; k++) for (let i = 0; i < D; i++) otherMeans[(k - 5) * D + i] = means[k][HALF * D + i];
  const siMeans = new Float32Array(5 * D);
  for (let k = 0; k < 5; k++) for (let i = 0; i < D; i++) siMeans[k * D + i] = means[k][HALF * D + i];
  const model = {
    label,
    siMeans,
    priorMean: Float32Array.from(priorSum),
    speechOffset: Float32Array.from(offN ? offSum.map((s) => s / offN) : offSum),
    w,
    b,
    chol,
    shift,
    otherMeans,
    mapQ,
    vowelMeans,
    bias: Float32Array.from(bias),
    params: { ...PARAMS, ...params },
    enrol: null,
  };
  return model;
}

/**
 * @typedef {object} SpeakerModel
 * @property {string} label
 * @property {Float32Array} priorMean speaker mean before any speech (average training speaker)
 * @property {Float32Array} speechOffset speech mean minus enrolment mean (training average)
 * @property {Float32Array} w K x (CONTEXT*D) classifier weights
 * @property {Float32Array} b K biases
 * @property {Float32Array} chol D x D upper-triangular U, U^T U the enrolment Gaussians' precision
 * @property {Float32Array} shift 5 x D sustained -> in-word shift per vowel
 * @property {Float32Array} otherMeans (K-5) x D centre-frame means of lab, cons, sil (speech-mean relative)
 * @property {Float32Array} siMeans 5 x D the classifier's centre-frame vowel means (speech-mean relative)
 * @property {Float32Array|null} mapQ X x D the precision's column blocks summed (adaptation section)
 * @property {Float32Array|null} vowelMeans 5 x X the classifier's vowel means, all context frames
 * @property {typeof PARAMS} params run-time parameters
 * @property {Float32Array} bias K per-class log-score biases
 * @property {{means: Float32Array, mean: Float32Array, frames: number}|null} enrol
 */

/**
 * Enrols a speaker from the frames of their five vowels (raw LPC cepstra; the model's features
 * are taken here).
 * @param {SpeakerModel} model
 * @param {ArrayLike<number>[][]} vowelFrames five arrays of cepstra (a i u e o)
 * @returns {SpeakerModel} a copy with `enrol` set
 */
export function enrol(model, vowelFrames) {
  const feat = featureMap(model);
  vowelFrames = vowelFrames.map((fs) => fs.map(feat));
  const means = new Float32Array(5 * D);
  const mean = new Float32Array(D);
  let frames = 0;
  vowelFrames.forEach((fs, v) => {
    const m = meanOf(fs);
    frames += fs.length;
    for (let i = 0; i < D; i++) { means[v * D + i] = m[i]; mean[i] += m[i] / 5; }
  });
  return { ...model, enrol: { means, mean, frames } };
}

/**
 * The classifier with its vowel means moved towards the enrolment: mu_k' = mu_k + lambda D_k, D_k
 * the enrolment vowel (shifted, speaker-mean relative) minus the classifier's centre mean, in
 * every context frame. With P the precision and Q its column blocks summed: w_k' = w_k + lambda Q d,
 * b_k' = b_k - lambda mu_k . Q d - lambda^2 / 2 d . R d, R the row blocks of Q summed (D x D).
 * f64, rounded to f32; the order of wasm-dsp/voice/src/speaker.rs `adapt_classifier`.
 * @param {SpeakerModel} model
 * @param {ArrayLike<number>[]} rel five D-vectors, the enrolment vowels relative to the speaker mean
 * @param {number} lambda
 * @returns {{w: Float32Array, b: Float32Array}}
 */
export function adaptClassifier(model, rel, lambda) {
  const w = Float32Array.from(model.w);
  const b = Float32Array.from(model.b);
  const lam = Math.fround(lambda);
  for (let k = 0; k < 5; k++) {
    const d = new Float64Array(D);
    for (let j = 0; j < D; j++) d[j] = rel[k][j] - model.siMeans[k * D + j];
    const qd = new Float64Array(X);
    for (let i = 0; i < X; i++) {
      let s = 0;
      for (let j = 0; j < D; j++) s += model.mapQ[i * D + j] * d[j];
      qd[i] = s;
    }
    let muQd = 0;
    for (let i = 0; i < X; i++) muQd += model.vowelMeans[k * X + i] * qd[i];
    let dRd = 0;
    for (let c = 0; c < CONTEXT; c++) for (let j = 0; j < D; j++) dRd += d[j] * qd[c * D + j];
    for (let i = 0; i < X; i++) w[k * X + i] = model.w[k * X + i] + lam * qd[i];
    b[k] = model.b[k] - lam * muQd - 0.5 * lam * lam * dRd;
  }
  return { w, b };
}

/** ||U d||^2 for upper-triangular U. */
function quad(u, d) {
  let q = 0;
  for (let i = 0; i < D; i++) {
    let s = 0;
    for (let j = i; j < D; j++) s += u[i * D + j] * d[j];
    q += s * s;
  }
  return q;
}

/**
 * Reference streaming decoder: frames in (from {@link analyse}), decisions out, two frames late.
 * Mirrors wasm-dsp/voice/src/speaker.rs.
 */
export class SpeakerDecoder {
  /**
   * @param {SpeakerModel} model
   * @param {object} [o]
   * @param {number[][]} o.keys key shapes a i u e o closed (13 mm each)
   * @param {number} [o.meanWeight] frames the starting mean stands for (default 300 enrolled, 50 not)
   * @param {number} [o.meanRate=1/300] floor of the running mean's rate
   * @param {number} [o.smoothing=0.8] one-pole coefficient of the mouth
   * @param {number} [o.vowelGate=0.5] below this gate openness `vowel` is closed
   */
  constructor(model, { keys, meanWeight, ...overrides } = {}) {
    const P = { ...model.params, ...overrides };
    this.p = P;
    this.m = model;
    this.keys = keys;
    this.feat = featureMap(model);
    this.mean = Float64Array.from(model.enrol ? model.enrol.mean.map((v, i) => v + model.speechOffset[i]) : model.priorMean);
    this.count = meanWeight ?? (model.enrol ? P.enrolWeight : P.priorWeight);
    this.ring = [];
    this.mouth = null;
    this.x = new Float64Array(X);
    // The five vowels' Gaussians (centre frame), relative to the speaker mean: from the
    // enrolment, shifted to in-word vowels, or without one the classifier's own vowel means.
    this.beta = model.enrol ? P.beta : P.betaNone;
    this.rel = [0, 1, 2, 3, 4].map((v) => Float64Array.from({ length: D }, (_, i) => (model.enrol
      ? model.enrol.means[v * D + i] + model.shift[v * D + i] - this.mean[i]
      : model.siMeans[v * D + i])));
    const adapted = model.enrol && P.mapLambda > 0 && model.mapQ ? adaptClassifier(model, this.rel, P.mapLambda) : null;
    this.w = adapted ? adapted.w : model.w;
    this.b = adapted ? adapted.b : model.b;
  }

  /**
   * Log-scores of the frame at the centre of the ring.
   * @returns {Float64Array}
   */
  scores() {
    const { m } = this;
    const x = stack(this.ring, HALF, this.mean, this.x);
    const s = new Float64Array(K);
    for (let k = 0; k < K; k++) {
      let v = this.b[k];
      for (let i = 0; i < X; i++) v += this.w[k * X + i] * x[i];
      s[k] = this.p.alpha * v + m.bias[k];
    }
    if (this.beta > 0) {
      const nf = this.p.enrolFrames;
      const u = m.chol;
      const d = new Float64Array(D);
      for (let j = HALF - (nf - 1) / 2; j <= HALF + (nf - 1) / 2; j++) {
        const c = this.ring[j].cep;
        for (let k = 0; k < K; k++) {
          for (let i = 0; i < D; i++) d[i] = c[i] - this.mean[i] - (k < 5 ? this.rel[k][i] : m.otherMeans[(k - 5) * D + i]);
          s[k] += -0.5 * this.beta * quad(u, d) / nf;
        }
      }
    }
    return s;
  }

  /**
   * Takes the next frame; returns the decision for the frame two hops earlier (null for the
   * first two frames).
   * @param {{t:number, cep:ArrayLike<number>, gate:number, levelDb:number, rms:number}} frame
   * @returns {{t:number, vowel:string, mouth:number[], post:Float64Array, gate:number, rms:number}|null}
   */
  push(frame) {
    frame = { ...frame, cep: this.feat(frame.cep) };
    if (this.ring.length === 0) for (let i = 0; i < HALF; i++) this.ring.push(frame);
    this.ring.push(frame);
    if (this.ring.length > CONTEXT) this.ring.shift();
    if (this.ring.length < CONTEXT) return null;
    const centre = this.ring[HALF];
    const s = this.scores();
    const top = Math.max(...s);
    const p = s.map((v) => Math.exp(v - top));
    const z = p.reduce((a, v) => a + v, 0);
    for (let k = 0; k < K; k++) p[k] /= z;
    // Mouth: vowels' key shapes and closed for lip closure and silence; other consonants take
    // no shape of their own (renormalised away: the blend is over the other classes' own
    // exponentials, so that a frame that is surely a consonant does not divide by 1 - p_cons ~ 0).
    let topOther = -Infinity;
    for (let k = 0; k < K; k++) if (k !== CONS) topOther = Math.max(topOther, s[k]);
    const e = s.map((v, k) => (k === CONS ? 0 : Math.exp(v - topOther)));
    const zOther = e.reduce((a, v) => a + v, 0);
    const closedKey = this.keys[5];
    const target = closedKey.map((c, j) => {
      let v = (e[LAB] + e[SIL]) * c;
      for (let k = 0; k < 5; k++) v += e[k] * this.keys[k][j];
      v /= zOther;
      return c + centre.gate * (v - c);
    });
    if (!this.mouth) this.mouth = [...closedKey];
    for (let j = 0; j < target.length; j++) this.mouth[j] += this.p.smoothing * (target[j] - this.mouth[j]);
    let best = 5;
    let bestP = p[LAB] + p[SIL];
    for (let k = 0; k < 5; k++) if (p[k] > bestP) { best = k; bestP = p[k]; }
    const vowel = centre.gate < this.p.vowelGate ? 'closed' : VOWELS[best];
    // The running mean takes voiced frames that are speech (not silence or lip closure).
    if (centre.gate >= 0.5 && p[SIL] + p[LAB] < 0.5 && this.p.meanRate > 0) {
      this.count++;
      const rate = Math.max(1 / this.count, this.p.meanRate);
      for (let i = 0; i < D; i++) this.mean[i] += rate * (centre.cep[i] - this.mean[i]);
    }
    return { t: centre.t, vowel, mouth: [...this.mouth], post: p, gate: centre.gate, rms: centre.rms };
  }
}

/**
 * Decodes a whole recording with the reference decoder.
 * @param {SpeakerModel} model
 * @param {Float32Array} samples
 * @param {number} rateHz
 * @param {ConstructorParameters<typeof SpeakerDecoder>[1]} o
 */
export function decode(model, samples, rateHz, o) {
  return decodeFrames(model, analyse(samples, rateHz), o);
}

/**
 * Decodes frames from {@link analyse} with the reference decoder.
 * @param {SpeakerModel} model
 * @param {ReturnType<typeof analyse>} frames
 * @param {ConstructorParameters<typeof SpeakerDecoder>[1]} o
 */
export function decodeFrames(model, frames, o) {
  const dec = new SpeakerDecoder(model, o);
  const out = [];
  for (const f of frames) {
    const r = dec.push(f);
    if (r) out.push(r);
  }
  return out;
}

/** Weights format version of the speaker model (docs/weights-format.md). */
export const SPEAKER_VERSION = 2;
const PARAM_ORDER = Object.keys(PARAMS);

function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) {
    c ^= b;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  }
  return (c ^ 0xffffffff) >>> 0;
}

/**
 * Serialises a model as a weights v2 file (the layout of wasm-dsp/voice/src/speaker.rs).
 * @param {SpeakerModel} model
 * @param {number[][]} keys key shapes a i u e o closed (6 x 13 mm)
 * @returns {Uint8Array}
 */
export function toBytes(model, keys) {
  const floats = [
    ...keys.flat(), null,
    ...PARAM_ORDER.map((k) => model.params[k]),
    ...model.priorMean, ...model.speechOffset, ...model.w, ...model.b, ...model.bias, ...model.chol,
    ...model.shift, ...model.siMeans, ...model.otherMeans,
    ...(model.mapQ ? [...model.mapQ, ...model.vowelMeans] : []),
    ...(model.enrol ? [...model.enrol.means, ...model.enrol.mean, model.enrol.frames] : []),
  ];
  const len = 20 + 16 + 4 * (floats.length - 1) + 4;
  const out = new Uint8Array(len);
  const dv = new DataView(out.buffer);
  out.set([0x56, 0x4f, 0x58, 0x57]);
  [SPEAKER_VERSION, K, D, CONTEXT, SM_HOP, LPC_ORDER, FRAME_LEN, (model.enrol ? 1 : 0) | (model.mapQ ? 2 : 0)].forEach((v, i) => dv.setUint16(4 + 2 * i, v, true));
  let p = 20;
  for (const f of floats) {
    if (f === null) {
      const label = new TextEncoder().encode(model.label).slice(0, 15);
      out.set(label, p);
      p += 16;
      continue;
    }
    if (!Number.isFinite(f)) throw new Error(`speaker model: non-finite value at byte ${p}`);
    dv.setFloat32(p, f, true);
    p += 4;
  }
  dv.setUint32(p, crc32(out.subarray(0, p)), true);
  return out;
}
