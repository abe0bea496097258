/**
 * Keeps the frame rate up on slow (software) WebGL by lowering the internal render resolution,
 * and raises it again when there is headroom. On a real GPU it stays at full resolution.
 */
export class ResolutionGovernor {
  /**
   * @param {object} [opts]
   * @param {number} [opts.targetFps=55] lower the resolution below this
   * @param {number} [opts.headroomFps=59] raise it above this
   * @param {number} [opts.minScale=0.4] never below this fraction of the full resolution
   * @param {number} [opts.windowMs=600] frame-rate measurement window
   */
  constructor({ targetFps = 55, headroomFps = 59, minScale = 0.4, windowMs = 600 } = {}) {
    this.targetFps = targetFps;
    this.headroomFps = headroomFps;
    this.minScale = minScale;
    this.windowMs = windowMs;
    this.scale = 1;
    this.frames = 0;
    this.windowStart = null;
    this.fps = 0;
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
    // Pixel-count changes under 2% are not worth a resize.
    if (Math.abs(this.scale - before) < 0.01) this.scale = before;
    return this.scale !== before;
  }
}
