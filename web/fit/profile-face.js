/**
 * From a 2D fit (one image point per standard-mesh skin vertex) to the stored profile face and back
 * to the full 3D personal model. The 3D rule itself (similarity to the standard face, depth from the
 * standard model, lips closed for the rest pose, authored parts following eyes and mouth) is the face
 * engineer's `fitPersonalModel` (web/render/face/personal-model.js); this module adds what the
 * fitting tool and the profile need: the 2D similarity in matrix form for the tool, the two-click placement, the
 * face JSON with its face-size normalisation, and the personal model rebuilt from a stored face.
 * Pure math, no DOM.
 * @module web/fit/profile-face
 */
import { FACE_FORMAT, FACE_VERSION, SKIN_VERTICES, SIZE_LANDMARKS } from '../../protocol/profile-format.js';
import { fitPersonalModel, umeyama2d } from '../render/face/personal-model.js';

/** Eye-centre landmarks used for the two-click placement: the mean of each eye's ring corners. */
export const EYE_CORNERS = { right: [33, 133], left: [362, 263] };

/**
 * Standard skin vertices as 2D points with y down (image orientation), mm.
 * @param {object} model face-model.json
 * @returns {number[][]} [[x, -y], ...] for the 468 skin vertices
 */
export function standard2d(model) {
  const out = [];
  for (let i = 0; i < SKIN_VERTICES; i++) out.push([model.positions[i * 3], -model.positions[i * 3 + 1]]);
  return out;
}

/**
 * Least-squares similarity transform `p = k R(theta) q + t` from points q to points p, in the matrix
 * form `applySimilarity` takes (the fit itself is `umeyama2d`, web/render/face/personal-model.js).
 * @param {number[][]} q source points
 * @param {number[][]} p target points (same length)
 * @returns {{a: number, b: number, tx: number, ty: number, scale: number, rotation: number}}
 *   the matrix is [[a, -b], [b, a]]; scale = hypot(a, b), rotation = atan2(b, a) (radians)
 */
export function fitSimilarityMatrix(q, p) {
  const T = umeyama2d(q, p);
  return { a: T.scale * T.cos, b: T.scale * T.sin, tx: T.tx, ty: T.ty, scale: T.scale, rotation: Math.atan2(T.sin, T.cos) };
}

/**
 * Applies a similarity transform to points.
 * @param {{a: number, b: number, tx: number, ty: number}} T
 * @param {number[][]} pts
 * @returns {number[][]}
 */
export function applySimilarity(T, pts) {
  return pts.map(([x, y]) => [T.a * x - T.b * y + T.tx, T.b * x + T.a * y + T.ty]);
}

/**
 * Places the standard mesh in an image from the two eye centres (the two-click fallback).
 * @param {object} model face-model.json
 * @param {[number, number]} rightEye image pixel of the subject's right eye (the viewer's left)
 * @param {[number, number]} leftEye image pixel of the subject's left eye
 * @returns {number[][]} 468 image points
 */
export function placeFromEyes(model, rightEye, leftEye) {
  const std = standard2d(model);
  const centre = (ids) => ids.reduce((s, i) => [s[0] + std[i][0] / ids.length, s[1] + std[i][1] / ids.length], [0, 0]);
  const T = fitSimilarityMatrix([centre(EYE_CORNERS.right), centre(EYE_CORNERS.left)], [rightEye, leftEye]);
  return applySimilarity(T, std);
}

/**
 * Builds the face JSON (format cyberspace.profile-face v1) from a fit.
 * @param {object} o
 * @param {object} o.model face-model.json
 * @param {number[][]} o.points 468 fitted points in texture pixels (y down)
 * @param {{width: number, height: number}} o.texture the stored texture's size
 * @param {object} [o.source] where the texture came from: {width, height, crop: [x, y, w, h]}
 * @param {object} [o.fit] how the fit was made: {method, edits, toolSeconds}
 * @returns {object} the face (passes validateFace)
 */
export function buildProfileFace({ model, points, texture, source, fit }) {
  if (points.length !== SKIN_VERTICES) throw new Error(`expected ${SKIN_VERTICES} points, got ${points.length}`);
  const fitted = fitPersonalModel(model, points, { imageWidth: texture.width, imageHeight: texture.height });
  const r4 = (v) => Math.round(v * 1e4) / 1e4;
  const positions = [];
  for (let i = 0; i < SKIN_VERTICES; i++) positions.push([r4(fitted.positions[i * 3]), r4(fitted.positions[i * 3 + 1]), r4(fitted.positions[i * 3 + 2])]);
  const L = SIZE_LANDMARKS;
  const widthMm = positions[L.left][0] - positions[L.right][0];
  const heightMm = positions[L.top][1] - positions[L.bottom][1];
  const { widthMm: w0, heightMm: h0 } = model.rig.standardSize;
  const sx = widthMm / w0;
  const sy = heightMm / h0;
  const face = {
    format: FACE_FORMAT,
    version: FACE_VERSION,
    model: { format: model.format, version: model.version, skinVertices: SKIN_VERTICES },
    texture: { width: texture.width, height: texture.height },
    points: points.map(([x, y]) => [r4(x), r4(y)]),
    positions,
    normalisation: {
      widthMm,
      heightMm,
      standardWidthMm: w0,
      standardHeightMm: h0,
      scale: [r4(sx), r4(sy), r4((sx + sy) / 2)],
      mmPerTexturePixel: r4(1 / fitted.pixelsPerMm),
      rollRad: r4((fitted.rollDeg * Math.PI) / 180),
    },
  };
  if (source) face.source = source;
  if (fit) face.fit = fit;
  return face;
}

/**
 * The full personal model for createFaceAvatar / computeFaceFields: the stored skin positions, the
 * authored parts placed by fitPersonalModel's rule, uvs from the texture points (v up; authored
 * parts keep the model's (0, 0)).
 * @param {object} model face-model.json
 * @param {object} face a validated profile face
 * @returns {{positions: Float32Array, uvs: Float32Array, photoMouth: {open: boolean, smiling: boolean, openRatio: number, smileRatio: number}}}
 *   photoMouth: what the photo's own mouth shows (an open or smiling one is drawn over:
 *   web/render/face/photo-lips.js)
 */
export function personalModel(model, face) {
  const fitted = fitPersonalModel(model, face.points, { imageWidth: face.texture.width, imageHeight: face.texture.height });
  const positions = Float32Array.from(fitted.positions);
  for (let i = 0; i < SKIN_VERTICES; i++) positions.set(face.positions[i], i * 3);
  const uvs = Float32Array.from(model.uvs);
  uvs.set(fitted.uvs.subarray(0, SKIN_VERTICES * 2));
  return { positions, uvs, photoMouth: fitted.mouth };
}
