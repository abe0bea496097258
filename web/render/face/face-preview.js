/**
 * A close-up stage for one face: camera, lights and a renderer helper, shared by the AU editor and
 * the contact-sheet page.
 * @module web/render/face/face-preview
 */
import * as THREE from 'three';

/**
 * Creates a scene with portrait lighting and a camera framing a face of the standard size.
 * @param {object} [o]
 * @param {number} [o.aspect=1]
 * @param {number|null} [o.background=0x20242c] clear colour, or null for transparent
 * @returns {{scene: THREE.Scene, camera: THREE.PerspectiveCamera}}
 */
export function createFaceStage({ aspect = 1, background = 0x20242c } = {}) {
  const scene = new THREE.Scene();
  if (background !== null) scene.background = new THREE.Color(background);
  scene.add(new THREE.HemisphereLight(0xfff4e8, 0x40382f, 1.3));
  const key = new THREE.DirectionalLight(0xffffff, 2.0);
  key.position.set(-0.3, 0.4, 1.0);
  scene.add(key);
  const fill = new THREE.DirectionalLight(0xdde8ff, 0.6);
  fill.position.set(0.6, 0.0, 0.5);
  scene.add(fill);
  // 24 deg vertical field of view at 0.47 m frames the 18 cm face with a margin
  const camera = new THREE.PerspectiveCamera(24, aspect, 0.05, 5);
  camera.position.set(0, -0.005, 0.47);
  camera.lookAt(0, -0.005, 0);
  return { scene, camera };
}
