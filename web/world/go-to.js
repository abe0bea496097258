/**
 * "Go to" someone (the people panel): this user's avatar glides, hopping over what stands in the
 * way when the way is long, to a point just outside the other's personal space, on the side it
 * came from, and ends facing them. Plain data in, plain data out; the frame loop drives it.
 * @module web/world/go-to
 */
import { keepOutside, wrapAngle } from './movement.js';
import { AVATAR_RADIUS_M } from './scenery.js';

/**
 * Where a "go to" stops: this far from the other's centre, a conversation's distance (walking
 * into someone stops at 1.0 m, the two footprints; closer than this, in Walk Mode, the other's
 * balloon fills the view).
 */
export const GO_TO_DISTANCE_M = 2;
/** Ways longer than this hop (a balloon's flight) instead of gliding along the ground. */
const HOP_FROM_M = 4;

/**
 * The heading that faces `to` from `from` (0 faces -z, positive turns left; movement.js facing).
 * @param {number[]} from [x, y, z] @param {number[]} to [x, y, z]
 */
export function headingTowards(from, to) {
  return wrapAngle(Math.atan2(-(to[0] - from[0]), -(to[2] - from[2])));
}

/**
 * Where to stop next to `target`, coming from `from`: GO_TO_DISTANCE_M from its centre towards
 * `from`, moved out of every solid (the scenery and every avatar's footprint, `target`'s
 * included), facing `target`.
 * @param {number[]} from [x, y, z]
 * @param {number[]} target [x, y, z]
 * @param {readonly {x:number, z:number, r:number}[]} solids
 * @param {{radiusM?:number, distanceM?:number}} [o]
 * @returns {{position:number[], heading:number}}
 */
export function arrivalPoint(from, target, solids, { radiusM = AVATAR_RADIUS_M, distanceM = GO_TO_DISTANCE_M } = {}) {
  let dx = from[0] - target[0];
  let dz = from[2] - target[2];
  let d = Math.hypot(dx, dz);
  if (d < 1e-6) [dx, dz, d] = [0, 1, 1];
  const p = keepOutside([target[0] + (dx / d) * distanceM, 0, target[2] + (dz / d) * distanceM], solids, radiusM);
  return { position: p, heading: headingTowards(p, target) };
}

/**
 * A glide from where `self` is now towards `target`.
 * @param {{position:number[], heading:number}} self
 * @param {number} targetId
 * @param {number[]} target its position now
 * @param {number} nowMs
 * @returns {{targetId:number, from:number[], fromHeading:number, startMs:number, durationMs:number, hopM:number}}
 */
export function planGoTo(self, targetId, target, nowMs) {
  const d = Math.hypot(target[0] - self.position[0], target[2] - self.position[2]);
  return {
    targetId,
    from: [self.position[0], 0, self.position[2]],
    fromHeading: self.heading,
    startMs: nowMs,
    durationMs: Math.min(2500, Math.max(500, 400 + d * 45)),
    hopM: d > HOP_FROM_M ? Math.min(5, d * 0.2) : 0,
  };
}

/**
 * Where the glide has got to at `nowMs`: eased from the start to the arrival point next to where
 * the target is now (it may have moved), up and down again on a hop; done at the arrival point,
 * on the ground.
 * @param {ReturnType<typeof planGoTo>} plan
 * @param {number[]} target the target's position now
 * @param {readonly {x:number, z:number, r:number}[]} solids
 * @param {number} nowMs
 * @param {number} [radiusM]
 * @returns {{position:number[], heading:number, done:boolean}}
 */
export function goToAt(plan, target, solids, nowMs, radiusM = AVATAR_RADIUS_M) {
  const t = Math.min(1, Math.max(0, (nowMs - plan.startMs) / plan.durationMs));
  const end = arrivalPoint(plan.from, target, solids, { radiusM });
  if (t >= 1) return { position: end.position, heading: end.heading, done: true };
  const e = t * t * (3 - 2 * t);
  const [x0, , z0] = plan.from;
  return {
    position: [x0 + (end.position[0] - x0) * e, plan.hopM * 4 * t * (1 - t), z0 + (end.position[2] - z0) * e],
    heading: wrapAngle(plan.fromHeading + wrapAngle(end.heading - plan.fromHeading) * e),
    done: false,
  };
}
