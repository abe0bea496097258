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

  /** Adds the tokens earned since the last call. */
  refill() {
    const t = this.now();
    this.tokens = Math.min(this.burst, this.tokens + (t - this.last) * this.ratePerMs);
    this.last = t;
  }

  /**
   * Takes `n` tokens.
   * @param {number} [n=1]
   * @returns {boolean} false when the bucket ran dry (the caller rejects the message)
   */
  take(n = 1) {
    this.refill();
    if (this.tokens < n) return false;
    this.tokens -= n;
    return true;
  }

  /**
   * Milliseconds until `n` tokens are there (0 when they are now); takes nothing.
   * @param {number} [n=1]
   */
  waitMs(n = 1) {
    this.refill();
    if (this.tokens >= n) return 0;
    return this.ratePerMs > 0 ? Math.ceil((n - this.tokens) / this.ratePerMs) : Infinity;
  }

  /** Whether the bucket has refilled to `burst` (it then holds nothing worth remembering). */
  get full() {
    this.refill();
    return this.tokens >= this.burst;
  }
}

/**
 * One token bucket per key (a remote address, a room name), forgotten once it has refilled: an
 * entry lives as long as its key has used the budget recently, whatever else happens to the key
 * (issue 16 item 5: the per-address connection rate was forgotten as soon as the address had no
 * open socket, so connecting one at a time was never limited).
 */
export class BucketMap {
  /**
   * @param {number} ratePerSecond sustained rate per key
   * @param {number} burst bucket size per key
   * @param {object} [o]
   * @param {() => number} [o.now=performance.now] clock in ms (injectable for tests)
   * @param {number} [o.sweepIntervalMs=10000] refilled buckets are dropped at most this often
   */
  constructor(ratePerSecond, burst, { now = () => performance.now(), sweepIntervalMs = 10000 } = {}) {
    this.ratePerSecond = ratePerSecond;
    this.burst = burst;
    this.now = now;
    this.sweepIntervalMs = sweepIntervalMs;
    /** @type {Map<string, TokenBucket>} */
    this.buckets = new Map();
    this.lastSweep = now();
  }

  /** The key's bucket (a full one when the key is new). */
  bucket(key) {
    this.maybeSweep();
    let b = this.buckets.get(key);
    if (!b) {
      b = new TokenBucket(this.ratePerSecond, this.burst, this.now);
      this.buckets.set(key, b);
    }
    return b;
  }

  /**
   * Takes `n` tokens from the key's bucket.
   * @returns {boolean} false when it ran dry
   */
  take(key, n = 1) { return this.bucket(key).take(n); }

  /** Milliseconds until the key may take `n` tokens (0: now); takes nothing. */
  waitMs(key, n = 1) {
    const b = this.buckets.get(key);
    return b ? b.waitMs(n) : 0;
  }

  /** Drops the buckets that have refilled (a new one would be the same). */
  sweep() {
    for (const [key, b] of this.buckets) if (b.full) this.buckets.delete(key);
    this.lastSweep = this.now();
  }

  maybeSweep() {
    if (this.now() - this.lastSweep >= this.sweepIntervalMs) this.sweep();
  }

  /** Keys remembered now. */
  get size() { return this.buckets.size; }
}

/**
 * Counts things held per key (open sockets per address), forgetting keys that hold none.
 */
export class CountMap {
  constructor() {
    /** @type {Map<string, number>} */
    this.counts = new Map();
  }
  /** @returns {number} the key's count */
  get(key) { return this.counts.get(key) ?? 0; }
  /** @returns {number} the count after adding one */
  add(key) { const n = this.get(key) + 1; this.counts.set(key, n); return n; }
  /** Removes one (never below zero). */
  remove(key) {
    const n = this.get(key) - 1;
    if (n > 0) this.counts.set(key, n);
    else this.counts.delete(key);
  }
  /** Keys holding at least one. */
  get size() { return this.counts.size; }
}
