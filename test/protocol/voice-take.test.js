// The guided take's timeline and per-vowel check (protocol/voice-take.js): the schedule's order
// and windows; the check on made-up frames (held, moving, silent); and on the core's own frames of
// held formant-synthesiser vowels (accepted) against the same speaker's vowels changing every
// 120 ms, as in running speech (refused). How the thresholds were chosen: bench/voice/take-check.js.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CEPSTRUM_LEN, ENROL_VOWELS } from '../../protocol/voice-constants.js';
import { ENROL_CAPTURE_GATE, TAKE_CHECK, TAKE_TIMING, checkTake, redoSchedule, takeSchedule, windowStats } from '../../protocol/voice-take.js';
import { createCore } from '../../tools/lipsync/analysis.js';
import { mulberry32, vowel } from '../../bench/voice/formant-synth.js';

test('the schedule: a 3-2-1 countdown, then a i u e o, each window inside its prompt and the pause after it', () => {
  const s = takeSchedule(10);
  assert.deepEqual(s.countdown.map((c) => [c.n, c.at]), [[3, 10], [2, 11], [1, 12]]);
  assert.deepEqual(s.prompts.map((p) => p.vowel), [...ENROL_VOWELS]);
  const spacing = TAKE_TIMING.vowelS + TAKE_TIMING.pauseS;
  s.prompts.forEach((p, k) => {
    assert.ok(Math.abs(p.at - (13 + k * spacing)) < 1e-9);
    assert.ok(Math.abs(p.until - p.at - TAKE_TIMING.vowelS) < 1e-9);
    assert.ok(p.window[0] > p.at && p.window[1] > p.until, 'the window starts after the prompt (reaction) and ends a little after it');
    if (k < 4) assert.ok(p.window[1] < s.prompts[k + 1].window[0], 'windows do not overlap');
  });
  assert.equal(s.end, s.prompts[4].window[1]);
  const r = redoSchedule(5, 3);
  assert.deepEqual(r.prompts.map((p) => [p.vowel, p.at]), [['e', 6]]);
  assert.deepEqual(r.countdown, [{ n: 1, at: 5 }]);
});

/** Frames of a made-up window: `n` frames around `centre` with a per-frame wobble. */
function frames(n, centre, wobble, rand, gate = 1) {
  return Array.from({ length: n }, (_, i) => ({ index: i, gate, cepstrum: Float32Array.from({ length: CEPSTRUM_LEN }, (_, j) => centre[j] + wobble * (rand() - 0.5)) }));
}

test('the check: held vowels pass; a moving spectrum is unsteady; a silent or short window is quiet', () => {
  const rand = mulberry32(3);
  const centres = ENROL_VOWELS.map((_, k) => Array.from({ length: CEPSTRUM_LEN }, (_, j) => Math.sin(k * 1.7 + j) / (j + 1)));
  const held = centres.map((c) => frames(60, c, 0.02, rand));
  const ok = checkTake(held);
  assert.equal(ok.ok, true, JSON.stringify(ok.vowels));
  assert.deepEqual(ok.redo, []);
  assert.ok(ok.vowels.every((v) => v.voiced === 60 && v.steadiness < 0.2));
  // The "e" window wanders between the five vowels: unsteady, and only it.
  const moving = held.slice();
  moving[3] = Array.from({ length: 60 }, (_, i) => frames(1, centres[i % 5], 0.02, rand)[0]).map((f, i) => ({ ...f, index: i }));
  const m = checkTake(moving);
  assert.equal(m.ok, false);
  assert.deepEqual(m.redo, [3]);
  assert.equal(m.vowels[3].problem, 'unsteady');
  // Unvoiced frames (gate under the capture gate) do not count; too few voiced frames is quiet.
  const quiet = held.slice();
  quiet[1] = frames(60, centres[1], 0.02, rand, ENROL_CAPTURE_GATE - 0.1);
  quiet[2] = frames(TAKE_CHECK.minVoiced - 1, centres[2], 0.02, rand);
  const q = checkTake(quiet);
  assert.deepEqual(q.redo, [1, 2]);
  assert.deepEqual(q.vowels.map((v) => v.problem), [null, 'quiet', 'quiet', null, null]);
  // Frame-to-frame steps only between consecutive frames: a gap in `index` is not a step.
  const gappy = [...frames(5, centres[0], 0, rand), ...frames(5, centres[1], 0, rand).map((f) => ({ ...f, index: f.index + 100 }))];
  assert.equal(windowStats(gappy).jitter, 0);
  // Nothing heard at all.
  assert.deepEqual(checkTake(ENROL_VOWELS.map(() => [])).vowels.map((v) => v.problem), ['quiet', 'quiet', 'quiet', 'quiet', 'quiet']);
});

/** Runs the core (speaker model, as the browser) on `x` and cuts the take's windows from its frames. */
function takeWindows(x, rate, start) {
  const core = createCore(rate);
  try {
    const f = core.push(x);
    return takeSchedule(start).prompts.map((p) => f.filter((fr) => fr.t >= p.window[0] && fr.t <= p.window[1]));
  } finally {
    core.destroy();
  }
}

test('on the core\'s frames: held synthesised vowels are accepted, the same vowels changing as in speech are refused', () => {
  const rate = 16000;
  const F = { a: [850, 1220, 2810], i: [310, 2790, 3310], u: [370, 950, 2670], e: [600, 2330, 2990], o: [590, 920, 2710] };
  const rand = mulberry32(11);
  const s = takeSchedule(0.5);
  const held = new Float32Array(Math.ceil((s.end + 0.5) * rate));
  s.prompts.forEach((p) => held.set(vowel({ rateHz: rate, seconds: 1.7, f0: 210, formants: F[p.vowel], rand }), Math.round(p.at * rate)));
  const good = checkTake(takeWindows(held, rate, 0.5));
  assert.equal(good.ok, true, JSON.stringify(good.vowels));
  // "Speech": a vowel every 120 ms in a fixed pseudo-random order, no pauses.
  const order = 'aeoiuoaeiuaoeuiaoeiu';
  const seg = Math.round(0.12 * rate);
  const speech = new Float32Array(held.length);
  for (let i = 0, k = 0; i + seg <= speech.length; i += seg, k++) speech.set(vowel({ rateHz: rate, seconds: 0.12, f0: 190 + 30 * rand(), formants: F[order[k % order.length]], rand }), i);
  const bad = checkTake(takeWindows(speech, rate, 0.5));
  assert.equal(bad.ok, false);
  assert.ok(bad.redo.length >= 3, JSON.stringify(bad.vowels));
});
