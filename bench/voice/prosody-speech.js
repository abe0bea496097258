/**
 * Syllable trains with a known prosody, voiced by the evaluation formant synthesiser
 * (bench/voice/formant-synth.js): a lively one (a falling phrase line, every third syllable
 * stressed by a high pitch accent and a louder peak) and a monotone one (one pitch, every
 * syllable alike), with the same timing and the same RMS level. Used by the prosody unit tests,
 * bench/voice/prosody.bench.js and e2e/prosody.test.js; every pitch, syllable and stress is known.
 * @module bench/voice/prosody-speech
 */
import { mulberry32, vowel } from './formant-synth.js';

/** F1-F3 (Hz) of a e i o u, an adult male's (Peterson & Barney-like). */
export const SYLLABLE_FORMANTS = Object.freeze([[730, 1090, 2440], [530, 1840, 2480], [270, 2290, 3010], [570, 840, 2410], [300, 870, 2240]]);

/**
 * @typedef {object} Syllable
 * @property {number} start first sample
 * @property {number} end one past the last sample
 * @property {boolean} stressed
 * @property {(tS: number) => number} f0 the pitch (Hz) over the syllable's own time
 */

/**
 * A train of vowel syllables separated by silence.
 * @param {object} [o]
 * @param {'lively'|'monotone'} [o.style='lively']
 * @param {number} [o.rateHz=16000]
 * @param {number} [o.syllables=24]
 * @param {number} [o.syllableRateHz=4] syllables per second
 * @param {number} [o.vowelShare=0.65] share of each syllable's time that is voiced (the rest silence)
 * @param {number} [o.f0Hz=120] the speaker's pitch (the monotone one's only pitch)
 * @param {number} [o.accentSt=6] lively: the pitch accent's height above the phrase line, semitones
 * @param {number} [o.stressDb=5] lively: how much louder a stressed syllable is than the others
 * @param {number} [o.stressEvery=3] lively: every this many syllables, one is stressed
 * @param {number} [o.levelDbfs=-22] RMS of the whole train (silences included), dBFS
 * @param {number} [o.seed=1]
 * @returns {{samples: Float32Array, rateHz: number, syllables: Syllable[], seconds: number}}
 */
export function syllableTrain({
  style = 'lively', rateHz = 16000, syllables = 24, syllableRateHz = 4, vowelShare = 0.65, f0Hz = 120,
  accentSt = 6, stressDb = 5, stressEvery = 3, levelDbfs = -22, seed = 1,
} = {}) {
  const rand = mulberry32(seed);
  const periodS = 1 / syllableRateHz;
  const n = Math.round(syllables * periodS * rateHz);
  const out = new Float32Array(n);
  const list = [];
  const phrase = 8;
  for (let k = 0; k < syllables; k++) {
    const lively = style === 'lively';
    const stressed = lively && k % stressEvery === 1;
    const seconds = periodS * vowelShare;
    // Lively: the phrase line falls from +1.5 to -1.5 semitones over each group of eight.
    const line = lively ? f0Hz * 2 ** ((1.5 - (3 * (k % phrase)) / (phrase - 1)) / 12) : f0Hz;
    const wobble = lively ? 2 ** ((rand() - 0.5) / 12) : 1;
    // A stressed syllable carries a high tone (accentSt up, falling 1.5 semitones through it); the
    // others fall half a semitone; the jumps between them fall in the silent gaps, as between
    // syllables a consonant carries them.
    const f0 = stressed
      ? (t) => line * 2 ** ((accentSt - (1.5 * t) / seconds) / 12)
      : (t) => line * wobble * (lively ? 2 ** ((-0.5 * t) / seconds / 12) : 1);
    const amp = stressed ? 10 ** (stressDb / 20) : 1;
    const v = vowel({ rateHz, seconds, f0, formants: SYLLABLE_FORMANTS[k % SYLLABLE_FORMANTS.length], rand, amp });
    const start = Math.round(k * periodS * rateHz);
    out.set(v.subarray(0, Math.min(v.length, n - start)), start);
    list.push({ start, end: start + v.length, stressed, f0 });
  }
  let e = 0;
  for (const x of out) e += x * x;
  const g = 10 ** (levelDbfs / 20) / Math.sqrt(e / n);
  for (let i = 0; i < n; i++) out[i] *= g;
  return { samples: out, rateHz, syllables: list, seconds: n / rateHz };
}

/**
 * Concatenates signals at one rate with silence between them.
 * @param {Float32Array[]} parts
 * @param {number} gapSamples
 */
export function withSilence(parts, gapSamples) {
  const n = parts.reduce((a, p) => a + p.length + gapSamples, gapSamples);
  const out = new Float32Array(n);
  let at = gapSamples;
  for (const p of parts) { out.set(p, at); at += p.length + gapSamples; }
  return out;
}
