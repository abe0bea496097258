/**
 * N face avatars animated at once through AvatarFace, the per-avatar facade the room uses (emotions
 * cycling with smooth onsets and releases, blinking, mouths talking), filling the window: a demo and
 * the render benchmark of bench/face/render.bench.js.
 * Query: ?n=16  ?seconds=4 (measurement length)  ?aa=1 (MSAA on)  ?deform=cpu|gpu (default: preferredDeform)  ?still=1
 * The renderer, scene and faces are web/render/face/face-grid-view.js.
 * Exposes window.faceGrid = {ready, result: null | {n, fps, frames, cpuMsPerFrame, setupMs}}.
 */
import { loadStandardFace } from '../render/face/face-fields.js';
import { createFaceGridView } from '../render/face/face-grid-view.js';
import { mouthFromKeyShapes } from '../render/face/expression.js';

const params = new URLSearchParams(location.search);
const n = Number(params.get('n') ?? 4);
const seconds = Number(params.get('seconds') ?? 4);
const still = params.get('still') === '1'; // no animation: isolates the cost of deforming
const styles = ['neutral', 'cartoon', 'cartoon-blue', 'cartoon-clown'];

async function main() {
  const face = await loadStandardFace();
  const grid = createFaceGridView({ face, n, styles, width: innerWidth, height: innerHeight, antialias: params.get('aa') === '1', deform: params.get('deform') });
  document.body.appendChild(grid.canvas);
  const { deform, setupMs } = grid;
  const emotionNames = Object.keys(face.emotions.emotions);
  const avatars = grid.faces.map((f, i) => ({ f, phase: i * 0.7 }));
  let frames = 0;
  let cpuMs = 0;
  let start = null;
  window.faceGrid.result = null;
  const animate = (v, i, s) => {
    // every 3 s the next emotion, every third one back to neutral
    const k = Math.floor((s + v.phase) / 3);
    if (k !== v.k) { v.k = k; v.f.setEmotion(k % 3 === 2 ? 'neutral' : emotionNames[(k + i) % 6], s); }
    const m = mouthFromKeyShapes({ a: 0.5 + 0.5 * Math.sin(s * 9 + v.phase), o: 0.3 * (1 + Math.sin(s * 5)) }, face.mouth);
    v.f.update(s, { mouth: m, viewerInHead: [0.3 * Math.sin(s), 0, 1] });
  };
  // performance.now() is coarsened in pages (to ~0.1 ms), so time the per-avatar update in a batch
  const batchN = 5000;
  const b0 = performance.now();
  for (let j = 0; j < batchN; j++) animate(avatars[0], 0, j / 60);
  const cpuUsPerAvatar = ((performance.now() - b0) * 1000) / batchN;
  function tick(now) {
    const s = now / 1000;
    const c0 = performance.now();
    if (!still) avatars.forEach((v, i) => animate(v, i, s));
    cpuMs += performance.now() - c0;
    grid.render();
    if (start === null) { start = now; cpuMs = 0; } else frames++;
    if (start !== null && now - start >= seconds * 1000 && !window.faceGrid.result) {
      window.faceGrid.result = { n, width: innerWidth, height: innerHeight, fps: (frames * 1000) / (now - start), frames, cpuMsPerFrame: cpuMs / frames, cpuUsPerAvatar, deform, setupMs, fieldsMs: face.setupMs };
    }
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);
}

window.faceGrid = { ready: main(), result: null };
window.faceGrid.ready.catch((e) => console.error('face grid failed:', e));
