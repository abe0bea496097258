#!/usr/bin/env node
/**
 * How the guided take's per-vowel check (protocol/voice-take.js `checkTake`) got its thresholds:
 * the same statistics on held vowels and on ordinary speech, analysed by the core as the browser
 * does (the speaker model, 16 ms frames, its gate and LPC cepstra).
 *
 * Held vowels:
 *  - the training voices' own enrolment recordings (var/voice-train/enrol: eight Festival
 *    diphone voices, a i u e o each in its own file, 0.15-0.9 s), per vowel, whole vowel;
 *  - takes of held vowels laid out on the take's timeline, 1.7 s each: Peterson & Barney speakers
 *    voiced by bench/voice/formant-synth.js, espeak-ng Japanese voices, and the enrolment
 *    recordings above stretched to 1.7 s by sox `tempo` (pitch kept);
 * ordinary speech, looped and read as a take at 24 offsets each:
 *  - real speakers' prompts from Debian's Asterisk packages (four speakers), the training
 *    voices' words (var/voice-train/diphone, 60 words each with their pauses), and espeak-ng
 *    sentences (en, it, es, de).
 * Prints, per set, the distribution of each window's voiced frames and steadiness (the
 * window's mean frame-to-frame cepstral distance over the spread of the five windows' means),
 * and how many takes and windows the shipped TAKE_CHECK accepts (the whole short vowels are not
 * takes: their steadiness counts from 4 voiced frames, and they are not expected to pass
 * `minVoiced`); then, pooled, how many held and speech windows and speech takes each candidate
 * `maxSteadiness` refuses or accepts. Sets whose sources are missing
 * are skipped (`npm run train:speaker` makes var/voice-train; scripts/setup.sh --test installs
 * the Asterisk prompts and espeak-ng).
 * Usage: node bench/voice/take-check.js [--json]
 * @module bench/voice/take-check
 */
import { existsSync, readFileSync, readdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { createCore } from '../../tools/lipsync/analysis.js';
import { parseWav, encodeWav } from '../../tools/lipsync/wav.js';
import { ENROL_DIR, DEFAULT_DIR, DIPHONE_VOICES } from '../../tools/lipsync/diphone-corpus.js';
import { ENROL_VOWELS } from '../../protocol/voice-constants.js';
import { TAKE_CHECK, TAKE_TIMING, checkTake, takeSchedule, windowStats } from '../../protocol/voice-take.js';
import { mulberry32, vowel as synthVowel } from './formant-synth.js';
import { KLETTRES_VOICES, REAL_VOICES, asterisk, klettresLetters } from './corpora.js';

const RATE = 16000;
const json = process.argv.includes('--json');
const tmp = mkdtempSync(path.join(tmpdir(), 'take-check-'));
process.on('exit', () => rmSync(tmp, { recursive: true, force: true }));

const readF32 = (f) => { const b = readFileSync(f); return new Float32Array(b.buffer, b.byteOffset, b.byteLength / 4).slice(); };
const frames = (samples, rateHz = RATE) => {
  const core = createCore(rateHz);
  try { return core.push(samples); } finally { core.destroy(); }
};
function readWav16k(file) {
  const out = path.join(tmp, 'r.wav');
  const r = spawnSync('sox', [file, '-r', String(RATE), '-c', '1', '-b', '16', out]);
  if (r.status !== 0) throw new Error(`sox ${file}: ${r.stderr}`);
  return parseWav(new Uint8Array(readFileSync(out))).samples;
}
function sox(samples, args) {
  const a = path.join(tmp, 'a.wav');
  const b = path.join(tmp, 'b.wav');
  writeFileSync(a, encodeWav(samples, RATE));
  const r = spawnSync('sox', [a, b, ...args]);
  if (r.status !== 0) throw new Error(`sox ${args.join(' ')}: ${r.stderr}`);
  return parseWav(new Uint8Array(readFileSync(b))).samples;
}
/** `x` made `seconds` long by sox `tempo` (pitch kept; in two steps where one would be under 0.1). */
function stretch(x, seconds) {
  const f = x.length / RATE / seconds;
  const steps = f < 0.1 ? [Math.sqrt(f), Math.sqrt(f)] : [f];
  return sox(x, steps.flatMap((s) => ['tempo', '-s', String(s)]));
}
/** The part of `x` louder than 30 dB under its peak (10 ms blocks). */
function trim(x) {
  const n = 160;
  const db = [];
  for (let i = 0; i + n <= x.length; i += n) { let s = 0; for (let j = i; j < i + n; j++) s += x[j] * x[j]; db.push(10 * Math.log10(s / n + 1e-12)); }
  const peak = Math.max(...db);
  const first = db.findIndex((d) => d > peak - 30);
  const last = db.length - 1 - [...db].reverse().findIndex((d) => d > peak - 30);
  return x.slice(first * n, (last + 1) * n);
}

/** Held vowels laid out on the take's timeline: vowel k from 0.1 s before its prompt to 1.6 s after. */
function heldTake(vowels) {
  const sched = takeSchedule(0.5);
  const out = new Float32Array(Math.ceil((sched.end + 1) * RATE));
  sched.prompts.forEach((p, k) => {
    const s = vowels[k];
    const at = Math.round((p.at - 0.1) * RATE);
    out.set(s.subarray(0, Math.min(s.length, out.length - at)), at);
  });
  return { samples: out, offsets: [0] };
}

/** Reads a take from `f` (frames of a signal) whose countdown starts at `start` s. */
function readTake(f, start) {
  const sched = takeSchedule(start);
  return sched.prompts.map((p) => f.filter((x) => x.t >= p.window[0] && x.t <= p.window[1]));
}

/** A looped recording, read as takes at `count` offsets spread over one loop. */
function speechTakes(samples, count = 24) {
  const len = samples.length / RATE;
  const take = takeSchedule(0).end + 0.5;
  const loops = Math.ceil((take + len) / len) + 1;
  const looped = new Float32Array(loops * samples.length);
  for (let i = 0; i < loops; i++) looped.set(samples, i * samples.length);
  const f = frames(looped);
  return Array.from({ length: count }, (_, i) => readTake(f, (i * len) / count));
}

const sets = [];
/** `whole`: whole short vowels, not takes: steadiness from 4 voiced frames on (the core's least). */
const add = (name, kind, takes, whole = false) => { if (takes.length) sets.push({ name, kind, takes, check: whole ? { ...TAKE_CHECK, minVoiced: 4 } : TAKE_CHECK }); };

// 1. The training voices' enrolment recordings, each vowel whole (not a take: per vowel).
const enrolVoices = DIPHONE_VOICES.filter((v) => existsSync(path.join(ENROL_DIR, v.voice, '004.f32')));
const enrolVowels = enrolVoices.map((v) => ENROL_VOWELS.map((_, k) => readF32(path.join(ENROL_DIR, v.voice, `00${k}.f32`))));
add('enrolment recordings (whole vowels)', 'held', enrolVowels.map((vs) => vs.map((s) => frames(s))), true);
// Real people's vowels: the letters a e i o u of the Asterisk prompts and of KLettres (short
// letter names, 0.3-0.8 s: whole vowels, onset and offset included, as the enrolment above).
{
  const items = [...asterisk(REAL_VOICES.map((v) => v.voice)), ...klettresLetters(KLETTRES_VOICES.map((v) => v.voice))];
  add('real letters a e i o u (Asterisk, KLettres; whole vowels)', 'held', items.map((it) => {
    const f = frames(it.test, it.rateHz);
    const byVowel = ENROL_VOWELS.map((v) => it.spans.find((s) => s.label === v));
    return byVowel.map((s) => (s ? f.filter((x) => x.t >= s.start / it.rateHz && x.t <= s.end / it.rateHz) : []));
  }).filter((w) => w.every((x) => x.length)), true);
}
// 2. Held takes.
add('enrolment recordings stretched to 1.7 s', 'held', enrolVowels.map((vs) => {
  const held = vs.map((s) => stretch(trim(s), 1.7));
  return readTake(frames(heldTake(held).samples), 0.5);
}));
{
  const csv = readFileSync(new URL('../../static/models/voice/pb52.csv', import.meta.url), 'utf8').trim().split('\n').slice(1).map((l) => l.split(','));
  const CODES = { a: 'aa', i: 'iy', u: 'uw', e: 'eh', o: 'ao' };
  const speakers = new Map();
  for (const [type, , sp, v, , f0, f1, f2, f3] of csv) {
    const key = `${type}${sp}`;
    if (!speakers.has(key)) speakers.set(key, {});
    speakers.get(key)[v] ??= { f0: +f0, formants: [+f1, +f2, +f3] };
  }
  const takes = [];
  let si = 0;
  for (const tok of speakers.values()) {
    if (!ENROL_VOWELS.every((v) => tok[CODES[v]])) continue;
    const rand = mulberry32(100 + si++);
    const held = ENROL_VOWELS.map((v) => synthVowel({ rateHz: RATE, seconds: 1.7, ...tok[CODES[v]], rand, amp: 0.3 }));
    takes.push(readTake(frames(heldTake(held).samples), 0.5));
  }
  add('formant synthesiser, Peterson & Barney speakers', 'held', takes);
}
const espeakOk = spawnSync('espeak-ng', ['--version']).status === 0;
if (espeakOk) {
  const takes = [];
  for (const voice of ['ja', 'ja+f2', 'ja+m3', 'it', 'es']) {
    const held = ENROL_VOWELS.map((v) => {
      const f = path.join(tmp, 'e.wav');
      spawnSync('espeak-ng', ['-v', voice, '-s', '80', '-w', f, `[[${v}:${v}:${v}:]]`]);
      const t = trim(readWav16k(f));
      return t.length >= 1.7 * RATE ? t.subarray(0, Math.round(1.7 * RATE)) : stretch(t, 1.7);
    });
    takes.push(readTake(frames(heldTake(held).samples), 0.5));
  }
  add('espeak-ng held vowels', 'held', takes);
}
// 3. Speech.
const AST = '/usr/share/asterisk/sounds';
for (const voice of ['es_MX_f_Allison', 'it_IT_m_Carlo', 'it_IT_f_Menardi', 'fr_CA_f_June']) {
  const dir = path.join(AST, voice);
  if (!existsSync(dir)) continue;
  const files = readdirSync(dir).filter((f) => f.endsWith('.wav')).sort().slice(0, 40);
  const parts = files.map((f) => trim(readWav16k(path.join(dir, f))));
  const gap = new Float32Array(Math.round(0.25 * RATE));
  const all = parts.flatMap((p) => [p, gap]);
  const n = all.reduce((s, p) => s + p.length, 0);
  const x = new Float32Array(Math.min(n, 40 * RATE));
  let o = 0;
  for (const p of all) { if (o >= x.length) break; x.set(p.subarray(0, x.length - o), o); o += p.length; }
  add(`speech: Asterisk prompts ${voice}`, 'speech', speechTakes(x));
}
for (const v of DIPHONE_VOICES) {
  const dir = path.join(DEFAULT_DIR, v.voice);
  if (!existsSync(path.join(dir, '000.f32'))) continue;
  const words = Array.from({ length: 60 }, (_, i) => readF32(path.join(dir, `${String(i * 5).padStart(3, '0')}.f32`)));
  const n = words.reduce((s, w) => s + w.length, 0);
  const x = new Float32Array(n);
  let o = 0;
  for (const w of words) { x.set(w, o); o += w.length; }
  add(`speech: training words ${v.voice}`, 'speech', speechTakes(x));
}
if (espeakOk) {
  const TEXT = {
    en: 'The quick brown fox jumps over the lazy dog. She sells sea shells by the sea shore, and the shells she sells are surely sea shells. Peter Piper picked a peck of pickled peppers.',
    it: 'Nel mezzo del cammin di nostra vita mi ritrovai per una selva oscura, che la diritta via era smarrita. Ahi quanto a dir qual era è cosa dura.',
    es: 'En un lugar de la Mancha, de cuyo nombre no quiero acordarme, no ha mucho tiempo que vivía un hidalgo de los de lanza en astillero.',
    de: 'Im Anfang war das Wort, und das Wort war bei Gott. Der schnelle braune Fuchs springt über den faulen Hund.',
  };
  for (const [lang, text] of Object.entries(TEXT)) {
    const f = path.join(tmp, 's.wav');
    spawnSync('espeak-ng', ['-v', lang, '-w', f, text]);
    add(`speech: espeak-ng ${lang}`, 'speech', speechTakes(readWav16k(f)));
  }
}

const q = (xs, p) => { const s = xs.filter(Number.isFinite).sort((a, b) => a - b); return s.length ? s[Math.min(s.length - 1, Math.floor(p * s.length))] : NaN; };
const f2 = (x) => (Number.isFinite(x) ? x.toFixed(2) : '-');
const report = [];
for (const set of sets) {
  const results = set.takes.map((w) => checkTake(w, set.check));
  const stead = results.flatMap((r) => r.vowels.map((v) => v.steadiness));
  const voiced = results.flatMap((r) => r.vowels.map((v) => v.voiced));
  const jitter = set.takes.flatMap((w) => w.map((x) => windowStats(x).jitter));
  const spread = results.map((r) => r.spread);
  const row = {
    set: set.name, kind: set.kind, takes: results.length,
    accepted: results.filter((r) => r.ok).length,
    windowsAccepted: results.reduce((s, r) => s + 5 - r.redo.length, 0),
    voiced: { min: Math.min(...voiced), p10: q(voiced, 0.1), median: q(voiced, 0.5) },
    jitter: { median: q(jitter, 0.5) }, spread: { median: q(spread, 0.5) },
    steadiness: { min: q(stead, 0), p10: q(stead, 0.1), median: q(stead, 0.5), p90: q(stead, 0.9), max: q(stead, 1) },
    worstHeldWindow: Math.max(...results.map((r) => Math.max(...r.vowels.map((v) => v.steadiness).filter(Number.isFinite)))),
    bestSpeechWindowOfTake: q(results.map((r) => Math.min(...r.vowels.map((v) => (Number.isFinite(v.steadiness) ? v.steadiness : Infinity)))), 0),
  };
  report.push(row);
}
// Every window's steadiness, pooled by kind, against candidate thresholds: held windows refused,
// speech windows and speech takes accepted (a take passes when all five windows do).
const pooled = (kind) => sets.filter((s) => s.kind === kind).flatMap((s) => s.takes.map((w) => checkTake(w, s.check).vowels.map((v) => v.steadiness)));
const held = pooled('held').flat().filter(Number.isFinite);
const speech = pooled('speech');
const sweep = [0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.7].map((th) => ({
  maxSteadiness: th,
  heldWindowsRefused: held.filter((x) => x > th).length, heldWindows: held.length,
  speechWindowsAccepted: speech.flat().filter((x) => x <= th).length, speechWindows: speech.flat().filter(Number.isFinite).length,
  speechTakesAccepted: speech.filter((t) => t.every((x) => x <= th)).length, speechTakes: speech.length,
}));
if (json) process.stdout.write(`${JSON.stringify({ check: TAKE_CHECK, timing: TAKE_TIMING, report, sweep }, null, 1)}\n`);
else {
  console.log(`TAKE_CHECK ${JSON.stringify(TAKE_CHECK)}  timing ${JSON.stringify(TAKE_TIMING)}`);
  console.log('set | takes accepted | windows accepted | voiced min/p10/med | jitter med | spread med | steadiness min/p10/med/p90/max');
  for (const r of report) {
    console.log(`${r.set} [${r.kind}] | ${r.accepted}/${r.takes} | ${r.windowsAccepted}/${r.takes * 5} | ${r.voiced.min}/${r.voiced.p10}/${r.voiced.median} | ${f2(r.jitter.median)} | ${f2(r.spread.median)} | ${f2(r.steadiness.min)}/${f2(r.steadiness.p10)}/${f2(r.steadiness.median)}/${f2(r.steadiness.p90)}/${f2(r.steadiness.max)}`);
  }
  console.log('maxSteadiness | held windows refused | speech windows accepted | speech takes accepted');
  for (const w of sweep) console.log(`${w.maxSteadiness} | ${w.heldWindowsRefused}/${w.heldWindows} | ${w.speechWindowsAccepted}/${w.speechWindows} | ${w.speechTakesAccepted}/${w.speechTakes}`);
}
