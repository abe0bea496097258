// Prosody features (protocol/prosody.js, issue 19) on synthetic voices whose pitch, syllables and
// stresses are known: the formant synthesiser of the evaluation (bench/voice/formant-synth.js) and
// its syllable trains (bench/voice/prosody-speech.js). No wasm here: the level of each frame is
// the RMS of its 32 ms window, as the core's is, and frames come every 16 ms with the pitch of
// the window around their centre, 48 ms after it (the speaker model's look-ahead), as in the
// worklet.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { PitchTracker, ProsodyTracker, PROSODY, pitchAt, semitones, yinPitch } from '../../protocol/prosody.js';
import { mulberry32, vowel } from '../../bench/voice/formant-synth.js';
import { syllableTrain, withSilence } from '../../bench/voice/prosody-speech.js';
import { dequantiseLevel, dequantisePitch, quantiseLevel, quantisePitch } from '../../web/voice-chat/mouth-codec.js';

const cents = (a, b) => 1200 * Math.log2(a / b);

/** Per-frame records as the worklet makes them (level from a 32 ms window, pitch at the centre). */
export function framesOf(samples, rateHz, { hopS = 0.016, windowS = 0.032, lookAheadS = 0.048 } = {}) {
  const p = new PitchTracker(rateHz);
  const win = Math.round(windowS * rateHz);
  const out = [];
  let pushed = 0;
  for (let t = windowS / 2; t + windowS / 2 <= samples.length / rateHz; t += hopS) {
    const until = Math.min(samples.length, Math.round((t + lookAheadS) * rateHz));
    if (until > pushed) { p.push(samples.subarray(pushed, until)); pushed = until; }
    const a = Math.round((t - windowS / 2) * rateHz);
    let e = 0;
    for (let i = a; i < a + win; i++) e += samples[i] * samples[i];
    out.push({ t, levelDb: 10 * Math.log10(e / win + 1e-12), f0Hz: p.at(t).f0Hz });
  }
  return out;
}

/** Trains (or sample arrays) joined with `gap` samples of silence before, between and after. */
const ws = (parts, gap) => withSilence(parts.map((p) => p.samples ?? p), gap);

function track(frames) {
  const tr = new ProsodyTracker();
  const nuclei = [];
  for (const f of frames) {
    tr.push(f);
    nuclei.push(...tr.takeNuclei());
  }
  return { tr, nuclei, summary: tr.summary() };
}

test('YIN finds the pitch of sustained vowels, 70-480 Hz, at 16, 44.1 and 48 kHz, within 40 cents', () => {
  for (const rateHz of [16000, 44100, 48000]) {
    for (const f0 of [70, 95, 120, 150, 190, 240, 300, 380, 480]) {
      for (const [k, formants] of [[730, 1090, 2440], [270, 2290, 3010], [300, 870, 2240]].entries()) {
        const x = vowel({ rateHz, seconds: 0.4, f0, formants, rand: mulberry32(f0 * 7 + k) });
        for (const t of [0.12, 0.2, 0.28]) {
          const r = pitchAt(x, rateHz, t);
          // the synthesiser's own 1 % vibrato and jitter are up to 20 cents
          assert.ok(r.f0Hz > 0 && Math.abs(cents(r.f0Hz, f0)) < 40, `${rateHz} Hz, F0 ${f0}, vowel ${k}, t ${t}: got ${r.f0Hz.toFixed(1)} Hz`);
          assert.ok(r.aperiodicity < 0.15, `aperiodicity ${r.aperiodicity}`);
        }
      }
    }
  }
});

test('YIN follows a glide (100 to 220 Hz in 0.6 s) and gives no pitch for silence or noise', () => {
  const rateHz = 16000;
  const f = (t) => 100 * (220 / 100) ** (t / 0.6);
  const x = vowel({ rateHz, seconds: 0.6, f0: f, formants: [530, 1840, 2480], rand: mulberry32(3) });
  for (const t of [0.1, 0.2, 0.3, 0.4, 0.5]) {
    const r = pitchAt(x, rateHz, t);
    assert.ok(Math.abs(cents(r.f0Hz, f(t))) < 40, `t ${t}: ${r.f0Hz.toFixed(1)} Hz, expected ${f(t).toFixed(1)}`);
  }
  assert.equal(pitchAt(new Float32Array(8000), rateHz, 0.25).f0Hz, 0, 'silence');
  const rand = mulberry32(9);
  const noise = Float32Array.from({ length: 8000 }, () => 0.1 * (rand() - 0.5));
  let voiced = 0;
  for (let t = 0.05; t < 0.45; t += 0.016) if (pitchAt(noise, rateHz, t).f0Hz > 0) voiced++;
  assert.ok(voiced <= 2, `white noise gave a pitch in ${voiced} of 25 windows`);
  // the scratch-free form agrees with the tracker
  const p = new PitchTracker(rateHz);
  p.push(x);
  assert.ok(p.tauMin >= 2 && p.tauMax >= Math.ceil(p.fs / PROSODY.f0MaxHz));
  const buf = new Float32Array(p.span);
  const r = yinPitch(buf, p.w, p.tauMin, p.tauMax, p.fs);
  assert.equal(r.f0Hz, 0, 'zeros');
});

test('a window whose samples are too old, or before the start, has no pitch', () => {
  const x = vowel({ rateHz: 16000, seconds: 1.2, f0: 150, formants: [730, 1090, 2440], rand: mulberry32(1) });
  const p = new PitchTracker(16000);
  p.push(x);
  assert.equal(p.at(0.2).f0Hz, 0, 'more than half a second ago');
  assert.ok(Math.abs(cents(p.at(1.0).f0Hz, 150)) < 30);
  assert.ok(p.at(5).f0Hz > 0, 'a time not yet come: the newest window');
  p.reset();
  assert.equal(p.at(0).f0Hz, 0);
});

test('speaking rate: syllable trains at 3, 4, 5 and 6 syllables a second are measured within 0.5', () => {
  for (const rate of [3, 4, 5, 6]) {
    for (const style of ['lively', 'monotone']) {
      const u = syllableTrain({ style, syllables: Math.round(rate * 6), syllableRateHz: rate, seed: rate });
      const x = ws([u], 8000);
      const { summary, nuclei } = track(framesOf(x, u.rateHz));
      assert.equal(nuclei.length, u.syllables.length, `${rate}/s ${style}: one nucleus per syllable`);
      // every nucleus lies in its own syllable
      nuclei.forEach((n, i) => {
        const s = u.syllables[i];
        const at = (n.peakT - 0.5) * u.rateHz;
        assert.ok(at >= s.start - 400 && at <= s.end + 400, `${rate}/s ${style}: nucleus ${i} at ${n.peakT.toFixed(3)} s`);
      });
      // the last 4 s are all speech (the silence after it is under speechHangS per frame)
      assert.ok(Math.abs(summary.rateHz - rate) <= 0.5, `${rate}/s ${style}: measured ${summary.rateHz.toFixed(2)}/s`);
    }
  }
});

test('pitch and its range: a lively train spans semitones, a monotone one almost none; the median is the speaker\'s', () => {
  for (const f0Hz of [110, 210]) {
    const lively = track(framesOf(ws([syllableTrain({ style: 'lively', f0Hz })], 8000), 16000)).summary;
    const mono = track(framesOf(ws([syllableTrain({ style: 'monotone', f0Hz })], 8000), 16000)).summary;
    assert.ok(lively.rangeSt >= 5, `lively range ${lively.rangeSt.toFixed(2)} st`);
    assert.ok(mono.rangeSt <= 1, `monotone range ${mono.rangeSt.toFixed(2)} st`);
    assert.ok(Math.abs(cents(mono.medianF0Hz, f0Hz)) < 30, `monotone median ${mono.medianF0Hz.toFixed(1)} Hz`);
    assert.ok(Math.abs(cents(lively.medianF0Hz, f0Hz)) < 150, `lively median ${lively.medianF0Hz.toFixed(1)} Hz`);
    assert.ok(Math.abs(lively.levelDb - mono.levelDb) < 4, 'the same level');
    assert.ok(lively.liveliness > 0.7 && mono.liveliness < 0.3, `liveliness ${lively.liveliness.toFixed(2)} vs ${mono.liveliness.toFixed(2)}`);
  }
});

test('stressed syllables: the lively train\'s accents are found, its other syllables and the monotone train give none', () => {
  const u = syllableTrain({ style: 'lively', syllables: 30 });
  const { nuclei } = track(framesOf(ws([u], 8000), 16000));
  assert.equal(nuclei.length, u.syllables.length);
  let hits = 0;
  let stressedSyllables = 0;
  nuclei.forEach((n, i) => {
    // the first two syllables have no context yet (no median level of earlier nuclei)
    if (i < 2) return;
    if (u.syllables[i].stressed) { stressedSyllables++; if (n.stressed) hits++; } else assert.equal(n.stressed, false, `syllable ${i} is not stressed`);
  });
  assert.ok(hits >= stressedSyllables - 1, `${hits} of ${stressedSyllables} stressed syllables found`);
  const mono = track(framesOf(ws([syllableTrain({ style: 'monotone', syllables: 30 })], 8000), 16000));
  assert.equal(mono.summary.stresses, 0);
  // Loud but level in pitch is not a stress: the monotone train with every third syllable 6 dB up.
  const loud = syllableTrain({ style: 'lively', accentSt: 0, syllables: 30 });
  assert.equal(track(framesOf(ws([loud], 8000), 16000)).summary.stresses, 0, 'loudness alone');
});

test('silence gives nothing; liveliness fades within hold + release of the last voiced frame', () => {
  const quiet = track(framesOf(new Float32Array(16000 * 3), 16000)).summary;
  assert.deepEqual([quiet.nuclei, quiet.stresses, quiet.liveliness, quiet.rangeSt, quiet.rateHz], [0, 0, 0, 0, 0]);
  const u = syllableTrain({ style: 'lively' });
  const frames = framesOf(ws([u], 16000 * 3), 16000);
  const tr = new ProsodyTracker();
  let lastVoiced = 0;
  for (const f of frames) { tr.push(f); if (f.f0Hz > 0) lastVoiced = f.t; }
  assert.equal(tr.summary().liveliness, 0, 'after 3 s of silence');
  assert.ok(tr.summary(lastVoiced + 0.1).liveliness > 0.5);
  assert.equal(tr.summary(lastVoiced + PROSODY.holdS + PROSODY.releaseS + 0.01).liveliness, 0);
});

test('what a receiver sees (quantised level and pitch, quiet frames missing) gives the same syllables and stresses', () => {
  const u = syllableTrain({ style: 'lively', syllables: 30 });
  const frames = framesOf(ws([u], 8000), 16000);
  const here = track(frames);
  // The media worker sends a quiet frame at most every 500 ms (web/voice-chat/media-worker.js).
  let lastSent = -Infinity;
  const sent = frames.filter((f) => {
    if (f.levelDb <= -60 && f.t - lastSent < 0.5) return false;
    lastSent = f.t;
    return true;
  });
  const wire = sent.map((f) => ({
    t: f.t, levelDb: dequantiseLevel(quantiseLevel(f.levelDb)), f0Hz: dequantisePitch(quantisePitch(f.f0Hz)).f0Hz,
  }));
  const there = track(wire);
  assert.equal(there.summary.nuclei, here.summary.nuclei);
  assert.equal(there.summary.stresses, here.summary.stresses);
  assert.ok(Math.abs(there.summary.rangeSt - here.summary.rangeSt) < 0.3, `range ${there.summary.rangeSt} there, ${here.summary.rangeSt} here`);
  assert.ok(Math.abs(semitones(there.summary.medianF0Hz) - semitones(here.summary.medianF0Hz)) < 0.2);
  assert.ok(Math.abs(there.summary.rateHz - here.summary.rateHz) < 0.1, `rate ${there.summary.rateHz} there, ${here.summary.rateHz} here: the same speaking time`);
});

test('frames out of order are dropped; an octave error is left out of the pitch statistics', () => {
  const tr = new ProsodyTracker();
  for (let i = 0; i < 60; i++) tr.push({ t: i * 0.016, levelDb: -20, f0Hz: i === 30 ? 240 : 120 });
  tr.push({ t: 0.1, levelDb: -20, f0Hz: 500 });
  const s = tr.summary();
  assert.ok(Math.abs(cents(s.medianF0Hz, 120)) < 1);
  assert.ok(s.rangeSt < 0.01, `range ${s.rangeSt}: the 240 Hz frame was left out`);
});
