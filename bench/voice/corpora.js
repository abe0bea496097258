/**
 * Held-out evaluation corpora for the voice core (never used in training or tuning):
 *  - Peterson & Barney (1952) speakers voiced by bench/voice/formant-synth.js (a synthesiser
 *    different from the trainer's), 76 speakers, token 1 for enrolment and token 2 for test;
 *  - espeak-ng Japanese voices made at eval time (`-v ja` and variants);
 *  - real recordings: Debian asterisk-core-sounds-es-wav / -it-wav, letters a e i o u.
 * Each item is {name, rateHz, enroll: Float32Array|null, test: Float32Array, spans} where spans
 * mark where each test vowel lies (input samples); everything else in `test` is silence.
 * @module bench/voice/corpora
 */
import { readFileSync, existsSync, mkdtempSync, rmSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { mulberry32, vowel } from './formant-synth.js';
import { parseWav } from '../../tools/lipsync/wav.js';

export const VOWEL_ORDER = ['a', 'i', 'u', 'e', 'o'];
/** Peterson & Barney vowel codes standing for a i u e o. */
const PB_CODES = { a: 'aa', i: 'iy', u: 'uw', e: 'eh', o: 'ao' };

/**
 * Joins segments with silence; returns the signal and the vowel spans.
 * @param {{label:string, samples:Float32Array}[]} segments
 * @param {number} rateHz
 * @param {number} gapSeconds silence between and around segments
 */
export function join(segments, rateHz, gapSeconds) {
  const gap = Math.round(gapSeconds * rateHz);
  const total = segments.reduce((n, s) => n + s.samples.length + gap, gap);
  const out = new Float32Array(total);
  const spans = [];
  let p = gap;
  for (const s of segments) {
    out.set(s.samples, p);
    spans.push({ label: s.label, start: p, end: p + s.samples.length });
    p += s.samples.length + gap;
  }
  return { samples: out, spans };
}

/**
 * Cuts leading and trailing parts quieter than `thresholdDb` below the peak (10 ms windows).
 * @param {Float32Array} x
 * @param {number} rateHz
 * @param {number} [thresholdDb=30]
 */
export function trimSilence(x, rateHz, thresholdDb = 30) {
  const w = Math.max(1, Math.round(0.01 * rateHz));
  const energies = [];
  for (let i = 0; i + w <= x.length; i += w) {
    let e = 0;
    for (let j = i; j < i + w; j++) e += x[j] * x[j];
    energies.push(e / w);
  }
  const peak = Math.max(...energies);
  const thr = peak * 10 ** (-thresholdDb / 10);
  const first = energies.findIndex((e) => e >= thr);
  let last = energies.length - 1;
  while (last > 0 && energies[last] < thr) last--;
  return x.slice(Math.max(0, first) * w, (last + 1) * w);
}

function pbSpeakers(csvPath) {
  const [header, ...rows] = readFileSync(csvPath, 'utf8').trim().split('\n');
  const h = header.split(',');
  const col = (n) => h.indexOf(n);
  const bySpeaker = new Map();
  for (const r of rows) {
    const f = r.split(',');
    const key = `${f[col('Type')]}${f[col('Speaker')]}`;
    if (!bySpeaker.has(key)) bySpeaker.set(key, { name: `pb-${f[col('Type')]}${f[col('Speaker')]}`, tokens: {} });
    const sp = bySpeaker.get(key);
    const v = f[col('Vowel')];
    (sp.tokens[v] ??= []).push({ f0: +f[col('F0')], formants: [+f[col('F1')], +f[col('F2')], +f[col('F3')]] });
  }
  return [...bySpeaker.values()];
}

/**
 * Peterson & Barney synthetic speakers.
 * @param {string} csvPath static/models/voice/pb52.csv
 * @param {number} [seed=52]
 */
export function peterson(csvPath, seed = 52) {
  const rates = [16000, 44100, 48000];
  return pbSpeakers(csvPath).map((sp, si) => {
    const rand = mulberry32(seed + si);
    const rateHz = rates[si % rates.length];
    const token = (v, k) => sp.tokens[PB_CODES[v]][Math.min(k, sp.tokens[PB_CODES[v]].length - 1)];
    const seg = (v, k, seconds) => ({ label: v, samples: vowel({ rateHz, seconds, ...token(v, k), rand }) });
    const enroll = join(VOWEL_ORDER.map((v) => seg(v, 0, 0.6)), rateHz, 0.35).samples;
    const order = ['o', 'e', 'u', 'a', 'i', 'a', 'u', 'i', 'o', 'e'];
    const test = join(order.map((v) => seg(v, 1, 0.4 + 0.2 * rand())), rateHz, 0.3);
    return { name: sp.name, rateHz, enroll, ...{ test: test.samples, spans: test.spans } };
  });
}

function espeakVowel(voice, v, args, dir) {
  const file = path.join(dir, `${voice.replace(/\W/g, '_')}-${v}-${args.join('')}.wav`);
  const r = spawnSync('espeak-ng', ['-v', voice, ...args, '-w', file, `[[${v}:${v}:]]`]);
  if (r.status !== 0) throw new Error(`espeak-ng -v ${voice} failed: ${r.stderr}`);
  const w = parseWav(new Uint8Array(readFileSync(file)));
  return { rateHz: w.sampleRateHz, samples: trimSilence(w.samples, w.sampleRateHz) };
}

/**
 * espeak-ng Japanese voices, made now. Enrolment at one speed/pitch, test at another.
 * @param {string[]} voices e.g. ['ja', 'ja+f2']
 */
export function espeak(voices) {
  if (spawnSync('espeak-ng', ['--version']).status !== 0) return [];
  const dir = mkdtempSync(path.join(tmpdir(), 'voice-eval-'));
  try {
    return voices.map((voice) => {
      const en = VOWEL_ORDER.map((v) => ({ label: v, ...espeakVowel(voice, v, ['-s', '90', '-p', '50'], dir) }));
      const rateHz = en[0].rateHz;
      const order = ['e', 'o', 'a', 'u', 'i'];
      const te = order.map((v) => ({ label: v, ...espeakVowel(voice, v, ['-s', '130', '-p', '65'], dir) }));
      const test = join(te, rateHz, 0.3);
      return { name: `espeak-${voice}`, rateHz, enroll: join(en, rateHz, 0.35).samples, test: test.samples, spans: test.spans };
    });
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/**
 * Real recordings of the letters a e i o u from Debian's Asterisk sound packages.
 * Only one token per vowel exists, so the enrolment uses the same utterances as the test
 * (reported as such).
 * @param {string[]} langs e.g. ['es', 'it']
 */
export function asterisk(langs) {
  const out = [];
  for (const lang of langs) {
    const dir = `/usr/share/asterisk/sounds/${lang}/letters`;
    if (!VOWEL_ORDER.every((v) => existsSync(path.join(dir, `${v}.wav`)))) continue;
    const segs = VOWEL_ORDER.map((v) => {
      const w = parseWav(new Uint8Array(readFileSync(path.join(dir, `${v}.wav`))));
      return { label: v, rateHz: w.sampleRateHz, samples: trimSilence(w.samples, w.sampleRateHz) };
    });
    const rateHz = segs[0].rateHz;
    const enroll = join(segs, rateHz, 0.35).samples;
    const order = ['e', 'o', 'a', 'u', 'i'].map((v) => segs[VOWEL_ORDER.indexOf(v)]);
    const test = join(order, rateHz, 0.3);
    out.push({ name: `asterisk-${lang}`, rateHz, enroll, test: test.samples, spans: test.spans, enrollIsTest: true });
  }
  return out;
}

/**
 * The same recordings split in time: enrolment on the first half of each vowel token (played
 * forward then backward, to be long enough), test on the second half (no sample is in both;
 * still the same utterance).
 * @param {string[]} langs
 */
export function asteriskSplit(langs) {
  const out = [];
  for (const lang of langs) {
    const dir = `/usr/share/asterisk/sounds/${lang}/letters`;
    if (!VOWEL_ORDER.every((v) => existsSync(path.join(dir, `${v}.wav`)))) continue;
    const segs = VOWEL_ORDER.map((v) => {
      const w = parseWav(new Uint8Array(readFileSync(path.join(dir, `${v}.wav`))));
      const x = trimSilence(w.samples, w.sampleRateHz);
      const h = Math.floor(x.length / 2);
      // The first half followed by itself reversed: twice as long, the same short-time spectra
      // (a reversed frame has the same autocorrelation), continuous at the join.
      const first = x.slice(0, h);
      const doubled = new Float32Array(2 * h);
      doubled.set(first);
      doubled.set(first.slice().reverse(), h);
      return { label: v, rateHz: w.sampleRateHz, first: doubled, second: x.slice(h) };
    });
    const rateHz = segs[0].rateHz;
    const enroll = join(segs.map((s) => ({ label: s.label, samples: s.first })), rateHz, 0.35).samples;
    const order = ['e', 'o', 'a', 'u', 'i'].map((v) => segs[VOWEL_ORDER.indexOf(v)]);
    const test = join(order.map((s) => ({ label: s.label, samples: s.second })), rateHz, 0.3);
    out.push({ name: `asterisk-split-${lang}`, rateHz, enroll, test: test.samples, spans: test.spans });
  }
  return out;
}
