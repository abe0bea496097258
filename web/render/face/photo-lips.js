/**
 * Lips drawn over a photo's open or smiling mouth (issue 18 §13): a grin or teeth in the texture
 * would show through every emotion and every vowel, since the face model's action units start
 * from a neutral, closed mouth. The photo's lips are painted over, on a copy of the texture, in
 * the person's own lip colour (the median of the photo's lip pixels, teeth left out), shaded
 * darker towards the line where the lips meet, with soft edges; the model's own mouth interior
 * (teeth, tongue, cavity) shows when the mouth opens. Canvas 2D only.
 * @module web/render/face/photo-lips
 */
import { RINGS } from '../../../protocol/face-topology.js';

/** Lip colour when the photo gives none (every sample looked like teeth or skin glare). */
const FALLBACK_LIP = [178, 102, 104];

const lerp = (a, b, t) => [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];

/**
 * @param {CanvasImageSource & {width: number, height: number}} photo the texture's picture
 * @param {ArrayLike<ArrayLike<number>>} points the 468 fitted points, in the picture's pixels
 * @returns {HTMLCanvasElement} a copy of the picture with the lips painted over
 */
export function paintNeutralLips(photo, points) {
  const canvas = document.createElement('canvas');
  canvas.width = photo.width;
  canvas.height = photo.height;
  const g = canvas.getContext('2d', { willReadFrequently: true });
  g.drawImage(photo, 0, 0);
  const at = (ids) => ids.map((i) => [points[i][0], points[i][1]]);
  const [ou, ol, iu, il] = [at(RINGS.outerUpper), at(RINGS.outerLower), at(RINGS.innerUpper), at(RINGS.innerLower)];
  const colour = lipColour(g, [[ou, iu], [ol, il]]);
  const width = Math.hypot(ou[ou.length - 1][0] - ou[0][0], ou[ou.length - 1][1] - ou[0][1]);
  // The line where the lips meet: half-way between the inner rings.
  const contact = iu.map((p, k) => lerp(p, il[k], 0.5));
  const xs = [...ou, ...ol].map((p) => p[0]);
  const ys = [...ou, ...ol].map((p) => p[1]);
  const top = Math.min(...ys);
  const bottom = Math.max(...ys);
  const mid = contact.reduce((s, p) => s + p[1], 0) / contact.length;
  const shade = (k) => `rgb(${colour.map((c) => Math.round(c * k)).join(',')})`;
  const grad = g.createLinearGradient(0, top, 0, bottom);
  const m = Math.min(0.95, Math.max(0.05, (mid - top) / (bottom - top || 1)));
  grad.addColorStop(0, shade(0.97));
  grad.addColorStop(m * 0.5, shade(1.04));
  grad.addColorStop(m, shade(0.72));
  grad.addColorStop(m + (1 - m) * 0.45, shade(1.08));
  grad.addColorStop(1, shade(0.95));
  g.save();
  g.filter = `blur(${Math.max(1, width * 0.025).toFixed(1)}px)`;
  g.fillStyle = grad;
  g.beginPath();
  ou.forEach(([x, y], k) => (k ? g.lineTo(x, y) : g.moveTo(x, y)));
  for (let k = ol.length - 1; k >= 0; k--) g.lineTo(ol[k][0], ol[k][1]);
  g.closePath();
  g.fill();
  // The contact line itself, thin and dark.
  g.filter = `blur(${Math.max(0.5, width * 0.01).toFixed(1)}px)`;
  g.strokeStyle = shade(0.5);
  g.lineWidth = Math.max(1, width * 0.018);
  g.lineCap = 'round';
  g.beginPath();
  contact.forEach(([x, y], k) => (k ? g.lineTo(x, y) : g.moveTo(x, y)));
  g.stroke();
  g.restore();
  canvas.dataset.lips = `${Math.round(Math.min(...xs))},${Math.round(top)} rgb(${colour.join(',')})`;
  return canvas;
}

/**
 * The median colour of the lips: pixels a quarter and two fifths of the way from each outer ring
 * point to its inner ring point, leaving out bright, grey ones (teeth, glare), and of those the
 * reddish ones where there are enough (a thin, stretched lip's samples also catch skin).
 * @param {CanvasRenderingContext2D} g
 * @param {Array<[number[][], number[][]]>} bands [outer ring, inner ring] pairs, aligned
 * @returns {number[]} [r, g, b]
 */
function lipColour(g, bands) {
  const samples = [];
  const reddish = []; // lip-coloured rather than skin-coloured: used when there are enough
  for (const [outer, inner] of bands) {
    for (let k = 1; k < outer.length - 1; k++) {
      for (const t of [0.25, 0.4]) {
        const [x, y] = lerp(outer[k], inner[k], t);
        const d = g.getImageData(Math.round(x) - 1, Math.round(y) - 1, 3, 3).data;
        for (let i = 0; i < d.length; i += 4) {
          const [r, gr, b] = [d[i], d[i + 1], d[i + 2]];
          const hi = Math.max(r, gr, b);
          const lo = Math.min(r, gr, b);
          if (hi > 170 && hi - lo < 45) continue; // teeth or glare
          samples.push([r, gr, b]);
          if (r > gr + 20 && r > b + 10) reddish.push([r, gr, b]);
        }
      }
    }
  }
  const use = reddish.length >= 8 ? reddish : samples;
  if (use.length < 8) return FALLBACK_LIP;
  return [0, 1, 2].map((c) => {
    const v = use.map((s) => s[c]).sort((a, b) => a - b);
    return v[v.length >> 1];
  });
}
