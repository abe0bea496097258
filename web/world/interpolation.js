/**
 * Smooth remote motion: positions arrive at 10-20 Hz; each peer keeps a short buffer of timestamped
 * snapshots and is drawn `delayMs` in the past, interpolated between the two snapshots around that
 * time. Beyond the newest snapshot it holds still (no overshoot).
 */

/** Shortest signed angle from a to b, in (-PI, PI]. */
export function angleDelta(a, b) {
  let d = (b - a) % (2 * Math.PI);
  if (d > Math.PI) d -= 2 * Math.PI;
  if (d <= -Math.PI) d += 2 * Math.PI;
  return d;
}

/** Buffer of {tMs, position, heading} snapshots for one remote avatar. */
export class SnapshotBuffer {
  /**
   * @param {object} [opts]
   * @param {number} [opts.delayMs=100] render this far behind the newest data
   * @param {number} [opts.capacity=32]
   */
  constructor({ delayMs = 100, capacity = 32 } = {}) {
    this.delayMs = delayMs;
    this.capacity = capacity;
    /** @type {{tMs:number, position:number[], heading:number}[]} */
    this.items = [];
  }

  /**
   * @param {number} tMs local receive time
   * @param {number[]} position
   * @param {number} heading
   */
  push(tMs, position, heading) {
    const last = this.items[this.items.length - 1];
    // Heading is unwrapped so that interpolation never spins the long way round.
    const h = last ? last.heading + angleDelta(last.heading, heading) : heading;
    if (last && tMs <= last.tMs) tMs = last.tMs + 0.001;
    this.items.push({ tMs, position: position.slice(), heading: h });
    if (this.items.length > this.capacity) this.items.shift();
  }

  /** Resets to one snapshot (join, teleport). */
  reset(tMs, position, heading) {
    this.items = [];
    this.push(tMs, position, heading);
  }

  /**
   * @param {number} nowMs
   * @returns {{position:number[], heading:number}|null}
   */
  sample(nowMs) {
    const items = this.items;
    if (items.length === 0) return null;
    const t = nowMs - this.delayMs;
    if (t <= items[0].tMs) return { position: items[0].position.slice(), heading: items[0].heading };
    for (let i = items.length - 1; i > 0; i--) {
      const a = items[i - 1];
      const b = items[i];
      if (t >= a.tMs && t <= b.tMs) {
        const f = (t - a.tMs) / (b.tMs - a.tMs);
        return {
          position: [0, 1, 2].map((k) => a.position[k] + (b.position[k] - a.position[k]) * f),
          heading: a.heading + (b.heading - a.heading) * f,
        };
      }
    }
    const last = items[items.length - 1];
    return { position: last.position.slice(), heading: last.heading };
  }

  /** Newest received state. */
  latest() {
    const last = this.items[this.items.length - 1];
    return last ? { position: last.position.slice(), heading: last.heading } : null;
  }

  /** The newest snapshot's position itself (not a copy; read it, do not change it), or null. */
  latestPosition() {
    return this.items[this.items.length - 1]?.position ?? null;
  }
}
