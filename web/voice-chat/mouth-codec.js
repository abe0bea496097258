/**
 * Compact mouth frames for the wire: each of the 13 values (mm) as one byte around its rest
 * value, 0.125 mm a step (±16 mm); the level in dBFS as one byte over -90..0 dB; the voice's
 * pitch as one byte in quarter semitones (MOUTH_PITCH of protocol/wire.js).
 */
import { VOWELS, MOUTH_PITCH } from '../../protocol/wire.js';

/** Millimetres per quantisation step. */
export const MOUTH_STEP_MM = 0.125;

/**
 * @param {ArrayLike<number>} mouth 13 values, mm
 * @param {ArrayLike<number>} rest 13 rest values, mm (static/models/mouth.json)
 * @returns {Uint8Array}
 */
export function quantiseMouth(mouth, rest) {
  const q = new Uint8Array(rest.length);
  for (let i = 0; i < rest.length; i++) {
    const v = Math.round((mouth[i] - rest[i]) / MOUTH_STEP_MM) + 128;
    q[i] = v < 0 ? 0 : v > 255 ? 255 : v;
  }
  return q;
}

/** @param {ArrayLike<number>} q @param {ArrayLike<number>} rest @returns {Float32Array} mm */
export function dequantiseMouth(q, rest) {
  const out = new Float32Array(rest.length);
  for (let i = 0; i < rest.length; i++) out[i] = rest[i] + (q[i] - 128) * MOUTH_STEP_MM;
  return out;
}

/** @param {number} db dBFS @returns {number} u8 */
export function quantiseLevel(db) {
  const v = Math.round(((db + 90) / 90) * 255);
  return v < 0 ? 0 : v > 255 ? 255 : v;
}

/** @param {number} q u8 @returns {number} dBFS */
export function dequantiseLevel(q) {
  return (q / 255) * 90 - 90;
}

/**
 * The pitch byte of a frame.
 * @param {number} f0Hz the frame's pitch, Hz (0 or less: unvoiced)
 * @param {boolean} [on=true] false: the sender does not share its prosody (MOUTH_PITCH.OFF)
 * @returns {number} u8
 */
export function quantisePitch(f0Hz, on = true) {
  if (!on) return MOUTH_PITCH.OFF;
  if (!(f0Hz > 0)) return MOUTH_PITCH.UNVOICED;
  const q = Math.round(MOUTH_PITCH.STEPS_PER_OCTAVE * Math.log2(f0Hz / MOUTH_PITCH.BASE_HZ)) + 2;
  return q < 2 ? 2 : q > 255 ? 255 : q;
}

/**
 * @param {number} q u8
 * @returns {{on: boolean, f0Hz: number}} on: the sender shares its prosody; f0Hz 0: unvoiced
 */
export function dequantisePitch(q) {
  if (q === MOUTH_PITCH.OFF) return { on: false, f0Hz: 0 };
  if (q === MOUTH_PITCH.UNVOICED) return { on: true, f0Hz: 0 };
  return { on: true, f0Hz: MOUTH_PITCH.BASE_HZ * 2 ** ((q - 2) / MOUTH_PITCH.STEPS_PER_OCTAVE) };
}

/** @param {string} vowel @returns {number} wire index */
export function vowelIndex(vowel) {
  const i = VOWELS.indexOf(vowel);
  return i < 0 ? VOWELS.length - 1 : i;
}

/**
 * Nearest key shape to a mouth vector (Euclidean, mm).
 * @param {ArrayLike<number>} mouth
 * @param {Record<string, number[]>} keyShapes
 * @returns {string}
 */
export function nearestVowel(mouth, keyShapes) {
  let best = 'closed';
  let bestD = Infinity;
  for (const [name, shape] of Object.entries(keyShapes)) {
    let d = 0;
    for (let i = 0; i < shape.length; i++) d += (mouth[i] - shape[i]) ** 2;
    if (d < bestD) { bestD = d; best = name; }
  }
  return best;
}
