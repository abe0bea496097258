/**
 * A personal face model from one frontal photo: the 468 face-mesh landmarks of the photo (MediaPipe
 * indices, e.g. from @vladmandic/human's facemesh) give the skin's x/y shape and its texture
 * coordinates; depth comes from the standard face; the authored parts follow the eyes and mouth.
 * This is the automatic first fit; the drag tool refines the result vertex by vertex.
 * Plain data, no three.js.
 * @module web/render/face/personal-model
 */
import { RINGS, closeLips } from '../../../protocol/face-topology.js';

/**
 * A photo's mouth counts as open above this gap between the inner lips (landmarks 13 and 14), as
 * a share of the mouth's width (61 to 291): closed lips measure 0-0.03, a toothy smile 0.16.
 */
export const OPEN_MOUTH_RATIO = 0.08;
/**
 * …and as smiling when the corners sit above the middle of the lips by this share of the mouth's
 * width (the standard face: -0.015, corners a little below; a broad smile 0.15).
 */
export const SMILE_RATIO = 0.07;

const SKIN = 468;

/**
 * Least-squares 2D similarity (rotation, uniform scale, translation) mapping points a onto b
 * (Umeyama without reflection), as scale, cos, sin and translation with an `apply` function. The
 * fitting tool's matrix form of the same fit is `fitSimilarityMatrix` (web/fit/profile-face.js).
 * @param {number[][]} a source points [x, y]
 * @param {number[][]} b target points [x, y]
 * @returns {{scale: number, cos: number, sin: number, tx: number, ty: number, apply: (p: number[]) => number[]}}
 */
export function umeyama2d(a, b) {
  const n = a.length;
  let [ax, ay, bx, by] = [0, 0, 0, 0];
  for (let i = 0; i < n; i++) { ax += a[i][0]; ay += a[i][1]; bx += b[i][0]; by += b[i][1]; }
  ax /= n; ay /= n; bx /= n; by /= n;
  let sxx = 0; let sxy = 0; let va = 0;
  for (let i = 0; i < n; i++) {
    const [px, py] = [a[i][0] - ax, a[i][1] - ay];
    const [qx, qy] = [b[i][0] - bx, b[i][1] - by];
    sxx += px * qx + py * qy; // cos part
    sxy += px * qy - py * qx; // sin part
    va += px * px + py * py;
  }
  const norm = Math.hypot(sxx, sxy);
  const cos = sxx / norm;
  const sin = sxy / norm;
  const scale = norm / va;
  const tx = bx - scale * (cos * ax - sin * ay);
  const ty = by - scale * (sin * ax + cos * ay);
  return { scale, cos, sin, tx, ty, apply: ([x, y]) => [scale * (cos * x - sin * y) + tx, scale * (sin * x + cos * y) + ty] };
}

/**
 * What a photo's mouth shows, from its landmarks: open (teeth or a gap between the lips) and
 * smiling (corners raised) fight the avatar's emotions, whose action units start from a neutral,
 * closed mouth.
 * @param {ArrayLike<ArrayLike<number>>} points the 468 landmarks [x, y] in image pixels, y down
 * @returns {{openRatio: number, smileRatio: number, open: boolean, smiling: boolean}}
 */
export function photoMouth(points) {
  const [l, r, up, lo] = [points[61], points[291], points[13], points[14]];
  const width = Math.hypot(r[0] - l[0], r[1] - l[1]) || 1;
  // Measured across the mouth's own axis, so a tilted head reads the same.
  const ax = (r[0] - l[0]) / width;
  const ay = (r[1] - l[1]) / width;
  const across = (p, q) => (q[0] - p[0]) * -ay + (q[1] - p[1]) * ax; // + is down the face
  const middle = [(up[0] + lo[0]) / 2, (up[1] + lo[1]) / 2];
  const corners = [(l[0] + r[0]) / 2, (l[1] + r[1]) / 2];
  const openRatio = across(up, lo) / width;
  const smileRatio = across(corners, middle) / width;
  return { openRatio, smileRatio, open: openRatio > OPEN_MOUTH_RATIO, smiling: smileRatio > SMILE_RATIO };
}

/** The lips and the skin round them, which a neutral mouth replaces (landmark indices). */
const LIP_RING = [...RINGS.outerUpper, ...RINGS.outerLower];

/**
 * Gives a fitted face the standard face's neutral, closed mouth where the photo's mouth is open
 * or smiling: the standard mouth, placed by the similarity that best maps its lips onto the
 * photo's (so it keeps the person's mouth size, place and tilt, but not the curve of the smile
 * or the gap), replaces the lips and, fading out, the skin round them. The texture coordinates
 * stay the photo's: the lips keep their colour.
 * @param {Float64Array} P skin positions (mm, x and y set; modified in place)
 * @param {ArrayLike<number>} std the standard positions
 */
function neutraliseMouth(P, std) {
  const from = LIP_RING.map((i) => [std[i * 3], std[i * 3 + 1]]);
  const to = LIP_RING.map((i) => [P[i * 3], P[i * 3 + 1]]);
  const T = umeyama2d(from, to);
  const [cx, cy] = from.reduce((c, p) => [c[0] + p[0] / from.length, c[1] + p[1] / from.length], [0, 0]);
  const half = (std[291 * 3] - std[61 * 3]) / 2;
  for (let i = 0; i < SKIN; i++) {
    // Full weight inside an ellipse round the lips (1.25 x the half-width across, 0.9 x it up and
    // down), none beyond twice that.
    const d = Math.hypot((std[i * 3] - cx) / (1.25 * half), (std[i * 3 + 1] - cy) / (0.9 * half));
    const w = d <= 1 ? 1 : d >= 2 ? 0 : 0.5 + 0.5 * Math.cos(Math.PI * (d - 1));
    if (w === 0) continue;
    const [x, y] = T.apply([std[i * 3], std[i * 3 + 1]]);
    P[i * 3] += w * (x - P[i * 3]);
    P[i * 3 + 1] += w * (y - P[i * 3 + 1]);
  }
}

function centroid(P, verts) {
  const c = [0, 0, 0];
  for (const v of verts) for (let k = 0; k < 3; k++) c[k] += P[v * 3 + k] / verts.length;
  return c;
}

/**
 * Fits the standard model to a photo's landmarks.
 * @param {object} model static/models/face-model.json
 * @param {ArrayLike<ArrayLike<number>>} landmarks 468 (or 478) points [x, y, ...] in image pixels, y down
 * @param {{imageWidth: number, imageHeight: number}} image
 * @returns {{positions: Float64Array, uvs: Float32Array, pixelsPerMm: number, rollDeg: number, mouth: ReturnType<typeof photoMouth>}}
 *   positions (mm, the model's frame: rotation removed, scaled to the standard face's overall size)
 *   and texture coordinates into the photo (v up) for createFaceAvatar({positions, uvs, texture});
 *   `mouth`: what the photo's mouth shows ({@link photoMouth}): an open or smiling one is given
 *   the standard face's neutral mouth
 * @throws {RangeError} with fewer than 468 landmarks or a degenerate fit
 */
export function fitPersonalModel(model, landmarks, { imageWidth, imageHeight }) {
  if (!landmarks || landmarks.length < SKIN) throw new RangeError(`need ${SKIN} landmarks, got ${landmarks?.length ?? 0}`);
  const std = model.positions;
  const img = Array.from({ length: SKIN }, (_, i) => [landmarks[i][0], -landmarks[i][1]]);
  const ref = Array.from({ length: SKIN }, (_, i) => [std[i * 3], std[i * 3 + 1]]);
  const sim = umeyama2d(img, ref);
  if (!(sim.scale > 0) || !Number.isFinite(sim.scale)) throw new RangeError('landmarks do not span a face');
  const n = model.counts.vertices;
  const P = Float64Array.from(std);
  for (let i = 0; i < SKIN; i++) {
    const [x, y] = sim.apply(img[i]);
    P[i * 3] = x;
    P[i * 3 + 1] = y;
  }
  const mouth = photoMouth(landmarks);
  if (mouth.open || mouth.smiling) neutraliseMouth(P, std);
  // depth: the standard face's, stretched with the face's width
  const s = model.rig.sizeLandmarks;
  const widthRatio = (P[s.left * 3] - P[s.right * 3]) / (std[s.left * 3] - std[s.right * 3]);
  for (let i = 0; i < SKIN; i++) P[i * 3 + 2] = std[i * 3 + 2] * widthRatio;
  closeLips(P, SKIN);
  // authored parts follow their anchors: eyeballs the eye rings, mouth parts the inner lip loop
  const mouthRing = [...RINGS.innerUpper, ...RINGS.innerLower];
  const anchors = { eyeball_r: RINGS.eyeR, eyeball_l: RINGS.eyeL, socket_r: RINGS.eyeR, socket_l: RINGS.eyeL, teeth_upper: mouthRing, teeth_lower: mouthRing, tongue: mouthRing, cavity: mouthRing };
  const mouthWidth = (Q) => Q[291 * 3] - Q[61 * 3];
  const kx = mouthWidth(P) / mouthWidth(std);
  for (const part of model.parts) {
    const ring = anchors[part.name];
    if (!ring) continue;
    const c0 = centroid(std, ring);
    const c1 = centroid(P, ring);
    const sx = part.name.startsWith('eyeball') || part.name.startsWith('socket') ? 1 : kx;
    for (let v = part.vertexStart; v < part.vertexStart + part.vertexCount; v++) {
      P[v * 3] = c1[0] + (std[v * 3] - c0[0]) * sx;
      P[v * 3 + 1] = std[v * 3 + 1] + (c1[1] - c0[1]);
      P[v * 3 + 2] = std[v * 3 + 2] + (c1[2] - c0[2]);
    }
  }
  const uvs = new Float32Array(n * 2);
  for (let i = 0; i < SKIN; i++) {
    uvs[i * 2] = landmarks[i][0] / imageWidth;
    uvs[i * 2 + 1] = 1 - landmarks[i][1] / imageHeight;
  }
  return { positions: P, uvs, pixelsPerMm: 1 / sim.scale, rollDeg: (Math.atan2(sim.sin, sim.cos) * 180) / Math.PI, mouth };
}
