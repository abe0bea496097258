/**
 * How one avatar's balloon body shows its emotion over time (the paper: anger swells slowly and
 * turns red, surprise bounces violently, happiness sways back/forth and left/right; sadness, disgust
 * and fear are our designs). The reactions are the `balloon` parameters of static/models/emotions.json
 * (customisable in the AU editor, carried on the wire), evaluated by balloonPose(); this module adds
 * the cross-fade between emotions so that a change never pops. Plain data in and out: the render
 * layer applies the pose.
 */
import { balloonPose } from './balloon-reaction.js';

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

/**
 * Pose of a reaction `tS` seconds after it started, at intensity 0..1.
 * @param {import('./balloon-reaction.js').BalloonParams} params
 * @param {number} tS
 * @param {number} [intensity=1]
 * @returns {BalloonPose}
 */
export function reactionPose(params, tS, intensity = 1) {
  const p = balloonPose(params, tS, intensity);
  return {
    scale: [p.scale, p.scale, p.scale],
    offset: [p.offsetX, p.offsetY, 0],
    pitch: p.pitchRad,
    roll: p.rollRad,
    yaw: p.yawRad,
    tint: p.tint,
    tintAmount: p.tintAmount,
  };
}

/** Linear blend of two poses; f = 0 gives a, 1 gives b. */
export function mixPose(a, b, f) {
  const m = (x, y) => x + (y - x) * f;
  // Blend the tinted colours, not the tints, so that white-to-red never passes through grey.
  const ca = a.tint.map((c) => 1 + (c - 1) * a.tintAmount);
  const cb = b.tint.map((c) => 1 + (c - 1) * b.tintAmount);
  return {
    scale: a.scale.map((v, i) => m(v, b.scale[i])),
    offset: a.offset.map((v, i) => m(v, b.offset[i])),
    pitch: m(a.pitch, b.pitch),
    roll: m(a.roll, b.roll),
    yaw: m(a.yaw, b.yaw),
    tint: ca.map((c, i) => m(c, cb[i])),
    tintAmount: 1,
  };
}

const smoothstep = (x) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));

/**
 * Follows one avatar's emotion over time, blending from the pose shown at a change to the new
 * reaction so that there is never a pop.
 */
export class BalloonAnimator {
  /**
   * @param {() => Record<string, import('./balloon-reaction.js').BalloonParams>} reactions the
   *   standard reactions by emotion name (from emotions.json; empty until it has loaded)
   * @param {number} [blendS=0.35] cross-fade time at each change
   */
  constructor(reactions = () => ({}), blendS = 0.35) {
    this.reactions = reactions;
    this.blendS = blendS;
    this.emotion = 'neutral';
    this.intensity = 1;
    this.custom = null;
    this.startS = 0;
    this.fromPose = restPose();
  }

  /**
   * @param {string} emotion name
   * @param {number} intensity 0..1
   * @param {number} nowS
   * @param {import('./balloon-reaction.js').BalloonParams|null} [custom] this user's own reaction
   */
  set(emotion, intensity, nowS, custom = null) {
    if (emotion === this.emotion && intensity === this.intensity && custom === this.custom) return;
    this.fromPose = this.pose(nowS);
    this.emotion = emotion;
    this.intensity = intensity;
    this.custom = custom;
    this.startS = nowS;
  }

  /** @param {number} nowS @returns {BalloonPose} */
  pose(nowS) {
    const params = this.custom ?? this.reactions()[this.emotion];
    const t = nowS - this.startS;
    const target = params ? reactionPose(params, t, this.intensity) : restPose();
    const f = smoothstep(t / this.blendS);
    return f >= 1 ? target : mixPose(this.fromPose, target, f);
  }
}
