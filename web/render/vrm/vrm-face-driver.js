/**
 * Drives a loaded VRM avatar (three-vrm) the way the built-in face is driven (issue 21, import):
 * every frame, what the built-in face would show (the 13 mouth values and the AUs:
 * web/render/face/avatar-face.js `update()`) becomes expression weights (web/vrm/vrm-drive.js),
 * gaze turns the lookAt, and `vrm.update` runs the expressions, lookAt and spring bones.
 * @module web/render/vrm/vrm-face-driver
 */
import { vrmExpressionWeights } from '../../vrm/vrm-drive.js';

/** One VRM avatar's driver. */
export class VrmFaceDriver {
  /**
   * @param {import('@pixiv/three-vrm').VRM} vrm
   * @param {{mouthJson: object, emotionSet: object}} o mouth.json and the wearer's emotion set
   *   (the same object every frame)
   */
  constructor(vrm, { mouthJson, emotionSet }) {
    this.vrm = vrm;
    this.options = { mouthJson, emotionSet };
    const manager = vrm.expressionManager;
    /** The expressions this avatar has, of those the driver sets. */
    this.names = new Set((manager?.expressions ?? []).map((e) => e.expressionName));
    /** @type {Record<string, number>} the weights set last frame (for tests: state()) */
    this.weights = {};
  }

  /**
   * @param {{aus?: Record<string, number>, mouth?: ArrayLike<number>}} shown
   * @param {{gaze?: {yawDeg: number, pitchDeg: number}, dtS?: number}} [o]
   */
  update(shown, { gaze, dtS = 1 / 60 } = {}) {
    const weights = vrmExpressionWeights(shown, this.options);
    const manager = this.vrm.expressionManager;
    for (const [name, w] of Object.entries(weights)) if (this.names.has(name)) manager.setValue(name, w);
    this.weights = weights;
    if (gaze && this.vrm.lookAt) {
      this.vrm.lookAt.target = null;
      this.vrm.lookAt.yaw = gaze.yawDeg;
      this.vrm.lookAt.pitch = gaze.pitchDeg;
    }
    this.vrm.update(dtS);
  }
}
