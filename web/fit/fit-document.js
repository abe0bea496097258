/**
 * The fit being edited: one image point per standard-mesh skin vertex, the edit operations of the
 * paper's coarse-to-fine GUI (whole mesh move / scale / rotate, a region with soft fall-off, a single
 * vertex), optional mirror symmetry, and undo/redo. Pure data, no DOM: the page drives it with
 * pointer events, the tests drive it directly.
 * @module web/fit/fit-document
 */
import { SKIN_VERTICES } from '../../protocol/profile-format.js';
import { fitSimilarityMatrix, standard2d } from './profile-face.js';

/** Regions a region drag can move (face-model.json `regions`, skin only). */
export const FIT_REGIONS = ['brow_r', 'brow_l', 'eye_r', 'eye_l', 'nose', 'lips', 'jaw', 'forehead', 'cheek'];
/** Highlighted rings: eyes and lips matter most (drawn thicker over the photo). */
export const FEATURE_RINGS = {
  eye_r: [33, 246, 161, 160, 159, 158, 157, 173, 133, 155, 154, 153, 145, 144, 163, 7, 33],
  eye_l: [263, 466, 388, 387, 386, 385, 384, 398, 362, 382, 381, 380, 374, 373, 390, 249, 263],
  lips_outer: [61, 185, 40, 39, 37, 0, 267, 269, 270, 409, 291, 375, 321, 405, 314, 17, 84, 181, 91, 146, 61],
  lips_inner: [78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308, 324, 318, 402, 317, 14, 87, 178, 88, 95, 78],
  brow_r: [70, 63, 105, 66, 107, 55, 65, 52, 53, 46, 70],
  brow_l: [300, 293, 334, 296, 336, 285, 295, 282, 283, 276, 300],
};
const MAX_HISTORY = 200;

/**
 * Gain of the whole-mesh scale drag: the fit's scale is multiplied by exp(gain x d), d the drag's
 * component away from the face centre in screen pixels (a 20 px drag outwards: x1.030, inwards:
 * x0.970), wherever the drag starts.
 */
export const SCALE_GAIN_PER_PX = 0.0015;
/**
 * Gain of the whole-mesh rotate drag: radians per screen pixel of the drag's component around the
 * face centre (0.1 degree per pixel; a 20 px drag turns the mesh 2 degrees), wherever it starts.
 */
export const ROTATE_GAIN_PER_PX = (0.1 * Math.PI) / 180;
/**
 * A scale or rotate drag that starts this close to the face centre (screen pixels) has no
 * meaningful "away from the centre": it is read as if it started to the right of the centre
 * (drag right to grow, down to turn clockwise).
 */
const NEAR_CENTRE_PX = 16;

const smoothstep = (e0, e1, x) => {
  const t = Math.min(1, Math.max(0, (x - e0) / (e1 - e0)));
  return t * t * (3 - 2 * t);
};

/** Mirror partner of every skin vertex (nearest vertex to (-x, y, z)); midline vertices pair with themselves. */
export function mirrorPairs(model) {
  const P = model.positions;
  const pairs = new Int32Array(SKIN_VERTICES);
  for (let i = 0; i < SKIN_VERTICES; i++) {
    // the closed lips' inner rings coincide: a partner on the other lip (layer) loses every tie
    const dist = (j) => (P[j * 3] + P[i * 3]) ** 2 + (P[j * 3 + 1] - P[i * 3 + 1]) ** 2 + (P[j * 3 + 2] - P[i * 3 + 2]) ** 2
      + (model.layer[j] === model.layer[i] ? 0 : 1e-6);
    let best = i;
    let bestD = dist(i);
    for (let j = 0; j < SKIN_VERTICES; j++) {
      const d = dist(j);
      if (d < bestD) { bestD = d; best = j; }
    }
    pairs[i] = best;
  }
  return pairs;
}

/** Unique undirected edges of the skin triangles (for drawing the wireframe). */
export function skinEdges(model) {
  const skin = model.parts.find((p) => p.name === 'skin');
  const seen = new Set();
  const edges = [];
  for (let t = skin.triangleStart; t < skin.triangleStart + skin.triangleCount; t++) {
    const tri = [model.triangles[t * 3], model.triangles[t * 3 + 1], model.triangles[t * 3 + 2]];
    for (let k = 0; k < 3; k++) {
      const a = Math.min(tri[k], tri[(k + 1) % 3]);
      const b = Math.max(tri[k], tri[(k + 1) % 3]);
      const key = a * 1024 + b;
      if (!seen.has(key)) { seen.add(key); edges.push([a, b]); }
    }
  }
  return edges;
}

/** The fit document: points, operations, mirror, history. */
export class FitDocument {
  /** @param {object} model face-model.json */
  constructor(model) {
    this.model = model;
    this.standard = standard2d(model);
    this.pairs = mirrorPairs(model);
    this.edges = skinEdges(model);
    this.regionOf = new Array(SKIN_VERTICES).fill(null);
    this.regions = {};
    for (const name of FIT_REGIONS) {
      this.regions[name] = (model.regions[name] ?? []).filter((v) => v < SKIN_VERTICES);
      for (const v of this.regions[name]) this.regionOf[v] = name;
    }
    /** @type {Float64Array|null} x, y per vertex (image pixels) */
    this.points = null;
    this.mirror = false;
    this.undoStack = [];
    this.redoStack = [];
    this.edits = 0;
    this.drag = null;
  }

  /**
   * Replaces all points (a new auto-fit or a loaded profile); undoable unless `resetHistory`.
   * @param {number[][]} points 468 [x, y]
   * @param {{resetHistory?: boolean}} [o]
   */
  setPoints(points, { resetHistory = false } = {}) {
    if (points.length !== SKIN_VERTICES) throw new Error(`expected ${SKIN_VERTICES} points, got ${points.length}`);
    if (resetHistory) { this.undoStack = []; this.redoStack = []; } else if (this.points) this.pushUndo();
    this.points = Float64Array.from(points.flat());
  }

  /** @returns {number[][]} plain [[x, y], ...] */
  vertices() {
    if (!this.points) return [];
    const out = [];
    for (let i = 0; i < SKIN_VERTICES; i++) out.push([this.points[i * 2], this.points[i * 2 + 1]]);
    return out;
  }

  /** Face pose in the image: similarity from the standard face (scale px/mm, rotation, centre). */
  pose() {
    const T = fitSimilarityMatrix(this.standard, this.vertices());
    const c = [0, 0];
    for (let i = 0; i < SKIN_VERTICES; i++) { c[0] += this.points[i * 2] / SKIN_VERTICES; c[1] += this.points[i * 2 + 1] / SKIN_VERTICES; }
    return { ...T, centre: c };
  }

  /**
   * Nearest vertex to an image point.
   * @param {number} x
   * @param {number} y
   * @param {number} [maxDist=Infinity] image pixels
   * @returns {number} vertex index or -1
   */
  nearest(x, y, maxDist = Infinity) {
    let best = -1;
    let bestD = maxDist * maxDist;
    for (let i = 0; i < SKIN_VERTICES; i++) {
      const d = (this.points[i * 2] - x) ** 2 + (this.points[i * 2 + 1] - y) ** 2;
      if (d < bestD) { bestD = d; best = i; }
    }
    return best;
  }

  /**
   * Starts a drag. Operations are applied to the snapshot taken here, so a drag is one undo step
   * and rounding never accumulates.
   * @param {'move'|'scale'|'rotate'|'region'|'vertex'} mode
   * @param {[number, number]} at image point where the drag starts
   * @param {{vertex?: number, falloffPx?: number, screenPxPerImagePx?: number}} [o] the grabbed
   *   vertex (region/vertex modes), the soft fall-off radius around a region (image pixels;
   *   default 12 % of the face width), and how many screen pixels one image pixel covers now (the
   *   scale and rotate gains are per screen pixel of the drag; default 1)
   */
  beginDrag(mode, at, { vertex = -1, falloffPx, screenPxPerImagePx = 1 } = {}) {
    if (!this.points) throw new Error('no fit to edit');
    const pose = this.pose();
    const faceWidthPx = pose.scale * this.model.rig.standardSize.widthMm;
    const start = Float64Array.from(this.points);
    const weights = new Float64Array(SKIN_VERTICES);
    if (mode === 'region' || mode === 'vertex') {
      if (vertex < 0) throw new Error(`${mode} drag needs a vertex`);
      const members = mode === 'vertex' ? [vertex] : this.regions[this.regionOf[vertex]] ?? [vertex];
      const fall = mode === 'vertex' ? (falloffPx ?? 0) : (falloffPx ?? 0.12 * faceWidthPx);
      for (let i = 0; i < SKIN_VERTICES; i++) {
        let d = Infinity;
        for (const m of members) d = Math.min(d, Math.hypot(start[i * 2] - start[m * 2], start[i * 2 + 1] - start[m * 2 + 1]));
        weights[i] = fall > 0 ? 1 - smoothstep(0, fall, d) : 0;
      }
      for (const m of members) weights[m] = 1;
    }
    // the face's vertical axis in the image (unit vector, pointing down the face) for mirroring
    const axis = [-Math.sin(pose.rotation), Math.cos(pose.rotation)];
    // scale and rotate: the unit vector from the face centre to where the drag starts (screen
    // pixels relate to image pixels by one factor, so the direction is the same in both)
    const c = pose.centre;
    const r0 = Math.hypot(at[0] - c[0], at[1] - c[1]);
    const out = r0 * screenPxPerImagePx >= NEAR_CENTRE_PX ? [(at[0] - c[0]) / r0, (at[1] - c[1]) / r0] : [1, 0];
    this.drag = { mode, at, start, weights, pose, axis, out, screenPxPerImagePx, moved: false };
  }

  /**
   * Updates the drag to the pointer's current image position.
   * @param {[number, number]} to
   */
  dragTo(to) {
    const g = this.drag;
    if (!g) return;
    const dx = to[0] - g.at[0];
    const dy = to[1] - g.at[1];
    const s = g.start;
    const p = this.points;
    const c = g.pose.centre;
    g.moved = g.moved || dx !== 0 || dy !== 0;
    if (g.mode === 'move') {
      for (let i = 0; i < SKIN_VERTICES; i++) { p[i * 2] = s[i * 2] + dx; p[i * 2 + 1] = s[i * 2 + 1] + dy; }
    } else if (g.mode === 'scale' || g.mode === 'rotate') {
      // proportional to the drag, not to where it started: the drag in screen pixels, split into
      // its part away from the centre (scale) and its part around it (rotate, clockwise on screen)
      const [ux, uy] = g.out;
      const away = (dx * ux + dy * uy) * g.screenPxPerImagePx;
      const around = (dy * ux - dx * uy) * g.screenPxPerImagePx;
      const k = g.mode === 'scale' ? Math.exp(SCALE_GAIN_PER_PX * away) : 1;
      const th = g.mode === 'rotate' ? ROTATE_GAIN_PER_PX * around : 0;
      const cos = Math.cos(th) * k;
      const sin = Math.sin(th) * k;
      for (let i = 0; i < SKIN_VERTICES; i++) {
        const x = s[i * 2] - c[0];
        const y = s[i * 2 + 1] - c[1];
        p[i * 2] = c[0] + cos * x - sin * y;
        p[i * 2 + 1] = c[1] + sin * x + cos * y;
      }
    } else {
      const w = g.weights;
      // mirrored displacement: reflect d about the face's vertical axis
      const along = dx * g.axis[0] + dy * g.axis[1];
      const mx = 2 * along * g.axis[0] - dx;
      const my = 2 * along * g.axis[1] - dy;
      for (let i = 0; i < SKIN_VERTICES; i++) {
        let ox = w[i] * dx;
        let oy = w[i] * dy;
        if (this.mirror) {
          const j = this.pairs[i];
          if (j === i) { ox = w[i] * along * g.axis[0]; oy = w[i] * along * g.axis[1]; } else { ox += w[j] * mx; oy += w[j] * my; }
        }
        p[i * 2] = s[i * 2] + ox;
        p[i * 2 + 1] = s[i * 2 + 1] + oy;
      }
    }
  }

  /** Abandons the drag (a second finger came down to pinch): the points are as before it. */
  cancelDrag() {
    const g = this.drag;
    this.drag = null;
    if (g) this.points = g.start;
  }

  /** Ends the drag; a drag that moved is one undo step. @returns {boolean} whether anything changed */
  endDrag() {
    const g = this.drag;
    this.drag = null;
    if (!g || !g.moved) return false;
    this.undoStack.push(g.start);
    if (this.undoStack.length > MAX_HISTORY) this.undoStack.shift();
    this.redoStack = [];
    this.edits++;
    return true;
  }

  /** Records the current points as one undo step (and drops the redo history). */
  pushUndo() {
    this.undoStack.push(Float64Array.from(this.points));
    if (this.undoStack.length > MAX_HISTORY) this.undoStack.shift();
    this.redoStack = [];
  }

  /** @returns {boolean} whether there was something to undo */
  undo() {
    if (!this.undoStack.length) return false;
    this.redoStack.push(this.points);
    this.points = this.undoStack.pop();
    return true;
  }

  /** @returns {boolean} whether there was something to redo */
  redo() {
    if (!this.redoStack.length) return false;
    this.undoStack.push(this.points);
    this.points = this.redoStack.pop();
    return true;
  }
}
