/**
 * Test helpers for the voice core: signal generators and the shipped wasm/weights.
 * @module test/voice/helpers
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
export const WASM = path.join(ROOT, 'static/wasm/voice.wasm');
export const WEIGHTS = path.join(ROOT, 'static/models/voice/voices.vxw');
export const ENROLL_WAV = path.join(ROOT, 'test/voice/fixtures/enroll-ja-espeak.wav');

/** @returns {WebAssembly.Module} the built worklet module (run scripts/build-wasm.sh first) */
export function voiceModule() {
  return new WebAssembly.Module(readFileSync(WASM));
}

/** @returns {Uint8Array} the shipped weights */
export function weights() {
  return new Uint8Array(readFileSync(WEIGHTS));
}

/**
 * Seeded white noise.
 * @param {number} n samples
 * @param {number} amp peak amplitude
 * @param {number} [seed=1]
 */
export function noise(n, amp, seed = 1) {
  let s = seed >>> 0 || 1;
  const out = new Float32Array(n);
  for (let i = 0; i < n; i++) {
    s ^= s << 13; s >>>= 0; s ^= s >>> 17; s ^= s << 5; s >>>= 0;
    out[i] = amp * (s / 4294967296 * 2 - 1);
  }
  return out;
}
