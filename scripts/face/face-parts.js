/**
 * Authored parts that MediaPipe's canonical mesh lacks: eyeballs behind the eye openings, upper and
 * lower teeth, a tongue and a mouth cavity behind the inner lip loop. All in mm in the standard-face
 * frame (x right, y up, z toward the viewer). Each part returns positions, triangles (local indices),
 * per-vertex colours (linear-ish sRGB 0..1) and per-vertex jaw weights (0 = fixed to the skull,
 * 1 = rigidly carried by the jaw).
 * @module scripts/face/face-parts
 */

/** @typedef {{name:string, positions:number[], triangles:number[], colors:number[], jawWeight:number[], uvs?:number[]}} Part */

function smoothstep(e0, e1, x) {
  const t = Math.min(1, Math.max(0, (x - e0) / (e1 - e0)));
  return t * t * (3 - 2 * t);
}

/**
 * A front-facing eyeball cap: a pole at the pupil and rings at polar angles (degrees) from the gaze
 * axis (+z); vertex colours paint pupil, iris and sclera on ring boundaries, so no texture is needed.
 * @param {string} name
 * @param {number[]} centre eyeball centre, mm
 * @param {number} radius mm
 * @param {number} [segments=8]
 * @returns {Part}
 */
export function eyeball(name, centre, radius, segments = 8) {
  const rings = [
    { deg: 9, color: [0.03, 0.03, 0.04] }, // pupil edge
    { deg: 12, color: [0.20, 0.12, 0.07] }, // iris inner
    { deg: 27, color: [0.36, 0.24, 0.14] }, // iris outer (limbus)
    { deg: 31, color: [0.93, 0.91, 0.88] }, // sclera
    { deg: 95, color: [0.80, 0.76, 0.74] }, // sclera, shaded toward the back
  ];
  const positions = [centre[0], centre[1], centre[2] + radius];
  const colors = [0.02, 0.02, 0.03];
  for (const ring of rings) {
    const th = (ring.deg * Math.PI) / 180;
    for (let s = 0; s < segments; s++) {
      const ph = (s / segments) * Math.PI * 2;
      positions.push(
        centre[0] + radius * Math.sin(th) * Math.cos(ph),
        centre[1] + radius * Math.sin(th) * Math.sin(ph),
        centre[2] + radius * Math.cos(th),
      );
      colors.push(...ring.color);
    }
  }
  const triangles = [];
  for (let s = 0; s < segments; s++) triangles.push(0, 1 + s, 1 + ((s + 1) % segments));
  for (let r = 0; r < rings.length - 1; r++) {
    for (let s = 0; s < segments; s++) {
      const a = 1 + r * segments + s;
      const b = 1 + r * segments + ((s + 1) % segments);
      const c = a + segments;
      const d = b + segments;
      triangles.push(a, c, d, a, d, b);
    }
  }
  return { name, positions, triangles, colors, jawWeight: new Array(positions.length / 3).fill(0) };
}

/**
 * The eye socket behind an eye opening: a band whose rim follows the opening (every other vertex
 * of `ring`, the eye ring's skin vertices, pushed out from the eyeball's axis and back under the
 * skin) and whose other edge runs round the eyeball, a little larger than it, behind its equator;
 * wound to face the inside. Seen through the opening at an oblique angle, the line of sight passes
 * beside the eyeball (a front cap, {@link eyeball}) and meets the band's tissue instead of whatever
 * lies behind the face (the balloon). Pinkish at the rim (the inner corner's caruncle), dark
 * behind. Sixteen vertices and sixteen triangles an eye, inside the face's vertex budget.
 * @param {string} name
 * @param {number[]} centre the eyeball's centre, mm
 * @param {number} radius mm (the eyeball's radius plus a margin)
 * @param {number[][]} ring the eye opening's skin vertices in order round it, mm
 * @param {object} [o]
 * @param {number} [o.spread=1.2] the rim's distance from the eyeball's axis, times the opening's
 * @param {number} [o.backMm=0.5] how far the rim lies behind the opening
 * @param {number} [o.backDeg=110] the back edge's angle from the gaze axis (+z)
 * @returns {Part}
 */
export function eyeSocket(name, centre, radius, ring, { spread = 1.2, backMm = 0.5, backDeg = 110 } = {}) {
  const rimColour = [0.45, 0.26, 0.24];
  const backColour = [0.12, 0.06, 0.06];
  const rim = ring.filter((_, k) => k % 2 === 0);
  const n = rim.length;
  const positions = [];
  const colors = [];
  for (const q of rim) {
    positions.push(centre[0] + (q[0] - centre[0]) * spread, centre[1] + (q[1] - centre[1]) * spread, q[2] - backMm);
    colors.push(...rimColour);
  }
  const th = (backDeg * Math.PI) / 180;
  for (const q of rim) {
    const ph = Math.atan2(q[1] - centre[1], q[0] - centre[0]);
    positions.push(
      centre[0] + radius * Math.sin(th) * Math.cos(ph),
      centre[1] + radius * Math.sin(th) * Math.sin(ph),
      centre[2] + radius * Math.cos(th),
    );
    colors.push(...backColour);
  }
  // Winding: the ring's direction round the axis decides which order faces the centre.
  const turn = Math.sign(rim.reduce((acc, q, k) => {
    const r = rim[(k + 1) % n];
    return acc + (q[0] - centre[0]) * (r[1] - centre[1]) - (q[1] - centre[1]) * (r[0] - centre[0]);
  }, 0)) || 1;
  const tri = (a, b, c) => (turn > 0 ? [a, c, b] : [a, b, c]);
  const triangles = [];
  for (let s = 0; s < n; s++) {
    const b = (s + 1) % n;
    triangles.push(...tri(s, s + n, b + n), ...tri(s, b + n, b));
  }
  return { name, positions, triangles, colors, jawWeight: new Array(positions.length / 3).fill(0) };
}

/**
 * One dental arch as a curved slab: front surface, biting edge and back surface, columns along a
 * parabola z = zFront - k x^2.
 * @param {object} o
 * @param {string} o.name
 * @param {number} o.zFront arch front at the midline, mm
 * @param {number} o.yRoot height of the gum line (hidden behind the lip), mm
 * @param {number} o.yEdge height of the biting edge at the midline, mm
 * @param {number} o.edgeRise how much the edge moves toward the root per mm^2 of x
 * @param {number} o.jawWeight 0 upper (skull), 1 lower (jaw)
 * @param {number} [o.halfWidth=19] mm
 * @param {number} [o.columns=9]
 * @param {number} [o.thickness=3] mm
 * @returns {Part}
 */
export function dentalArch({ name, zFront, yRoot, yEdge, edgeRise, jawWeight, halfWidth = 19, columns = 9, thickness = 3 }) {
  const k = 0.03;
  const positions = [];
  const colors = [];
  const sign = Math.sign(yRoot - yEdge); // +1 upper arch (root above the edge)
  // rows: 0 front-root, 1 front-edge, 2 back-edge, 3 back-root
  for (let c = 0; c < columns; c++) {
    const x = -halfWidth + (2 * halfWidth * c) / (columns - 1);
    const z = zFront - k * x * x;
    const edge = yEdge + sign * edgeRise * x * x;
    const shade = 0.97 - 0.35 * (Math.abs(x) / halfWidth) ** 2;
    const ivory = [0.95 * shade, 0.93 * shade, 0.86 * shade];
    positions.push(x, yRoot, z, x, edge, z, x, edge, z - thickness, x, yRoot, z - thickness);
    colors.push(...ivory, ...ivory, ...ivory.map((v) => v * 0.8), ...ivory.map((v) => v * 0.6));
  }
  const triangles = [];
  for (let c = 0; c < columns - 1; c++) {
    const a = c * 4;
    const b = (c + 1) * 4;
    for (let r = 0; r < 3; r++) {
      // winding chosen so the front faces +z for the upper arch; materials are double-sided anyway
      triangles.push(a + r, a + r + 1, b + r + 1, a + r, b + r + 1, b + r);
    }
  }
  return { name, positions, triangles, colors, jawWeight: new Array(columns * 4).fill(jawWeight) };
}

/**
 * The tongue: a low dome lying on the floor of the mouth behind the lower teeth, carried by the jaw.
 * @param {number} yFloor top of the tongue at the tip, mm
 * @param {number} zTip mm
 * @returns {Part}
 */
export function tongue(yFloor, zTip) {
  const nx = 5;
  const nz = 4;
  const positions = [];
  const colors = [];
  for (let j = 0; j < nz; j++) {
    const z = zTip - j * 11;
    const halfW = 13 + j * 2.5;
    for (let i = 0; i < nx; i++) {
      const u = -1 + (2 * i) / (nx - 1);
      const x = u * halfW;
      const y = yFloor + 2.5 * (1 - u * u) * Math.min(1, 0.4 + j * 0.3) - (j === 0 ? 1.5 * u * u : 0);
      positions.push(x, y, z);
      const shade = 1 - 0.5 * (j / (nz - 1));
      colors.push(0.84 * shade, 0.42 * shade, 0.42 * shade);
    }
  }
  const triangles = [];
  for (let j = 0; j < nz - 1; j++) {
    for (let i = 0; i < nx - 1; i++) {
      const a = j * nx + i;
      triangles.push(a, a + nx, a + nx + 1, a, a + nx + 1, a + 1);
    }
  }
  return { name: 'tongue', positions, triangles, colors, jawWeight: new Array(nx * nz).fill(1) };
}

/**
 * The mouth cavity: a dark bag behind the lips whose rim is wider than the widest lip opening, so
 * nothing behind the face shows through the mouth. Its lower half is carried by the jaw.
 * @param {number} yContact height of the lip contact line, mm
 * @param {number} [segments=12]
 * @returns {Part}
 */
export function mouthCavity(yContact, segments = 12) {
  const rings = [
    { z: 40, kz: 0.035, halfW: 30, up: 10, down: 15, color: [0.36, 0.09, 0.09] },
    { z: 18, kz: 0.0, halfW: 32, up: 13, down: 20, color: [0.18, 0.04, 0.04] },
  ];
  const positions = [];
  const colors = [];
  const jawWeight = [];
  for (const ring of rings) {
    for (let s = 0; s < segments; s++) {
      const ph = (s / segments) * Math.PI * 2;
      const x = ring.halfW * Math.cos(ph);
      const sy = Math.sin(ph);
      const y = yContact + (sy >= 0 ? ring.up : ring.down) * sy;
      positions.push(x, y, ring.z - ring.kz * x * x);
      colors.push(...ring.color);
      jawWeight.push(smoothstep(yContact + 4, yContact - 8, y));
    }
  }
  positions.push(0, yContact - 3, -8);
  colors.push(0.06, 0.01, 0.01);
  jawWeight.push(0.5);
  const back = segments * 2;
  const triangles = [];
  for (let s = 0; s < segments; s++) {
    const a = s;
    const b = (s + 1) % segments;
    triangles.push(a, b, b + segments, a, b + segments, a + segments);
    triangles.push(a + segments, b + segments, back);
  }
  return { name: 'cavity', positions, triangles, colors, jawWeight };
}
