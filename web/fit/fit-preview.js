/**
 * Live 3D preview of the fitted, texture-mapped face (web/render/face/ avatar), with the six
 * emotions and five vowels to play so unnatural spots show up. Rebuilt when the fit changes
 * (fields recomputed for the personal positions in wasm, ~1-15 ms). The three.js view is
 * web/render/face/photo-face-view.js.
 * @module web/fit/fit-preview
 */
import { loadStandardFace, computeFaceFields } from '../render/face/face-fields.js';
import { loadFaceWasm } from '../render/face/face-wasm.js';
import { PhotoFaceView } from '../render/face/photo-face-view.js';
import { ExpressionTimeline, mouthFromKeyShapes } from '../render/face/expression.js';
import { buildProfileFace, personalModel } from './profile-face.js';
import { paintNeutralLips } from '../render/face/photo-lips.js';
import { ENROL_VOWELS } from '../../protocol/voice-constants.js';

/** Vowels the preview can play (mouth.json key shapes). */
export const PREVIEW_VOWELS = ENROL_VOWELS;

/** The 3D preview beside the editor. */
export class FitPreview {
  /** @param {HTMLElement} host element the canvas goes into */
  constructor(host) {
    this.host = host;
    this.avatar = null;
    this.mouth = null;
    this.vowel = null;
    this.buildMs = 0;
  }

  /** Loads the standard face, the wasm and starts rendering. */
  async init() {
    this.face = await loadStandardFace();
    this.wasm = await loadFaceWasm();
    this.view = new PhotoFaceView(this.host);
    this.timeline = new ExpressionTimeline(this.face.emotions.timing);
    this.view.start(() => this.frame());
  }

  /** Sets this frame's expression (the view renders it). */
  frame() {
    const now = performance.now() / 1000;
    if (this.avatar) {
      let mouth = this.face.mouth.keyShapes.closed;
      if (this.vowel && now < this.vowel.untilS) mouth = mouthFromKeyShapes({ [this.vowel.name]: 1 }, this.face.mouth);
      this.avatar.setExpression({ aus: this.timeline.sample(now), mouth });
    }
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
    const { positions, uvs, photoMouth } = personalModel(model, fitted);
    const fields = computeFaceFields({ wasm: this.wasm, model, au, positions });
    // An open or smiling mouth in the photo is drawn over with closed lips (web/render/face/photo-lips.js).
    const shown = photoMouth.open || photoMouth.smiling ? paintNeutralLips(photo, points) : photo;
    this.lipsPainted = shown !== photo;
    this.avatar = this.view.showPhotoFace({ photo: shown, model, fields, mouth, positions, uvs });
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
