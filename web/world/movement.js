/**
 * Avatar kinematics as in the paper: forward, back, turn left, turn right. Plain data in, plain
 * data out; the input layer produces an intent, the render layer draws the result.
 */

/** Walking speed, m/s. */
export const WALK_SPEED = 3;
/** Turning speed, rad/s. */
export const TURN_SPEED = 2.1;
/** Avatars stay inside this square (metres from the origin). */
export const WORLD_HALF_SIZE = 60;

/**
 * @typedef {object} MoveIntent
 * @property {number} forward -1 (back) .. 1 (forward)
 * @property {number} turn -1 (right) .. 1 (left)
 */

/**
 * Unit vector the avatar faces for a heading (0 = -z; positive turns left, seen from above).
 * @param {number} heading radians
 * @returns {number[]} [x, z]
 */
export function facing(heading) {
  return [-Math.sin(heading), -Math.cos(heading)];
}

/**
 * Advances position and heading by one time step.
 * @param {{position:number[], heading:number}} s current state (not modified)
 * @param {MoveIntent} intent
 * @param {number} dtS seconds
 * @returns {{position:number[], heading:number, moved:boolean}}
 */
export function step(s, intent, dtS) {
  const dt = Math.min(Math.max(dtS, 0), 0.1); // a stalled tab must not teleport
  const heading = s.heading + clamp(intent.turn, -1, 1) * TURN_SPEED * dt;
  const [fx, fz] = facing(heading);
  const v = clamp(intent.forward, -1, 1) * WALK_SPEED * dt;
  const position = [
    clamp(s.position[0] + fx * v, -WORLD_HALF_SIZE, WORLD_HALF_SIZE),
    s.position[1],
    clamp(s.position[2] + fz * v, -WORLD_HALF_SIZE, WORLD_HALF_SIZE),
  ];
  const moved = heading !== s.heading || position[0] !== s.position[0] || position[2] !== s.position[2];
  return { position, heading: wrapAngle(heading), moved };
}

/** @param {number} a radians @returns {number} a in [-PI, PI) */
export function wrapAngle(a) {
  return ((((a + Math.PI) % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI)) - Math.PI;
}

function clamp(v, lo, hi) {
  return v < lo ? lo : v > hi ? hi : v;
}
