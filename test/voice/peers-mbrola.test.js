// The pure parts of the peers' MBROLA bench (bench/voice/peers-mbrola.js): enrolment segmentation,
// wLipSync calibration windows and profile, output mapping, scoring. No browser, no MBROLA.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import {
  DEV_LAGS_MS, PEER_SYSTEMS, WLIPSYNC_PROFILE, WL_CLOSED_LEVEL, WL_NAMES, calibrationTimes, lagSweep, peerFrames, scorePeerFrames, scoreRun, segmentEnrolment, summarise, truncateItem, wlipsyncProfile, wlipsyncVowel,
} from '../../bench/voice/peers-mbrola.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');

/** 0.5 s silence, then five 0.8 s tones with 0.5 s pauses, at 8 kHz; a quiet click in one pause. */
function enrolment() {
  const r = 8000;
  const x = new Float32Array(Math.round(7 * r));
  for (let v = 0; v < 5; v++) {
    const a = Math.round((0.5 + 1.3 * v) * r);
    for (let i = 0; i < 0.8 * r; i++) x[a + i] = 0.3 * Math.sin((2 * Math.PI * (200 + 50 * v) * i) / r);
  }
  for (let i = 0; i < 40; i++) x[Math.round(1.5 * r) + i] = 0.0001; // -80 dBFS: not voiced
  // A 20 ms dip to silence inside the third tone: bridged, not a split.
  x.fill(0, Math.round(3.2 * r), Math.round(3.22 * r));
  return { x, r };
}

test('segmentEnrolment: five voiced runs in order, pauses clear of them', () => {
  const { x, r } = enrolment();
  const { vowels, pauses } = segmentEnrolment(x, r);
  assert.equal(vowels.length, 5);
  vowels.forEach((v, i) => {
    assert.ok(Math.abs(v.start - (0.5 + 1.3 * i)) <= 0.011, `start ${i}: ${v.start}`);
    assert.ok(Math.abs(v.end - (1.3 + 1.3 * i)) <= 0.011, `end ${i}: ${v.end}`);
  });
  assert.equal(pauses.length, 6);
  for (const p of pauses) for (const v of vowels) assert.ok(p.end <= v.start - 0.049 || p.start >= v.end + 0.049);
  assert.throws(() => segmentEnrolment(x.subarray(0, Math.round(3.5 * r)), r), /expected 5 voiced runs/);
});

test('segmentEnrolment: short bursts are not vowels but keep the pauses away from them', () => {
  const { x, r } = enrolment();
  for (let i = 0; i < 0.1 * r; i++) x[Math.round(6.7 * r) + i] = 0.3 * Math.sin(i); // 100 ms burst after the last vowel
  const { vowels, pauses } = segmentEnrolment(x, r);
  assert.equal(vowels.length, 5);
  assert.ok(vowels[4].end < 6.6);
  assert.ok(pauses.every((p) => p.end <= 6.65 || p.start >= 6.85), JSON.stringify(pauses));
});

test('calibrationTimes: every vowel window inside the middle 60 % of its run, silence windows in pauses', () => {
  const seg = { vowels: [0, 1, 2, 3, 4].map((i) => ({ start: 1 + i, end: 1.8 + i })), pauses: [{ start: 0, end: 0.95 }, { start: 1.85, end: 1.95 }] };
  const w = WLIPSYNC_PROFILE.sampleCount / WLIPSYNC_PROFILE.targetSampleRate;
  const t = calibrationTimes(seg);
  assert.deepEqual(Object.keys(t), WL_NAMES);
  for (const [i, name] of WL_NAMES.slice(0, 5).entries()) {
    assert.equal(t[name].length, WLIPSYNC_PROFILE.mfccDataCount);
    for (const end of t[name]) {
      assert.ok(end - w >= 1 + i + 0.16 - 1e-9 && end <= 1.64 + i + 1e-9, `${name} ${end}`);
    }
    assert.ok(t[name][t[name].length - 1] - t[name][0] > 0.3, 'spread over the interval');
  }
  assert.equal(t['-'].length, WLIPSYNC_PROFILE.mfccDataCount);
  for (const end of t['-']) assert.ok(seg.pauses.some((p) => end - w >= p.start - 1e-9 && end <= p.end + 1e-9), `- ${end}`);
  // A vowel too short for the middle: the whole run; pauses too short for a window: none.
  const short = calibrationTimes({ vowels: [{ start: 0, end: 0.07 }, ...seg.vowels.slice(1)], pauses: [{ start: 0, end: 0.05 }] });
  assert.ok(short.A.every((e) => e >= w && e <= 0.07));
  assert.deepEqual(short['-'], []);
});

const mfcc = (k) => Array.from({ length: 12 }, (_, i) => k * 10 + i);

test('wlipsyncProfile: the shipped-sample settings, each template twice (12 entries), checked inputs', () => {
  const m = Object.fromEntries(WL_NAMES.map((n, k) => [n, Array.from({ length: 12 }, () => mfcc(k))]));
  const p = wlipsyncProfile(m);
  assert.equal(p.compareMethod, 2);
  assert.equal(p.mfccDataCount, 12);
  assert.equal(p.useStandardization, false);
  assert.deepEqual(p.mfccs.map((e) => e.name), [...WL_NAMES, ...WL_NAMES]);
  assert.deepEqual(p.mfccs[6].mfccCalibrationDataList, p.mfccs[0].mfccCalibrationDataList);
  assert.deepEqual(p.mfccs[2].mfccCalibrationDataList[0].array, mfcc(2));
  assert.throws(() => wlipsyncProfile({ ...m, A: m.A.slice(0, 5) }), /A has 5 frames/);
  assert.throws(() => wlipsyncProfile({ ...m, I: m.I.map(() => [...mfcc(1).slice(0, 11), NaN]) }), /bad MFCC/);
  // No silence frames: five templates, still listed twice.
  assert.equal(wlipsyncProfile({ ...m, '-': [] }).mfccs.length, 10);
});

test('wlipsyncVowel: heaviest phoneme to our vowel, silence or a low shown level closed', () => {
  assert.equal(wlipsyncVowel({ wlName: 'A', wlLevel: 0.9 }), 'a');
  assert.equal(wlipsyncVowel({ wlName: 'O', wlLevel: WL_CLOSED_LEVEL }), 'o');
  assert.equal(wlipsyncVowel({ wlName: 'O', wlLevel: WL_CLOSED_LEVEL - 0.01 }), 'closed');
  assert.equal(wlipsyncVowel({ wlName: '-', wlLevel: 1 }), 'closed');
  assert.equal(wlipsyncVowel({ wlName: null, wlLevel: 0 }), 'closed');
  assert.equal(wlipsyncVowel({ wlName: 'S', wlLevel: 1 }), 'other');
});

// At 1000 Hz one sample is one ms (as in mbrola.test.js).
const PHONES = [
  { start: 0, end: 300, phone: '_', cls: 'sil' },
  { start: 300, end: 400, phone: 'a', cls: 'a' },
  { start: 400, end: 450, phone: 'm', cls: 'lab' },
  { start: 450, end: 700, phone: 'i:', cls: 'i' },
  { start: 700, end: 760, phone: 'p', cls: 'lab' },
  { start: 760, end: 1000, phone: '_', cls: 'sil' },
];
const IT = { phones: PHONES, rateHz: 1000 };

test('scorePeerFrames: the MBROLA frame rules, bilabials closed by any closed sample inside', () => {
  const frames = [
    { t: 0.1, vowel: 'closed' }, // silence, right
    { t: 0.2, vowel: 'a' }, // silence, wrong
    { t: 0.31, vowel: 'a' }, // 10 ms into a: not scored
    { t: 0.35, vowel: 'a' }, // a, right
    { t: 0.42, vowel: 'closed' }, // inside m: closes it
    { t: 0.5, vowel: 'e' }, // i, wrong
    { t: 0.6, vowel: 'viseme_kk' }, // i, counted as other
    { t: 0.72, vowel: 'i' }, // inside p, not closed
    { t: 0.9, vowel: 'closed' }, // silence, right
  ];
  const s = scorePeerFrames(frames, IT);
  assert.deepEqual([s.ok, s.n, s.closedOk, s.closedN, s.labOk, s.labN], [1, 3, 2, 3, 1, 2]);
  assert.equal(s.conf.i.e, 1);
  assert.equal(s.conf.i.other, 1);
  assert.equal(s.conf.a.a, 1);
});

test('our scoring is the same rule, with the lips nearly closed (inner lips <= 1.5 mm) closing a bilabial', async () => {
  const { scoreFrames, NEAR_CLOSED_MM } = await import('../../bench/voice/eval-mbrola.js');
  const { loadMouthIndex } = await import('../../tools/lipsync/analysis.js');
  const ix = loadMouthIndex();
  const mouth = (gapMm) => { const m = new Array(13).fill(0); m[ix.upper_inner_y] = gapMm / 2; m[ix.lower_inner_y] = -gapMm / 2; return m; };
  const frames = [
    { t: 0.35, vowel: 'a', mouth: mouth(8) },
    { t: 0.42, vowel: 'a', mouth: mouth(NEAR_CLOSED_MM) }, // inside m: nearly closed closes it
    { t: 0.5, vowel: 'i', mouth: mouth(4) },
    { t: 0.72, vowel: 'i', mouth: mouth(NEAR_CLOSED_MM + 0.5) }, // inside p: open
  ];
  const s = scoreFrames(frames, IT, ix);
  assert.deepEqual([s.ok, s.n, s.labOk, s.labN], [2, 2, 1, 2]);
  assert.deepEqual([scorePeerFrames(frames, IT).labOk], [0], 'a peer needs a closed output');
});

test('peerFrames and summarise: wLipSync mapped from its raw state, pooled and per-voice figures', () => {
  const samples = [{ t: 0.35, headaudio: 'a', wawa: 'e', loudness: 'a', wlName: 'A', wlLevel: 0.5 }, { t: 0.5, headaudio: 'i', wawa: 'i', loudness: 'a', wlName: '-', wlLevel: 0.9 }];
  const f = peerFrames(samples);
  assert.deepEqual(Object.keys(f), PEER_SYSTEMS.map((x) => x.key));
  assert.deepEqual(f.wlipsync.map((x) => x.vowel), ['a', 'closed']);
  assert.deepEqual(Object.keys(peerFrames(samples.map(({ wlName, wlLevel, ...s }) => s))), ['headaudio', 'wawa', 'loudness']);
  const v1 = Object.fromEntries(Object.entries(f).map(([k, fr]) => [k, scorePeerFrames(fr, IT)]));
  const v2 = { ...v1, headaudio: { ...v1.headaudio, ok: 0 } };
  const t = summarise([{ name: 'one', systems: v1 }, { name: 'two', systems: v2 }]);
  assert.equal(t.headaudio.n, 4);
  assert.equal(t.headaudio.ok, 2);
  assert.equal(t.headaudio.meanVoiceAcc, 0.5);
  assert.deepEqual(t.headaudio.lowestVoice, { name: 'two', acc: 0 });
  assert.equal(t.wlipsync.vowelAcc, 0.5);
  assert.equal(t.loudness.labN, 0); // no sample inside a bilabial: no share, not 0 %
  assert.ok(Number.isNaN(t.loudness.bilabialClosed));
});

test('scoreRun and lagSweep: a system 50 ms late is right once moved back by 50 ms', () => {
  const at = (t) => { const p = PHONES.find((x) => x.start <= t * 1000 && x.end > t * 1000); return !p || p.cls === 'sil' || p.cls === 'lab' ? 'closed' : p.cls; };
  const samples = Array.from({ length: 100 }, (_, k) => {
    const t = k / 100;
    const v = at(t - 0.05);
    return { t, headaudio: v, wawa: v, loudness: v, wlName: v === 'closed' ? '-' : v.toUpperCase(), wlLevel: 1 };
  });
  const [late] = scoreRun([samples], [IT]);
  const [moved] = scoreRun([samples], [IT], { headaudio: 50 });
  assert.ok(late.headaudio.ok < late.headaudio.n);
  assert.equal(moved.headaudio.ok, moved.headaudio.n);
  assert.equal(moved.headaudio.closedOk, moved.headaudio.closedN);
  assert.deepEqual(moved.wawa, late.wawa, 'other systems not moved');
  const sweep = lagSweep([samples], [IT], [0, 50, 100]);
  for (const { key } of PEER_SYSTEMS) {
    assert.equal(sweep[key].lagMs, 50);
    assert.equal(sweep[key].vowelAcc, 1);
    assert.deepEqual(sweep[key].curve.map(([l]) => l), [0, 50, 100]);
  }
  assert.deepEqual(Object.keys(DEV_LAGS_MS), PEER_SYSTEMS.map((x) => x.key));
});

test('truncateItem: the first N seconds with only the phones and spans wholly inside', () => {
  const it = { rateHz: 1000, test: new Float32Array(1000), phones: PHONES, spans: [{ label: 'a', start: 300, end: 400, tokenStart: 300, tokenEnd: 700 }] };
  const t = truncateItem(it, 0.5);
  assert.equal(t.test.length, 500);
  assert.deepEqual(t.phones.map((p) => p.phone), ['_', 'a', 'm']);
  assert.deepEqual(t.spans, []);
  assert.equal(truncateItem(it, null), it);
});

// Why every template is listed twice: wlipsync@1.3.1's execute() fills only as many live MFCCs as
// the profile has entries. If an upgrade fixes that, this fails and the duplication can go.
const WASM = path.join(process.env.PEERS_DIR ?? path.join(ROOT, 'node_modules'), 'wlipsync', 'dist', 'wlipsync.wasm');
test('wlipsync@1.3.1 computes as many live coefficients as the profile has entries', { skip: !existsSync(WASM) && 'wlipsync not installed' }, async () => {
  const live = async (entries) => {
    const memory = new WebAssembly.Memory({ initial: 4 });
    const { instance } = await WebAssembly.instantiate(readFileSync(WASM), { env: { memory } });
    const w = instance.exports;
    new Float32Array(memory.buffer, w.load_profile(16000, 1024, 30, 2, entries, 1, 0), entries * 12).fill(1);
    w.precompute_profile();
    w.set_input(48000);
    const ring = new Float32Array(memory.buffer, w.get_input_buffer(), w.get_input_buffer_size());
    for (let i = 0; i < ring.length; i++) ring[i] = Math.sin(i * 0.05) + 0.3 * Math.sin(i * 0.31);
    w.execute(0);
    return Array.from(new Float32Array(memory.buffer, w.mfccOut.value, 12)).filter((v) => v !== 0).length;
  };
  assert.equal(await live(6), 6);
  assert.equal(await live(12), 12);
});
