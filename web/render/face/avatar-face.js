/**
 * Everything one avatar's face needs per frame, behind one object: the deforming face mesh, the
 * emotion timeline (smooth onset and release), blinking, the speech/expression blend, mouth
 * sanitising and gaze. The room client owns one per avatar: it calls setEmotion() when the avatar's
 * emotion changes and update() every frame with the current mouth values.
 * @module web/render/face/avatar-face
 */
import { createFaceAvatar, preferredDeform } from './face-avatar.js';
import { createFaceTexture } from './face-texture.js';
import { placeFaceOnBalloon } from './balloon-face.js';
import { ExpressionTimeline, blendWithSpeech, mouthOpenness, sanitizeMouth, addAus, scaleAus, createBlinker, gazeAt, EYE_LIMIT_DEG } from './expression.js';

/** An eye rotation within EYE_LIMIT_DEG. @param {{yawDeg:number, pitchDeg:number}} g */
function clampGaze(g) {
  const c = (v, m) => Math.max(-m, Math.min(m, Number.isFinite(v) ? v : 0));
  return { yawDeg: c(g.yawDeg, EYE_LIMIT_DEG.yaw), pitchDeg: c(g.pitchDeg, EYE_LIMIT_DEG.pitch) };
}

/** One avatar's face. */
export class AvatarFace {
  /**
   * @param {object} o
   * @param {typeof import('three')} o.THREE the three.js namespace (for the default texture)
   * @param {{model: object, mouth: object, emotions: object, fields: object}} o.face from loadStandardFace()
   * @param {import('three').Texture} [o.texture] face texture; default painted `style`
   * @param {string} [o.style='neutral'] default texture style
   * @param {import('three').WebGLRenderer} [o.renderer] picks the deformation path (preferredDeform)
   * @param {'cpu'|'gpu'} [o.deform] explicit deformation path (overrides `renderer`)
   * @param {number} [o.seed=1] blink pattern (e.g. the user id)
   * @param {{radiusM: number, scale?: number[], front?: '-z'|'+z'}} [o.balloon] put the face on a balloon
   * @param {ArrayLike<number>} [o.positions] personal model positions (fields must match)
   * @param {ArrayLike<number>} [o.uvs] personal texture coordinates
   */
  constructor({ THREE, face, texture, style = 'neutral', renderer, deform, seed = 1, balloon, positions, uvs }) {
    this.face = face;
    /** The painted style shown, or null for a given texture (a photo). */
    this.style = texture ? null : style;
    this.ownTexture = texture ? null : createFaceTexture(THREE, face.model, { style });
    this.avatar = createFaceAvatar({
      model: face.model, fields: face.fields, mouth: face.mouth, texture: texture ?? this.ownTexture,
      positions, uvs, deform: deform ?? (renderer ? preferredDeform(renderer) : 'cpu'),
    });
    if (balloon) placeFaceOnBalloon(this.avatar.object, { standardHeightMm: face.model.rig.standardSize.heightMm, ...balloon });
    this.timeline = new ExpressionTimeline(face.emotions.timing);
    this.blink = createBlinker({ seed });
    this.emotion = 'neutral';
    this.shown = { aus: {}, mouth: face.mouth.keyShapes.closed.slice() };
  }

  /** The three.js object to add to the body. @returns {import('three').Object3D} */
  get object() {
    return this.avatar.object;
  }

  /**
   * Changes the emotion: the face rises into it (and out of the previous one) smoothly and holds it
   * until the next change; 'neutral' (or null) releases it.
   * @param {string|null} name an emotion of emotions.json, a custom one (give `aus`), or neutral
   * @param {number} nowS
   * @param {{aus?: Record<string, number>, intensity?: number}} [o] custom or redefined AU weights
   *   (e.g. from the wire), scaled by `intensity` (0..1, default 1)
   */
  setEmotion(name, nowS, { aus, intensity = 1 } = {}) {
    const key = name ?? 'neutral';
    const base = aus ?? this.face.emotions.emotions[key]?.aus;
    if (key === 'neutral' || !base) {
      this.timeline.release(nowS);
    } else {
      this.timeline.trigger(scaleAus(base, intensity), nowS, { apexS: Infinity });
    }
    // An emotion change comes with a blink (issue 19); the first emotion set is no change.
    if (key !== this.emotion && this.shownOnce) {
      this.blink.trigger(nowS);
      this.emotionAtS = nowS;
    }
    this.emotion = key;
  }

  /**
   * Draws the face for this frame.
   * @param {number} nowS
   * @param {object} [o]
   * @param {ArrayLike<number>} [o.mouth] 13 mouth values (mm) from the voice network or the wire
   * @param {{yawDeg:number, pitchDeg:number}} [o.gaze] eye rotation relative to the face
   *   (web/render/avatar-gaze.js), clamped to what eyes can do (gazeAt's limits)
   * @param {ArrayLike<number>} [o.viewerInHead] or a point to look at in the head's frame (x to the
   *   subject's left, y up, z out of the face); eyes look ahead when neither is given
   * @param {Record<string, number>|null} [o.addAus] AU weights added on top of the expression this
   *   frame (the voice's brow raise, web/world/voice-liveliness.js), clamped to 0..1
   * @returns {{aus: Record<string, number>, mouth: number[], blink: {weight:number, count:number, recentAtS:number[]}, emotionAtS:number|null}}
   *   what is shown (for state()); blink: the lids' blink weight now (0 open, 1 closed; AU45, drawn
   *   with AU43's field), the blinks begun so far and when the last few began (s, nowS's clock);
   *   emotionAtS: when the emotion last changed (null: not since the face was made)
   */
  update(nowS, { mouth, gaze, viewerInHead, addAus: extra = null } = {}) {
    this.shownOnce = true;
    const m = sanitizeMouth(mouth ?? this.face.mouth.keyShapes.closed, this.face.mouth);
    const blink = this.blink(nowS);
    const aus = addAus(blendWithSpeech(this.timeline.sample(nowS), mouthOpenness(m, this.face.mouth)), { AU43: blink }, extra ?? {});
    const eyes = gaze ? clampGaze(gaze) : viewerInHead ? gazeAt(viewerInHead) : { yawDeg: 0, pitchDeg: 0 };
    this.avatar.setExpression({ aus, mouth: m, gaze: eyes });
    this.shown = {
      ...this.avatar.getExpression(), eyes, emotionAtS: this.emotionAtS ?? null,
      blink: { weight: blink, count: this.blink.count(nowS), recentAtS: this.blink.recent(nowS) },
    };
    return this.shown;
  }

  /** Tints the face (e.g. the body's emotion colour at 0.6x). @param {number[]} rgb @param {number} amount */
  setTint(rgb, amount) {
    this.avatar.setTint(rgb, amount);
  }

  /** Frees GPU resources. */
  dispose() {
    this.avatar.dispose();
    this.ownTexture?.dispose();
  }
}
