/**
 * Held-out evaluation corpora for the voice core (never used in training or tuning):
 *  - Peterson & Barney (1952) speakers voiced by bench/voice/formant-synth.js (a synthesiser
 *    different from the trainer's), 76 speakers, token 1 for enrolment and token 2 for test;
 *  - espeak-ng Japanese voices made at eval time (`-v ja` and variants);
 *  - real recordings from Debian's Asterisk sound packages (REAL_VOICES): the letters a e i o u,
 *    and, as held-out test tokens, letter names that are a plosive + one of our vowels, and
 *    number, weekday and month words (ASTERISK_WORDS; vowels found by energy nuclei);
 *  - real recordings from Debian's klettres-data (KLETTRES_VOICES): letters a e i o u for the
 *    enrolment, consonant-vowel syllables (and some letter names) as held-out test tokens.
 * Each item is {name, rateHz, enroll: Float32Array|null, test: Float32Array, spans} where spans
 * mark where each test vowel lies (input samples); everything else in `test` is silence.
 * @module bench/voice/corpora
 */
import { readFileSync, readdirSync, existsSync, mkdtempSync, rmSync } from 'node:fs';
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
    if (s.vowels) {
      // A word with several vowels: one span each (offsets inside the segment); `tokenEnd`: where
      // the whole token ends, so that its consonants between and after the vowels are not scored.
      for (const v of s.vowels) spans.push({ label: v.label, start: p + v.start, end: p + v.end, tokenStart: p, tokenEnd: p + s.samples.length });
    } else {
      // `vowelStart`: where the vowel begins inside a consonant-vowel segment (default 0).
      // `tokenStart`: where the whole token (consonant included) begins, for what counts as voice.
      spans.push({ label: s.label, start: p + (s.vowelStart ?? 0), end: p + s.samples.length, tokenStart: p });
    }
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
  { voice: 'es_MX_f_Allison', pkg: 'asterisk-core-sounds-es-wav', vowels: 'aeiou', cv: { k: 'a', q: 'u' }, words: 'es' },
  { voice: 'it_IT_m_Carlo', pkg: 'asterisk-core-sounds-it-wav', vowels: 'aeiou', cv: { b: 'i', d: 'i', p: 'i', t: 'i', q: 'u' }, words: 'it' },
  { voice: 'it_IT_f_Menardi', pkg: 'asterisk-prompt-it-menardi-wav', vowels: 'aeiou', cv: { b: 'i', d: 'i', p: 'i', t: 'i', q: 'u' }, words: 'it' },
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

/**
 * Words of the Asterisk `digits/` folder, by file name (Asterisk's own convention in every
 * language: digits/N is the number N, day-0..6 Sunday..Saturday, mon-0..11 January..December;
 * checked against the packages' transcriptions core-sounds-es.txt / core-sounds-it.txt), spelled
 * without accents. Which are used and where their vowels lie follows fixed rules
 * ({@link wordVowels}, {@link vowelNuclei}), written before any accuracy on them was seen.
 */
export const ASTERISK_WORDS = Object.freeze({
  es: {
    0: 'cero', 1: 'uno', '1F': 'una', '1M': 'un', 2: 'dos', 3: 'tres', 4: 'cuatro', 5: 'cinco', 6: 'seis', 7: 'siete', 8: 'ocho',
    9: 'nueve', 10: 'diez', 11: 'once', 12: 'doce', 13: 'trece', 14: 'catorce', 15: 'quince', 16: 'dieciseis',
    17: 'diecisiete', 18: 'dieciocho', 19: 'diecinueve', 20: 'veinte', 30: 'treinta', 40: 'cuarenta', 50: 'cincuenta',
    60: 'sesenta', 70: 'setenta', 80: 'ochenta', 90: 'noventa',
    'day-0': 'domingo', 'day-1': 'lunes', 'day-2': 'martes', 'day-3': 'miercoles', 'day-4': 'jueves', 'day-5': 'viernes', 'day-6': 'sabado',
    'mon-0': 'enero', 'mon-1': 'febrero', 'mon-2': 'marzo', 'mon-3': 'abril', 'mon-4': 'mayo', 'mon-5': 'junio', 'mon-6': 'julio',
    'mon-7': 'agosto', 'mon-8': 'septiembre', 'mon-9': 'octubre', 'mon-10': 'noviembre', 'mon-11': 'diciembre',
  },
  it: {
    0: 'zero', 1: 'uno', 2: 'due', 3: 'tre', 4: 'quattro', 5: 'cinque', 6: 'sei', 7: 'sette', 8: 'otto', 9: 'nove', 10: 'dieci',
    11: 'undici', 12: 'dodici', 13: 'tredici', 14: 'quattordici', 15: 'quindici', 16: 'sedici', 17: 'diciassette', 18: 'diciotto',
    19: 'diciannove', 20: 'venti', 21: 'ventuno', 28: 'ventotto', 30: 'trenta', 31: 'trentuno', 38: 'trentotto',
    40: 'quaranta', 41: 'quarantuno', 48: 'quarantotto', 50: 'cinquanta', 51: 'cinquantuno', 58: 'cinquantotto',
    60: 'sessanta', 61: 'sessantuno', 68: 'sessantotto', 70: 'settanta', 71: 'settantuno', 78: 'settantotto',
    80: 'ottanta', 81: 'ottantuno', 88: 'ottantotto', 90: 'novanta', 91: 'novantuno', 98: 'novantotto',
    'day-0': 'domenica', 'day-1': 'lunedi', 'day-2': 'martedi', 'day-3': 'mercoledi', 'day-4': 'giovedi', 'day-5': 'venerdi', 'day-6': 'sabato',
    'mon-0': 'gennaio', 'mon-1': 'febbraio', 'mon-2': 'marzo', 'mon-3': 'aprile', 'mon-4': 'maggio', 'mon-5': 'giugno', 'mon-6': 'luglio',
    'mon-7': 'agosto', 'mon-8': 'settembre', 'mon-9': 'ottobre', 'mon-10': 'novembre', 'mon-11': 'dicembre',
  },
});

/**
 * The vowel letters of a word in spelling order, or null when the word is not used: two vowel
 * letters side by side (diphthongs, hiatus, qu/gu + vowel, Italian ci/gi + vowel) or a y.
 * (Spanish and Italian a e i o u are our five vowels; unstressed ones are not reduced.)
 * @param {string} word
 * @returns {string[]|null}
 */
export function wordVowels(word) {
  if (/[aeiou]{2}|y/.test(word)) return null;
  const v = word.match(/[aeiou]/g);
  return v ? [...v] : null;
}

/**
 * Vowel nuclei of a trimmed word by its energy: 20 ms windows every 10 ms; a nucleus is a run of
 * windows within 15 dB of the word's loudest lasting at least 50 ms; its vowel is the part of the
 * run within 6 dB of the run's own loudest window (leaving out nasals, laterals and fricatives at
 * its edges). Returns null unless there are exactly `count` nuclei (the word is then not used).
 * @param {Float32Array} x
 * @param {number} rateHz
 * @param {number} count vowel letters of the word
 * @returns {{start:number, end:number}[]|null} sample offsets
 */
export function vowelNuclei(x, rateHz, count) {
  const w = Math.round(0.02 * rateHz);
  const hop = Math.round(0.01 * rateHz);
  const e = [];
  for (let i = 0; i + w <= x.length; i += hop) {
    let s = 0;
    for (let j = i; j < i + w; j++) s += x[j] * x[j];
    e.push(10 * Math.log10(s / w + 1e-20));
  }
  const peak = Math.max(...e);
  const runs = [];
  for (let k = 0; k < e.length; k++) {
    if (e[k] < peak - 15) continue;
    let m = k;
    while (m + 1 < e.length && e[m + 1] >= peak - 15) m++;
    if ((m - k) * hop + w >= 0.05 * rateHz) runs.push([k, m]);
    k = m;
  }
  if (runs.length !== count) return null;
  return runs.map(([k, m]) => {
    const top = Math.max(...e.slice(k, m + 1));
    let a = k;
    while (e[a] < top - 6) a++;
    let b = m;
    while (e[b] < top - 6) b--;
    return { start: a * hop, end: b * hop + w };
  });
}

function digitWord(voice, name) {
  const file = path.join('/usr/share/asterisk/sounds', voice, 'digits', `${name}.wav`);
  if (!existsSync(file)) return null;
  const w = parseWav(new Uint8Array(readFileSync(file)));
  return { rateHz: w.sampleRateHz, samples: trimSilence(w.samples, w.sampleRateHz) };
}

/**
 * Held-out words: enrolment on the letters a e i o u (as {@link asteriskHeldOut}), test on the
 * number, weekday and month words of {@link ASTERISK_WORDS} that pass {@link wordVowels} and
 * {@link vowelNuclei}; each nucleus is labelled with the vowel letter in the same place.
 * @param {string[]} voices
 * @returns {object[]} items (with `speaker`, the voice, and `words`: how many were used / offered)
 */
export function asteriskWords(voices) {
  const out = [];
  for (const v of realVoices(voices).filter((r) => r.vowels.length === 5 && r.words)) {
    const enrolSegs = VOWEL_ORDER.map((l) => ({ label: l, ...letter(v.voice, l) }));
    const testSegs = [];
    let offered = 0;
    for (const [name, word] of Object.entries(ASTERISK_WORDS[v.words])) {
      const vowels = wordVowels(word);
      const t = vowels && digitWord(v.voice, name);
      if (!t) continue;
      offered++;
      const nuclei = vowelNuclei(t.samples, t.rateHz, vowels.length);
      if (nuclei) testSegs.push({ label: word, ...t, vowels: nuclei.map((n, i) => ({ label: vowels[i], ...n })) });
    }
    const rateHz = enrolSegs[0].rateHz;
    const test = join(testSegs, rateHz, 0.3);
    out.push({ name: `${v.voice} words`, speaker: v.voice, rateHz, enroll: join(enrolSegs, rateHz, 0.35).samples, test: test.samples, spans: test.spans, words: { used: testSegs.map((s) => s.label), offered } });
  }
  return out;
}

/**
 * KLettres (Debian `klettres-data`, KDE's alphabet tutor): per language, a native speaker saying
 * the letters (`alpha/`) and consonant-vowel syllables (`syllab/`), Ogg Vorbis, listed with their
 * displayed text in `<lang>/sounds.xml`; decoded with sox at eval time. None is used in training
 * or any training choice.
 *
 * Rules, fixed before any accuracy was seen:
 *  - enrolment: the speaker's five vowel letters (`enrol`: sounds.xml names for a i u e o);
 *  - test tokens (never in the enrolment): each syllable whose sounds.xml text is one or more
 *    consonant letters followed by exactly one vowel letter ({@link cvVowel}, {@link SCRIPTS}:
 *    BA, ŘE, MÁ, GLI, ТЬСЯ, ЛЮ; not QUE, GÜE, LL, ВЫ, МАЙ), labelled with that vowel; `exclude`
 *    drops syllables whose vowel letter is not our vowel there (Russian жи ши ци: [ɨ]); `vowels`
 *    limits the labels (French e is /ə/ and u /y/); `letters` adds letter names that are a
 *    consonant + one of our vowels (as for the Asterisk voices), and for a voice without
 *    enrolment its vowel letters;
 *  - the vowel of a test token is its last 65% after trimming (as for the Asterisk letters).
 * Same speaker for enrolment and test: judged from F0 before scoring (median F0 of the vowel
 * letters against that of the test tokens). German syllables are a man's voice (~110 Hz) and
 * its letters another voice (~230 Hz), so German uses its consonant letter names only;
 * Malayalam (letters clipped at full scale and periodic at ~400 Hz for 2 s, syllables ~110 Hz)
 * and others without the five vowel letters as our vowels (da, nl, hu: its a is [ɒ]; lt; he;
 * en; tn has no o, u) are not used. pt_BR is a child's voice in both (F0 250-330 Hz; credited
 * to a father and his nine-year-old son). ru and uk are not credited and may be one speaker.
 */
export const KLETTRES_DIR = '/usr/share/klettres';
/**
 * Real voices for development choices (adaptation and training settings), never reported as
 * held-out results: the Czech, Russian and Ukrainian KLettres speakers (ru and uk may be one
 * speaker, so both are here). Fixed on 2026-12-13 before any choice was made on them;
 * `bench/voice/dev.js --real` scores them, and `bench/voice/eval.js` keeps them out of its
 * held-out pool and reports them on a line of their own.
 */
export const REAL_DEV_VOICES = Object.freeze(['klettres-cs', 'klettres-ru', 'klettres-uk']);
const LATIN_VOWEL_LETTERS = Object.freeze({ a: 'A', i: 'I', u: 'U', e: 'E', o: 'O' });
export const KLETTRES_VOICES = Object.freeze([
  { voice: 'klettres-es', lang: 'es', enrol: LATIN_VOWEL_LETTERS, syllables: {} },
  { voice: 'klettres-it', lang: 'it', enrol: LATIN_VOWEL_LETTERS, syllables: {} },
  { voice: 'klettres-pt_BR', lang: 'pt_BR', enrol: LATIN_VOWEL_LETTERS, syllables: {} },
  { voice: 'klettres-cs', lang: 'cs', enrol: LATIN_VOWEL_LETTERS, syllables: {} },
  { voice: 'klettres-ru', lang: 'ru', enrol: { a: 'А', i: 'И', u: 'У', e: 'Э', o: 'О' }, syllables: { script: 'ru', exclude: ['жи', 'ши', 'ци'] } },
  { voice: 'klettres-uk', lang: 'uk', enrol: { a: 'А', i: 'І', u: 'У', e: 'Е', o: 'О' }, syllables: { script: 'uk' } },
  // German letter names: be ce de ge pe te we (e), ha ka (a), qu = /ku:/ (u).
  { voice: 'klettres-de', lang: 'de', enrol: LATIN_VOWEL_LETTERS, letters: { B: 'e', C: 'e', D: 'e', G: 'e', P: 'e', T: 'e', W: 'e', H: 'a', K: 'a', Q: 'u' } },
  // French: no enrolment (its letters e and u are /ə/ and /y/); letters a i o, bé cé dé gé pé té vé (e), ka (a).
  { voice: 'klettres-fr', lang: 'fr', enrol: null, syllables: { vowels: 'aio' }, letters: { A: 'a', I: 'i', O: 'o', K: 'a', B: 'e', C: 'e', D: 'e', G: 'e', P: 'e', T: 'e', V: 'e' } },
]);

/**
 * Vowel letters per script and what they stand for among our vowels; `others` are vowel letters
 * that are none of ours (a syllable ending in one is not used). Latin accents are stripped first
 * (MÁ -> ma, ŘE -> re, ÑA -> na); Cyrillic letters are kept as they are (й, ё, ї are letters of
 * their own). я ё ю є ї are a o u e i after a palatalised consonant.
 */
export const SCRIPTS = Object.freeze({
  latin: { strip: true, vowels: { a: 'a', e: 'e', i: 'i', o: 'o', u: 'u' }, others: '' },
  ru: { strip: false, vowels: { а: 'a', я: 'a', э: 'e', е: 'e', и: 'i', о: 'o', ё: 'o', у: 'u', ю: 'u' }, others: 'ы' },
  uk: { strip: false, vowels: { а: 'a', я: 'a', е: 'e', є: 'e', і: 'i', ї: 'i', о: 'o', у: 'u', ю: 'u' }, others: 'и' },
});

/**
 * The vowel of a syllable text made of consonant letters and then exactly one vowel letter, or null.
 * @param {string} text e.g. 'BA', 'ŘE', 'ТЬСЯ'
 * @param {{script?: string, vowels?: string, exclude?: string[]}} [o] `vowels`: which of our
 *   vowels may be the label; `exclude`: syllable texts (lower case) not to use
 * @returns {string|null}
 */
export function cvVowel(text, { script = 'latin', vowels = 'aeiou', exclude = [] } = {}) {
  const sc = SCRIPTS[script];
  let s = text.toLowerCase();
  if (sc.strip) s = s.normalize('NFD').replace(/\p{M}/gu, '').normalize('NFC');
  const chars = [...s];
  if (chars.length < 2 || exclude.includes(s)) return null;
  const isVowelLetter = (c) => c in sc.vowels || sc.others.includes(c);
  const last = chars[chars.length - 1];
  const ok = chars.slice(0, -1).every((c) => /\p{L}/u.test(c) && !isVowelLetter(c) && (!sc.strip || /[a-z]/.test(c)));
  if (!ok || !(last in sc.vowels) || !vowels.includes(sc.vowels[last])) return null;
  return sc.vowels[last];
}

/**
 * The sound lists of a KLettres sounds.xml.
 * @param {string} xml
 * @returns {{alphabet: {name:string, file:string}[], syllables: {name:string, file:string}[]}}
 */
export function parseKlettresSounds(xml) {
  const section = (tag) => {
    const m = new RegExp(`<${tag}>([\\s\\S]*?)</${tag}>`).exec(xml);
    return m ? [...m[1].matchAll(/<sound\s+name="([^"]*)"\s+file="([^"]*)"/g)].map((s) => ({ name: s[1], file: s[2] })) : [];
  };
  return { alphabet: section('alphabet'), syllables: section('syllables') };
}

/**
 * Which files a KLettres voice enrols on and is tested on, with labels (no audio read).
 * @param {object} v entry of KLETTRES_VOICES
 * @param {{alphabet: {name:string, file:string}[], syllables: {name:string, file:string}[]}} sounds
 * @param {string[]} syllabFiles file names in `<lang>/syllab/` (used where sounds.xml lists no syllables)
 * @returns {{enrol: {label:string, file:string}[]|null, test: {label:string, file:string, cv:boolean}[]}}
 */
export function klettresPlan(v, sounds, syllabFiles = []) {
  const letter = (name) => sounds.alphabet.find((s) => s.name === name)?.file;
  const enrol = v.enrol ? VOWEL_ORDER.map((l) => ({ label: l, file: letter(v.enrol[l]) })) : null;
  if (enrol && enrol.some((e) => !e.file)) throw new Error(`${v.voice}: sounds.xml lacks a vowel letter`);
  const test = [];
  const seen = new Set();
  if (v.syllables) {
    const list = sounds.syllables.length
      ? sounds.syllables
      : [...syllabFiles].sort().map((f) => ({ name: f.replace(/\.[^.]*$/, ''), file: `${v.lang}/syllab/${f}` }));
    for (const s of list) {
      const label = cvVowel(s.name, v.syllables);
      if (label && !seen.has(s.file)) { seen.add(s.file); test.push({ label, file: s.file, cv: true }); }
    }
  }
  for (const [name, label] of Object.entries(v.letters ?? {})) {
    const file = letter(name);
    // A bare vowel letter is the whole vowel; a consonant letter name is consonant + vowel.
    if (file && !seen.has(file)) { seen.add(file); test.push({ label, file, cv: name.length !== 1 || !'AEIOU'.includes(name) }); }
  }
  return { enrol, test };
}

function klettresAvailable(v) {
  return existsSync(path.join(KLETTRES_DIR, v.lang, 'sounds.xml'));
}

/**
 * KLettres items: `heldOut` (enrolment on the five vowel letters, test on the syllables and letter
 * names chosen by {@link klettresPlan}), or `letters` (enrolment = test: the five vowel letters,
 * reported as such, as for the Asterisk letters). Voices whose language folder is absent are
 * skipped, and all of them if sox (to decode Ogg Vorbis) is missing.
 * @param {string[]} voices e.g. ['klettres-es']
 * @param {'heldOut'|'letters'} mode
 */
function klettresItems(voices, mode) {
  const chosen = KLETTRES_VOICES.filter((v) => voices.includes(v.voice) && klettresAvailable(v) && (mode === 'heldOut' || v.enrol));
  if (!chosen.length || spawnSync('sox', ['--version']).status !== 0) return [];
  const dir = mkdtempSync(path.join(tmpdir(), 'voice-eval-klettres-'));
  let n = 0;
  const decode = (file) => {
    const out = path.join(dir, `${n++}.wav`);
    // -D: no dither (sox dithers with a random seed when it reduces the bit depth, and every
    // run would then score slightly different samples).
    const r = spawnSync('sox', ['-D', path.join(KLETTRES_DIR, file), '-b', '16', '-c', '1', out]);
    if (r.status !== 0) throw new Error(`sox could not decode ${file}: ${r.stderr}`);
    const w = parseWav(new Uint8Array(readFileSync(out)));
    return { rateHz: w.sampleRateHz, samples: trimSilence(w.samples, w.sampleRateHz) };
  };
  try {
    return chosen.map((v) => {
      const sounds = parseKlettresSounds(readFileSync(path.join(KLETTRES_DIR, v.lang, 'sounds.xml'), 'utf8'));
      const syllabDir = path.join(KLETTRES_DIR, v.lang, 'syllab');
      const plan = klettresPlan(v, sounds, existsSync(syllabDir) ? readdirSync(syllabDir) : []);
      const enrolSegs = plan.enrol?.map((e) => ({ label: e.label, ...decode(e.file) }));
      const testSegs = mode === 'letters'
        ? ['e', 'o', 'a', 'u', 'i'].map((l) => enrolSegs[VOWEL_ORDER.indexOf(l)])
        : plan.test.map((t) => {
          const seg = { label: t.label, ...decode(t.file) };
          return t.cv ? { ...seg, vowelStart: Math.floor(CV_VOWEL_FROM * seg.samples.length) } : seg;
        });
      const rateHz = testSegs[0].rateHz;
      if ([...(enrolSegs ?? []), ...testSegs].some((s) => s.rateHz !== rateHz)) throw new Error(`${v.voice}: files at different rates`);
      const test = join(testSegs, rateHz, 0.3);
      const enroll = enrolSegs ? join(enrolSegs, rateHz, 0.35).samples : null;
      return { name: v.voice, rateHz, enroll, test: test.samples, spans: test.spans, ...(mode === 'letters' && { enrollIsTest: true }) };
    });
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/**
 * Held-out KLettres tokens (see {@link klettresItems}, mode `heldOut`).
 * @param {string[]} voices
 */
export function klettresHeldOut(voices) {
  return klettresItems(voices, 'heldOut');
}

/**
 * KLettres vowel letters, enrolment = test (see {@link klettresItems}, mode `letters`).
 * @param {string[]} voices
 */
export function klettresLetters(voices) {
  return klettresItems(voices, 'letters');
}
