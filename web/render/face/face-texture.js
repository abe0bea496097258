/**
 * Default face textures painted procedurally in the face model's UV space (MediaPipe canonical UV
 * layout): a neutral photo-like face and three cartoon faces. Painted by this code, so there is no
 * third-party image and no licence beyond the project's own. Needs a 2D canvas (browser or
 * OffscreenCanvas).
 * @module web/render/face/face-texture
 */
import { seededRandom } from '../../../protocol/seeded-random.js';

/** Styles this module paints. */
export const FACE_TEXTURE_STYLES = ['neutral', 'cartoon', 'cartoon-blue', 'cartoon-clown'];

const BROW_UPPER_R = [70, 63, 105, 66, 107];
const BROW_LOWER_R = [46, 53, 52, 65, 55];
const BROW_UPPER_L = [300, 293, 334, 296, 336];
const BROW_LOWER_L = [276, 283, 282, 295, 285];
const EYE_UPPER_R = [33, 246, 161, 160, 159, 158, 157, 173, 133];
const EYE_LOWER_R = [33, 7, 163, 144, 145, 153, 154, 155, 133];
const EYE_UPPER_L = [263, 466, 388, 387, 386, 385, 384, 398, 362];
const EYE_LOWER_L = [263, 249, 390, 373, 374, 380, 381, 382, 362];
const LIP_OUTER = [61, 185, 40, 39, 37, 0, 267, 269, 270, 409, 291, 375, 321, 405, 314, 17, 84, 181, 91, 146];
const LIP_UPPER_INNER = [78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308];
const LIP_LOWER_INNER = [78, 95, 88, 178, 87, 14, 317, 402, 318, 324, 308];
const FACE_OVAL = [10, 338, 297, 332, 284, 251, 389, 356, 454, 323, 361, 288, 397, 365, 379, 378, 400, 377, 152,
  148, 176, 149, 150, 136, 172, 58, 132, 93, 234, 127, 162, 21, 54, 103, 67, 109];

const PALETTES = {
  neutral: { skin: '#d8a586', skinLight: '#e7bca0', skinDark: '#b57f63', blush: 'rgba(214,110,100,0.22)', brow: '#3a2418', lip: '#b96a63', lipDark: '#8a4440', lash: '#2a1a14', outline: null },
  cartoon: { skin: '#ffd2b0', skinLight: '#ffe2c8', skinDark: '#f0b890', blush: 'rgba(255,110,130,0.55)', brow: '#3a2a20', lip: '#e0505a', lipDark: '#a02836', lash: '#1a1010', outline: '#6a3a28' },
  'cartoon-blue': { skin: '#7ab8f0', skinLight: '#9ccdf6', skinDark: '#5a96d8', blush: 'rgba(150,90,220,0.45)', brow: '#1c2a60', lip: '#3a3aa0', lipDark: '#20206a', lash: '#101030', outline: '#1c3a70' },
  'cartoon-clown': { skin: '#f6f2ee', skinLight: '#ffffff', skinDark: '#e0dad4', blush: 'rgba(255,60,60,0.6)', brow: '#202020', lip: '#e01818', lipDark: '#901010', lash: '#101010', outline: '#303030' },
};

const rng = seededRandom;

/**
 * Paints a face texture.
 * @param {object} model static/models/face-model.json (its uvs place the features)
 * @param {object} [o]
 * @param {string} [o.style='neutral'] one of FACE_TEXTURE_STYLES
 * @param {number} [o.size=512] canvas size in pixels
 * @param {HTMLCanvasElement|OffscreenCanvas} [o.canvas] canvas to paint into (created if absent)
 * @returns {HTMLCanvasElement|OffscreenCanvas}
 */
export function paintFaceTexture(model, { style = 'neutral', size = 512, canvas } = {}) {
  const pal = PALETTES[style];
  if (!pal) throw new Error(`unknown face texture style "${style}" (one of ${FACE_TEXTURE_STYLES.join(', ')})`);
  const cv = canvas ?? (typeof document !== 'undefined' ? document.createElement('canvas') : new OffscreenCanvas(size, size));
  cv.width = size;
  cv.height = size;
  const g = cv.getContext('2d');
  const uv = (v) => [model.uvs[v * 2] * size, (1 - model.uvs[v * 2 + 1]) * size];
  const mid = (a, b, t = 0.5) => [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
  const path = (verts, close = true) => {
    g.beginPath();
    verts.forEach((v, i) => { const p = Array.isArray(v) ? v : uv(v); if (i) g.lineTo(p[0], p[1]); else g.moveTo(p[0], p[1]); });
    if (close) g.closePath();
  };
  const blob = (p, r, color, sx = 1, sy = 1) => {
    const gr = g.createRadialGradient(p[0], p[1], 0, p[0], p[1], r);
    gr.addColorStop(0, color);
    gr.addColorStop(1, color.replace(/[\d.]+\)$/, '0)'));
    g.save(); g.translate(p[0], p[1]); g.scale(sx, sy); g.translate(-p[0], -p[1]);
    g.fillStyle = gr; g.fillRect(p[0] - r, p[1] - r, 2 * r, 2 * r); g.restore();
  };
  const cartoon = style !== 'neutral';
  const px = size / 512;

  // base skin with soft light from the front: lighter centre, darker toward the outline
  g.fillStyle = pal.skinDark;
  g.fillRect(0, 0, size, size);
  const c = uv(4);
  const base = g.createRadialGradient(c[0], c[1] - 40 * px, 30 * px, c[0], c[1], 280 * px);
  base.addColorStop(0, pal.skinLight);
  base.addColorStop(0.45, pal.skin);
  base.addColorStop(1, pal.skinDark);
  g.fillStyle = base;
  path(FACE_OVAL);
  g.fill();
  if (!cartoon) {
    // mottling: many faint spots, seeded so the texture is identical on every run
    const r = rng(7);
    for (let i = 0; i < 2500; i++) {
      const x = r() * size; const y = r() * size;
      g.fillStyle = r() < 0.5 ? 'rgba(120,60,40,0.05)' : 'rgba(255,230,210,0.05)';
      g.fillRect(x, y, (1 + r() * 2) * px, (1 + r() * 2) * px);
    }
    // shading of the eye sockets, nose sides, chin and jaw
    blob(mid(uv(159), uv(145)), 38 * px, 'rgba(120,70,55,0.22)', 1.2, 0.9);
    blob(mid(uv(386), uv(374)), 38 * px, 'rgba(120,70,55,0.22)', 1.2, 0.9);
    blob(uv(6), 30 * px, 'rgba(255,235,215,0.35)', 0.5, 1.6);
    blob(uv(199), 40 * px, 'rgba(255,225,205,0.2)');
    g.strokeStyle = 'rgba(140,80,60,0.12)'; g.lineWidth = 7 * px; g.lineCap = 'round';
    path([mid(uv(129), uv(206), 0.3), mid(uv(206), uv(61), 0.2), mid(uv(206), uv(61), 0.6)], false); g.stroke();
    path([mid(uv(358), uv(426), 0.3), mid(uv(426), uv(291), 0.2), mid(uv(426), uv(291), 0.6)], false); g.stroke();
  }
  // cheeks
  blob(uv(50), (cartoon ? 34 : 46) * px, pal.blush);
  blob(uv(280), (cartoon ? 34 : 46) * px, pal.blush);
  if (style === 'cartoon-clown') {
    blob(uv(4), 26 * px, 'rgba(230,20,20,1)');
    for (const [up, lo] of [[159, 145], [386, 374]]) {
      g.fillStyle = '#2850d0';
      const p = mid(uv(up), uv(lo));
      g.beginPath(); g.moveTo(p[0], p[1] - 55 * px); g.lineTo(p[0] + 10 * px, p[1]); g.lineTo(p[0], p[1] + 55 * px); g.lineTo(p[0] - 10 * px, p[1]); g.closePath(); g.fill();
    }
  }
  // brows: filled band between the rows, then hair strokes
  for (const [up, lo] of [[BROW_UPPER_R, BROW_LOWER_R], [BROW_UPPER_L, BROW_LOWER_L]]) {
    g.fillStyle = pal.brow;
    g.globalAlpha = cartoon ? 1 : 0.8;
    path([...up, ...[...lo].reverse()].map((v, i, a) => {
      const p = uv(v);
      // pull the band toward its centre line so it reads as a brow, not a stripe
      const q = uv(a[a.length - 1 - i]);
      return mid(p, q, cartoon ? 0.18 : 0.22);
    }));
    g.fill();
    g.globalAlpha = 1;
    if (!cartoon) {
      const r = rng(up[0]);
      g.strokeStyle = pal.brow; g.lineWidth = 1.4 * px;
      for (let i = 0; i < 160; i++) {
        const t = r(); const k = Math.floor(t * (up.length - 1)); const f = t * (up.length - 1) - k;
        const a = mid(uv(up[k]), uv(up[k + 1]), f); const b = mid(uv(lo[k]), uv(lo[k + 1]), f);
        const p = mid(b, a, 0.15 + 0.6 * r());
        const dir = up === BROW_UPPER_R ? -1 : 1;
        g.globalAlpha = 0.5 + 0.4 * r();
        g.beginPath(); g.moveTo(p[0], p[1]); g.lineTo(p[0] + dir * (5 + 4 * r()) * px, p[1] - (2 + 3 * r()) * px); g.stroke();
      }
      g.globalAlpha = 1;
    }
  }
  // eyes: crease above, lash line on the upper lid, thin line on the lower lid
  for (const [up, lo] of [[EYE_UPPER_R, EYE_LOWER_R], [EYE_UPPER_L, EYE_LOWER_L]]) {
    g.lineCap = 'round'; g.lineJoin = 'round';
    g.strokeStyle = cartoon ? pal.outline : 'rgba(110,60,45,0.45)'; g.lineWidth = 3 * px;
    path(up.map((v) => { const p = uv(v); return [p[0], p[1] - 9 * px]; }), false); g.stroke();
    g.strokeStyle = pal.lash; g.lineWidth = (cartoon ? 6 : 4) * px;
    path(up, false); g.stroke();
    g.lineWidth = (cartoon ? 3 : 1.6) * px; g.globalAlpha = 0.8;
    path(lo, false); g.stroke(); g.globalAlpha = 1;
  }
  // nose: nostrils and, for cartoons, an outline of the wings
  for (const v of [79, 309]) {
    const p = mid(uv(v), uv(v === 79 ? 98 : 327), 0.35);
    g.fillStyle = cartoon ? pal.outline : 'rgba(70,30,25,0.75)';
    g.beginPath(); g.ellipse(p[0], p[1], 6 * px, 3.5 * px, 0, 0, Math.PI * 2); g.fill();
  }
  if (cartoon) {
    g.strokeStyle = pal.outline; g.lineWidth = 3 * px;
    path([98, 97, 2, 326, 327], false); g.stroke();
  }
  // lips: outer shape, darker toward the contact line, highlight on the lower lip
  g.fillStyle = pal.lip;
  path(LIP_OUTER); g.fill();
  g.strokeStyle = pal.lipDark; g.lineWidth = (cartoon ? 5 : 3) * px;
  path(LIP_UPPER_INNER, false); g.stroke();
  path(LIP_LOWER_INNER, false); g.stroke();
  if (cartoon) { g.lineWidth = 2.5 * px; g.strokeStyle = pal.outline; path(LIP_OUTER); g.stroke(); }
  blob(mid(uv(14), uv(17), 0.45), 14 * px, 'rgba(255,255,255,0.25)', 1.8, 0.6);
  if (cartoon) {
    g.strokeStyle = pal.outline; g.lineWidth = 4 * px;
    path(FACE_OVAL); g.stroke();
  }
  return cv;
}

/**
 * A three.js texture of a default face.
 * @param {typeof import('three')} THREE the three.js namespace (kept as a parameter so this module
 *   also paints canvases without three.js)
 * @param {object} model
 * @param {{style?: string, size?: number}} [o]
 * @returns {import('three').CanvasTexture}
 */
export function createFaceTexture(THREE, model, o = {}) {
  const tex = new THREE.CanvasTexture(paintFaceTexture(model, o));
  tex.colorSpace = THREE.SRGBColorSpace;
  tex.anisotropy = 4;
  return tex;
}
