/**
 * Keeps the frame rate up on slow (software) WebGL by lowering the internal render resolution,
 * and raises it again when there is headroom. On a real GPU it stays at full resolution.
 * How far it may go down depends on how many avatars are in view: with a few (a conversation)
 * the picture stays sharp, at least `fewAvatarsMinScale` of the page's resolution (issue 20);
 * only a crowd may lower it further, to `minScale`.
 */
export class ResolutionGovernor {
  /**
   * @param {object} [opts]
   * @param {number} [opts.targetFps=55] lower the resolution below this
   * @param {number} [opts.headroomFps=59] raise it above this
   * @param {number} [opts.minScale=0.5] never below this fraction of the full resolution (width
   *   and height each)
   * @param {number} [opts.fewAvatarsMinScale=0.75] …nor below this one with `fewAvatars` or
   *   fewer avatars in view
   * @param {number} [opts.fewAvatars=4]
   * @param {number} [opts.windowMs=600] frame-rate measurement window
   */
  constructor({ targetFps = 55, headroomFps = 59, minScale = 0.5, fewAvatarsMinScale = 0.75, fewAvatars = 4, windowMs = 600 } = {}) {
    this.targetFps = targetFps;
    this.headroomFps = headroomFps;
    this.crowdMinScale = minScale;
    this.fewAvatarsMinScale = Math.max(minScale, fewAvatarsMinScale);
    this.fewAvatars = fewAvatars;
    this.windowMs = windowMs;
    this.avatarsInView = 0;
    this.scale = 1;
    this.frames = 0;
    this.windowStart = null;
    this.fps = 0;
  }

  /** The least scale allowed now (for the avatars in view). */
  get minScale() {
    return this.avatarsInView <= this.fewAvatars ? this.fewAvatarsMinScale : this.crowdMinScale;
  }

  /** True while the resolution is below the page's (the HUD says so). */
  get lowered() {
    return this.scale < 1;
  }

  /**
   * Tells how many avatars (other than your own) are in view; the scale is raised at once to the
   * floor this allows.
   * @param {number} n
   * @returns {boolean} true when `scale` changed and the renderer must be resized
   */
  setAvatarsInView(n) {
    this.avatarsInView = n;
    if (this.scale >= this.minScale) return false;
    this.scale = this.minScale;
    return true;
  }

  /**
   * Counts one frame.
   * @param {number} nowMs
   * @returns {boolean} true when `scale` changed and the renderer must be resized
   */
  frame(nowMs) {
    if (this.windowStart === null) this.windowStart = nowMs;
    this.frames++;
    const elapsed = nowMs - this.windowStart;
    if (elapsed < this.windowMs) return false;
    this.fps = (this.frames * 1000) / elapsed;
    this.frames = 0;
    this.windowStart = nowMs;
    const before = this.scale;
    if (this.fps < this.targetFps) this.scale = Math.max(this.minScale, this.scale * Math.sqrt(this.fps / this.targetFps));
    else if (this.fps > this.headroomFps) this.scale = Math.min(1, this.scale * 1.05);
    // Pixel-count changes under 2% are not worth a resize (but the floor is always reached).
    if (Math.abs(this.scale - before) < 0.01 && this.scale !== this.minScale) this.scale = before;
    return this.scale !== before;
  }
}
