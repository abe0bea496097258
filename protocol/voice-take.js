/**
 * The guided one-take voice setup (issue 18 §11): its timeline (a 3-2-1 countdown, then a timed
 * prompt for each of a i u e o) and the per-vowel check that refuses a take that is not five held
 * vowels, computed on the analysed frames the page already receives during the take (their LPC
 * cepstra and gate). Plain functions, no DOM: the room page (web/ui/voice-setup.js), the threshold
 * study (bench/voice/take-check.js), the Node tests and the e2e test's recording share them.
 * @module protocol/voice-take
 */
import { CEPSTRUM_LEN, ENROL_VOWELS } from './voice-constants.js';

/**
 * The take's timeline, seconds. Each vowel is prompted for `vowelS`, with `pauseS` before the
 * next; the frames of vowel k are those of its window, from `lagS` after its prompt (the time to
 * react) to `tailS` after the prompt ends (a vowel held a little past it).
 */
export const TAKE_TIMING = Object.freeze({ countdownS: 3, vowelS: 1.2, pauseS: 0.6, lagS: 0.3, tailS: 0.2 });

/**
 * Gate openness for a frame to count as voiced: the core's enrolment capture gate
 * (CAPTURE_GATE in wasm-dsp/voice/src/adapt.rs, which `voice_constant` does not export), so that
 * the check counts the frames the core learns from.
 */
export const ENROL_CAPTURE_GATE = 0.9;

/**
 * Thresholds of the per-vowel check (how they were chosen: bench/voice/take-check.js and
 * docs/voice.md, "The guided take").
 * - `minVoiced`: voiced frames a prompt's window needs (at the speaker model's 16 ms hop).
 * - `maxSteadiness`: the window's mean frame-to-frame cepstral distance over the mean distance
 *   between the five windows' mean cepstra must stay under this.
 */
export const TAKE_CHECK = Object.freeze({ minVoiced: 30, maxSteadiness: 0.5 });

/**
 * The timeline of a take whose countdown starts at `startS` (any clock in seconds; the page uses
 * its AudioContext's, the clock the frames' `captureTime` is on).
 * @param {number} startS
 * @param {typeof TAKE_TIMING} [timing]
 * @returns {{start:number, countdown:{n:number, at:number}[], prompts:{vowel:string, index:number,
 *   at:number, until:number, window:[number, number]}[], end:number}} `end`: the last window's end
 */
export function takeSchedule(startS, timing = TAKE_TIMING) {
  const { countdownS, vowelS, pauseS, lagS, tailS } = timing;
  const steps = Math.max(1, Math.round(countdownS));
  const countdown = Array.from({ length: steps }, (_, i) => ({ n: steps - i, at: startS + (i * countdownS) / steps }));
  const first = startS + countdownS;
  const prompts = ENROL_VOWELS.map((vowel, index) => {
    const at = first + index * (vowelS + pauseS);
    return { vowel, index, at, until: at + vowelS, window: [at + lagS, at + vowelS + tailS] };
  });
  return { start: startS, countdown, prompts, end: prompts[prompts.length - 1].window[1] };
}

/**
 * The timeline of one vowel prompted again (a redo) at `startS`: a short countdown of one second,
 * then the prompt.
 * @param {number} startS
 * @param {number} index 0..4
 * @param {typeof TAKE_TIMING} [timing]
 */
export function redoSchedule(startS, index, timing = TAKE_TIMING) {
  const { vowelS, lagS, tailS } = timing;
  const at = startS + 1;
  return { start: startS, countdown: [{ n: 1, at: startS }], prompts: [{ vowel: ENROL_VOWELS[index], index, at, until: at + vowelS, window: [at + lagS, at + vowelS + tailS] }], end: at + vowelS + tailS };
}

/**
 * @typedef {object} TakeFrame the part of a capture frame the check reads
 * @property {ArrayLike<number>} cepstrum CEPSTRUM_LEN LPC cepstrum coefficients
 * @property {number} gate 0..1
 * @property {number} [index] frame number (consecutive frames differ by 1)
 */

function distance(a, b) {
  let s = 0;
  for (let i = 0; i < CEPSTRUM_LEN; i++) s += (a[i] - b[i]) ** 2;
  return Math.sqrt(s);
}

/**
 * Statistics of one window: voiced frames, their mean cepstrum and the mean distance between
 * consecutive voiced frames (how fast the spectrum moves).
 * @param {TakeFrame[]} frames the window's frames in time order
 * @param {number} [gate=ENROL_CAPTURE_GATE]
 * @returns {{voiced:number, mean:Float64Array|null, jitter:number}}
 */
export function windowStats(frames, gate = ENROL_CAPTURE_GATE) {
  const mean = new Float64Array(CEPSTRUM_LEN);
  let voiced = 0;
  let steps = 0;
  let sum = 0;
  let prev = null;
  for (const f of frames) {
    const ok = f.gate >= gate;
    if (ok) {
      voiced++;
      for (let i = 0; i < CEPSTRUM_LEN; i++) mean[i] += f.cepstrum[i];
      if (prev && (f.index === undefined || prev.index === undefined || f.index === prev.index + 1)) {
        sum += distance(f.cepstrum, prev.cepstrum);
        steps++;
      }
    }
    prev = ok ? f : null;
  }
  if (voiced === 0) return { voiced, mean: null, jitter: NaN };
  for (let i = 0; i < CEPSTRUM_LEN; i++) mean[i] /= voiced;
  return { voiced, mean, jitter: steps > 0 ? sum / steps : NaN };
}

/**
 * The per-vowel check of a take.
 * @param {TakeFrame[][]} windows the frames of each prompt's window, a i u e o
 * @param {typeof TAKE_CHECK} [check]
 * @returns {{ok:boolean, spread:number, redo:number[], vowels:{vowel:string, voiced:number,
 *   jitter:number, steadiness:number, problem:null|'quiet'|'unsteady'}[]}} `spread`: the mean
 *   distance between the windows' mean cepstra (over the windows with enough voice); `redo`: the
 *   vowels (indices) that failed; `problem`: 'quiet' (too few voiced frames: not heard, or too
 *   short), 'unsteady' (the spectrum moved: not one held vowel)
 */
export function checkTake(windows, check = TAKE_CHECK) {
  const stats = windows.map((w) => windowStats(w));
  const heard = stats.filter((s) => s.voiced >= check.minVoiced);
  let spread = NaN;
  if (heard.length >= 2) {
    let sum = 0;
    let n = 0;
    for (let i = 0; i < heard.length; i++) for (let j = i + 1; j < heard.length; j++) { sum += distance(heard[i].mean, heard[j].mean); n++; }
    spread = sum / n;
  }
  const vowels = stats.map((s, k) => {
    const steadiness = s.voiced >= check.minVoiced && spread > 0 ? s.jitter / spread : NaN;
    let problem = null;
    if (s.voiced < check.minVoiced) problem = 'quiet';
    else if (!(steadiness <= check.maxSteadiness)) problem = 'unsteady';
    return { vowel: ENROL_VOWELS[k], voiced: s.voiced, jitter: s.jitter, steadiness, problem };
  });
  const redo = vowels.flatMap((v, k) => (v.problem ? [k] : []));
  return { ok: redo.length === 0 && windows.length === ENROL_VOWELS.length, spread, redo, vowels };
}
