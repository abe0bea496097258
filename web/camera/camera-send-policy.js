/**
 * When the camera's AU estimate goes on the wire (issue 19): as AU weights on the existing
 * EXPRESSION message, exactly like a custom emotion, paced to fit the relay's EXPRESSION limit
 * (protocol/wire.js DEFAULT_LIMITS.maxExpressionsPerSecond, 5 a second sustained): the camera takes
 * one a second less than the limit, so that an emotion key pressed while the camera runs always
 * has a token left. Receivers cross-fade to each new set of weights over the emotion onset
 * (0.35 s, static/models/emotions.json), which smooths the low rate. Plain logic, no DOM.
 * @module web/camera/camera-send-policy
 */
import { DEFAULT_LIMITS } from '../../protocol/wire.js';

/** EXPRESSION messages a second the camera sends at most. */
export const CAMERA_SENDS_PER_SECOND = Math.max(1, DEFAULT_LIMITS.maxExpressionsPerSecond - 1);

/** The wire id the camera's expression travels under (the custom-emotion id, as F8-F12 use). */
export const CAMERA_EMOTION_ID = 7;

/** The EXPRESSION label of the camera's expression (what others' people panels may show). */
export const CAMERA_LABEL = 'camera';

/**
 * Decides, frame by frame, whether to send the camera's estimate.
 */
export class CameraSendPolicy {
  /**
   * @param {object} [o]
   * @param {number} [o.perSecond=CAMERA_SENDS_PER_SECOND]
   * @param {number} [o.minChange=0.04] a new estimate goes out only when some AU moved by this much
   *   since the last one sent (the wire carries 1/255 steps; smaller changes are jitter)
   * @param {number} [o.keepAliveS=2] and at least this often while the camera runs
   */
  constructor({ perSecond = CAMERA_SENDS_PER_SECOND, minChange = 0.04, keepAliveS = 2 } = {}) {
    this.intervalS = 1 / perSecond;
    this.minChange = minChange;
    this.keepAliveS = keepAliveS;
    this.lastS = -Infinity;
    /** @type {Record<string, number>|null} */
    this.lastSent = null;
  }

  /**
   * @param {Record<string, number>} aus the estimate now (0..1)
   * @param {number} nowS
   * @param {{emotionHeld?: boolean}} [o] emotionHeld: an emotion key (or button) holds the face;
   *   the camera then sends nothing, and resends once it is released
   * @returns {Record<string, number>|null} the weights to send now (non-zero ones, 2 decimals), or null
   */
  decide(aus, nowS, { emotionHeld = false } = {}) {
    if (emotionHeld) {
      this.lastSent = null;
      return null;
    }
    if (nowS - this.lastS < this.intervalS - 1e-6) return null;
    const out = {};
    for (const [k, v] of Object.entries(aus)) {
      const r = Math.round(Math.min(1, Math.max(0, v)) * 100) / 100;
      if (r > 0) out[k] = r;
    }
    const prev = this.lastSent;
    const changed = !prev || [...new Set([...Object.keys(out), ...Object.keys(prev)])]
      .some((k) => Math.abs((out[k] ?? 0) - (prev[k] ?? 0)) >= this.minChange);
    if (!changed && nowS - this.lastS < this.keepAliveS) return null;
    // slots on a fixed grid while sending steadily (frames arriving at 30 Hz must not stretch
    // 0.25 s to 0.27 s), restarted after a pause so that no burst follows it
    this.lastS = nowS - this.lastS < 2 * this.intervalS ? this.lastS + this.intervalS : nowS;
    this.lastSent = out;
    return out;
  }

  /** Forget what was sent (the camera was switched off, or the connection came back). */
  reset() {
    this.lastS = -Infinity;
    this.lastSent = null;
  }
}
