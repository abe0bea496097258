/**
 * N face avatars animated at once through AvatarFace, the per-avatar facade the room uses (emotions
 * cycling with smooth onsets and releases, blinking, mouths talking), filling the window: a demo and
 * the render benchmark of bench/face/render.bench.js.
 * Query: ?n=16  ?seconds=4 (measurement length)  ?aa=1 (MSAA on)  ?deform=cpu|gpu (default: preferredDeform)  ?still=1
 * Exposes window.faceGrid = {ready, result: null | {n, fps, frames, cpuMsPerFrame, setupMs}}.
 */
import * as THREE from 'three';
import { loadStandardFace } from '../render/face/face-fields.js';
import { preferredDeform } from '../render/face/face-avatar.js';
import { createFaceTexture } from '../render/face/face-texture.js';
import { AvatarFace } from '../render/face/avatar-face.js';
import { mouthFromKeyShapes } from '../render/face/expression.js';

const params = new URLSearchParams(location.search);
const n = Number(params.get('n') ?? 4);
const seconds = Number(params.get('seconds') ?? 4);
const still = params.get('still') === '1'; // no animation: isolates the cost of deforming
const styles = ['neutral', 'cartoon', 'cartoon-blue', 'cartoon-clown'];

async function main() {
  const face = await loadStandardFace();
  const renderer = new THREE.WebGLRenderer({ antialias: params.get('aa') === '1' });
  renderer.setPixelRatio(1);
  renderer.setSize(innerWidth, innerHeight);
  document.body.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x87a8d0);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.4));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(-1, 2, 3);
  scene.add(sun);
  const cols = Math.ceil(Math.sqrt(n * (innerWidth / innerHeight)));
  const rows = Math.ceil(n / cols);
  const camera = new THREE.PerspectiveCamera(40, innerWidth / innerHeight, 0.05, 50);
  camera.position.set(0, 0, Math.max(rows * 0.25, cols * 0.25 / camera.aspect) / Math.tan((20 * Math.PI) / 180) + 0.1);
  const textures = styles.map((style) => createFaceTexture(THREE, face.model, { style }));
  const emotionNames = Object.keys(face.emotions.emotions);
  const avatars = [];
  const deform = params.get('deform') ?? preferredDeform(renderer);
  const t0 = performance.now();
  for (let i = 0; i < n; i++) {
    const f = new AvatarFace({ THREE, face, texture: textures[i % textures.length], deform, seed: i + 1 });
    f.object.position.set(((i % cols) - (cols - 1) / 2) * 0.25, (Math.floor(i / cols) - (rows - 1) / 2) * -0.25, 0);
    scene.add(f.object);
    avatars.push({ f, phase: i * 0.7 });
  }
  const setupMs = performance.now() - t0;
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
    renderer.render(scene, camera);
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
