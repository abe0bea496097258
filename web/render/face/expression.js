/**
 * Expression timing and blending as plain functions (no three.js): smooth onset/apex/offset
 * envelopes, cross-fades between emotions, mouth shapes interpolated from the vowel key shapes, and
 * the rule that lets speech and expression share the mouth.
 * @module web/render/face/expression
 */
import { seededRandom } from '../../../protocol/seeded-random.js';

/** Smootherstep: 0 at 0, 1 at 1, zero first and second derivatives at both ends (no pops). */
export function smootherstep(x) {
  const t = Math.min(1, Math.max(0, x));
  return t * t * t * (t * (t * 6 - 15) + 10);
}

/**
 * Intensity of an expression `t` seconds after it was triggered: rises over onset, holds for apex,
 * falls over offset. With `apexS = Infinity` it holds until released.
 * @param {number} t seconds since the trigger
 * @param {{onsetS:number, apexS:number, offsetS:number}} timing
 * @returns {number} 0..1
 */
export function envelope(t, { onsetS, apexS, offsetS }) {
  if (t <= 0) return 0;
  if (t < onsetS) return smootherstep(t / onsetS);
  if (t < onsetS + apexS) return 1;
  return 1 - smootherstep((t - onsetS - apexS) / offsetS);
}

/**
 * Scales an AU weight map.
 * @param {Record<string, number>} aus
 * @param {number} k
 * @returns {Record<string, number>}
 */
export function scaleAus(aus, k) {
  const out = {};
  for (const [name, w] of Object.entries(aus)) out[name] = w * k;
  return out;
}

/**
 * Adds AU maps, clamping each weight to 0..1.
 * @param {...Record<string, number>} maps
 * @returns {Record<string, number>}
 */
export function addAus(...maps) {
  const out = {};
  for (const m of maps) for (const [k, w] of Object.entries(m)) out[k] = (out[k] ?? 0) + w;
  for (const k of Object.keys(out)) out[k] = Math.min(1, Math.max(0, out[k]));
  return out;
}

/**
 * Drives one face's expressions over time: triggered emotions (or custom AU maps) rise, hold and
 * fall with smooth envelopes; a new trigger cross-fades from whatever is showing, so nothing pops.
 */
export class ExpressionTimeline {
  /** @param {{onsetS:number, apexS:number, offsetS:number}} [timing] */
  constructor(timing = { onsetS: 0.35, apexS: 2.0, offsetS: 0.6 }) {
    this.timing = timing;
    /** @type {{aus: Record<string, number>, startS: number, from: Record<string, number>}|null} */
    this.active = null;
  }

  /**
   * Starts an expression at time `nowS`.
   * @param {Record<string, number>} aus AU weights at the apex
   * @param {number} nowS
   * @param {{apexS?: number}} [o] `apexS: Infinity` holds until release()
   */
  trigger(aus, nowS, o = {}) {
    const from = this.sample(nowS);
    this.active = { aus, startS: nowS, from, apexS: o.apexS ?? this.timing.apexS };
  }

  /** Starts the offset now (for held expressions). @param {number} nowS */
  release(nowS) {
    if (!this.active) return;
    const shown = this.sample(nowS);
    this.active = { aus: shown, startS: nowS - this.timing.onsetS, from: {}, apexS: 0 };
  }

  /**
   * AU weights at time `nowS`.
   * @param {number} nowS
   * @returns {Record<string, number>}
   */
  sample(nowS) {
    const a = this.active;
    if (!a) return {};
    const t = nowS - a.startS;
    const timing = { ...this.timing, apexS: a.apexS };
    const rise = t < timing.onsetS ? smootherstep(t / timing.onsetS) : 1;
    const level = envelope(t, timing);
    // during onset: cross-fade from what was showing; afterwards: the envelope alone
    const target = scaleAus(a.aus, level);
    if (rise >= 1) return target;
    return addAus(scaleAus(a.from, 1 - rise), target);
  }
}

/**
 * Mouth parameters (absolute mm, mouth.json order) from vowel key-shape weights. Weights need not sum
 * to 1: the remainder goes to "closed".
 * @param {Partial<Record<'a'|'i'|'u'|'e'|'o'|'closed', number>>} weights
 * @param {object} mouthJson static/models/mouth.json
 * @returns {number[]} 13 values
 */
export function mouthFromKeyShapes(weights, mouthJson) {
  const closed = mouthJson.keyShapes.closed;
  const out = closed.slice();
  for (const [k, w] of Object.entries(weights)) {
    const shape = mouthJson.keyShapes[k];
    if (!shape) throw new Error(`unknown key shape "${k}"`);
    for (let i = 0; i < out.length; i++) out[i] += w * (shape[i] - closed[i]);
  }
  return out;
}

/** AUs that fight the mouth shape of speech (opening, pressing, pouting); they fade as it opens. */
export const SPEECH_SUPPRESSED_AUS = ['AU17', 'AU18', 'AU23', 'AU24', 'AU25', 'AU26', 'AU27'];

/**
 * Blends an expression with speech. Lip-opening AUs (25/26/27) and lip-pressing AUs (23/24) fight
 * the mouth shape, so they fade out as the mouth opens; corner AUs (12/15/20) stay, so a smile
 * survives talking. `openness` 0..1 is how far the mouth is open (e.g. jaw drop / 13 mm).
 * @param {Record<string, number>} aus
 * @param {number} openness
 * @returns {Record<string, number>}
 */
export function blendWithSpeech(aus, openness) {
  const k = 1 - Math.min(1, Math.max(0, openness));
  const out = { ...aus };
  for (const name of SPEECH_SUPPRESSED_AUS) if (name in out) out[name] *= k;
  return out;
}

/**
 * How open a mouth is, 0..1, from its jaw parameter.
 * @param {number[]} mouth 13 values
 * @param {object} mouthJson
 * @returns {number}
 */
export function mouthOpenness(mouth, mouthJson) {
  const j = mouthJson.parameters.findIndex((p) => p.name === 'jaw_y');
  const rest = mouthJson.parameters[j].rest;
  const open = mouthJson.keyShapes.a[j];
  return Math.min(1, Math.max(0, (mouth[j] - rest) / (open - rest)));
}

/** Blinks (AU45, drawn with AU43's lid field) come every 2 to 6 s (issue 19). */
export const BLINK_INTERVAL_S = Object.freeze({ min: 2, max: 6 });

/**
 * @typedef {object} Blinker
 * @property {(nowS: number) => number} sample (also: call the blinker itself) the lid weight at
 *   nowS, 0 open .. 1 closed
 * @property {(nowS: number) => void} trigger blinks now (an emotion change), unless a blink is
 *   under way; the next natural blink comes 2-6 s after this one
 * @property {(nowS: number) => number} count blinks begun up to nowS
 * @property {(nowS: number) => number[]} recent when the last KEPT_BLINKS blinks up to nowS began
 *   (s, oldest first)
 */

/** Blinks whose start times a blinker keeps for `recent`. */
export const KEPT_BLINKS = 8;

/**
 * Natural blinking: the eyes-closed weight over time. Blinks come at intervals drawn uniformly from
 * [minIntervalS, maxIntervalS] (seeded, so every client shows the same avatar blinking alike until
 * an emotion change, which `trigger` turns into a blink), each a smooth close and open of
 * `durationS` (a smootherstep bump, so no pops). Times must not go backwards by more than one
 * blink (the frame clock does not).
 * @param {object} [o]
 * @param {number} [o.minIntervalS=2] @param {number} [o.maxIntervalS=6]
 * @param {number} [o.durationS=0.18] close + open time
 * @param {number} [o.seed=1]
 * @returns {Blinker & ((nowS: number) => number)} callable: the weight at nowS
 */
export function createBlinker({ minIntervalS = BLINK_INTERVAL_S.min, maxIntervalS = BLINK_INTERVAL_S.max, durationS = 0.18, seed = 1 } = {}) {
  const random = seededRandom(seed);
  const interval = () => minIntervalS + (maxIntervalS - minIntervalS) * random();
  // blink start times, extended lazily; the first within one interval of the clock's origin
  let starts = [interval() * random()];
  let counted = 0; // blinks dropped from `starts` that had begun
  const extend = (nowS) => {
    while (starts[starts.length - 1] < nowS + durationS) starts.push(starts[starts.length - 1] + interval());
    // keep the list short: of the blinks that ended more than one duration ago, the last
    // KEPT_BLINKS are kept (recent), the rest only counted
    let past = 0;
    while (past < starts.length - 1 && starts[past] + 2 * durationS < nowS) past++;
    const drop = Math.max(0, past - KEPT_BLINKS);
    if (drop) { counted += drop; starts = starts.slice(drop); }
  };
  const sample = (nowS) => {
    extend(nowS);
    for (let i = starts.length - 1; i >= 0; i--) {
      const t = (nowS - starts[i]) / durationS;
      if (t >= 0 && t <= 1) return t < 0.5 ? smootherstep(t * 2) : smootherstep((1 - t) * 2);
    }
    return 0;
  };
  const blinker = (nowS) => sample(nowS);
  blinker.sample = sample;
  blinker.trigger = (nowS) => {
    extend(nowS);
    if (sample(nowS) > 0) return;
    // the blink now replaces the ones to come; natural blinks resume one interval after it
    starts = starts.filter((t) => t <= nowS);
    starts.push(nowS);
    starts.push(nowS + interval());
  };
  blinker.count = (nowS) => {
    extend(nowS);
    return counted + starts.filter((t) => t <= nowS).length;
  };
  blinker.recent = (nowS) => {
    extend(nowS);
    return starts.filter((t) => t <= nowS).slice(-KEPT_BLINKS);
  };
  return blinker;
}

/**
 * How far eyes turn in their sockets, degrees (yaw either way, pitch up or down); a gaze further
 * round turns the head (the balloon) by the rest (web/render/avatar-gaze.js).
 */
export const EYE_LIMIT_DEG = Object.freeze({ yaw: 30, pitch: 20 });

/**
 * Eye rotation that looks from a head at a target, for eye contact: the target in the head's frame
 * (x right, y up, z forward out of the face) becomes yaw/pitch, clamped to what eyes can do.
 * @param {ArrayLike<number>} targetInHead target position in the head's frame (any unit)
 * @param {{maxYawDeg?: number, maxPitchDeg?: number}} [o]
 * @returns {{yawDeg: number, pitchDeg: number}} for setExpression({gaze}); 0 when the target is behind
 */
export function gazeAt(targetInHead, { maxYawDeg = EYE_LIMIT_DEG.yaw, maxPitchDeg = EYE_LIMIT_DEG.pitch } = {}) {
  const [x, y, z] = targetInHead;
  if (!(z > 0)) return { yawDeg: 0, pitchDeg: 0 };
  const deg = 180 / Math.PI;
  const clamp = (v, m) => Math.max(-m, Math.min(m, v));
  return { yawDeg: clamp(Math.atan2(x, z) * deg, maxYawDeg), pitchDeg: clamp(Math.atan2(y, Math.hypot(x, z)) * deg, maxPitchDeg) };
}

/**
 * Makes any 13 mouth values drawable, so a voice network that overshoots cannot tear or invert the
 * lips: each value is clamped to the range the key shapes span (widened by `marginMm`), then the
 * lips keep at least 60 % of their rest thickness, never overlap, the corners stay within 4 mm of
 * symmetric, the side points stay above/below the corners, the mouth keeps half its rest width, and
 * the chin stays below the lower lip.
 * @param {ArrayLike<number>} mouth 13 values (mm); NaN/absent values become the rest value
 * @param {object} mouthJson
 * @param {number} [marginMm=2]
 * @returns {number[]}
 */
export function sanitizeMouth(mouth, mouthJson, marginMm = 2) {
  const shapes = Object.values(mouthJson.keyShapes);
  const P = mouthJson.parameters;
  const v = P.map((p, i) => {
    let lo = Infinity;
    let hi = -Infinity;
    for (const s of shapes) { lo = Math.min(lo, s[i]); hi = Math.max(hi, s[i]); }
    const x = Number.isFinite(mouth[i]) ? mouth[i] : p.rest;
    return Math.min(hi + marginMm, Math.max(lo - marginMm, x));
  });
  const ix = Object.fromEntries(P.map((p, i) => [p.name, i]));
  const rest = (n) => P[ix[n]].rest;
  const keep = 0.6;
  // the lips do not overlap
  if (v[ix.upper_inner_y] < v[ix.lower_inner_y]) {
    const mid = (v[ix.upper_inner_y] + v[ix.lower_inner_y]) / 2;
    v[ix.upper_inner_y] = mid;
    v[ix.lower_inner_y] = mid;
  }
  // lip thickness, and the chin below the lower lip
  v[ix.upper_outer_y] = Math.max(v[ix.upper_outer_y], v[ix.upper_inner_y] + keep * (rest('upper_outer_y') - rest('upper_inner_y')));
  v[ix.lower_outer_y] = Math.min(v[ix.lower_outer_y], v[ix.lower_inner_y] - keep * (rest('lower_inner_y') - rest('lower_outer_y')));
  v[ix.jaw_y] = Math.min(v[ix.jaw_y], v[ix.lower_outer_y] - keep * (rest('lower_outer_y') - rest('jaw_y')));
  // corners at most `asym` mm apart in height and in distance from the midline (key shapes are symmetric)
  const asym = 4;
  const meanY = (v[ix.corner_r_y] + v[ix.corner_l_y]) / 2;
  const dy = Math.max(-asym, Math.min(asym, v[ix.corner_r_y] - v[ix.corner_l_y]));
  v[ix.corner_r_y] = meanY + dy / 2;
  v[ix.corner_l_y] = meanY - dy / 2;
  const meanHalfW = (v[ix.corner_l_x] - v[ix.corner_r_x]) / 2;
  const dx = Math.max(-asym, Math.min(asym, v[ix.corner_r_x] + v[ix.corner_l_x]));
  v[ix.corner_r_x] = -meanHalfW + dx / 2;
  v[ix.corner_l_x] = meanHalfW + dx / 2;
  // width, and the side points on the right side of the corners
  const halfW = 0.5 * (rest('corner_l_x') - rest('corner_r_x')) / 2;
  v[ix.corner_r_x] = Math.min(v[ix.corner_r_x], -halfW);
  v[ix.corner_l_x] = Math.max(v[ix.corner_l_x], halfW);
  const cornerTop = Math.max(v[ix.corner_r_y], v[ix.corner_l_y]);
  const cornerLow = Math.min(v[ix.corner_r_y], v[ix.corner_l_y]);
  // ...and between the corners and the midline points: the lip line keeps its curvature
  v[ix.upper_side_y] = Math.min(v[ix.upper_outer_y] + 1, Math.max(v[ix.upper_side_y], cornerTop + keep * (rest('upper_side_y') - rest('corner_r_y')), v[ix.upper_inner_y] + 1));
  v[ix.lower_side_y] = Math.max(v[ix.lower_outer_y], Math.min(v[ix.lower_side_y], cornerLow - keep * (rest('corner_r_y') - rest('lower_side_y')), v[ix.lower_inner_y] - 1));
  return v;
}
