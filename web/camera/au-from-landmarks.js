/**
 * Action Units and head pose from face-mesh landmarks (issue 19, "Camera-driven expression"): plain
 * functions and one small stateful estimator, no DOM, no three.js, so that the camera worker, the
 * tests and the benchmark run the same code.
 *
 * How: the 468 points of `@vladmandic/human`'s face mesh carry the canonical mesh's indices, which
 * are the face model's vertex indices (docs/face-model.md). The points are put in a face frame
 * (origin between the eye centres, x along the eye line, y up, lengths in inter-ocular distances),
 * which removes position, in-plane roll and scale. A few geometric ratios are read there (brow
 * heights, lid openings, lip corners, lip gap, chin drop). What one unit of each AU does to these
 * ratios is computed from the model itself: the standard face's marker vertices moved by au.json's
 * marker displacements. The change of the ratios from the user's own neutral face (a one-second
 * calibration) is then explained as a mix of AUs by a box-constrained least-squares fit (weights
 * 0..1), so that AUs sharing a feature (AU1 and AU2 both raise the brows; AU25 and AU26 both part
 * the lips) are told apart by the others. The result is smoothed over time.
 * @module web/camera/au-from-landmarks
 */

/** The AUs the camera estimates, in this order (names of static/models/au.json). */
export const CAMERA_AUS = Object.freeze(['AU1', 'AU2', 'AU4', 'AU6', 'AU12', 'AU15', 'AU25', 'AU26', 'AU43']);

/** Landmark (= face model vertex) indices the estimator reads, by the face model's marker names. */
export const LANDMARKS = Object.freeze({
  eyeOuterR: 33, eyeInnerR: 133, eyeOuterL: 263, eyeInnerL: 362,
  browInnerUpperR: 107, browInnerLowerR: 55, browInnerUpperL: 336, browInnerLowerL: 285,
  browMidR: 105, browMidL: 334,
  browOuterUpperR: 70, browOuterLowerR: 46, browOuterUpperL: 300, browOuterLowerL: 276,
  lidUpperR: 159, lidUpperL: 386, lidLowerR: 145, lidLowerL: 374,
  infraorbitalR: 119, infraorbitalL: 348, malarR: 50, malarL: 280,
  cornerR: 61, cornerL: 291, lipUpperInner: 13, lipLowerInner: 14, lipLower: 17, chin: 152,
  noseTip: 4,
});

const L = LANDMARKS;

/**
 * Names of the features (ratios in inter-ocular distances, y up), in the order of the vectors
 * {@link faceFeatures} returns.
 */
export const FEATURE_NAMES = Object.freeze([
  'browInnerR', 'browInnerL', 'browMidR', 'browMidL', 'browOuterR', 'browOuterL', 'browGap',
  'lidUpperR', 'lidUpperL', 'lidLowerR', 'lidLowerL', 'cheekR', 'cheekL',
  'cornerRy', 'cornerLy', 'mouthWidth', 'lipGap', 'lipLower', 'chin',
]);

/**
 * How much each feature counts in the fit. The brow gap and mouth width are horizontal and change
 * little with any AU but AU4 and AU12; they are weighted up so that those AUs are not left to the
 * vertical features alone.
 */
const FEATURE_WEIGHTS = Float64Array.from(FEATURE_NAMES, (n) => (n === 'browGap' || n === 'mouthWidth' ? 2 : 1));

/**
 * How much of each feature's change the face mesh reports, for the change the model's own
 * geometry predicts (1 = all of it), by feature name; a feature and its mirror image share one
 * value. The mesh (a network trained on real faces, regressing toward its mean face) sees about
 * half of the brows' and the mouth's motion and hardly any of the lids' and cheeks'. Measured by
 * `node bench/camera/au-renders.js --gains`: the standard face rendered at 0.25, 0.5 and 1 of the
 * camera clip's mixtures and at 1 of each AU alone, played by Chromium's fake camera and run
 * through the face mesh as the camera worker runs it, and, per feature, the least-squares gain of
 * the measured change on the predicted one (docs/camera.md lists them with their fit). Not fitted to any assertion: a model-wide property of
 * the face mesh, used for every user; the user's own neutral face is still the zero.
 */
export const MESH_RESPONSE = Object.freeze({
  browInner: 0.44, browMid: 0.52, browOuter: 0.34, browGap: 0.06, lidUpper: 0.11, lidLower: 0, cheek: 0.11,
  corner: 0.80, mouthWidth: 0.57, lipGap: 0.64, lipLower: 1.19, chin: 0.34,
});

/**
 * The fit's ridge (fitAus), in squared inter-ocular distances. With MESH_RESPONSE, AUs whose
 * motion the mesh hardly reports (AU43's lids at 0.1, AU6's cheeks at 0) have small basis vectors,
 * and a least-squares fit would read any landmark noise there as a large weight (AU43 1.0 on
 * raised brows and on a smile); the ridge holds those down and barely touches the AUs the mesh
 * sees. Chosen on the same renders (bench/camera/au-renders.js): the mean error over all renders
 * and AUs is 0.135 at 0, 0.106 at 3e-4, 0.095 at 1e-3, 0.092 at 2e-3 and 0.091 at 4e-3, while the
 * mean estimate of the AUs shown falls from 0.51 (at 1e-3) to 0.42 (true mean 0.74): 1e-3 keeps
 * most of what is shown.
 */
export const FIT_RIDGE = 0.001;

/** A feature's name in MESH_RESPONSE (the side dropped: cornerRy -> corner). @param {string} feature */
export const responseKey = (feature) => feature.replace(/(R|L)y?$/, '');

/** The features measured along the eye line (the others are heights). */
const HORIZONTAL = FEATURE_NAMES.map((n) => n === 'browGap' || n === 'mouthWidth');

/**
 * Face frame of a set of landmarks: origin between the eye centres, unit x from the subject's
 * right eye to the left one, y up (image y points down), length unit the inter-ocular distance.
 * @param {ArrayLike<ArrayLike<number>>} points landmarks [x, y] (image pixels, y down), indexed as the mesh
 * @returns {{ox:number, oy:number, ux:number, uy:number, iod:number, rollDeg:number}|null} null when
 *   the eyes coincide (no face)
 */
export function faceFrame(points) {
  const rx = (points[L.eyeOuterR][0] + points[L.eyeInnerR][0]) / 2;
  const ry = (points[L.eyeOuterR][1] + points[L.eyeInnerR][1]) / 2;
  const lx = (points[L.eyeOuterL][0] + points[L.eyeInnerL][0]) / 2;
  const ly = (points[L.eyeOuterL][1] + points[L.eyeInnerL][1]) / 2;
  const dx = lx - rx;
  const dy = ly - ry;
  const iod = Math.hypot(dx, dy);
  if (!(iod > 1e-9)) return null;
  // roll: the eye line's angle on the image, + when the subject's left eye is lower (head tilted
  // toward the left shoulder as the camera sees it)
  return { ox: (rx + lx) / 2, oy: (ry + ly) / 2, ux: dx / iod, uy: dy / iod, iod, rollDeg: (Math.atan2(dy, dx) * 180) / Math.PI };
}

/**
 * The feature vector of one set of landmarks (see {@link FEATURE_NAMES}), plus the nose tip in the
 * face frame for head pose.
 * @param {ArrayLike<ArrayLike<number>>} points at least 468 landmarks [x, y(, z)], image pixels, y down
 * @returns {{features: Float64Array, nose: number[], rollDeg: number, iodPx: number}|null} null
 *   for too few points or a degenerate face
 */
export function faceFeatures(points) {
  if (!points || points.length < 468) return null;
  const fr = faceFrame(points);
  if (!fr) return null;
  const { ox, oy, ux, uy, iod } = fr;
  // x along the eye line, y up: the image's y axis points down, so up is (uy, -ux)
  const X = (i) => ((points[i][0] - ox) * ux + (points[i][1] - oy) * uy) / iod;
  const Y = (i) => ((points[i][0] - ox) * uy - (points[i][1] - oy) * ux) / iod;
  const eyeYR = (Y(L.eyeOuterR) + Y(L.eyeInnerR)) / 2;
  const eyeYL = (Y(L.eyeOuterL) + Y(L.eyeInnerL)) / 2;
  const f = new Float64Array(FEATURE_NAMES.length);
  let k = 0;
  f[k++] = (Y(L.browInnerUpperR) + Y(L.browInnerLowerR)) / 2;
  f[k++] = (Y(L.browInnerUpperL) + Y(L.browInnerLowerL)) / 2;
  f[k++] = Y(L.browMidR);
  f[k++] = Y(L.browMidL);
  f[k++] = (Y(L.browOuterUpperR) + Y(L.browOuterLowerR)) / 2;
  f[k++] = (Y(L.browOuterUpperL) + Y(L.browOuterLowerL)) / 2;
  f[k++] = X(L.browInnerUpperL) - X(L.browInnerUpperR);
  f[k++] = Y(L.lidUpperR) - eyeYR;
  f[k++] = Y(L.lidUpperL) - eyeYL;
  f[k++] = Y(L.lidLowerR) - eyeYR;
  f[k++] = Y(L.lidLowerL) - eyeYL;
  f[k++] = (Y(L.infraorbitalR) + Y(L.malarR)) / 2;
  f[k++] = (Y(L.infraorbitalL) + Y(L.malarL)) / 2;
  // the mouth's heights from the nose tip, the rigid point nearest to them: the face mesh moves
  // its lower face as a whole with some expressions (in a smile the nose tip, lips and chin all
  // drop about 0.05 inter-ocular distances below the eye line), which this reference cancels
  const mref = Y(L.noseTip);
  f[k++] = Y(L.cornerR) - mref;
  f[k++] = Y(L.cornerL) - mref;
  f[k++] = X(L.cornerL) - X(L.cornerR);
  f[k++] = Y(L.lipUpperInner) - Y(L.lipLowerInner);
  f[k++] = Y(L.lipLower) - mref;
  f[k++] = Y(L.chin) - mref;
  return { features: f, nose: [X(L.noseTip), Y(L.noseTip)], rollDeg: fr.rollDeg, iodPx: iod };
}

/**
 * The standard face's marker vertices seen from the front (orthographic, image y down), optionally
 * moved by AU weights with au.json's marker displacements. Only marker vertices move; the others
 * stay (the estimator reads markers only).
 * @param {{positions: number[], markers: {expression: {name:string, vertex:number}[]}}} model face-model.json
 * @param {{actionUnits: Record<string, {markers: Record<string, number[]>}>}} au au.json
 * @param {Record<string, number>} [weights={}] AU weights
 * @returns {number[][]} 468 points [x, y] in mm, y down
 */
export function modelLandmarks(model, au, weights = {}) {
  const pts = [];
  for (let i = 0; i < 468; i++) pts.push([model.positions[3 * i], -model.positions[3 * i + 1], model.positions[3 * i + 2]]);
  const vertexOf = new Map(model.markers.expression.map((m) => [m.name, m.vertex]));
  for (const [name, w] of Object.entries(weights)) {
    const def = au.actionUnits[name];
    if (!def || !w) continue;
    for (const [marker, d] of Object.entries(def.markers)) {
      const v = vertexOf.get(marker);
      if (v === undefined) continue;
      pts[v][0] += w * d[0];
      pts[v][1] -= w * d[1];
      pts[v][2] += w * d[2];
    }
  }
  return pts;
}

/**
 * What one unit of each AU does to the features on the standard face, as the face mesh reports it:
 * the basis of the fit.
 * @param {object} model face-model.json
 * @param {object} au au.json
 * @param {readonly string[]} [aus=CAMERA_AUS]
 * @param {Record<string, number>|null} [response=MESH_RESPONSE] the face mesh's response per feature;
 *   null: the model's geometry as it is (landmarks that follow the face exactly)
 * @returns {{aus: string[], basis: Float64Array[], noseDepth: number, depth: Float64Array}}
 *   basis[a][feature]; noseDepth: how far the nose tip stands in front of the eyes, in inter-ocular
 *   distances (head pose); depth[feature]: for a height, the same difference of the landmarks'
 *   depths (toward the camera, inter-ocular distances), which a nod turns into height by sin(pitch);
 *   0 for the horizontal features
 */
export function auBasis(model, au, aus = CAMERA_AUS, response = MESH_RESPONSE) {
  const neutralPts = modelLandmarks(model, au);
  const neutral = faceFeatures(neutralPts).features;
  const gain = FEATURE_NAMES.map((n) => (response ? response[responseKey(n)] ?? 1 : 1));
  const basis = aus.map((name) => {
    const f = faceFeatures(modelLandmarks(model, au, { [name]: 1 })).features;
    return Float64Array.from(f, (v, i) => gain[i] * (v - neutral[i]));
  });
  const eyeZ = (neutralPts[L.eyeOuterR][2] + neutralPts[L.eyeInnerR][2] + neutralPts[L.eyeOuterL][2] + neutralPts[L.eyeInnerL][2]) / 4;
  const iod = faceFrame(neutralPts).iod;
  // the features of the face with each landmark's depth in place of its height (image y down: -z)
  const depthFeatures = faceFeatures(neutralPts.map((p) => [p[0], -(p[2] - eyeZ)])).features;
  const depth = Float64Array.from(depthFeatures, (v, i) => (HORIZONTAL[i] ? 0 : v));
  return { aus: [...aus], basis, noseDepth: (neutralPts[L.noseTip][2] - eyeZ) / iod, depth };
}

/**
 * Box-constrained least squares: the weights w (each in 0..1) that best explain `delta` as
 * Σ w_a basis[a], with per-feature weights. Cyclic coordinate descent, exact for this convex
 * problem once converged (each step minimises over one weight with the others fixed).
 * @param {Float64Array[]} basis basis[a][feature]
 * @param {ArrayLike<number>} delta feature change from neutral
 * @param {ArrayLike<number>} [featureWeights]
 * @param {number} [iterations=40]
 * @param {number} [ridge=0] adds ridge x Σ w² to the squared residual: a weight whose motion
 *   the features hardly show (a small basis vector) is not pushed up by landmark noise
 * @returns {Float64Array} weights, one per basis vector
 */
export function fitAus(basis, delta, featureWeights = FEATURE_WEIGHTS, iterations = 40, ridge = 0) {
  const A = basis.length;
  const F = delta.length;
  const w = new Float64Array(A);
  const residual = Float64Array.from(delta);
  const norms = basis.map((b) => { let s = 0; for (let i = 0; i < F; i++) s += featureWeights[i] * b[i] * b[i]; return s; });
  for (let it = 0; it < iterations; it++) {
    for (let a = 0; a < A; a++) {
      if (!(norms[a] > 0)) continue;
      const b = basis[a];
      let dot = 0;
      for (let i = 0; i < F; i++) dot += featureWeights[i] * b[i] * residual[i];
      const next = Math.min(1, Math.max(0, (dot + norms[a] * w[a]) / (norms[a] + ridge)));
      const step = next - w[a];
      if (step !== 0) {
        for (let i = 0; i < F; i++) residual[i] -= step * b[i];
        w[a] = next;
      }
    }
  }
  return w;
}

/**
 * The camera's AU estimator for one user: calibrates on the neutral face, then turns each frame's
 * landmarks into smoothed AU weights and head angles.
 */
export class AuEstimator {
  /**
   * @param {object} o
   * @param {object} o.model face-model.json
   * @param {object} o.au au.json
   * @param {number} [o.calibrationS=1] how long the "look neutral" step collects frames
   * @param {number} [o.smoothingS=0.08] time constant of the exponential smoothing (s); 0: none
   * @param {number} [o.sensitivity=1] scales the estimate (au.json's motions are 1.3-2x a relaxed
   *   adult's, docs/face-model.md, so a real face may want 1.5)
   * @param {number} [o.deadZone=0.05] weights below this are shown as 0 (landmark jitter)
   * @param {Record<string, number>|null} [o.meshResponse=MESH_RESPONSE] see auBasis; null for
   *   landmarks that follow the face exactly (the unit tests' deformed model)
   */
  constructor({ model, au, calibrationS = 1, smoothingS = 0.08, sensitivity = 1, deadZone = 0.05, meshResponse = MESH_RESPONSE, ridge = FIT_RIDGE }) {
    const b = auBasis(model, au, CAMERA_AUS, meshResponse);
    this.aus = b.aus;
    this.basis = b.basis;
    this.noseDepth = b.noseDepth;
    this.depth = b.depth;
    this.calibrationS = calibrationS;
    this.smoothingS = smoothingS;
    this.sensitivity = sensitivity;
    this.deadZone = deadZone;
    this.ridge = ridge;
    /** @type {{features: Float64Array, nose: number[], rollDeg: number}|null} the user's neutral face */
    this.neutral = null;
    this.collect = null;
    this.smoothed = new Float64Array(this.aus.length);
    this.head = { yawDeg: 0, pitchDeg: 0, rollDeg: 0 };
    this.lastS = null;
  }

  /** Starts (or restarts) the "look neutral" step at `nowS`; the next calibrationS seconds of frames set the neutral face. */
  calibrate(nowS) {
    this.collect = { startS: nowS, n: 0, sum: new Float64Array(FEATURE_NAMES.length), nose: [0, 0], roll: 0 };
  }

  /** @returns {boolean} a neutral face is known */
  get calibrated() {
    return this.neutral !== null;
  }

  /**
   * One camera frame.
   * @param {ArrayLike<ArrayLike<number>>|null} points the frame's 468 landmarks (image pixels, y
   *   down), or null when no face was found (the estimate then relaxes toward neutral)
   * @param {number} nowS the frame's time, seconds
   * @returns {{aus: Record<string, number>, head: {yawDeg:number, pitchDeg:number, rollDeg:number},
   *   calibrating: boolean, calibrated: boolean, calibrationProgress: number, face: boolean}}
   */
  update(points, nowS) {
    const ff = points ? faceFeatures(points) : null;
    const c = this.collect;
    if (c && nowS >= c.startS) {
      // only frames taken after the step began: one still in flight from before may show anything
      if (ff) {
        for (let i = 0; i < ff.features.length; i++) c.sum[i] += ff.features[i];
        c.nose[0] += ff.nose[0]; c.nose[1] += ff.nose[1]; c.roll += ff.rollDeg; c.n++;
      }
      if (nowS - c.startS >= this.calibrationS && c.n > 0) {
        this.neutral = { features: c.sum.map((s) => s / c.n), nose: [c.nose[0] / c.n, c.nose[1] / c.n], rollDeg: c.roll / c.n };
        this.collect = null;
        this.smoothed.fill(0);
      }
    }
    const raw = new Float64Array(this.aus.length);
    let head = { yawDeg: 0, pitchDeg: 0, rollDeg: 0 };
    if (ff && this.neutral && !this.collect) {
      const asinDeg = (v) => (Math.asin(Math.max(-1, Math.min(1, v))) * 180) / Math.PI;
      head = {
        yawDeg: asinDeg((ff.nose[0] - this.neutral.nose[0]) / this.noseDepth),
        pitchDeg: asinDeg((ff.nose[1] - this.neutral.nose[1]) / this.noseDepth),
        rollDeg: ff.rollDeg - this.neutral.rollDeg,
      };
      // A turned head shortens the eye line (the length unit) by cos(yaw), which would lengthen
      // every height; a nod shortens the heights by cos(pitch) and shifts each landmark by its
      // depth x sin(pitch) (the brows, in front of the eyes, rise as the head tips back). Undone
      // here with the standard face's depths, so that turning away or nodding is not read as
      // lowered lip corners or raised brows.
      const rad = Math.PI / 180;
      const cy = Math.cos(head.yawDeg * rad);
      const cp = Math.cos(head.pitchDeg * rad);
      const sp = Math.sin(head.pitchDeg * rad);
      const delta = ff.features.map((v, i) => (HORIZONTAL[i] ? v : (v * cy - this.depth[i] * sp) / cp) - this.neutral.features[i]);
      const w = fitAus(this.basis, delta, FEATURE_WEIGHTS, 40, this.ridge);
      for (let a = 0; a < w.length; a++) raw[a] = Math.min(1, w[a] * this.sensitivity);
    }
    const dt = this.lastS === null ? Infinity : Math.max(0, nowS - this.lastS);
    this.lastS = nowS;
    const k = this.smoothingS > 0 ? 1 - Math.exp(-dt / this.smoothingS) : 1;
    for (let a = 0; a < raw.length; a++) this.smoothed[a] += k * (raw[a] - this.smoothed[a]);
    for (const key of ['yawDeg', 'pitchDeg', 'rollDeg']) this.head[key] += k * (head[key] - this.head[key]);
    const aus = {};
    for (let a = 0; a < this.aus.length; a++) {
      const v = this.smoothed[a];
      aus[this.aus[a]] = v < this.deadZone ? 0 : Math.round(v * 1000) / 1000;
    }
    const progress = this.collect ? Math.min(1, (nowS - this.collect.startS) / this.calibrationS) : this.neutral ? 1 : 0;
    return { aus, head: { ...this.head }, calibrating: Boolean(this.collect), calibrated: this.calibrated, calibrationProgress: progress, face: Boolean(ff) };
  }
}
