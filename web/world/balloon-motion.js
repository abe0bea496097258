/**
 * How the balloon body shows an emotion (the paper: anger swells slowly and turns red, surprise
 * bounces violently, happiness sways back/forth and left/right; sadness, disgust and fear are our
 * designs). One parametric model; each emotion is a set of parameters a user can customise and send.
 * Pure functions: the render layer applies the pose to the balloon mesh.
 */

/**
 * @typedef {object} BalloonReaction
 * @property {number} onsetS seconds to reach the full reaction
 * @property {number} swell body scale at full reaction (1 = unchanged)
 * @property {number} squash vertical stretch (+) or squash (-), as a fraction
 * @property {number[]} color tint colour [r, g, b] 0..1
 * @property {number} colorAmount 0..1 how far the body colour moves to the tint
 * @property {number} bounceM height of the bounce, metres
 * @property {number} bounceHz bounces per second
 * @property {number} swayRad amplitude of the back/forth and left/right sway, radians
 * @property {number} swayHz sway cycles per second
 * @property {number} sinkM how far the body sinks, metres
 * @property {number} leanRad forward lean (+) or recoil (-), radians
 * @property {number} yawRad turn away, radians
 * @property {number} shiverM lateral shiver amplitude, metres
 * @property {number} shiverHz shiver frequency
 */

const NONE = Object.freeze({
  onsetS: 0.3, swell: 1, squash: 0, color: [1, 1, 1], colorAmount: 0, bounceM: 0, bounceHz: 0,
  swayRad: 0, swayHz: 0, sinkM: 0, leanRad: 0, yawRad: 0, shiverM: 0, shiverHz: 0,
});

/** Default reactions by emotion name. @type {Readonly<Record<string, BalloonReaction>>} */
export const DEFAULT_BALLOON_REACTIONS = Object.freeze({
  neutral: NONE,
  anger: { ...NONE, onsetS: 2.5, swell: 1.35, color: [1, 0.12, 0.08], colorAmount: 0.8, shiverM: 0.01, shiverHz: 14 },
  sadness: { ...NONE, onsetS: 1.5, swell: 0.92, squash: -0.06, color: [0.35, 0.45, 0.8], colorAmount: 0.5, sinkM: 0.25, leanRad: 0.3, bounceM: 0.02, bounceHz: 0.3 },
  happiness: { ...NONE, onsetS: 0.4, swell: 1.05, color: [1, 0.85, 0.3], colorAmount: 0.35, swayRad: 0.22, swayHz: 1.2, bounceM: 0.05, bounceHz: 2.4 },
  disgust: { ...NONE, onsetS: 0.6, swell: 0.95, squash: 0.06, color: [0.5, 0.75, 0.2], colorAmount: 0.55, leanRad: -0.22, yawRad: 0.45 },
  surprise: { ...NONE, onsetS: 0.15, swell: 1.1, color: [1, 1, 0.75], colorAmount: 0.2, bounceM: 0.5, bounceHz: 2.6 },
  fear: { ...NONE, onsetS: 0.25, swell: 0.8, color: [0.8, 0.85, 1], colorAmount: 0.5, leanRad: -0.15, sinkM: 0.1, shiverM: 0.035, shiverHz: 9 },
});

/**
 * @typedef {object} BalloonPose
 * @property {number[]} scale [sx, sy, sz]
 * @property {number[]} offset [x, y, z] metres in the avatar's frame (x right, z back)
 * @property {number} pitch forward lean, radians
 * @property {number} roll radians
 * @property {number} yaw radians
 * @property {number[]} tint [r, g, b]
 * @property {number} tintAmount 0..1
 */

/** The pose at rest. @returns {BalloonPose} */
export function restPose() {
  return { scale: [1, 1, 1], offset: [0, 0, 0], pitch: 0, roll: 0, yaw: 0, tint: [1, 1, 1], tintAmount: 0 };
}

const smoothstep = (x) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));

/**
 * Pose of a reaction `tS` seconds after it started, at intensity 0..1.
 * @param {BalloonReaction} r
 * @param {number} tS
 * @param {number} [intensity=1]
 * @returns {BalloonPose}
 */
export function reactionPose(r, tS, intensity = 1) {
  const ramp = smoothstep(tS / Math.max(r.onsetS, 1e-3)) * intensity;
  const s = 1 + (r.swell - 1) * ramp;
  const sq = r.squash * ramp;
  const swayPhase = 2 * Math.PI * r.swayHz * tS;
  const bounce = r.bounceM * Math.abs(Math.sin(Math.PI * r.bounceHz * tS)) * Math.min(1, ramp * 3);
  return {
    scale: [s * (1 - sq / 2), s * (1 + sq), s * (1 - sq / 2)],
    offset: [
      r.shiverM * Math.sin(2 * Math.PI * r.shiverHz * tS) * ramp + 0.6 * r.swayRad * Math.sin(swayPhase / 2) * ramp,
      -r.sinkM * ramp + bounce,
      0,
    ],
    pitch: r.leanRad * ramp + r.swayRad * Math.sin(swayPhase) * ramp,
    roll: r.swayRad * Math.sin(swayPhase / 2 + Math.PI / 3) * ramp,
    yaw: r.yawRad * ramp,
    tint: r.color.slice(),
    tintAmount: r.colorAmount * ramp,
  };
}

/** Linear blend of two poses; f = 0 gives a, 1 gives b. */
export function mixPose(a, b, f) {
  const m = (x, y) => x + (y - x) * f;
  // Blend the tinted colours, not the tints, so that white-to-red never passes through grey.
  const ca = a.tint.map((c) => 1 + (c - 1) * a.tintAmount);
  const cb = b.tint.map((c) => 1 + (c - 1) * b.tintAmount);
  const colour = ca.map((c, i) => m(c, cb[i]));
  return {
    scale: a.scale.map((v, i) => m(v, b.scale[i])),
    offset: a.offset.map((v, i) => m(v, b.offset[i])),
    pitch: m(a.pitch, b.pitch),
    roll: m(a.roll, b.roll),
    yaw: m(a.yaw, b.yaw),
    tint: colour,
    tintAmount: 1,
  };
}

/**
 * Follows one avatar's emotion over time, blending from the pose shown at a change to the new
 * reaction so that there is never a pop.
 */
export class BalloonAnimator {
  /**
   * @param {Record<string, BalloonReaction>} [reactions=DEFAULT_BALLOON_REACTIONS]
   * @param {number} [blendS=0.35] cross-fade time at each change
   */
  constructor(reactions = DEFAULT_BALLOON_REACTIONS, blendS = 0.35) {
    this.reactions = reactions;
    this.blendS = blendS;
    this.emotion = 'neutral';
    this.intensity = 1;
    this.startS = 0;
    this.fromPose = restPose();
    this.lastPose = restPose();
  }

  /**
   * @param {string} emotion name
   * @param {number} intensity 0..1
   * @param {number} nowS
   */
  set(emotion, intensity, nowS) {
    if (emotion === this.emotion && intensity === this.intensity) return;
    this.fromPose = this.pose(nowS);
    this.emotion = emotion;
    this.intensity = intensity;
    this.startS = nowS;
  }

  /** @param {number} nowS @returns {BalloonPose} */
  pose(nowS) {
    const r = this.reactions[this.emotion] ?? this.reactions.neutral ?? NONE;
    const t = nowS - this.startS;
    const target = reactionPose(r, t, this.intensity);
    const f = smoothstep(t / this.blendS);
    this.lastPose = f >= 1 ? target : mixPose(this.fromPose, target, f);
    return this.lastPose;
  }
}
