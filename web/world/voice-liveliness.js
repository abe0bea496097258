/**
 * The voice's prosody on the avatar (issue 19, "expression from the voice"): a speaker's
 * liveliness (protocol/prosody.js) sways the balloon back/forth and left/right, every syllable
 * nucleus gives it a small hop (a stressed one a larger hop) and every stressed syllable raises
 * the brows a little (AU1 + AU2). Silence gives none of it. Plain data in and out, on the frames'
 * own clock (a speaker's capture time as heard, or the own capture time); the render layer adds
 * the result to the emotion's pose (web/render/avatar-view.js).
 * @module web/world/voice-liveliness
 */
import { ProsodyTracker } from '../../protocol/prosody.js';

/** How much motion full liveliness gives. */
export const LIVELINESS_MOTION = Object.freeze({
  /** Sway amplitude at liveliness 1, degrees (happiness sways 10 and 12). */
  swayPitchDeg: 4,
  swayRollDeg: 5,
  swayHz: 0.8,
  /** A syllable's hop at liveliness 1, metres, and how long it lasts, s. */
  hopM: 0.03,
  hopS: 0.22,
  /** A stressed syllable hops this much higher. */
  stressHop: 1.6,
  /** Brow raise on a stressed syllable (AU1 and AU2 weight, 0..1): rise, hold, fall (s). */
  brow: 0.35,
  browRiseS: 0.08,
  browHoldS: 0.15,
  browFallS: 0.4,
  /** Liveliness rises towards its target with this time constant, s (it falls with the target). */
  smoothS: 0.5,
});

const smoothstep = (x) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));

/**
 * What one avatar shows of its voice's prosody now.
 * @typedef {object} LivelinessFrame
 * @property {number} pitchRad forward sway to add to the balloon's pose
 * @property {number} rollRad sideways sway
 * @property {number} liftM hop to add to the balloon's height
 * @property {number} brow AU1 and AU2 weight to add to the face
 * @property {number} liveliness 0..1 (smoothed)
 * @property {number} swayDeg the sideways sway's amplitude now, degrees
 */

/** A frame of no motion (prosody off or silent). @type {Readonly<LivelinessFrame>} */
export const STILL = Object.freeze({ pitchRad: 0, rollRad: 0, liftM: 0, brow: 0, liveliness: 0, swayDeg: 0 });

/** One speaker's prosody and the motion it gives. */
export class VoiceLiveliness {
  /** @param {Partial<typeof LIVELINESS_MOTION>} [motion] */
  constructor(motion = {}) {
    this.m = { ...LIVELINESS_MOTION, ...motion };
    this.tracker = new ProsodyTracker();
    this.reset();
  }

  reset() {
    this.tracker.reset();
    this.level = 0;
    this.lastS = null;
    this.phase = 0;
    /** Recent hops and brow raises: {t, amp}. */
    this.hops = [];
    this.brows = [];
    /** The largest hop, brow raise and sway amplitude shown since the start (for state()). */
    this.maxLiftM = 0;
    this.maxBrow = 0;
    this.maxSwayDeg = 0;
  }

  /**
   * One frame of the voice (from the worklet, or a MOUTH frame from the wire).
   * @param {{t: number, levelDb: number, f0Hz: number}} f
   */
  push(f) {
    this.tracker.push(f);
    const fresh = this.tracker.takeNuclei();
    if (!fresh.length) return;
    const live = Math.max(this.level, this.tracker.summary(f.t).liveliness);
    for (const n of fresh) {
      this.hops.push({ t: n.t, amp: this.m.hopM * live * (n.stressed ? this.m.stressHop : 1) });
      if (n.stressed) this.brows.push({ t: n.t, amp: this.m.brow });
    }
  }

  /**
   * The motion at `tS` (the frames' clock). Call it once per drawn frame, with a time that only
   * goes forward (an earlier time is answered without advancing the smoothing).
   * @param {number} tS
   * @returns {LivelinessFrame}
   */
  sample(tS) {
    const m = this.m;
    const target = this.tracker.summary(tS).liveliness;
    if (this.lastS !== null && tS > this.lastS) {
      const dt = Math.min(0.25, tS - this.lastS);
      // Rising, it follows smoothly; falling, it follows the target at once (whose activity term
      // already fades over PROSODY.releaseS), so that silence stills the balloon in 1.4 s.
      this.level = target < this.level ? target : this.level + (target - this.level) * (1 - Math.exp(-dt / m.smoothS));
      this.phase = (this.phase + 2 * Math.PI * m.swayHz * dt) % (2 * Math.PI);
    }
    if (this.lastS === null || tS > this.lastS) this.lastS = tS;
    const L = this.level;
    const deg = Math.PI / 180;
    let liftM = 0;
    this.hops = this.hops.filter((h) => tS - h.t < m.hopS);
    for (const h of this.hops) {
      const u = (tS - h.t) / m.hopS;
      if (u >= 0) liftM = Math.max(liftM, h.amp * Math.sin(Math.PI * u));
    }
    let brow = 0;
    const browS = m.browRiseS + m.browHoldS + m.browFallS;
    this.brows = this.brows.filter((b) => tS - b.t < browS);
    for (const b of this.brows) {
      const a = tS - b.t;
      if (a < 0) continue;
      const env = a < m.browRiseS ? smoothstep(a / m.browRiseS) : a < m.browRiseS + m.browHoldS ? 1 : 1 - smoothstep((a - m.browRiseS - m.browHoldS) / m.browFallS);
      brow = Math.max(brow, b.amp * env);
    }
    this.maxLiftM = Math.max(this.maxLiftM, liftM);
    this.maxBrow = Math.max(this.maxBrow, brow);
    this.maxSwayDeg = Math.max(this.maxSwayDeg, m.swayRollDeg * L);
    return {
      pitchRad: L > 0 ? deg * m.swayPitchDeg * L * Math.sin(this.phase) : 0,
      rollRad: L > 0 ? deg * m.swayRollDeg * L * Math.sin(this.phase + Math.PI / 2) : 0,
      liftM,
      brow,
      liveliness: L,
      swayDeg: m.swayRollDeg * L,
    };
  }

  /**
   * Plain data for state(): the prosody and the motion now.
   * @param {LivelinessFrame} shown what sample() gave for this drawn frame
   */
  report(shown) {
    const s = this.tracker.summary();
    return {
      levelDb: Number.isFinite(s.levelDb) ? s.levelDb : null, f0Hz: s.f0Hz, medianF0Hz: s.medianF0Hz, rangeSt: s.rangeSt,
      rateHz: s.rateHz, nuclei: s.nuclei, stresses: s.stresses,
      liveliness: shown.liveliness, swayDeg: shown.swayDeg, liftM: shown.liftM, brow: shown.brow,
      peak: { swayDeg: this.maxSwayDeg, liftM: this.maxLiftM, brow: this.maxBrow },
    };
  }
}
