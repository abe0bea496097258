/**
 * Token bucket: `ratePerSecond` tokens are added per second up to `burst`; each message takes one.
 */
export class TokenBucket {
  /**
   * @param {number} ratePerSecond sustained rate
   * @param {number} burst bucket size
   * @param {() => number} [now=performance.now] clock in ms (injectable for tests)
   */
  constructor(ratePerSecond, burst, now = () => performance.now()) {
    this.ratePerMs = ratePerSecond / 1000;
    this.burst = burst;
    this.tokens = burst;
    this.now = now;
    this.last = now();
  }

  /**
   * Takes `n` tokens.
   * @param {number} [n=1]
   * @returns {boolean} false when the bucket ran dry (the caller rejects the message)
   */
  take(n = 1) {
    const t = this.now();
    this.tokens = Math.min(this.burst, this.tokens + (t - this.last) * this.ratePerMs);
    this.last = t;
    if (this.tokens < n) return false;
    this.tokens -= n;
    return true;
  }
}
