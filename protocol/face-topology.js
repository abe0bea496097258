/**
 * MediaPipe face-mesh topology used by the face rules (lip, eye and brow rings) and the lip-closing
 * rule that makes the rest pose a closed mouth. Shared by the build script (standard face) and the
 * browser (personal models fitted to a photo). Plain data, no three.js.
 * @module protocol/face-topology
 */

/** MediaPipe vertex rings used by the rules (lips, eyes, brows), subject's right = _R. */
export const RINGS = {
  outerUpper: [61, 185, 40, 39, 37, 0, 267, 269, 270, 409, 291],
  outerLower: [61, 146, 91, 181, 84, 17, 314, 405, 321, 375, 291],
  innerUpper: [78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308],
  innerLower: [78, 95, 88, 178, 87, 14, 317, 402, 318, 324, 308],
  eyeR: [33, 7, 163, 144, 145, 153, 154, 155, 133, 173, 157, 158, 159, 160, 161, 246],
  eyeL: [263, 249, 390, 373, 374, 380, 381, 382, 362, 398, 384, 385, 386, 387, 388, 466],
  browR: [70, 63, 105, 66, 107, 46, 53, 52, 65, 55],
  browL: [300, 293, 334, 296, 336, 276, 283, 282, 295, 285],
};


/**
 * Piecewise-linear value of a ring (sorted by x) at x.
 * @param {ArrayLike<number>} P positions, xyz interleaved
 * @param {number[]} ring vertex indices
 * @param {number} x
 * @param {number} k coordinate index (1 = y, 2 = z)
 * @returns {number}
 */
export function ringAt(P, ring, x, k) {
  const pts = ring.map((v) => [P[v * 3], P[v * 3 + k]]).sort((a, b) => a[0] - b[0]);
  if (x <= pts[0][0]) return pts[0][1];
  for (let i = 1; i < pts.length; i++) {
    if (x <= pts[i][0]) {
      const t = (x - pts[i - 1][0]) / (pts[i][0] - pts[i - 1][0] || 1);
      return pts[i - 1][1] + t * (pts[i][1] - pts[i - 1][1]);
    }
  }
  return pts[pts.length - 1][1];
}

function insidePolygon(P, poly, x, y) {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const xi = P[poly[i] * 3], yi = P[poly[i] * 3 + 1];
    const xj = P[poly[j] * 3], yj = P[poly[j] * 3 + 1];
    if ((yi > y) !== (yj > y) && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

/**
 * Vertices of the upper or lower lip: between its outer and inner rings, rings included, corners
 * excluded.
 * @param {ArrayLike<number>} P positions, xyz interleaved
 * @param {number} n vertex count to search
 * @param {boolean} upper
 * @returns {number[]} sorted vertex indices
 */
export function lipVertices(P, n, upper) {
  const outer = upper ? RINGS.outerUpper : RINGS.outerLower;
  const inner = upper ? RINGS.innerUpper : RINGS.innerLower;
  const poly = [...outer, ...[...inner].reverse()];
  const set = new Set([...outer, ...inner]);
  for (let v = 0; v < n; v++) if (insidePolygon(P, poly, P[v * 3], P[v * 3 + 1])) set.add(v);
  for (const c of [61, 291, 78, 308]) set.delete(c);
  return [...set].sort((a, b) => a - b);
}

/**
 * Closes MediaPipe's slightly parted lips (5.5 mm at the midline) so the standard face's rest pose is
 * the closed mouth: each lip vertex moves toward the contact line by its fraction of the way from the
 * outer ring (fixed) to the inner ring (moved to the mid-line between both inner rings).
 * @param {Float64Array|number[]} P positions (mm), modified in place
 * @param {number} n skin vertex count (468)
 * @returns {{upper: number[], lower: number[]}} the lip vertices
 */
export function closeLips(P, n) {
  const lips = { upper: lipVertices(P, n, true), lower: lipVertices(P, n, false) };
  const orig = Float64Array.from(P);
  for (const [which, verts] of Object.entries(lips)) {
    const upper = which === 'upper';
    const outer = upper ? RINGS.outerUpper : RINGS.outerLower;
    const inner = upper ? RINGS.innerUpper : RINGS.innerLower;
    for (const v of verts) {
      const x = orig[v * 3];
      const yo = ringAt(orig, outer, x, 1);
      const yi = ringAt(orig, inner, x, 1);
      const t = Math.max(0, Math.min(1, (yo - orig[v * 3 + 1]) / (yo - yi || 1)));
      const midY = (ringAt(orig, RINGS.innerUpper, x, 1) + ringAt(orig, RINGS.innerLower, x, 1)) / 2;
      const midZ = (ringAt(orig, RINGS.innerUpper, x, 2) + ringAt(orig, RINGS.innerLower, x, 2)) / 2;
      P[v * 3 + 1] += t * (midY - yi);
      P[v * 3 + 2] += t * (midZ - ringAt(orig, inner, x, 2));
    }
  }
  return lips;
}

