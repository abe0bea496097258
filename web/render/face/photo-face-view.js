/**
 * An orbitable close-up of one face textured with a photo: the three.js side of the fitting tool's
 * live preview (web/fit/fit-preview.js), which rebuilds the face whenever the fit changes.
 * @module web/render/face/photo-face-view
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { createFaceAvatar, preferredDeform } from './face-avatar.js';
import { createFaceStage } from './face-preview.js';

/** Renderer, close-up stage and orbit controls; the face is (re)placed with showPhotoFace(). */
export class PhotoFaceView {
  /** @param {HTMLElement} host element the canvas goes into (its size, else 360 x 360) */
  constructor(host) {
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    const w = host.clientWidth || 360;
    const h = host.clientHeight || 360;
    renderer.setSize(w, h);
    host.appendChild(renderer.domElement);
    renderer.domElement.setAttribute('aria-label', '3D preview of the fitted face');
    const { scene, camera } = createFaceStage({ aspect: w / h });
    this.controls = new OrbitControls(camera, renderer.domElement);
    this.controls.target.set(0, -0.005, 0);
    this.controls.update();
    /** @type {import('./face-avatar.js').FaceAvatar|null} */
    this.avatar = null;
    this.texture = null;
    Object.assign(this, { renderer, scene, camera });
    /** The deformation path of this renderer (preferredDeform). */
    this.deform = preferredDeform(renderer);
  }

  /**
   * Replaces the face: a new avatar with the photo as its texture (the texture is kept while the
   * photo stays the same canvas). The personal model is normalised to the standard face's size, so
   * the same camera frames it.
   * @param {object} o
   * @param {HTMLCanvasElement} o.photo
   * @param {object} o.model face-model.json
   * @param {object} o.fields computeFaceFields() for these positions
   * @param {object} o.mouth mouth.json
   * @param {Float32Array} o.positions personal model positions
   * @param {Float32Array} o.uvs texture coordinates into the photo (v up)
   * @returns {import('./face-avatar.js').FaceAvatar}
   */
  showPhotoFace({ photo, model, fields, mouth, positions, uvs }) {
    if (!this.texture || this.texture.image !== photo) {
      this.texture?.dispose();
      this.texture = new THREE.CanvasTexture(photo);
      this.texture.colorSpace = THREE.SRGBColorSpace;
    }
    const avatar = createFaceAvatar({ model, fields, mouth, texture: this.texture, positions, uvs, shading: 'standard', deform: this.deform });
    if (this.avatar) { this.scene.remove(this.avatar.object); this.avatar.dispose(); }
    this.avatar = avatar;
    this.scene.add(avatar.object);
    return avatar;
  }

  /**
   * Renders every animation frame, after `onFrame` (where the caller sets the expression).
   * @param {() => void} onFrame
   */
  start(onFrame) {
    this.renderer.setAnimationLoop(() => {
      onFrame();
      this.renderer.render(this.scene, this.camera);
    });
  }
}
