/**
 * Where an avatar looks (issue 19, eye contact), as plain data: the user's own gaze from the view
 * and the people around (whom it is turned towards, whom the pointer rests on, who speaks), and the
 * small saccades every viewer adds to the eyes it draws. The wire carries the result
 * ({target, yaw, pitch}, protocol/wire.js `Gaze`); web/render/avatar-view.js turns it into eye and
 * head rotation.
 * @module web/world/gaze
 */
import { GAZE_AHEAD, GAZE_MAX_PITCH_DEG, GAZE_MAX_YAW_DEG } from '../../protocol/wire.js';
import { seededRandom } from '../../protocol/seeded-random.js';

/** Someone this close to the view axis (degrees) is the one you are turned towards. */
export const GAZE_CONE_DEG = 20;
/** People further than this (m) are not looked at by being in view. */
export const GAZE_RANGE_M = 12;
/** A speaker this close (m) and in front (within GAZE_MAX_YAW_DEG of the heading) draws the eyes. */
export const SPEAKER_GAZE_RANGE_M = 8;

const DEG = 180 / Math.PI;

/**
 * The direction from `from` to `to` relative to a heading, in degrees: yaw + to the left (heading's
 * sense: 0 faces -z, positive turns counter-clockwise seen from above), pitch + up.
 * @param {number[]} from [x, y, z] @param {number[]} to [x, y, z] @param {number} headingRad
 * @returns {{yaw:number, pitch:number, distance:number}} distance in metres
 */
export function directionFrom(from, to, headingRad) {
  const dx = to[0] - from[0];
  const dy = to[1] - from[1];
  const dz = to[2] - from[2];
  const horizontal = Math.hypot(dx, dz);
  // the heading's forward is (-sin h, -cos h); the yaw of (dx, dz) measured the same way
  const bearing = Math.atan2(-dx, -dz);
  return { yaw: wrapDeg((bearing - headingRad) * DEG), pitch: Math.atan2(dy, horizontal) * DEG, distance: Math.hypot(horizontal, dy) };
}

/** An angle in degrees wrapped to [-180, 180). @param {number} deg */
export function wrapDeg(deg) {
  return ((((deg + 180) % 360) + 360) % 360) - 180;
}

/**
 * The user's own gaze: whom (and which way) this avatar looks.
 * 1. In Walk Mode, the person the pointer rests on.
 * 2. Else the person it is turned towards: within GAZE_CONE_DEG of the view axis and GAZE_RANGE_M,
 *    the one closest to the axis.
 * 3. Else the nearest current speaker within SPEAKER_GAZE_RANGE_M in front of it.
 * 4. Else nobody: along the view axis.
 * @param {object} o
 * @param {{position:number[], heading:number}} o.self
 * @param {Iterable<{id:number, position:number[], speaking?:boolean}>} o.people the others, where
 *   they are shown now
 * @param {{yaw:number, pitch:number}} [o.view] the view axis relative to the heading, degrees (the
 *   centre of the screen in Walk Mode; 0, 0 in Fly Mode, where the avatar looks where it faces)
 * @param {number|null} [o.pointerTarget] the person under the resting pointer (Walk Mode), or null
 * @param {number} o.eyeHeightM eyes above the feet (web/render/avatar-view.js EYE_HEIGHT)
 * @returns {import('../../protocol/wire.js').Gaze} yaw and pitch in whole degrees within the wire's limits
 */
export function chooseGaze({ self, people, view = GAZE_AHEAD, pointerTarget = null, eyeHeightM }) {
  const eye = (p) => [p[0], p[1] + eyeHeightM, p[2]];
  const from = eye(self.position);
  const seen = [];
  for (const p of people) seen.push({ id: p.id, speaking: Boolean(p.speaking), ...directionFrom(from, eye(p.position), self.heading) });
  // whole degrees, as the wire carries them: this user's state() shows what the others receive
  const aim = (who) => ({ target: who.id, yaw: clampDeg(who.yaw, GAZE_MAX_YAW_DEG), pitch: clampDeg(who.pitch, GAZE_MAX_PITCH_DEG) });
  if (pointerTarget !== null) {
    const who = seen.find((p) => p.id === pointerTarget);
    if (who) return aim(who);
  }
  let best = null;
  let bestOff = GAZE_CONE_DEG;
  for (const p of seen) {
    if (p.distance > GAZE_RANGE_M) continue;
    const off = angleBetween(p, view);
    if (off <= bestOff) { best = p; bestOff = off; }
  }
  if (best) return aim(best);
  let speaker = null;
  for (const p of seen) {
    if (!p.speaking || p.distance > SPEAKER_GAZE_RANGE_M || Math.abs(p.yaw) > GAZE_MAX_YAW_DEG) continue;
    if (!speaker || p.distance < speaker.distance) speaker = p;
  }
  if (speaker) return aim(speaker);
  return { target: null, yaw: clampDeg(view.yaw, GAZE_MAX_YAW_DEG), pitch: clampDeg(view.pitch, GAZE_MAX_PITCH_DEG) };
}

/**
 * Whether a gaze needs no new STATE: the same target, or, looking at nobody, the same whole
 * degrees. A target's direction changes as either of the two moves, but every viewer aims at the
 * target itself; the angles then only serve viewers who do not know the target, and go with the
 * next state sent anyway (a move, or the idle one each second). So a user standing and watching
 * someone walk by sends no more than before.
 */
export function sameGaze(a, b) {
  const target = a.target ?? null;
  if (target !== (b.target ?? null)) return false;
  return target !== null || (Math.round(a.yaw) === Math.round(b.yaw) && Math.round(a.pitch) === Math.round(b.pitch));
}

/**
 * Angle between two directions given as yaw/pitch in degrees (great-circle distance).
 * @param {{yaw:number, pitch:number}} a @param {{yaw:number, pitch:number}} b
 * @returns {number} degrees, 0..180
 */
export function angleBetween(a, b) {
  const r = Math.PI / 180;
  const va = unit(a.yaw * r, a.pitch * r);
  const vb = unit(b.yaw * r, b.pitch * r);
  const dot = va[0] * vb[0] + va[1] * vb[1] + va[2] * vb[2];
  return Math.acos(Math.max(-1, Math.min(1, dot))) * DEG;
}

function unit(yaw, pitch) {
  return [Math.sin(yaw) * Math.cos(pitch), Math.sin(pitch), Math.cos(yaw) * Math.cos(pitch)];
}

/** Whole degrees within ±max (-0 made 0). */
function clampDeg(v, max) {
  return Math.round(Math.max(-max, Math.min(max, v))) || 0;
}

/**
 * Saccade sizes, degrees: small hops over a face looked at (between its eyes and mouth), larger
 * ones while looking at nobody; fixations between them last 0.3-1.5 s.
 */
export const SACCADES = Object.freeze({ onFaceDeg: 1.5, freeDeg: 5, minFixationS: 0.3, maxFixationS: 1.5 });

/**
 * Natural saccades: the eyes rest (fixate) for a while, then jump to a point nearby. Returns the
 * offset from the gaze direction at a time, a step function (a saccade takes ~30 ms, which the
 * eyes' own easing in the renderer gives). Seeded, so a test can reproduce it; each viewer draws
 * them itself, so they cost nothing on the wire.
 * @param {{seed?: number}} [o]
 * @returns {(nowS: number, onFace: boolean) => {yaw:number, pitch:number}} degrees
 */
export function createSaccades({ seed = 1 } = {}) {
  const random = seededRandom(seed ^ 0x5acade);
  let nextS = -Infinity;
  let unitOffset = [0, 0];
  return (nowS, onFace) => {
    if (nowS >= nextS || nowS < nextS - SACCADES.maxFixationS) {
      nextS = nowS + SACCADES.minFixationS + (SACCADES.maxFixationS - SACCADES.minFixationS) * random();
      // a point in the unit disc, flatter in pitch (eyes scan faces and scenes mostly sideways)
      const a = 2 * Math.PI * random();
      const r = Math.sqrt(random());
      unitOffset = [Math.cos(a) * r, Math.sin(a) * r * 0.6];
    }
    const size = onFace ? SACCADES.onFaceDeg : SACCADES.freeDeg;
    return { yaw: unitOffset[0] * size, pitch: unitOffset[1] * size };
  };
}
