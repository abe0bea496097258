/**
 * The voice worklet's per-frame records, in Node: the wasm voice core and the pitch tracker fed
 * the same 128-sample render quanta as in web/audio/voice-worklet.js, each frame given the pitch of
 * the window around its centre. For the prosody bench and tests.
 * @module tools/lipsync/prosody-frames
 */
import { createCore } from './analysis.js';
import { PitchTracker } from '../../protocol/prosody.js';

/** Samples per render quantum of an AudioWorklet. */
const QUANTUM = 128;

/**
 * @param {Float32Array} samples
 * @param {number} rateHz
 * @param {{core?: import('../../protocol/voice-core.js').VoiceCore, model?: 'speaker'|'paper'}} [o]
 *   an existing core (reset first), else a new one of `model`
 * @returns {{t: number, levelDb: number, f0Hz: number, aperiodicity: number, gate: number, vowel: string, pitchUs: number}[]}
 *   pitchUs: microseconds the pitch estimate of that frame took
 */
export function prosodyFrames(samples, rateHz, { core, model = 'speaker' } = {}) {
  const c = core ?? createCore(rateHz, { model });
  if (core) c.reset();
  const pitch = new PitchTracker(rateHz);
  const out = [];
  try {
    for (let i = 0; i < samples.length; i += QUANTUM) {
      const x = samples.subarray(i, Math.min(samples.length, i + QUANTUM));
      pitch.push(x);
      c.push(x, (f) => {
        const t0 = performance.now();
        const p = pitch.at(f.t);
        const pitchUs = (performance.now() - t0) * 1000;
        out.push({ t: f.t, levelDb: f.levelDb, f0Hz: p.f0Hz, aperiodicity: p.aperiodicity, gate: f.gate, vowel: f.vowel, pitchUs });
      });
    }
  } finally {
    if (!core) c.destroy();
  }
  return out;
}
