/**
 * The lobby's live preview of the avatar's look: the standard face painted in the chosen style on
 * a balloon of the chosen colour, as the room draws it (web/render/face/balloon-stage.js).
 * @module web/render/face/look-preview
 */
import { loadStandardFace } from './face-fields.js';
import { BalloonStage } from './balloon-stage.js';
import { createFaceAvatar } from './face-avatar.js';
import { createFaceTexture } from './face-texture.js';

/**
 * @param {HTMLElement} host the element the preview's canvas goes into (its size)
 * @param {import('../../../protocol/look.js').Look} look
 * @returns {Promise<{set: (look: import('../../../protocol/look.js').Look) => void,
 *   shown: () => import('../../../protocol/look.js').Look,
 *   setMouth: (mouth: ArrayLike<number>|null) => void, mouth: () => number[]}>} setMouth: the 13
 *   mouth values (mm, mouth.json order) to draw, e.g. a microphone test's frames; null closes it
 */
export async function createLookPreview(host, look) {
  const face = await loadStandardFace();
  const stage = new BalloonStage(host);
  let texture = createFaceTexture(stage.THREE, face.model, { style: look.faceStyle });
  const avatar = createFaceAvatar({ model: face.model, fields: face.fields, mouth: face.mouth, texture, deform: stage.deform });
  stage.show(avatar);
  let shown = { ...look };
  function set(next) {
    stage.setBodyColour(next.balloonColor);
    if (next.faceStyle !== shown.faceStyle) {
      const old = texture;
      texture = createFaceTexture(stage.THREE, face.model, { style: next.faceStyle });
      avatar.setTexture(texture);
      old.dispose();
    }
    shown = { ...next };
  }
  const rest = face.mouth.parameters.map((p) => p.rest);
  /** @param {ArrayLike<number>|null} m */
  function setMouth(m) {
    avatar.setExpression({ mouth: m ?? rest });
  }
  set(look);
  stage.start(() => {});
  return { set, shown: () => ({ ...shown }), setMouth, mouth: () => avatar.getExpression().mouth };
}
