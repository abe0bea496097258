#!/usr/bin/env node
/**
 * Training words spoken by real speakers' diphones: Festival's diphone voices (Debian festvox-*)
 * are cut from recordings of one real speaker each, so their vowels have that speaker's real
 * spectral envelope, not a formant synthesiser's. This writes, per voice, a few hundred short
 * nonsense words (a vowel alone, CV, CVCV, CVCVCV, VCV) with Festival's own phone timings, for
 * the trainer's `--diphone DIR` (wasm-dsp/voice-train/src/diphone.rs); optionally also at a
 * child's pitch ({@link CHILD_PITCH_SETS}).
 *
 * Output, per set: DIR/<voice>[-child]/NNN.f32 (16 kHz mono little-endian float32) and NNN.lab
 * (one line per phone: `start end class phone`, seconds; class a|i|u|e|o|sil|lab|cons), and
 * DIR/manifest.json.
 * Deterministic: the word list comes from --seed; Festival and sox are deterministic.
 * Usage: node tools/lipsync/diphone-corpus.js [--out DIR] [--words N] [--seed S] [--quiet]; any other
 * argument, or a count that is not a whole number (N >= 1, S >= 0), is refused with exit status 2.
 * @module tools/lipsync/diphone-corpus
 */
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { seededRandom } from '../../protocol/seeded-random.js';
import { EXIT_USAGE, UsageError, parseFlags } from './cli-args.js';
import { ENROL_VOWELS, SAMPLE_RATE_HZ } from '../../protocol/voice-constants.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
export const DEFAULT_DIR = path.join(ROOT, 'var/voice-train/diphone');

/**
 * Voices used for training, by Festival voice name, with the Debian package that holds it. The
 * development voices (bench/voice/corpora.js REAL_DEV_VOICES) are other speakers; Festival's
 * Russian voice is a unit-selection voice with a reduced-vowel phone set, not used.
 */
export const DIPHONE_VOICES = Object.freeze([
  { voice: 'lp_diphone', lang: 'it', pkg: 'festvox-italp16k', speaker: 'Italian woman' },
  { voice: 'pc_diphone', lang: 'it', pkg: 'festvox-itapc16k', speaker: 'Italian man' },
  { voice: 'suo_fi_lj_diphone', lang: 'fi', pkg: 'festvox-suopuhe-lj', speaker: 'Finnish woman' },
  { voice: 'hy_fi_mv_diphone', lang: 'fi', pkg: 'festvox-suopuhe-mv', speaker: 'Finnish man' },
  { voice: 'czech_dita', lang: 'cs', pkg: 'festvox-czech-dita', speaker: 'Czech woman' },
  { voice: 'czech_krb', lang: 'cs', pkg: 'festvox-czech-krb', speaker: 'Czech boy' },
  { voice: 'czech_machac', lang: 'cs', pkg: 'festvox-czech-machac', speaker: 'Czech man' },
  { voice: 'czech_ph', lang: 'cs', pkg: 'festvox-czech-ph', speaker: 'Czech man' },
]);

/** Pitch range of the child-pitch sets, Hz: a young child's (most adult voices stay below 300 Hz). */
export const CHILD_PITCH_HZ = Object.freeze({ lo: 260, hi: 460 });

/**
 * The voices again at a child's pitch ({@link CHILD_PITCH_HZ}; 150 words of list seed 3, in
 * `<voice>-child`): the same real vocal tracts, their spectra sampled by harmonics as far apart as
 * a child's (the synthetic speakers and the voices' own pitch stay below about 300 Hz). Not in the
 * default corpus: `node tools/lipsync/train.js --child-pitch` adds them (docs/voice.md says what
 * they gave).
 */
export const CHILD_PITCH_SETS = Object.freeze(
  DIPHONE_VOICES.map((v) => Object.freeze({ ...v, dir: `${v.voice}-child`, words: 150, seed: 3, pitch: CHILD_PITCH_HZ })),
);

/** Where {@link ENROL_SETS} are written: the training speakers' own enrolments. */
export const ENROL_DIR = path.join(ROOT, 'var/voice-train/enrol');

/**
 * Each training voice's enrolment, as a user records it in Voice setup: a, i, u, e, o each held
 * (Festival's durations stretched 5 times: 0.4-0.7 s of steady vowel). The speaker model learns
 * from them how a sustained vowel differs from the same vowel inside words
 * (tools/lipsync/speaker-model.js).
 */
export const ENROL_SETS = Object.freeze(
  DIPHONE_VOICES.map((v) => Object.freeze({ ...v, list: ENROL_VOWELS, stretch: 5 })),
);

const CONSONANTS = ['p', 'b', 'm', 't', 'd', 'n', 'k', 'g', 'l', 'r', 's', 'v'];
const VOWELS = ENROL_VOWELS;

/** Class of a Festival phone name: one of our vowels, silence, a lip closure, or another consonant. */
export function phoneClass(phone) {
  if (phone === '#' || phone === 'pau' || phone === 'sil' || phone === '_') return 'sil';
  const base = phone.replace(/[0-9:]+$/u, '');
  const v = { a: 'a', i: 'i', u: 'u', e: 'e', o: 'o', E: 'e', O: 'o' }[base];
  if (v) return v;
  if (['p', 'b', 'm'].includes(base)) return 'lab';
  return 'cons';
}

/**
 * The word list: each word is plain lower-case letters that every voice's letter-to-sound reads
 * as written (a e i o u and common consonants).
 * @param {number} n
 * @param {number} seed
 * @returns {string[]}
 */
export function wordList(n, seed) {
  const r = seededRandom(seed);
  const pick = (xs) => xs[Math.floor(r() * xs.length)];
  const words = [];
  for (let i = 0; i < n; i++) {
    const kind = i % 10;
    const syl = () => pick(CONSONANTS) + pick(VOWELS);
    if (kind === 0) words.push(VOWELS[(i / 10) % 5 | 0]);
    else if (kind <= 4) words.push(syl());
    else if (kind <= 7) words.push(syl() + syl());
    else if (kind === 8) words.push(syl() + syl() + syl());
    else words.push(pick(VOWELS) + syl());
  }
  return words;
}

function scheme(voice, words, dir, stretch, from, to, f0) {
  const lines = [`(voice_${voice})`];
  if (f0) {
    // Each syllable falls from `word_f0` to 0.9 times it (Festival's general intonation method;
    // the "Duff" method fails with some voices).
    lines.push(
      '(defvar word_f0 200)',
      "(define (word_targets utt syl) (list (list (item.feat syl 'syllable_start) word_f0) (list (item.feat syl 'syllable_end) (* 0.9 word_f0))))",
      "(Parameter.set 'Int_Method 'General)",
      "(Parameter.set 'Int_Target_Method Int_Targets_General)",
      "(set! int_general_params (list (list 'targ_func word_targets)))",
    );
  }
  words.forEach((w, i) => {
    if (i < from || i >= to) return;
    const id = String(i).padStart(3, '0');
    lines.push(`(Parameter.set 'Duration_Stretch ${stretch[i].toFixed(2)})`);
    if (f0) lines.push(`(set! word_f0 ${f0[i].toFixed(0)})`);
    lines.push(`(set! utt (SynthText "${w}"))`);
    lines.push(`(utt.save.wave utt "${dir}/${id}.wav" 'riff)`);
    lines.push(`(utt.save.segs utt "${dir}/${id}.segs")`);
  });
  return lines.join('\n') + '\n';
}

/** Parses Festival's .segs (end time per phone) into labelled spans. */
export function parseSegs(text) {
  const out = [];
  let start = 0;
  for (const line of text.split('\n')) {
    const m = /^\s*([0-9.]+)\s+\S+\s+(\S+)\s*$/.exec(line);
    if (!m) continue;
    const end = Number(m[1]);
    out.push({ start, end, phone: m[2], cls: phoneClass(m[2]) });
    start = end;
  }
  return out;
}

/**
 * Writes the corpus (skips a voice whose directory already holds a complete set for the same
 * word list).
 * @param {{out?: string, words?: number, seed?: number, quiet?: boolean, voices?: object[]}} [o]
 *   `voices`: entries of DIPHONE_VOICES to make (default all). An entry may also name its own
 *   `dir` (default its voice), `words` and `seed`, and a `pitch` range `{lo, hi}` in Hz: each
 *   word's syllables then fall from a pitch drawn in that range to 0.9 times it, instead of the
 *   voice's own intonation (the same speaker's vowels at a child's pitch); `list`, its own words
 *   instead of the drawn list, and `stretch`, one duration stretch for all of them.
 * @returns {{dir: string, voices: {voice: string, words: number, seconds: number}[]}}
 */
export function buildCorpus({ out = DEFAULT_DIR, words = 300, seed = 1, quiet = false, voices = DIPHONE_VOICES } = {}) {
  for (const [cmd, pkg] of [['festival', 'festival'], ['sox', 'sox']]) {
    if (spawnSync(cmd, ['--version']).error) throw new Error(`${cmd} is not installed (Debian package ${pkg}); run: bash scripts/setup.sh --train`);
  }
  mkdirSync(out, { recursive: true });
  const manifest = { source: 'Festival diphone voices (Debian festvox-*), see docs/sources.md', seed, voices: [] };
  for (const v of voices) {
    const list = v.list ?? wordList(v.words ?? words, v.seed ?? seed);
    const key = JSON.stringify({ words: list, ...(v.pitch && { pitch: v.pitch }), ...(v.stretch && { stretch: v.stretch }), version: 1 });
    const dir = path.join(out, v.dir ?? v.voice);
    const stamp = path.join(dir, 'stamp.json');
    if (existsSync(stamp) && readFileSync(stamp, 'utf8') === key) {
      const seconds = readdirSync(dir).filter((f) => f.endsWith('.f32')).reduce((a, f) => a + readFileSync(path.join(dir, f)).length / 4 / SAMPLE_RATE_HZ, 0);
      manifest.voices.push({ ...v, words: list.length, seconds });
      continue;
    }
    rmSync(dir, { recursive: true, force: true });
    mkdirSync(dir, { recursive: true });
    const r = seededRandom((v.seed ?? seed) * 7919 + v.voice.length);
    const stretch = list.map(() => v.stretch ?? 0.9 + 0.8 * r());
    const f0 = v.pitch && list.map(() => v.pitch.lo + (v.pitch.hi - v.pitch.lo) * r());
    if (!quiet) process.stderr.write(`[diphone] ${v.dir ?? v.voice} (${v.speaker}${v.pitch ? `, pitch ${v.pitch.lo}-${v.pitch.hi} Hz` : ''}): ${list.length} words…\n`);
    // One Festival process per 40 words: a long run of utterances in one process can crash it.
    // Festival also crashes on a few (word, duration stretch) pairs (e.g. lp_diphone "a" at
    // 0.97): such a word is spoken again at stretch 1.
    let from = 0;
    let retried = -1;
    while (from < list.length) {
      const to = Math.min(list.length, from + 40);
      const scm = path.join(dir, 'make.scm');
      writeFileSync(scm, scheme(v.voice, list, dir, stretch, from, to, f0));
      const f = spawnSync('festival', ['-b', scm], { encoding: 'utf8' });
      rmSync(scm);
      let done = from;
      while (done < to && existsSync(path.join(dir, `${String(done).padStart(3, '0')}.segs`))) done++;
      if (done === to && f.status === 0) { from = to; continue; }
      if (retried === done) {
        throw new Error(`festival could not speak "${list[done]}" with ${v.voice} (package ${v.pkg}; run: bash scripts/setup.sh --train): status ${f.status ?? f.signal} ${(f.stderr ?? '').slice(-400)}`);
      }
      retried = done;
      stretch[done] = 1;
      from = done;
    }
    let seconds = 0;
    list.forEach((_, i) => {
      const id = String(i).padStart(3, '0');
      const wav = path.join(dir, `${id}.wav`);
      const raw = path.join(dir, `${id}.f32`);
      const s = spawnSync('sox', ['-D', wav, '-t', 'raw', '-e', 'floating-point', '-b', '32', '-c', '1', '-r', String(SAMPLE_RATE_HZ), raw]);
      if (s.status !== 0) throw new Error(`sox could not convert ${wav}: ${s.stderr}`);
      const segs = parseSegs(readFileSync(path.join(dir, `${id}.segs`), 'utf8'));
      writeFileSync(path.join(dir, `${id}.lab`), segs.map((g) => `${g.start.toFixed(4)} ${g.end.toFixed(4)} ${g.cls} ${g.phone}`).join('\n') + '\n');
      rmSync(wav);
      rmSync(path.join(dir, `${id}.segs`));
      seconds += readFileSync(raw).length / 4 / SAMPLE_RATE_HZ;
    });
    writeFileSync(stamp, key);
    manifest.voices.push({ ...v, words: list.length, seconds });
  }
  // The trainer reads every voice directory here: remove any left from another voice list.
  const names = new Set(voices.map((v) => v.dir ?? v.voice));
  for (const e of readdirSync(out, { withFileTypes: true })) {
    if (e.isDirectory() && !names.has(e.name)) rmSync(path.join(out, e.name), { recursive: true, force: true });
  }
  writeFileSync(path.join(out, 'manifest.json'), JSON.stringify(manifest, null, 1));
  return { dir: out, voices: manifest.voices };
}

/**
 * Reads the command line of `diphone-corpus.js` into {@link buildCorpus} options.
 * @param {string[]} argv arguments after the script name
 * @returns {{out: string, words: number, seed: number, quiet: boolean}}
 * @throws {UsageError} for an unknown or repeated flag, a missing value, or a count that is not a
 *   whole number in range
 */
export function parseCorpusArgs(argv) {
  const f = parseFlags(argv, { '--out': { value: 'string' }, '--words': { value: 'integer', min: 1 }, '--seed': { value: 'integer', min: 0 }, '--quiet': {} });
  return { out: path.resolve(f['--out'] ?? DEFAULT_DIR), words: f['--words'] ?? 300, seed: f['--seed'] ?? 1, quiet: f['--quiet'] === true };
}

if (process.argv[1] && fileURLToPath(import.meta.url) === path.resolve(process.argv[1])) {
  let opts;
  try {
    opts = parseCorpusArgs(process.argv.slice(2));
  } catch (e) {
    if (!(e instanceof UsageError)) throw e;
    process.stderr.write(`diphone-corpus: ${e.message}\nusage: node tools/lipsync/diphone-corpus.js [--out DIR] [--words N] [--seed S] [--quiet]\n`);
    process.exitCode = EXIT_USAGE;
  }
  if (opts) {
    const res = buildCorpus(opts);
    for (const v of res.voices) process.stderr.write(`[diphone] ${v.dir ?? v.voice}: ${v.words} words, ${v.seconds.toFixed(1)} s\n`);
  }
}
