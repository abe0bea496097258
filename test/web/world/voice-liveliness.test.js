// The voice's prosody on the balloon (web/world/voice-liveliness.js, issue 19): a lively voice
// sways and hops the balloon more than a monotone one of the same level and raises the brows on
// its stressed syllables; silence gives nothing, and the motion dies away after the voice stops.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { VoiceLiveliness, LIVELINESS_MOTION, STILL } from '../../../web/world/voice-liveliness.js';
import { PitchTracker } from '../../../protocol/prosody.js';
import { syllableTrain, withSilence } from '../../../bench/voice/prosody-speech.js';

/** Frames every 16 ms (level of the 32 ms window, pitch at its centre), as the worklet gives them. */
function framesOf(samples, rateHz) {
  const p = new PitchTracker(rateHz);
  const win = Math.round(0.032 * rateHz);
  const out = [];
  let pushed = 0;
  for (let t = 0.016; t + 0.016 <= samples.length / rateHz; t += 0.016) {
    const until = Math.min(samples.length, Math.round((t + 0.048) * rateHz));
    p.push(samples.subarray(pushed, until));
    pushed = until;
    const a = Math.round((t - 0.016) * rateHz);
    let e = 0;
    for (let i = a; i < a + win; i++) e += samples[i] * samples[i];
    out.push({ t, levelDb: 10 * Math.log10(e / win + 1e-12), f0Hz: p.at(t).f0Hz });
  }
  return out;
}

/** Plays frames into a VoiceLiveliness, sampling it at 60 Hz, and sums up what was shown. */
function play(frames, endS) {
  const v = new VoiceLiveliness();
  let k = 0;
  const shown = [];
  for (let t = 0; t <= endS; t += 1 / 60) {
    while (k < frames.length && frames[k].t <= t) v.push(frames[k++]);
    shown.push({ t, ...v.sample(t) });
  }
  const max = (key, from = 0, to = Infinity) => Math.max(0, ...shown.filter((s) => s.t >= from && s.t < to).map((s) => Math.abs(s[key])));
  let raises = 0;
  for (let i = 1; i < shown.length; i++) if (shown[i].brow > 0 && shown[i - 1].brow === 0) raises++;
  return { v, shown, max, raises };
}

const rate = 16000;
const lead = 16000; // 1 s of silence before, 3 s after
const signal = (style) => withSilence([syllableTrain({ style, syllables: 24 }).samples], lead);
const seconds = (x) => x.length / rate;

test('lively speech sways and hops the balloon more than monotone speech of the same level, and raises the brows', () => {
  const lively = signal('lively');
  const mono = signal('monotone');
  const a = play(framesOf(lively, rate), seconds(lively));
  const b = play(framesOf(mono, rate), seconds(mono));
  const speech = [2, 7]; // s: inside the 6 s train, after its first second
  const sway = [a.max('swayDeg', ...speech), b.max('swayDeg', ...speech)];
  const lift = [a.max('liftM', ...speech), b.max('liftM', ...speech)];
  const roll = [a.max('rollRad', ...speech), b.max('rollRad', ...speech)];
  assert.ok(sway[0] > 2.5 * sway[1], `sway amplitude ${sway[0].toFixed(2)} vs ${sway[1].toFixed(2)} deg`);
  assert.ok(sway[0] <= LIVELINESS_MOTION.swayRollDeg + 1e-9);
  assert.ok(roll[0] > roll[1], 'the balloon itself rolls more');
  assert.ok(lift[0] > 2 * lift[1], `hop ${lift[0].toFixed(3)} vs ${lift[1].toFixed(3)} m`);
  assert.ok(lift[1] > 0, 'monotone speech still hops a little on its syllables');
  assert.ok(a.max('brow') > 0.3 && a.max('brow') <= LIVELINESS_MOTION.brow, `brow ${a.max('brow')}`);
  assert.ok(a.raises >= 5, `${a.raises} brow raises on 8 stressed syllables`);
  assert.equal(b.max('brow'), 0, 'no brow raise for monotone speech');
  assert.equal(b.raises, 0);
  assert.equal(b.v.tracker.summary().stresses, 0);
});

test('silence gives no motion at all, and the motion dies away within 1.5 s of the voice stopping', () => {
  const quiet = play(framesOf(new Float32Array(rate * 4), rate), 4);
  for (const key of ['swayDeg', 'liftM', 'brow', 'pitchRad', 'rollRad', 'liveliness']) assert.equal(quiet.max(key), 0, key);
  const lively = signal('lively');
  const a = play(framesOf(lively, rate), seconds(lively));
  const end = 1 + 6; // the train ends 7 s in
  const after = [end + PROSODY_QUIET_S, seconds(lively)];
  for (const key of ['swayDeg', 'liftM', 'brow', 'liveliness']) assert.equal(a.max(key, ...after), 0, `${key} after the voice stopped`);
  // nothing came at all (a muted speaker): the same, from the clock alone
  const v = new VoiceLiveliness();
  for (const f of framesOf(lively, rate).filter((f) => f.t < 4)) v.push(f);
  for (let t = 4; t < 6; t += 1 / 60) v.sample(t);
  assert.deepEqual(v.sample(6), { ...STILL });
});

const PROSODY_QUIET_S = 1.5;
