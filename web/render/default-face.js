import { paintedTexture } from './canvas-texture.js';

/**
 * The default face drawn on a canvas, one texture per emotion (made once, shared by all avatars):
 * brows, eyes and mouth change with the emotion so a face reads even before the real face model.
 */

const SIZE = 256;
const cache = new Map();

/** Brow tilt (rad, + = inner ends up), brow lift (px), mouth curve (+ = smile), mouth open (px). */
const FACE_SHAPES = {
  neutral: { browTilt: 0, browLift: 0, smile: 0, open: 0, eyeOpen: 1 },
  anger: { browTilt: -0.45, browLift: -8, smile: -0.5, open: 4, eyeOpen: 0.8 },
  sadness: { browTilt: 0.45, browLift: 4, smile: -0.8, open: 0, eyeOpen: 0.7 },
  happiness: { browTilt: 0, browLift: 6, smile: 1, open: 10, eyeOpen: 0.75 },
  disgust: { browTilt: -0.25, browLift: -4, smile: -0.4, open: 3, eyeOpen: 0.6, asym: true },
  surprise: { browTilt: 0.1, browLift: 16, smile: 0, open: 26, eyeOpen: 1.35 },
  fear: { browTilt: 0.5, browLift: 12, smile: -0.3, open: 12, eyeOpen: 1.3 },
};

function drawFace(g, shape) {
  g.clearRect(0, 0, SIZE, SIZE);
  const skin = g.createRadialGradient(SIZE * 0.45, SIZE * 0.4, 20, SIZE / 2, SIZE / 2, SIZE / 2);
  skin.addColorStop(0, '#ffe2c6');
  skin.addColorStop(1, '#e9b48d');
  g.fillStyle = skin;
  g.beginPath();
  g.ellipse(SIZE / 2, SIZE / 2, SIZE * 0.46, SIZE * 0.49, 0, 0, Math.PI * 2);
  g.fill();

  // Eyes
  for (const side of [-1, 1]) {
    const cx = SIZE / 2 + side * 48;
    const cy = 104;
    g.fillStyle = '#fff';
    g.beginPath();
    g.ellipse(cx, cy, 22, 14 * shape.eyeOpen, 0, 0, Math.PI * 2);
    g.fill();
    g.fillStyle = '#3b2a1e';
    g.beginPath();
    g.arc(cx, cy, 9, 0, Math.PI * 2);
    g.fill();
    // Brow: inner end at the centre side.
    const tilt = shape.browTilt * (shape.asym && side > 0 ? 0.3 : 1);
    const by = cy - 30 - shape.browLift;
    g.strokeStyle = '#5a3b25';
    g.lineWidth = 7;
    g.lineCap = 'round';
    g.beginPath();
    g.moveTo(cx - side * 22, by - Math.sin(tilt) * 22);
    g.lineTo(cx + side * 22, by + Math.sin(tilt) * 10);
    g.stroke();
  }
  // Nose
  g.strokeStyle = '#c98f6a';
  g.lineWidth = 4;
  g.beginPath();
  g.moveTo(SIZE / 2, 118);
  g.quadraticCurveTo(SIZE / 2 - 10, 152, SIZE / 2 + 4, 156);
  g.stroke();
  // Mouth: a curve whose middle sags for sadness and rises for a smile, opened by `open`.
  const mx = SIZE / 2;
  const my = 190;
  const w = 40;
  const curve = -shape.smile * 16;
  g.fillStyle = '#7a2630';
  g.strokeStyle = '#8e3a3a';
  g.lineWidth = 5;
  g.beginPath();
  g.moveTo(mx - w, my + curve * -0.6);
  g.quadraticCurveTo(mx, my + curve * 1.4, mx + w, my + curve * -0.6 + (shape.asym ? -8 : 0));
  if (shape.open > 0) {
    g.quadraticCurveTo(mx, my + curve * 1.4 + shape.open * 1.6, mx - w, my + curve * -0.6);
    g.fill();
  }
  g.stroke();
}

/**
 * @param {string} emotion
 * @returns {import('three').Texture} the shared default face texture for that emotion
 */
export function defaultFaceTexture(emotion) {
  const key = FACE_SHAPES[emotion] ? emotion : 'neutral';
  let texture = cache.get(key);
  if (!texture) {
    texture = paintedTexture(SIZE, (g) => drawFace(g, FACE_SHAPES[key]));
    cache.set(key, texture);
  }
  return texture;
}
