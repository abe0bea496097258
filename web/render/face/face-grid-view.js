/**
 * The three.js side of the face-grid page (web/editor/face-grid.js): a full-window renderer and a
 * scene with N AvatarFaces in a grid, the painted styles taken in turn.
 * @module web/render/face/face-grid-view
 */
import * as THREE from 'three';
import { preferredDeform } from './face-avatar.js';
import { createFaceTexture } from './face-texture.js';
import { AvatarFace } from './avatar-face.js';

/**
 * Creates the renderer, the scene and the faces.
 * @param {object} o
 * @param {object} o.face loadStandardFace() result
 * @param {number} o.n how many faces
 * @param {string[]} o.styles face texture styles, one per face in turn
 * @param {number} o.width canvas width, CSS pixels (pixel ratio 1)
 * @param {number} o.height canvas height, CSS pixels
 * @param {boolean} [o.antialias=false] MSAA
 * @param {'cpu'|'gpu'|null} [o.deform] deformation path; default preferredDeform(renderer)
 * @returns {{canvas: HTMLCanvasElement, faces: AvatarFace[], deform: string, setupMs: number, render: () => void}}
 *   setupMs: time to create the N faces
 */
export function createFaceGridView({ face, n, styles, width, height, antialias = false, deform = null }) {
  const renderer = new THREE.WebGLRenderer({ antialias });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x87a8d0);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.4));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(-1, 2, 3);
  scene.add(sun);
  const cols = Math.ceil(Math.sqrt(n * (width / height)));
  const rows = Math.ceil(n / cols);
  const camera = new THREE.PerspectiveCamera(40, width / height, 0.05, 50);
  camera.position.set(0, 0, Math.max(rows * 0.25, cols * 0.25 / camera.aspect) / Math.tan((20 * Math.PI) / 180) + 0.1);
  const textures = styles.map((style) => createFaceTexture(THREE, face.model, { style }));
  const faces = [];
  const path = deform ?? preferredDeform(renderer);
  const t0 = performance.now();
  for (let i = 0; i < n; i++) {
    const f = new AvatarFace({ THREE, face, texture: textures[i % textures.length], deform: path, seed: i + 1 });
    f.object.position.set(((i % cols) - (cols - 1) / 2) * 0.25, (Math.floor(i / cols) - (rows - 1) / 2) * -0.25, 0);
    scene.add(f.object);
    faces.push(f);
  }
  const setupMs = performance.now() - t0;
  return { canvas: renderer.domElement, faces, deform: path, setupMs, render: () => renderer.render(scene, camera) };
}
