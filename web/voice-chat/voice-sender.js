import { CAPTURE_CLOCK_HZ } from '../../protocol/wire.js';
import { SAMPLE_RATE_HZ } from '../../protocol/voice-constants.js';

/** Opus settings (PLATFORM: 24 kbit/s speech is ~61 bytes per 20 ms packet). */
export const OPUS_CONFIG = Object.freeze({
  codec: 'opus',
  sampleRate: SAMPLE_RATE_HZ,
  numberOfChannels: 1,
  bitrate: 24000,
  // No encoder DTX: Chromium stamps output packets by counting them, so frames it suppresses would
  // shift every later timestamp. Silence is skipped here instead (SILENCE_DBFS, below).
  opus: { frameDuration: 20000, application: 'voip' },
});

/** Chunks quieter than this (dBFS) are not sent once the hangover has passed. */
export const SILENCE_DBFS = -55;
/** Keep sending this long after the voice falls silent, so word endings are not clipped. */
const HANGOVER_CHUNKS = 10;

/**
 * Encodes 20 ms microphone chunks as Opus (WebCodecs) and hands each packet, stamped with its
 * capture time on the capture AudioContext's clock, to `onPacket`. Silence past a short hangover
 * is not sent (our own DTX). Runs in the media worker (web/voice-chat/media-worker.js), fed by
 * the pcm-tap AudioWorklet through a MessagePort, so the main thread is never on the audio path.
 */
export class VoiceSender {
  /**
   * @param {object} opts
   * @param {(captureSample:number, opus:Uint8Array) => void} opts.onPacket
   * @param {number} [opts.bitrate=24000]
   */
  constructor({ onPacket, bitrate = OPUS_CONFIG.bitrate }) {
    this.onPacket = onPacket;
    this.config = { ...OPUS_CONFIG, bitrate };
    this.transmitting = true;
    this.stats = { packets: 0, bytes: 0, chunksIn: 0, silentSkipped: 0, encodeLatencyMs: null };
    this.encoder = null;
    /** Capture stamps of the chunks inside the encoder, oldest first: one packet per chunk. */
    this.inFlight = [];
    this.quietChunks = HANGOVER_CHUNKS;
  }

  /** Starts the encoder. Throws a clear error where WebCodecs Opus is missing. */
  async start() {
    if (typeof AudioEncoder === 'undefined') throw new Error('this browser has no WebCodecs AudioEncoder: voice cannot be sent');
    const support = await AudioEncoder.isConfigSupported(this.config);
    if (!support.supported) throw new Error('this browser cannot encode Opus with WebCodecs');
    this.encoder = new AudioEncoder({
      output: (chunk) => this.encoderOnOutput(chunk),
      error: (e) => console.error(`Opus encoder: ${e.message}`),
    });
    this.encoder.configure(this.config);
  }

  /** Mute and push-to-talk gate: nothing is encoded or sent while false. @param {boolean} on */
  setTransmitting(on) {
    this.transmitting = on;
  }

  /**
   * One chunk from the pcm-tap worklet.
   * @param {{startFrame:number, samples:Float32Array, sampleRate:number}} chunk
   */
  push({ startFrame, samples, sampleRate }) {
    if (!this.transmitting || this.encoder?.state !== 'configured') return;
    this.stats.chunksIn++;
    // The encoder is configured at 16 kHz; a context at another rate would need resampling first.
    if (sampleRate !== this.config.sampleRate) return;
    let sum = 0;
    for (let i = 0; i < samples.length; i++) sum += samples[i] * samples[i];
    const db = 10 * Math.log10(sum / samples.length + 1e-12);
    this.quietChunks = db < SILENCE_DBFS ? this.quietChunks + 1 : 0;
    this.inFlight.push({ captureSample: Math.round((startFrame / sampleRate) * CAPTURE_CLOCK_HZ), send: this.quietChunks <= HANGOVER_CHUNKS, inMs: performance.now() });
    const data = new AudioData({
      format: 'f32-planar',
      sampleRate,
      numberOfFrames: samples.length,
      numberOfChannels: 1,
      timestamp: Math.round((startFrame / sampleRate) * 1e6),
      data: samples,
    });
    this.encoder.encode(data);
    data.close();
  }

  encoderOnOutput(chunk) {
    const input = this.inFlight.shift();
    if (!input) return;
    // From the chunk reaching the worker to its packet, ms.
    this.stats.encodeLatencyMs = performance.now() - input.inMs;
    if (!input.send) {
      this.stats.silentSkipped++;
      return;
    }
    const opus = new Uint8Array(chunk.byteLength);
    chunk.copyTo(opus);
    this.stats.packets++;
    this.stats.bytes += opus.length;
    this.onPacket(input.captureSample, opus);
  }

  stop() {
    if (this.encoder && this.encoder.state !== 'closed') this.encoder.close();
  }
}
