// The guided take (web/audio/guided-take.js) on a fake capture whose clock the test moves: the
// steps in order, the worklet told to open and close each vowel's capture at its window's times
// on the audio clock, a take that fails the check refused without asking the core to learn
// anything, one vowel redone on its own, the core's own refusal passed on; and the plain-words
// messages of the voice setup (web/ui/voice-setup.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CEPSTRUM_LEN, ENROL_VOWELS, MOUTH_LEN } from '../../../protocol/voice-constants.js';
import { takeSchedule } from '../../../protocol/voice-take.js';
import { seededRandom as mulberry32 } from '../../../protocol/seeded-random.js';
import { GuidedTake } from '../../../web/audio/guided-take.js';
import { beforeText, refusalMessage } from '../../../web/ui/voice-setup.js';

class FakeCapture extends EventTarget {
  constructor() {
    super();
    this.context = { currentTime: 0 };
    this.calls = [];
    this.finishes = 0;
    this.outcome = async () => ({ result: { model: 'speaker', label: 'speaker-v2' }, profile: new ArrayBuffer(8) });
  }
  enrollBegin(vowel, at) { this.calls.push(at === undefined ? [vowel] : [vowel, at]); }
  enrollFinish() { this.finishes++; return this.outcome(); }
}

const rand = mulberry32(5);
const centre = (k) => Array.from({ length: CEPSTRUM_LEN }, (_, j) => Math.cos(k * 2.1 + j) / (j + 1));
/** A held vowel k (a small wobble around its centre), or with `moving` a different vowel each frame. */
const frameAt = (t, k, i, moving) => ({
  captureTime: t, index: i, gate: 1, levelDb: -20, vowel: ENROL_VOWELS[k],
  mouth: new Float32Array(MOUTH_LEN), cepstrum: Float32Array.from(centre(moving ? i % 5 : k), (c) => c + 0.01 * (rand() - 0.5)),
});

/** Runs the take's clock from `from` to `to` (s), a frame every 16 ms (50 ms behind the clock). */
async function play(take, cap, from, to, { moving = [] } = {}) {
  take.stopTimer();
  let i = Math.round(from / 0.016);
  for (let t = from; t <= to; t += 0.016, i++) {
    cap.context.currentTime = t;
    const ft = t - 0.05;
    const p = take.schedule.prompts.find((x) => ft >= x.at - 0.1 && ft < x.at + 1.7);
    if (p) cap.dispatchEvent(new CustomEvent('frame', { detail: frameAt(ft, p.index, i, moving.includes(p.index)) }));
    else cap.dispatchEvent(new CustomEvent('frame', { detail: { ...frameAt(ft, 0, i), gate: 0 } }));
    take.tick();
    if (['learning', 'refused', 'done'].includes(take.state.phase)) break;
  }
  await new Promise((r) => setTimeout(r, 0));
}

test('a good take: countdown, the five prompts in order, captures planned on the audio clock, learnt', async () => {
  const cap = new FakeCapture();
  const take = new GuidedTake(cap);
  let done = null;
  take.addEventListener('done', (e) => { done = e.detail; });
  cap.context.currentTime = 2;
  take.start();
  const s = takeSchedule(2);
  assert.deepEqual(cap.calls, [[-1], ...s.prompts.flatMap((p) => [[p.index, p.window[0]], [-1, p.window[1]]])]);
  await play(take, cap, 2, s.end + 2);
  assert.equal(take.state.phase, 'done');
  assert.equal(cap.finishes, 1);
  assert.equal(done.result.label, 'speaker-v2');
  assert.deepEqual(take.history.filter((h) => !h.startsWith('pause')), ['countdown:3', 'countdown:2', 'countdown:1', 'prompt:a', 'prompt:i', 'prompt:u', 'prompt:e', 'prompt:o', 'checking', 'learning', 'done']);
  assert.deepEqual(take.history.filter((h) => h.startsWith('pause')), ['pause:i', 'pause:u', 'pause:e', 'pause:o']);
  assert.ok(take.windows.every((w) => w.frames.length > 60));
  assert.deepEqual(take.readings().map((r) => r.vowel), [...ENROL_VOWELS]);
});

test('an unsteady vowel is refused without learning; Redo records it alone; the core\'s refusal is passed on', async () => {
  const cap = new FakeCapture();
  const take = new GuidedTake(cap);
  take.start();
  await play(take, cap, 0, 20, { moving: [3] });
  assert.equal(take.state.phase, 'refused');
  assert.equal(cap.finishes, 0, 'nothing learnt');
  assert.deepEqual(take.state.refusal, { reason: 'check', code: 'TAKE_NOT_HELD', redo: [3] });
  assert.match(refusalMessage(take.state), /^Your \u201ce\u201d was not held steady \u2014 press Redo e\.$/);
  // Redo "e": a one-second countdown, then only its prompt; the others' frames are kept.
  const kept = take.windows[0].frames.length;
  cap.calls.length = 0;
  cap.context.currentTime = 30;
  take.redo(3);
  assert.deepEqual(cap.calls.map((c) => c[0]), [-1, 3, -1]);
  // The core finds "e" too close to "i" this time.
  cap.outcome = async () => { throw Object.assign(new Error('two enrolment vowels sound alike'), { errorName: 'ERR_ENROL_CONFUSED', detail: { expected: 3, got: 1 } }); };
  await play(take, cap, 30, 35);
  assert.equal(take.windows[0].frames.length, kept);
  assert.equal(cap.finishes, 1);
  assert.deepEqual(take.state.refusal, { reason: 'confused', code: 'ERR_ENROL_CONFUSED', redo: [3], like: 1 });
  assert.equal(refusalMessage(take.state), 'Your \u201ce\u201d sounded too much like your \u201ci\u201d. Press Redo e and say \u201ce\u201d as in \u201cmet\u201d.');
  // Cancel in the middle of a take: at once, and the worklet drops the captures still planned.
  cap.context.currentTime = 40;
  take.start();
  take.stopTimer();
  cap.context.currentTime = 43.5;
  take.tick();
  assert.equal(take.state.phase, 'prompt');
  take.cancel();
  assert.deepEqual(cap.calls.at(-1), [-1]);
  assert.equal(take.state.phase, 'cancelled');
  assert.equal(cap.finishes, 1);
});

test('messages in plain words: speech, silence, two short vowels; what the mouth showed before', () => {
  const vowels = (problems) => problems.map((problem, k) => ({ vowel: ENROL_VOWELS[k], voiced: 50, steadiness: 1, problem }));
  const st = (problems) => ({ refusal: { reason: 'check', code: 'TAKE_NOT_HELD', redo: problems.flatMap((p, k) => (p ? [k] : [])) }, check: { vowels: vowels(problems) } });
  const speech = refusalMessage(st(['unsteady', 'unsteady', 'unsteady', 'unsteady', 'quiet']));
  assert.match(speech, /^That did not sound like five held vowels: your \u201ca\u201d, \u201ci\u201d, \u201cu\u201d and \u201ce\u201d were not held steady, and we did not hear your \u201co\u201d long enough\./);
  assert.match(speech, /Record all five again/);
  assert.match(refusalMessage(st(['quiet', 'quiet', 'quiet', 'quiet', 'quiet'])), /^We did not hear you\./);
  assert.equal(refusalMessage(st([null, 'quiet', null, null, 'quiet'])), 'We did not hear your \u201ci\u201d and \u201co\u201d long enough \u2014 press Redo i and Redo o, and say it a little louder and hold it until the bar is full.');
  for (const m of [speech, refusalMessage(st([null, 'unsteady', null, null, null]))]) assert.doesNotMatch(m, /ERR_|TAKE_|frames|steadiness|cepstr/i);
  assert.equal(beforeText(ENROL_VOWELS.map((v) => ({ vowel: v === 'u' ? 'o' : v }))), 'Before this setup your avatar\u2019s mouth showed \u201co\u201d for your \u201cu\u201d; now it has learnt your five vowels.');
});
