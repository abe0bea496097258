/**
 * Live 3D preview of the fitted, texture-mapped face (web/render/face/ avatar), with the six
 * emotions and five vowels to play so unnatural spots show up. Rebuilt when the fit changes
 * (fields recomputed for the personal positions in wasm, ~1-15 ms).
 * @module web/fit/fit-preview
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { loadStandardFace, computeFaceFields } from '../render/face/face-fields.js';
import { loadFaceWasm } from '../render/face/face-wasm.js';
import { createFaceAvatar, preferredDeform } from '../render/face/face-avatar.js';
import { createFaceStage } from '../render/face/face-preview.js';
import { ExpressionTimeline, mouthFromKeyShapes } from '../render/face/expression.js';
import { buildProfileFace, personalModel } from './profile-face.js';
import { ENROL_VOWELS } from '../../protocol/voice-constants.js';

/** Vowels the preview can play (mouth.json key shapes). */
export const PREVIEW_VOWELS = ENROL_VOWELS;

/** The 3D preview beside the editor. */
export class FitPreview {
  /** @param {HTMLElement} host element the canvas goes into */
  constructor(host) {
    this.host = host;
    this.avatar = null;
    this.texture = null;
    this.mouth = null;
    this.vowel = null;
    this.buildMs = 0;
  }

  /** Loads the standard face, the wasm and starts rendering. */
  async init() {
    this.face = await loadStandardFace();
    this.wasm = await loadFaceWasm();
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    const w = this.host.clientWidth || 360;
    const h = this.host.clientHeight || 360;
    renderer.setSize(w, h);
    this.host.appendChild(renderer.domElement);
    renderer.domElement.setAttribute('aria-label', '3D preview of the fitted face');
    const { scene, camera } = createFaceStage({ aspect: w / h });
    this.controls = new OrbitControls(camera, renderer.domElement);
    this.controls.target.set(0, -0.005, 0);
    this.controls.update();
    Object.assign(this, { renderer, scene, camera, deform: preferredDeform(renderer) });
    this.timeline = new ExpressionTimeline(this.face.emotions.timing);
    renderer.setAnimationLoop(() => this.frame());
  }

  frame() {
    const now = performance.now() / 1000;
    if (this.avatar) {
      let mouth = this.face.mouth.keyShapes.closed;
      if (this.vowel && now < this.vowel.untilS) mouth = mouthFromKeyShapes({ [this.vowel.name]: 1 }, this.face.mouth);
      this.avatar.setExpression({ aus: this.timeline.sample(now), mouth });
    }
    this.renderer.render(this.scene, this.camera);
  }

  /**
   * Shows a fit: builds the personal model and a new avatar with the photo as its texture.
   * @param {HTMLCanvasElement} photo
   * @param {number[][]} points 468 fitted points in photo pixels
   */
  show(photo, points) {
    if (!this.face) return;
    const t0 = performance.now();
    const { model, au, mouth } = this.face;
    const fitted = buildProfileFace({ model, points, texture: { width: photo.width, height: photo.height } });
    const { positions, uvs } = personalModel(model, fitted);
    const fields = computeFaceFields({ wasm: this.wasm, model, au, positions });
    if (!this.texture || this.texture.image !== photo) {
      this.texture?.dispose();
      this.texture = new THREE.CanvasTexture(photo);
      this.texture.colorSpace = THREE.SRGBColorSpace;
    }
    const avatar = createFaceAvatar({ model, fields, mouth, texture: this.texture, positions, uvs, shading: 'standard', deform: this.deform });
    // the personal model is normalised to the standard face's size: the same camera frames it
    if (this.avatar) { this.scene.remove(this.avatar.object); this.avatar.dispose(); }
    this.avatar = avatar;
    this.scene.add(avatar.object);
    this.buildMs = performance.now() - t0;
  }

  /** @param {string} name emotion name in emotions.json */
  playEmotion(name) {
    const e = this.face?.emotions.emotions[name];
    if (e) this.timeline.trigger(e.aus, performance.now() / 1000);
  }

  /** @param {string} vowel one of PREVIEW_VOWELS */
  playVowel(vowel) {
    this.vowel = { name: vowel, untilS: performance.now() / 1000 + 1.2 };
  }

  /** Emotion names in function-key order. */
  emotionNames() {
    return Object.keys(this.face?.emotions.emotions ?? {});
  }
}
