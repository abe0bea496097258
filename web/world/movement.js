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
 * @property {number} [yaw] a heading change to make now, radians (positive: left), besides the
 *   turn: what a finger looking round turned by since the last step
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
 * Advances position and heading by one time step. A walking avatar does not pass through the
 * `solids` (circles on the ground: the scenery, other avatars' footprints): a step that would end
 * inside one ends on its edge instead, so that walking into something slides along it.
 * @param {{position:number[], heading:number}} s current state (not modified)
 * @param {MoveIntent} intent
 * @param {number} dtS seconds
 * @param {readonly {x:number, z:number, r:number}[]} [solids] circles the avatar's centre must
 *   stay `radiusM` outside of
 * @param {number} [radiusM] the avatar's own footprint radius
 * @returns {{position:number[], heading:number, moved:boolean}}
 */
export function step(s, intent, dtS, solids = [], radiusM = 0) {
  const dt = Math.min(Math.max(dtS, 0), 0.1); // a stalled tab must not teleport
  const heading = s.heading + (intent.yaw ?? 0) + clamp(intent.turn, -1, 1) * TURN_SPEED * dt;
  const [fx, fz] = facing(heading);
  const v = clamp(intent.forward, -1, 1) * WALK_SPEED * dt;
  let position = [
    clamp(s.position[0] + fx * v, -WORLD_HALF_SIZE, WORLD_HALF_SIZE),
    s.position[1],
    clamp(s.position[2] + fz * v, -WORLD_HALF_SIZE, WORLD_HALF_SIZE),
  ];
  if (v !== 0 && solids.length) position = keepOutside(position, solids, radiusM);
  const moved = heading !== s.heading || position[0] !== s.position[0] || position[2] !== s.position[2];
  return { position, heading: wrapAngle(heading), moved };
}

/**
 * Moves a point out of every circle it is inside (grown by `radiusM`), along the line from the
 * circle's centre: two passes, for a point pushed from one circle into a neighbour.
 * @param {number[]} position [x, y, z] (not modified)
 * @param {readonly {x:number, z:number, r:number}[]} solids
 * @param {number} radiusM
 * @returns {number[]} the new [x, y, z]
 */
export function keepOutside(position, solids, radiusM) {
  let [x, y, z] = position;
  for (let pass = 0; pass < 2; pass++) {
    for (const c of solids) {
      const dx = x - c.x;
      const dz = z - c.z;
      const min = c.r + radiusM;
      const d2 = dx * dx + dz * dz;
      if (d2 >= min * min) continue;
      const d = Math.sqrt(d2);
      // Exactly on a centre: out towards +x (any direction would do; this one is deterministic).
      const [ux, uz] = d > 1e-9 ? [dx / d, dz / d] : [1, 0];
      x = c.x + ux * min;
      z = c.z + uz * min;
    }
  }
  return [clamp(x, -WORLD_HALF_SIZE, WORLD_HALF_SIZE), y, clamp(z, -WORLD_HALF_SIZE, WORLD_HALF_SIZE)];
}

/** @param {number} a radians @returns {number} a in [-PI, PI) */
export function wrapAngle(a) {
  return ((((a + Math.PI) % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI)) - Math.PI;
}

function clamp(v, lo, hi) {
  return v < lo ? lo : v > hi ? hi : v;
}
