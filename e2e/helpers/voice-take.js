/**
 * Fake-microphone recordings laid out on the guided voice setup's timeline (protocol/voice-take.js)
 * and a user who starts the take on cue. The fake microphone plays its WAV in a loop from when the
 * page opens it, so a test cannot choose where in the file a take begins; it can listen instead:
 * the loop's long silence before "a" is found in the frames the page shows (their capture time),
 * and Start is pressed `countdownS` before the next loop's "a", as a user who counts along would.
 * @module e2e/helpers/voice-take
 */
import { TAKE_TIMING } from '../../protocol/voice-take.js';

/** Silence before "a" in the loop, s (the cue: the only pause of over 2.5 s). */
export const LEAD_S = 4;
/** Silence after "o", s. */
export const TAIL_S = 2;
/** Each vowel lasts from its prompt to 0.1 s before the next prompt. */
export const HELD_S = TAKE_TIMING.vowelS + TAKE_TIMING.pauseS - 0.1;

/**
 * One loop: LEAD_S of silence, then vowel k from LEAD_S + k x (prompt spacing) for HELD_S, then
 * TAIL_S of silence. A vowel longer than HELD_S is cut (20 ms fades), a shorter one left as it is.
 * @param {Float32Array[]} vowels a i u e o
 * @param {number} rateHz
 * @returns {{samples: Float32Array, loopS: number, onsetS: number}}
 */
export function takeLoop(vowels, rateHz) {
  const spacing = TAKE_TIMING.vowelS + TAKE_TIMING.pauseS;
  const loopS = LEAD_S + (vowels.length - 1) * spacing + HELD_S + TAIL_S;
  const samples = new Float32Array(Math.round(loopS * rateHz));
  const fade = Math.round(0.02 * rateHz);
  vowels.forEach((v, k) => {
    const n = Math.min(v.length, Math.round(HELD_S * rateHz));
    const seg = v.slice(0, n);
    for (let i = 0; i < fade && i < n; i++) {
      const w = i / fade;
      seg[i] *= w;
      seg[n - 1 - i] *= w;
    }
    samples.set(seg, Math.round((LEAD_S + k * spacing) * rateHz));
  });
  return { samples, loopS, onsetS: LEAD_S };
}

/**
 * In the open voice setup: waits for the loop's "a" (a voiced frame after at least 2.5 s without
 * one), then cues the take (`voiceSetup.cue`) so that the next loop's "a" falls on the "a" prompt
 * and presses `selector` (Start, or Record all five again) at once. On a loaded machine the
 * page's timers and a test's round trips run late by seconds, so the press comes early and the
 * cue says where on the audio clock the countdown begins, as a user who waits for the beat would.
 * @param {import('playwright-core').Page} page
 * @param {{loopS: number, selector?: string, timeoutMs?: number, leadS?: number}} o leadS: the
 *   least time from the press to the countdown
 * @returns {Promise<{onset: number, cue: number, pressedAt: number}>} capture-clock times, s
 */
export function startTakeOnCue(page, { loopS, selector = '#voice-take-start', timeoutMs = 60000, leadS = 0.5 }) {
  return page.evaluate(async ({ loopS, selector, countdownS, timeoutMs, leadS }) => {
    const api = window.cyberspace.voiceSetup;
    const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
    const deadline = performance.now() + timeoutMs;
    let quietSince = null;
    let lastT = null;
    let onset = null;
    // Every frame the page got (the voice setup keeps the last seconds), not only the latest when
    // the timer fires: a lagging timer would find the onset late.
    while (onset === null) {
      if (performance.now() > deadline) throw new Error('no pause of 2.5 s followed by a voice in the fake microphone');
      await sleep(8);
      for (const l of api.frames()) {
        if (lastT !== null && l.captureTime <= lastT) continue;
        lastT = l.captureTime;
        if (l.gate < 0.5) quietSince ??= l.captureTime;
        else {
          if (quietSince !== null && l.captureTime - quietSince >= 2.5) { onset = l.captureTime; break; }
          quietSince = null;
        }
      }
    }
    const pressedAt = api.state().audioTime;
    let cue = onset - countdownS;
    while (cue < pressedAt + leadS) cue += loopS;
    api.cue(cue);
    document.querySelector(selector).click();
    return { onset, cue, pressedAt };
  }, { loopS, selector, countdownS: TAKE_TIMING.countdownS, timeoutMs, leadS });
}
