/**
 * Maps one speaker's capture clock onto this listener's playback clock, with an adaptive jitter
 * allowance: audio is scheduled at `captureS + offsetS`, and the speaker's mouth is drawn for the
 * capture time being heard now (`heardS - offsetS`). Both use the same offset, so the face shows
 * what you hear by construction — no empirical delay constant.
 */
export class PlayoutClock {
  /**
   * @param {object} [opts]
   * @param {number} [opts.window=150] observations kept (3 s of 20 ms packets)
   * @param {number} [opts.marginS=0.015] scheduling and decoding margin added to the jitter
   * @param {number} [opts.spurtGapS=0.12] a pause this long starts a talk-spurt, where the delay may shrink
   * @param {number} [opts.maxJitterS=0.2] never wait longer than this beyond the fastest transit:
   *   rarer, later packets are lost (and concealed) rather than delaying everyone's voice
   * @param {number} [opts.quantile=0.95] share of packets the delay should let arrive in time
   */
  constructor({ window = 150, marginS = 0.015, spurtGapS = 0.12, maxJitterS = 0.2, quantile = 0.95 } = {}) {
    this.window = window;
    this.quantile = quantile;
    this.maxJitterS = maxJitterS;
    this.marginS = marginS;
    this.spurtGapS = spurtGapS;
    this.transits = [];
    this.offsetS = NaN;
    this.lastCaptureS = -Infinity;
  }

  /**
   * Records that media whose first sample was captured at `captureS` (speaker clock) became
   * available, whole, at `arrivalS` (listener clock): the offset then lets it start on time.
   * @returns {number} the offset to schedule this media with
   */
  observe(captureS, arrivalS) {
    const transit = arrivalS - captureS;
    this.transits.push(transit);
    if (this.transits.length > this.window) this.transits.shift();
    const sorted = [...this.transits].sort((a, b) => a - b);
    const base = sorted[0];
    const p95 = sorted[Math.min(sorted.length - 1, Math.floor(sorted.length * this.quantile))];
    this.baseS = base;
    const target = Math.min(p95, base + this.maxJitterS) + this.marginS;
    const spurtStart = captureS - this.lastCaptureS > this.spurtGapS;
    this.lastCaptureS = Math.max(this.lastCaptureS, captureS);
    // Grow at once (a late packet would be lost); shrink only where a pause hides it.
    if (!(this.offsetS >= target) || (spurtStart && target < this.offsetS - 0.005)) this.offsetS = target;
    return this.offsetS;
  }

  /** Transit spread over the window, ms above the fastest: {p50Ms, p95Ms, maxMs}. */
  summary() {
    const d = this.transits.map((t) => (t - this.baseS) * 1000).sort((a, b) => a - b);
    const q = (f) => d[Math.min(d.length - 1, Math.floor(d.length * f))] ?? null;
    return { transitP50Ms: q(0.5), transitP95Ms: q(0.95), transitMaxMs: q(1) };
  }

  /** Jitter-buffer delay beyond the fastest transit seen, seconds. */
  get bufferDelayS() {
    return Number.isFinite(this.offsetS) ? this.offsetS - this.baseS : NaN;
  }
}
