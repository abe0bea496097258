/**
 * A close-up of a loaded VRM avatar with orbit controls: the three.js side of the VRM viewer page
 * (/fit/vrm.html). Expressions are set by name and held for a moment; the VRM is updated every
 * frame (expressions, lookAt, spring bones).
 * @module web/render/vrm/vrm-view
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

/** Renderer, lights, camera; the avatar is placed with show(). */
export class VrmView {
  /** @param {HTMLElement} host element the canvas goes into (its size, else 480 x 480) */
  constructor(host) {
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderer.setSize(host.clientWidth || 480, host.clientHeight || 480);
    host.appendChild(renderer.domElement);
    renderer.domElement.setAttribute('aria-label', '3D view of the VRM avatar');
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x9cc7ee);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, 2, 3);
    scene.add(sun);
    const camera = new THREE.PerspectiveCamera(30, renderer.domElement.width / renderer.domElement.height, 0.05, 50);
    this.controls = new OrbitControls(camera, renderer.domElement);
    Object.assign(this, { renderer, scene, camera, vrm: null, root: null, hold: null, drive: null, clock: new THREE.Clock() });
  }

  /**
   * Shows an avatar, framing its head (the humanoid head bone, else the whole scene).
   * @param {{vrm: object|null, scene: THREE.Object3D}} loaded vrm-load.js loadVrm()
   */
  show({ vrm, scene }) {
    if (this.root) this.scene.remove(this.root);
    this.root = scene;
    this.vrm = vrm;
    this.scene.add(scene);
    scene.updateMatrixWorld(true);
    const box = new THREE.Box3();
    const head = vrm?.humanoid?.getRawBoneNode('head');
    // the head's meshes (the balloon or head, the face) bound what to frame
    const target = head ?? scene;
    box.setFromObject(target);
    if (box.isEmpty()) box.setFromObject(scene);
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const d = (Math.max(size.y, size.x) * 0.6) / Math.tan((15 * Math.PI) / 180);
    this.camera.position.set(centre.x, centre.y, centre.z + d);
    this.camera.near = d / 50;
    this.camera.far = d * 10;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(centre);
    this.controls.update();
  }

  /**
   * Shows an expression at full weight for `seconds` (or until another is set).
   * @param {string|null} name
   * @param {number} [seconds=1.5]
   */
  play(name, seconds = 1.5) {
    this.hold = name ? { name, until: performance.now() / 1000 + seconds } : null;
  }

  /**
   * Hands the avatar to a per-frame driver (e.g. a VrmFaceDriver fed as the room feeds the built-in
   * face), or with null back to play().
   * @param {((dtS: number) => void)|null} drive called every frame instead of the expression hold
   */
  setDrive(drive) {
    this.drive = drive;
  }

  /** Starts rendering every animation frame. */
  start() {
    this.renderer.setAnimationLoop(() => {
      const dt = Math.min(0.1, this.clock.getDelta());
      const m = this.vrm?.expressionManager;
      if (this.drive && this.vrm) {
        this.drive(dt); // sets the expressions and runs vrm.update
      } else {
        if (m) {
          for (const e of m.expressions) m.setValue(e.expressionName, 0);
          if (this.hold && performance.now() / 1000 < this.hold.until) m.setValue(this.hold.name, 1);
        }
        this.vrm?.update(dt);
      }
      this.renderer.render(this.scene, this.camera);
    });
  }
}
