/**
 * Held-out evaluation corpora for the voice core (never used in training or tuning):
 *  - Peterson & Barney (1952) speakers voiced by bench/voice/formant-synth.js (a synthesiser
 *    different from the trainer's), 76 speakers, token 1 for enrolment and token 2 for test;
 *  - espeak-ng Japanese voices made at eval time (`-v ja` and variants);
 *  - real recordings from Debian's Asterisk sound packages (REAL_VOICES): the letters a e i o u,
 *    and, as held-out test tokens, letter names that are a plosive + one of our vowels.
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
    // `vowelStart`: where the vowel begins inside a consonant-vowel segment (default 0).
    // `tokenStart`: where the whole token (consonant included) begins, for what counts as voice.
    spans.push({ label: s.label, start: p + (s.vowelStart ?? 0), end: p + s.samples.length, tokenStart: p });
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
 * Real voices in Debian's Asterisk sound packages (none used in training or any training choice).
 * `vowels`: letters whose name is one of our vowels (a i u e o) for this speaker; French e (/ə/)
 * and u (/y/) are not, so June has no five-vowel enrolment. `cv`: letter names that are a
 * plosive + one of our vowels (checked against the speaker's own vowel letters by LPC formants),
 * used as test tokens that are never in the enrolment. The Russian voice (asterisk-core-sounds-
 * ru-wav, ru_RU_f_IvrvoiceRU) is not used: its letters/a,e,i,o,u.wav are the English letter names
 * (/eɪ/, /iː/, /aɪ/, /oʊ/, /juː/ by their formant tracks), diphthongs except e = /i/, so it has
 * no enrolment either and a single token.
 */
export const REAL_VOICES = Object.freeze([
  { voice: 'es_MX_f_Allison', pkg: 'asterisk-core-sounds-es-wav', vowels: 'aeiou', cv: { k: 'a', q: 'u' } },
  { voice: 'it_IT_m_Carlo', pkg: 'asterisk-core-sounds-it-wav', vowels: 'aeiou', cv: { b: 'i', d: 'i', p: 'i', t: 'i', q: 'u' } },
  { voice: 'it_IT_f_Menardi', pkg: 'asterisk-prompt-it-menardi-wav', vowels: 'aeiou', cv: { b: 'i', d: 'i', p: 'i', t: 'i', q: 'u' } },
  { voice: 'fr_CA_f_June', pkg: 'asterisk-core-sounds-fr-wav', vowels: 'aio', cv: { k: 'a', b: 'e', d: 'e', p: 'e', t: 'e' } },
]);
/** Part of a plosive + vowel letter name before its vowel is taken to begin (burst, transition). */
const CV_VOWEL_FROM = 0.35;

function letter(voice, name) {
  const file = path.join('/usr/share/asterisk/sounds', voice, 'letters', `${name}.wav`);
  if (!existsSync(file)) return null;
  const w = parseWav(new Uint8Array(readFileSync(file)));
  return { rateHz: w.sampleRateHz, samples: trimSilence(w.samples, w.sampleRateHz) };
}

function realVoices(voices) {
  return REAL_VOICES.filter((v) => voices.includes(v.voice) && [...v.vowels].every((l) => existsSync(path.join('/usr/share/asterisk/sounds', v.voice, 'letters', `${l}.wav`))));
}

/**
 * Real recordings of the letters a e i o u (speakers with all five). Only one token per vowel
 * exists, so the enrolment uses the same utterances as the test (reported as such).
 * @param {string[]} voices voice folders, e.g. ['es_MX_f_Allison', 'it_IT_m_Carlo']
 */
export function asterisk(voices) {
  const out = [];
  for (const v of realVoices(voices).filter((r) => r.vowels.length === 5)) {
    const segs = VOWEL_ORDER.map((l) => ({ label: l, ...letter(v.voice, l) }));
    const rateHz = segs[0].rateHz;
    const enroll = join(segs, rateHz, 0.35).samples;
    const order = ['e', 'o', 'a', 'u', 'i'].map((l) => segs[VOWEL_ORDER.indexOf(l)]);
    const test = join(order, rateHz, 0.3);
    out.push({ name: v.voice, rateHz, enroll, test: test.samples, spans: test.spans, enrollIsTest: true });
  }
  return out;
}

/**
 * The same recordings split in time: enrolment on the first half of each vowel token (played
 * forward then backward, to be long enough), test on the second half (no sample is in both;
 * still the same utterance).
 * @param {string[]} voices
 */
export function asteriskSplit(voices) {
  const out = [];
  for (const v of realVoices(voices).filter((r) => r.vowels.length === 5)) {
    const segs = VOWEL_ORDER.map((l) => {
      const { rateHz, samples: x } = letter(v.voice, l);
      const h = Math.floor(x.length / 2);
      // The first half followed by itself reversed: twice as long, the same short-time spectra
      // (a reversed frame has the same autocorrelation), continuous at the join.
      const first = x.slice(0, h);
      const doubled = new Float32Array(2 * h);
      doubled.set(first);
      doubled.set(first.slice().reverse(), h);
      return { label: l, rateHz, first: doubled, second: x.slice(h) };
    });
    const rateHz = segs[0].rateHz;
    const enroll = join(segs.map((s) => ({ label: s.label, samples: s.first })), rateHz, 0.35).samples;
    const order = ['e', 'o', 'a', 'u', 'i'].map((l) => segs[VOWEL_ORDER.indexOf(l)]);
    const test = join(order.map((s) => ({ label: s.label, samples: s.second })), rateHz, 0.3);
    out.push({ name: `${v.voice} (split)`, rateHz, enroll, test: test.samples, spans: test.spans });
  }
  return out;
}

/**
 * Held-out tokens: enrolment on the speaker's vowel letters a e i o u (when all five exist),
 * test on other utterances only — the plosive + vowel letter names of `cv` (vowel = the last
 * 65% of the trimmed token), plus, for a speaker without enrolment, the vowel letters.
 * @param {string[]} voices
 */
export function asteriskHeldOut(voices) {
  const out = [];
  for (const v of realVoices(voices)) {
    const canEnrol = v.vowels.length === 5;
    const enrolSegs = canEnrol ? VOWEL_ORDER.map((l) => ({ label: l, ...letter(v.voice, l) })) : [];
    const testSegs = Object.entries(v.cv).map(([name, label]) => {
      const t = letter(v.voice, name);
      return t && { label, ...t, vowelStart: Math.floor(CV_VOWEL_FROM * t.samples.length) };
    }).filter(Boolean);
    if (!canEnrol) testSegs.push(...[...v.vowels].map((l) => ({ label: l, ...letter(v.voice, l) })));
    const rateHz = testSegs[0].rateHz;
    const test = join(testSegs, rateHz, 0.3);
    out.push({ name: v.voice, rateHz, enroll: canEnrol ? join(enrolSegs, rateHz, 0.35).samples : null, test: test.samples, spans: test.spans });
  }
  return out;
}
