/**
 * The 2D editor view: the photo with the wireframe over it (eyes and lips highlighted), zoom
 * (wheel, buttons) and pan (right or middle drag, or Shift+drag), and the mapping between screen
 * and image pixels that the pointer handlers need.
 * @module web/fit/fit-view
 */
import { FEATURE_RINGS } from './fit-document.js';

/** Draws a FitDocument over a photo on a canvas. */
export class FitView {
  /**
   * @param {HTMLCanvasElement} canvas
   */
  constructor(canvas) {
    this.canvas = canvas;
    this.g = canvas.getContext('2d');
    /** @type {HTMLCanvasElement|null} */
    this.photo = null;
    this.zoom = 1;
    this.panX = 0;
    this.panY = 0;
    this.highlight = null; // {vertices: number[]} region being dragged
    this.hover = -1;
    this.eyeClicks = [];
  }

  /** Fits the photo into the canvas (zoom 1 = whole photo visible). @param {HTMLCanvasElement|null} photo */
  setPhoto(photo) {
    this.photo = photo;
    this.resetView();
  }

  resetView() {
    this.zoom = 1;
    this.panX = 0;
    this.panY = 0;
  }

  /** Screen pixels per image pixel at the current zoom. */
  scale() {
    if (!this.photo) return 1;
    return Math.min(this.canvas.width / this.photo.width, this.canvas.height / this.photo.height) * this.zoom;
  }

  /** Client (CSS) pixels per image pixel: what a pointer moves over one image pixel. */
  clientScale() {
    const r = this.canvas.getBoundingClientRect();
    return (this.scale() * r.width) / this.canvas.width;
  }

  /** Image-to-canvas offset (photo centred, then panned). */
  origin() {
    const s = this.scale();
    return [(this.canvas.width - this.photo.width * s) / 2 + this.panX, (this.canvas.height - this.photo.height * s) / 2 + this.panY];
  }

  /**
   * Canvas pixel (CSS pixels of the element) to image pixel.
   * @param {number} clientX
   * @param {number} clientY
   * @returns {[number, number]}
   */
  toImage(clientX, clientY) {
    const r = this.canvas.getBoundingClientRect();
    const cx = ((clientX - r.left) * this.canvas.width) / r.width;
    const cy = ((clientY - r.top) * this.canvas.height) / r.height;
    const s = this.scale();
    const [ox, oy] = this.origin();
    return [(cx - ox) / s, (cy - oy) / s];
  }

  /**
   * Image pixel to client (page) coordinates: what a test clicks to hit a vertex.
   * @param {number} x
   * @param {number} y
   * @returns {[number, number]}
   */
  toClient(x, y) {
    const r = this.canvas.getBoundingClientRect();
    const s = this.scale();
    const [ox, oy] = this.origin();
    return [r.left + ((ox + x * s) * r.width) / this.canvas.width, r.top + ((oy + y * s) * r.height) / this.canvas.height];
  }

  /**
   * Zooms by a factor keeping the image point under (clientX, clientY) fixed.
   * @param {number} factor
   * @param {number} [clientX] default: the centre
   * @param {number} [clientY]
   */
  zoomAt(factor, clientX, clientY) {
    if (!this.photo) return;
    const r = this.canvas.getBoundingClientRect();
    const cxC = clientX ?? r.left + r.width / 2;
    const cyC = clientY ?? r.top + r.height / 2;
    const [ix, iy] = this.toImage(cxC, cyC);
    this.zoom = Math.min(16, Math.max(0.25, this.zoom * factor));
    const [sx, sy] = this.toClient(ix, iy);
    this.panX -= ((sx - cxC) * this.canvas.width) / r.width;
    this.panY -= ((sy - cyC) * this.canvas.height) / r.height;
  }

  /** Pans by a client-pixel delta. @param {number} dx @param {number} dy */
  panBy(dx, dy) {
    const r = this.canvas.getBoundingClientRect();
    this.panX += (dx * this.canvas.width) / r.width;
    this.panY += (dy * this.canvas.height) / r.height;
  }

  /**
   * Draws the photo and the fit.
   * @param {import('./fit-document.js').FitDocument} doc
   */
  draw(doc) {
    const { g, canvas } = this;
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.fillStyle = '#15181e';
    g.fillRect(0, 0, canvas.width, canvas.height);
    if (!this.photo) return;
    const s = this.scale();
    const [ox, oy] = this.origin();
    g.setTransform(s, 0, 0, s, ox, oy);
    g.imageSmoothingEnabled = s < 2;
    g.drawImage(this.photo, 0, 0);
    const lw = 1 / s;
    for (const [x, y] of this.eyeClicks) {
      g.strokeStyle = '#ffcc00';
      g.lineWidth = 2 * lw;
      g.beginPath(); g.arc(x, y, 6 * lw, 0, Math.PI * 2); g.stroke();
    }
    const p = doc.points;
    if (!p) return;
    g.lineWidth = lw;
    g.strokeStyle = 'rgba(80, 220, 255, 0.55)';
    g.beginPath();
    for (const [a, b] of doc.edges) { g.moveTo(p[a * 2], p[a * 2 + 1]); g.lineTo(p[b * 2], p[b * 2 + 1]); }
    g.stroke();
    const ring = (ids, colour, width) => {
      g.strokeStyle = colour;
      g.lineWidth = width * lw;
      g.beginPath();
      ids.forEach((v, i) => (i ? g.lineTo(p[v * 2], p[v * 2 + 1]) : g.moveTo(p[v * 2], p[v * 2 + 1])));
      g.stroke();
    };
    ring(FEATURE_RINGS.brow_r, 'rgba(160, 255, 140, 0.8)', 1.5);
    ring(FEATURE_RINGS.brow_l, 'rgba(160, 255, 140, 0.8)', 1.5);
    ring(FEATURE_RINGS.eye_r, '#ffe14d', 2);
    ring(FEATURE_RINGS.eye_l, '#ffe14d', 2);
    ring(FEATURE_RINGS.lips_outer, '#ff5fa2', 2);
    ring(FEATURE_RINGS.lips_inner, '#ff5fa2', 1.5);
    if (this.highlight) {
      g.fillStyle = 'rgba(255, 140, 40, 0.9)';
      for (const v of this.highlight) g.fillRect(p[v * 2] - 1.5 * lw, p[v * 2 + 1] - 1.5 * lw, 3 * lw, 3 * lw);
    }
    // vertex dots once they are far enough apart to be told apart
    if (s >= 1.5) {
      g.fillStyle = 'rgba(255, 255, 255, 0.85)';
      const r = Math.min(2.5, 0.9 * s) * lw;
      for (let i = 0; i < 468; i++) g.fillRect(p[i * 2] - r, p[i * 2 + 1] - r, 2 * r, 2 * r);
    }
    if (this.hover >= 0) {
      g.strokeStyle = '#ffffff';
      g.lineWidth = 1.5 * lw;
      g.beginPath(); g.arc(p[this.hover * 2], p[this.hover * 2 + 1], 4 * lw, 0, Math.PI * 2); g.stroke();
    }
  }
}
