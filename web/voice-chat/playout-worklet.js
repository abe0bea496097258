/**
 * AudioWorkletProcessor 'voice-playout': one remote speaker's jitter buffer and playout, on the
 * audio thread. Decoded packets come straight from the media worker through the MessagePort posted
 * to it as `{port}`; each is observed on arrival by a PlayoutClock (transit spread -> adaptive
 * delay) and played at `capture time + offset` on this context's clock. Holes inside a talk-spurt
 * are concealed by repeating the last packet, fading out. The node's own port reports the offset
 * (the main thread draws the speaker's mouth with the same offset: lip sync by construction) and
 * the counters.
 * @module web/voice-chat/playout-worklet
 */
import { PlayoutClock } from './playout-clock.js';
import { SAMPLE_RATE_HZ } from '../../protocol/voice-constants.js';
import { PLAYOUT_PROCESSOR } from '../../protocol/thread-messages.js';

const CAPTURE_HZ = SAMPLE_RATE_HZ;
/** Longest hole concealed, in capture samples (60 ms). */
const CONCEAL_MAX = 960;
/** Packets older than this behind the play position are dropped (capture samples, 2 s). */
const KEEP_BEHIND = 32000;
const REPORT_INTERVAL_S = 0.1;

class PlayoutProcessor extends AudioWorkletProcessor {
  constructor(options) {
    super();
    const o = options.processorOptions ?? {};
    // Waits at most 120 ms beyond the fastest transit: a stall longer than that (seen on busy
    // machines) costs a dropout, concealed, instead of seconds of delay for everyone. Chosen on
    // recorded arrival traces replayed offline (docs/voice-chat.md), checked on fresh runs.
    this.clock = new PlayoutClock({ marginS: o.marginS ?? 0.01, window: o.window ?? 150, maxJitterS: o.maxJitterS ?? 0.12 });
    /** Decoded packets in capture order: {start, end, pcm} (capture samples at 16 kHz). */
    this.packets = [];
    this.lastEnd = -Infinity;
    this.lastPcm = null;
    this.inHole = false;
    this.position = -Infinity;
    this.stats = { received: 0, late: 0, concealed: 0 };
    this.lastReport = -Infinity;
    this.reportedOffset = NaN;
    this.port.onmessage = (ev) => {
      if (ev.data?.port) ev.data.port.onmessage = (e) => this.onPacket(e.data);
    };
  }

  /** @param {{captureSample:number, pcm:Float32Array, sampleRate:number}} p */
  onPacket({ captureSample, pcm, sampleRate: rate }) {
    this.stats.received++;
    // At 16 kHz (the decoder's rate) one sample is one capture sample; otherwise resample linearly.
    let samples = pcm;
    if (rate !== CAPTURE_HZ) {
      const n = Math.round((pcm.length * CAPTURE_HZ) / rate);
      samples = new Float32Array(n);
      for (let i = 0; i < n; i++) {
        const x = (i * rate) / CAPTURE_HZ;
        const k = Math.floor(x);
        const f = x - k;
        samples[i] = pcm[k] * (1 - f) + (pcm[Math.min(k + 1, pcm.length - 1)] ?? 0) * f;
      }
    }
    // The earliest this packet can sound is the next render quantum.
    const arrivalS = (currentFrame + 128) / sampleRate;
    this.clock.observe(captureSample / CAPTURE_HZ, arrivalS);
    const end = captureSample + samples.length;
    if (end <= this.position) {
      this.stats.late++;
      return;
    }
    const list = this.packets;
    let i = list.length;
    while (i > 0 && list[i - 1].start > captureSample) i--;
    if (i > 0 && list[i - 1].start === captureSample) return; // duplicate
    list.splice(i, 0, { start: captureSample, end, pcm: samples });
    if (this.clock.offsetS !== this.reportedOffset) this.report();
  }

  /** The capture-clock sample to play at context frame `frame` (fractional). */
  captureAt(frame) {
    return (frame / sampleRate - this.clock.offsetS) * CAPTURE_HZ;
  }

  /** Sample at capture position `c` (integer), or null where no packet covers it. */
  sampleAt(c) {
    const list = this.packets;
    while (list.length && list[0].end <= c) {
      const p = list.shift();
      this.lastEnd = p.end;
      this.lastPcm = p.pcm;
    }
    const p = list[0];
    if (p && p.start <= c) return p.pcm[c - p.start];
    return null;
  }

  process(_inputs, outputs) {
    const out = outputs[0]?.[0];
    if (!out) return true;
    if (!Number.isFinite(this.clock.offsetS)) {
      out.fill(0);
      return true;
    }
    const n = out.length;
    for (let i = 0; i < n; i++) {
      const c = Math.round(this.captureAt(currentFrame + i));
      let v = this.sampleAt(c);
      if (v === null) {
        const gap = c - this.lastEnd;
        if (this.lastPcm && gap >= 0 && gap < CONCEAL_MAX) {
          // Concealment: the previous packet again, fading out over the longest hole concealed.
          if (!this.inHole) this.stats.concealed++;
          this.inHole = true;
          v = this.lastPcm[gap % this.lastPcm.length] * 0.6 * (1 - gap / CONCEAL_MAX);
        } else v = 0;
      } else this.inHole = false;
      out[i] = v;
    }
    this.position = this.captureAt(currentFrame + n);
    while (this.packets.length && this.packets[0].end < this.position - KEEP_BEHIND) this.packets.shift();
    if (currentTime - this.lastReport >= REPORT_INTERVAL_S) this.report();
    return true;
  }

  report() {
    this.lastReport = currentTime;
    this.reportedOffset = this.clock.offsetS;
    this.port.postMessage({ offsetS: this.clock.offsetS, bufferDelayS: this.clock.bufferDelayS, ...this.clock.summary(), ...this.stats });
  }
}

registerProcessor(PLAYOUT_PROCESSOR, PlayoutProcessor);
