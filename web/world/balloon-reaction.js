/**
 * Balloon-body reactions to emotions as a pure function of time (no three.js): the renderer applies
 * the returned pose to the balloon. Parameters come from static/models/emotions.json (`balloon` of
 * each emotion), can be customised in the AU editor and are small enough to send on the wire.
 * @module web/world/balloon-reaction
 */

/**
 * @typedef {object} BalloonParams
 * @property {number} scale target scale (1 = rest)
 * @property {number} scaleTimeS time constant of swelling/shrinking (s)
 * @property {string} tint '#rrggbb' the body blends toward
 * @property {number} tintAmount 0..1
 * @property {number} bounceAmplitudeM vertical bounce (m)
 * @property {number} bounceHz
 * @property {number} swayPitchDeg back/forth sway amplitude
 * @property {number} swayRollDeg left/right sway amplitude
 * @property {number} swayHz
 * @property {number} tiltForwardDeg static lean (negative = back)
 * @property {number} [yawAwayDeg] turn away
 * @property {number} shiverAmplitudeM fast horizontal tremble (m)
 * @property {number} shiverHz
 * @property {number} sinkM how far the body sinks (m)
 */

/**
 * @typedef {object} BalloonPose
 * @property {number} scale uniform scale factor of the body
 * @property {number} offsetY vertical offset (m)
 * @property {number} offsetX sideways offset (m)
 * @property {number} pitchRad forward lean (+ = forward)
 * @property {number} rollRad sideways lean
 * @property {number} yawRad turn
 * @property {[number, number, number]} tint linear 0..1 RGB of the tint colour
 * @property {number} tintAmount 0..1, already scaled by the emotion's intensity
 */

/**
 * Parses '#rrggbb'.
 * @param {string} hex
 * @returns {[number, number, number]} 0..1 each
 */
export function hexToRgb(hex) {
  const m = /^#([0-9a-f]{6})$/i.exec(hex);
  if (!m) throw new Error(`tint must be #rrggbb, got "${hex}"`);
  const n = parseInt(m[1], 16);
  return [((n >> 16) & 255) / 255, ((n >> 8) & 255) / 255, (n & 255) / 255];
}

/**
 * The balloon's pose `t` seconds after an emotion started, at expression intensity `level` (0..1,
 * e.g. the envelope of the expression timeline, so the body calms down as the face does).
 * Swelling follows a first-order rise with `scaleTimeS` (anger swells slowly); oscillations are
 * sines faded in with the level, so nothing jumps.
 * @param {BalloonParams} p
 * @param {number} t seconds since the emotion was triggered
 * @param {number} level 0..1
 * @returns {BalloonPose}
 */
export function balloonPose(p, t, level) {
  const k = Math.max(0, Math.min(1, level));
  const tt = Math.max(0, t);
  const rise = 1 - Math.exp(-tt / Math.max(1e-3, p.scaleTimeS));
  const deg = Math.PI / 180;
  const w = (hz) => 2 * Math.PI * hz * tt;
  return {
    scale: 1 + (p.scale - 1) * rise * k,
    offsetY: k * (p.bounceAmplitudeM * Math.abs(Math.sin(w(p.bounceHz) / 2)) - p.sinkM * rise),
    offsetX: k * p.shiverAmplitudeM * Math.sin(w(p.shiverHz)),
    pitchRad: k * deg * (p.tiltForwardDeg * rise + p.swayPitchDeg * Math.sin(w(p.swayHz))),
    rollRad: k * deg * p.swayRollDeg * Math.sin(w(p.swayHz) + Math.PI / 2),
    yawRad: k * deg * (p.yawAwayDeg ?? 0) * rise,
    tint: hexToRgb(p.tint),
    tintAmount: k * p.tintAmount * rise,
  };
}
