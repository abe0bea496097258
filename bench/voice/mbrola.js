/**
 * Labelled real speech from MBROLA diphone voices, for development and evaluation only.
 *
 * Each MBROLA voice is a set of diphones cut from recordings of one real speaker. MBROLA is given
 * the phones with their durations (ms) and pitch points, so every phone boundary of the output is
 * known exactly: unlike the letter recordings in corpora.js, running speech here (consonants,
 * vowel-vowel hiatus, bilabial closures, pauses) comes with sample-exact labels.
 *
 * Licence: the MBROLA voices are for non-commercial use. The audio made here is kept under var/
 * (git-ignored), never committed, and never used to train shipped weights (docs/sources.md).
 * Only the voices of MBROLA_VOICES may be installed or used; every other MBROLA voice is reserved.
 *
 * CLI: `node bench/voice/mbrola.js [--split dev|eval|all]` installs, builds and prints a summary.
 * @module bench/voice/mbrola
 */
import { existsSync, mkdirSync, readFileSync, readdirSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseWav } from '../../tools/lipsync/wav.js';
import { seededRandom } from '../../protocol/seeded-random.js';

const REPO = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
/** Private MBROLA state: apt lists and .debs, extracted files, synthesis cache (all git-ignored). */
export const MBROLA_DIR = path.join(REPO, 'var', 'mbrola');
const APT_DIR = path.join(MBROLA_DIR, 'apt');
const ROOT_DIR = path.join(MBROLA_DIR, 'root');
const CACHE_DIR = path.join(MBROLA_DIR, 'cache');
/** The extracted program (it links only libc and libm, so it runs from there without LD paths). */
export const MBROLA_BIN = path.join(ROOT_DIR, 'usr', 'bin', 'mbrola');
const voiceDb = (voice) => path.join(ROOT_DIR, 'usr', 'share', 'mbrola', voice, voice);

/** Our five vowels, in enrolment order. */
export const VOWELS = Object.freeze(['a', 'i', 'u', 'e', 'o']);

const C13 = ['m', 'b', 'p', 't', 'd', 'k', 'g', 'n', 'l', 's', 'f', 'v', 'r'];
const C13R = ['m', 'b', 'p', 't', 'd', 'k', 'g', 'n', 'l', 's', 'f', 'v', 'R'];
// Spanish has no /v/ phone (the voices have no v diphones).
const C12ES = ['m', 'b', 'p', 't', 'd', 'k', 'g', 'n', 'l', 's', 'f', 'r'];
const AIUEO = { a: 'a', i: 'i', u: 'u', e: 'e', o: 'o' };
// German (and Hungarian) long vowels are the cardinal ones; the short ones are lax (I U E O).
const LONG = { a: 'a:', i: 'i:', u: 'u:', e: 'e:', o: 'o:' };

/**
 * A voice of the table.
 * @typedef {object} MbrolaVoice
 * @property {string} voice MBROLA name (also the Debian package `mbrola-<voice>`)
 * @property {string} lang BCP-47 language of the speaker
 * @property {'m'|'f'} sex from the voice's own documentation
 * @property {number} rateHz native output rate (checked against each synthesised file)
 * @property {number} f0 natural pitch used here (Hz)
 * @property {'dev'|'eval'} split
 * @property {{a:string,i:string,u:string,e:string,o:string}} vowels our vowel -> the voice's phone
 * @property {string[]} consonants the voice's phones used between vowels
 */

const V = (voice, lang, sex, rateHz, f0, split, vowels, consonants) =>
  Object.freeze({ voice, lang, sex, rateHz, f0, split, vowels: Object.freeze({ ...vowels }), consonants: Object.freeze([...consonants]) });

/**
 * The voices used, with a split fixed before any scoring: within each language the voices
 * alternate dev, eval, dev, ... in table order; the languages with one voice alternate among
 * themselves, alphabetically, from eval (af1 eval, ca1 dev, cz2 eval, ...), which makes 18 and
 * 18. Never change it after seeing results.
 * Phone symbols are from each voice's `mbrola -i` notes and were checked by synthesis (no
 * unknown diphone for any consonant-vowel, vowel-consonant, vowel-vowel or pause pair, except
 * the few that the generator avoids, see missingDiphones). Sexes are from the voices' notes.
 * @type {readonly MbrolaVoice[]}
 */
export const MBROLA_VOICES = Object.freeze([
  V('br1', 'pt-BR', 'm', 16000, 120, 'dev', AIUEO, C13),
  V('br3', 'pt-BR', 'm', 22050, 115, 'eval', AIUEO, C13),
  V('br4', 'pt-BR', 'f', 16000, 210, 'dev', AIUEO, C13),
  V('de1', 'de', 'f', 16000, 200, 'dev', LONG, C13R),
  V('de2', 'de', 'm', 16000, 115, 'eval', LONG, C13R),
  V('de3', 'de', 'f', 22050, 205, 'dev', LONG, C13R),
  V('de5', 'de', 'f', 22050, 195, 'eval', LONG, C13R),
  V('de6', 'de', 'm', 22050, 120, 'dev', LONG, C13R),
  V('de7', 'de', 'f', 22050, 210, 'eval', LONG, C13R),
  V('es3', 'es', 'f', 16000, 205, 'dev', AIUEO, C12ES),
  V('es4', 'es', 'm', 16000, 125, 'eval', AIUEO, C12ES),
  V('fr2', 'fr', 'f', 22050, 220, 'dev', AIUEO, C13R),
  V('fr3', 'fr', 'm', 16000, 115, 'eval', AIUEO, C13R),
  V('fr4', 'fr', 'f', 22050, 200, 'dev', AIUEO, C13R),
  V('fr5', 'fr', 'm', 16000, 120, 'eval', AIUEO, C13R),
  V('fr6', 'fr', 'm', 16000, 125, 'dev', AIUEO, C13R),
  V('fr7', 'fr', 'm', 16000, 118, 'eval', AIUEO, C13R),
  // Italian: the stressed vowels (A2 ...) and the voices' upper-case consonant names.
  V('it1', 'it', 'm', 16000, 120, 'dev', { a: 'A2', i: 'I2', u: 'U2', e: 'E2', o: 'O2' }, ['M', 'B', 'P', 'T', 'D', 'K', 'G', 'N', 'L', 'S', 'F', 'V', 'R']),
  V('it2', 'it', 'f', 16000, 200, 'eval', { a: 'A2', i: 'I2', u: 'U2', e: 'E2', o: 'O2' }, ['M', 'B', 'P', 'T', 'D', 'K', 'G', 'N', 'L', 'S', 'F', 'V', 'R']),
  V('mx1', 'es-MX', 'm', 16000, 118, 'dev', AIUEO, C12ES),
  V('mx2', 'es-MX', 'm', 16000, 128, 'eval', AIUEO, C12ES),
  V('nl2', 'nl', 'm', 16000, 115, 'dev', AIUEO, C13),
  V('nl3', 'nl', 'f', 16000, 205, 'eval', AIUEO, C13),
  // Swedish: short a is the open front [a] (long A: is back); long i: u: e: o: are cardinal.
  V('sw1', 'sv', 'm', 16000, 120, 'dev', { a: 'a', i: 'i:', u: 'u:', e: 'e:', o: 'o:' }, C13),
  V('sw2', 'sv', 'f', 16000, 210, 'eval', { a: 'a', i: 'i:', u: 'u:', e: 'e:', o: 'o:' }, C13),
  // Turkish: these voices write i as I (their @ is the back unrounded vowel).
  V('tr1', 'tr', 'm', 16000, 120, 'dev', { ...AIUEO, i: 'I' }, C13),
  V('tr2', 'tr', 'f', 22050, 210, 'eval', { ...AIUEO, i: 'I' }, C13),
  // The languages with one voice, alphabetically, alternating from eval (18 voices each side).
  V('af1', 'af', 'm', 16000, 122, 'eval', AIUEO, C13),
  V('ca1', 'fr-CA', 'm', 16000, 112, 'dev', AIUEO, C13R),
  // Czech short i is lax; long i: is the cardinal one.
  V('cz2', 'cs', 'm', 16000, 125, 'eval', { ...AIUEO, i: 'i:' }, C13),
  // Estonian: the notes write A, but the voice's a is named a.
  V('ee1', 'et', 'm', 16000, 115, 'dev', AIUEO, C13),
  V('gr2', 'el', 'm', 22050, 125, 'eval', AIUEO, C13),
  // Hungarian short a is rounded [ɒ] and short e is [ɛ]: the long vowels are the cardinal ones.
  V('hu1', 'hu', 'f', 16000, 200, 'dev', LONG, C13),
  V('pl1', 'pl', 'f', 16000, 210, 'eval', AIUEO, C13),
  V('pt1', 'pt', 'f', 22050, 215, 'dev', AIUEO, C13),
  V('ro1', 'ro', 'm', 16000, 110, 'eval', AIUEO, C13),
]);
const BY_NAME = new Map(MBROLA_VOICES.map((v) => [v.voice, v]));

/** True for a bilabial phone symbol of the table (m b p, upper case in the Italian voices). */
export const isBilabial = (phone) => /^[mbp]$/i.test(phone);

// ---------------------------------------------------------------------------------------------
// Installation

/**
 * The Debian mirror the system uses, read from its deb822 sources (`URIs:` of an enabled `deb`
 * stanza for bookworm), else from one-line `deb` entries. Read at run time so that nothing here
 * names a host.
 * @returns {string}
 */
export function systemMirror() {
  const dir = '/etc/apt/sources.list.d';
  const files = existsSync(dir) ? readdirSync(dir).filter((f) => f.endsWith('.sources')).map((f) => path.join(dir, f)) : [];
  for (const f of files) {
    for (const stanza of readFileSync(f, 'utf8').split(/\n\s*\n/)) {
      const field = (k) => (stanza.match(new RegExp(`^${k}:\\s*(.+)$`, 'mi')) || [])[1]?.trim().split(/\s+/) ?? [];
      if (field('Enabled')[0]?.toLowerCase() === 'no') continue;
      if (field('Types').includes('deb') && field('Suites').includes('bookworm') && field('URIs').length) return field('URIs')[0];
    }
  }
  const lists = ['/etc/apt/sources.list', ...(existsSync(dir) ? readdirSync(dir).filter((f) => f.endsWith('.list')).map((f) => path.join(dir, f)) : [])];
  for (const f of lists.filter(existsSync)) {
    const m = readFileSync(f, 'utf8').match(/^deb\s+(?:\[[^\]]*\]\s+)?(\S+)\s+bookworm\s/m);
    if (m) return m[1];
  }
  throw new Error('no Debian bookworm mirror found in /etc/apt/sources.list.d or /etc/apt/sources.list');
}

function sh(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { encoding: 'utf8', maxBuffer: 1 << 26, ...opts });
  if (r.error) return { ok: false, out: String(r.error.message) };
  return { ok: r.status === 0, out: `${r.stdout ?? ''}${r.stderr ?? ''}`.trim() };
}

/**
 * Installs the MBROLA program and the given voices into var/mbrola/root from Debian's contrib
 * and non-free components, through a private apt state (var/mbrola/apt) that never touches the
 * system's sources or /usr/share/mbrola. Only explicitly named packages are downloaded.
 * Idempotent: what is already extracted is skipped without any network access.
 * @param {{voices?: string[], quiet?: boolean}} [opts] voices default to all of MBROLA_VOICES
 * @returns {{bin: string, installed: string[], failed: {voice: string, error: string}[]}}
 * @throws {Error} when a voice is not in MBROLA_VOICES, or the program itself cannot be installed
 */
export function installMbrola({ voices = MBROLA_VOICES.map((v) => v.voice), quiet = false } = {}) {
  for (const v of voices) if (!BY_NAME.has(v)) throw new Error(`MBROLA voice "${v}" is not one of MBROLA_VOICES; only those may be installed`);
  const log = (s) => quiet || console.error(`[mbrola] ${s}`);
  const want = [...(existsSync(MBROLA_BIN) ? [] : ['mbrola']), ...voices.filter((v) => !existsSync(voiceDb(v))).map((v) => `mbrola-${v}`)];
  const failed = [];
  if (want.length) {
    mkdirSync(path.join(APT_DIR, 'lists', 'partial'), { recursive: true });
    mkdirSync(path.join(APT_DIR, 'cache', 'archives', 'partial'), { recursive: true });
    mkdirSync(ROOT_DIR, { recursive: true });
    const O = ['-o', `Dir::Etc::SourceList=${path.join(APT_DIR, 'sources.list')}`, '-o', 'Dir::Etc::SourceParts=/dev/null',
      '-o', `Dir::State::Lists=${path.join(APT_DIR, 'lists')}`, '-o', `Dir::Cache=${path.join(APT_DIR, 'cache')}`, '-o', 'APT::Sandbox::User=root'];
    const debOf = (pkg) => readdirSync(APT_DIR).find((f) => f.startsWith(`${pkg}_`) && f.endsWith('.deb'));
    const missing = want.filter((p) => !debOf(p));
    if (missing.length) {
      writeFileSync(path.join(APT_DIR, 'sources.list'), `deb ${systemMirror()} bookworm contrib non-free\n`);
      log(`apt-get update (contrib non-free), then download ${missing.join(' ')}`);
      const up = sh('apt-get', [...O, 'update']);
      const upError = `apt-get update of the private contrib/non-free lists failed (network?): ${up.out.slice(-800)}`;
      if (!up.ok && missing.includes('mbrola')) throw new Error(`MBROLA: ${upError}`);
      // Without lists the missing voices fail (reported); the installed ones still serve.
      if (!up.ok) failed.push(...missing.map((p) => ({ voice: p.slice(7), error: upError })));
      // One call for all; if it fails, one call per package tells which ones cannot be had.
      else if (!sh('apt-get', [...O, 'download', ...missing], { cwd: APT_DIR }).ok) {
        for (const p of missing) {
          const r = sh('apt-get', [...O, 'download', p], { cwd: APT_DIR });
          if (!r.ok) {
            if (p === 'mbrola') throw new Error(`MBROLA: download of the program (package mbrola) failed:\n${r.out.slice(-1500)}`);
            failed.push({ voice: p.slice(7), error: `download of ${p} failed: ${r.out.split('\n').slice(-2).join(' ')}` });
          }
        }
      }
    }
    for (const p of want) {
      const deb = debOf(p);
      if (!deb) continue;
      const r = sh('dpkg-deb', ['-x', path.join(APT_DIR, deb), ROOT_DIR]);
      if (!r.ok) {
        if (p === 'mbrola') throw new Error(`MBROLA: dpkg-deb -x ${deb} failed: ${r.out}`);
        failed.push({ voice: p.slice(7), error: `dpkg-deb -x ${deb} failed: ${r.out}` });
      } else log(`extracted ${deb}`);
    }
  }
  if (!existsSync(MBROLA_BIN)) throw new Error(`MBROLA: ${MBROLA_BIN} missing after extraction`);
  for (const v of voices) {
    if (!existsSync(voiceDb(v)) && !failed.some((f) => f.voice === v)) failed.push({ voice: v, error: `voice file ${voiceDb(v)} missing after extraction` });
  }
  return { bin: MBROLA_BIN, installed: voices.filter((v) => existsSync(voiceDb(v))), failed };
}

// ---------------------------------------------------------------------------------------------
// Synthesis

/**
 * Samples of each phone as MBROLA makes them: it truncates each phone's duration to whole
 * samples (measured at 22.05 kHz: 99 ms phones drift by 0.95 sample each when labels are
 * rounded from the running total, 101 ms ones by none), so the labels truncate per phone too.
 * @param {MbrolaVoice} v
 * @param {Pho[]} phones
 * @returns {number[]}
 */
export const phoneSamples = (v, phones) => phones.map((p) => Math.floor((p.ms * v.rateHz) / 1000));
const hash = (s) => createHash('sha1').update(s).digest('hex').slice(0, 16);
// MBROLA drops up to about a pitch period at the end of a file; it does not drift inside one
// (measured: the vowel-to-pause boundaries of a 60 s file stay within 3 ms). Accept up to this
// much and pad or cut the end (always a pause) so that the labels hold exactly.
const LENGTH_TOLERANCE_S = 0.02;

/**
 * One phone of a .pho file.
 * @typedef {object} Pho
 * @property {string} phone the voice's symbol ('_' = pause)
 * @property {number} ms integer duration
 * @property {[number, number][]} [pitch] (percent of the phone, Hz) points
 */

/** The .pho text of a phone list. */
export function phoText(phones) {
  return `${phones.map((p) => [p.phone, p.ms, ...(p.pitch ?? []).flatMap(([q, f]) => [Math.round(q), Math.round(f)])].join(' ')).join('\n')}\n`;
}

/**
 * Synthesises a phone list with one voice (cached in var/mbrola/cache/<voice>/ by the hash of
 * the .pho text). Unknown diphones are fatal (no -e), so no silently replaced phone can slip in.
 * @param {MbrolaVoice} v
 * @param {Pho[]} phones
 * @returns {{samples: Float32Array, lengthErrorMs: number}} exactly sum(ms) long at v.rateHz
 */
function synth(v, phones) {
  const text = phoText(phones);
  const dir = path.join(CACHE_DIR, v.voice);
  const wav = path.join(dir, `${hash(text)}.wav`);
  if (!existsSync(wav)) {
    mkdirSync(dir, { recursive: true });
    const pho = `${wav}.pho`;
    // A per-process temporary name: two builds at once must not write into one file.
    const tmp = `${wav}.${process.pid}.tmp.wav`;
    writeFileSync(pho, text);
    // Some voices clip at full volume ("Saturation on x-y"): retry quieter rather than keep clipping.
    let r;
    for (const vol of [1, 0.6, 0.35]) {
      r = sh(MBROLA_BIN, ['-v', String(vol), voiceDb(v.voice), pho, tmp]);
      if (!r.ok) throw new Error(`mbrola ${v.voice} failed: ${r.out.slice(0, 400)}`);
      if (!/Saturation/.test(r.out)) break;
    }
    if (r.out && !/^(Saturation[^\n]*\n?)*$/.test(r.out)) throw new Error(`mbrola ${v.voice} warned: ${r.out.slice(0, 400)}`);
    renameSync(tmp, wav);
  }
  const w = parseWav(readFileSync(wav));
  if (w.sampleRateHz !== v.rateHz) throw new Error(`${v.voice}: mbrola wrote ${w.sampleRateHz} Hz, the table says ${v.rateHz}`);
  const want = phoneSamples(v, phones).reduce((s, n) => s + n, 0);
  const err = w.samples.length - want;
  if (Math.abs(err) > LENGTH_TOLERANCE_S * v.rateHz) throw new Error(`${v.voice}: output is ${w.samples.length} samples, the phones sum to ${want}`);
  const samples = new Float32Array(want);
  samples.set(w.samples.subarray(0, want));
  return { samples, lengthErrorMs: (1000 * err) / v.rateHz };
}

/** The synthesis of a phone list, for other benches (bench/voice/prosody.bench.js). */
export { synth as synthPlan };

/**
 * Diphones of the voice that MBROLA does not know, among all pairs of the pause, the voice's five
 * vowels and its consonants (found by one `mbrola -e` run over every pair; cached). E.g. German
 * has no word-final d g (final devoicing), the Brazilian voices no final m n l.
 * @param {MbrolaVoice} v
 * @returns {Set<string>} 'x-y' names
 */
export function missingDiphones(v) {
  const syms = ['_', ...VOWELS.map((k) => v.vowels[k]), ...v.consonants];
  const text = `${syms.flatMap((x) => syms.flatMap((y) => [`${x} 80 50 150`, `${y} 80 50 150`])).join('\n')}\n`;
  const dir = path.join(CACHE_DIR, v.voice);
  const file = path.join(dir, `missing-${hash(text)}.json`);
  if (!existsSync(file)) {
    mkdirSync(dir, { recursive: true });
    writeFileSync(`${file}.pho`, text);
    const r = sh(MBROLA_BIN, ['-e', voiceDb(v.voice), `${file}.pho`, `${file}.wav`]);
    if (!r.ok) throw new Error(`mbrola -e ${v.voice} (diphone probe) failed: ${r.out.slice(0, 400)}`);
    rmSync(`${file}.wav`, { force: true });
    writeFileSync(file, JSON.stringify([...r.out.matchAll(/Warning: (\S+-\S+) unknown/g)].map((m) => m[1])));
  }
  return new Set(JSON.parse(readFileSync(file, 'utf8')));
}

// ---------------------------------------------------------------------------------------------
// Utterances

const seedOf = (seed, voice) => [...voice].reduce((h, c) => Math.imul(h ^ c.charCodeAt(0), 0x01000193) >>> 0, (0x811c9dc5 ^ seed) >>> 0);
// Syllable shapes of the test words; VV = a hiatus of two different vowels (e.g. "ai", "eo").
const WORD_SHAPES = ['CV', 'CVC', 'VCV', 'CVCV', 'CVCVCV', 'CVV', 'CVVCV', 'VCVV'];
const clsOf = (v, phone) => {
  if (phone === '_') return 'sil';
  const k = VOWELS.find((x) => v.vowels[x] === phone);
  return k ?? (isBilabial(phone) ? 'lab' : 'cons');
};

/**
 * The phone lists of the test utterances of one voice: `n` utterances of 3-6 words, each word
 * of one of WORD_SHAPES, words separated by 50-150 ms pauses or run together, 200 ms of pause
 * at each end (so that two joined utterances have 0.4 s between them). Every diphone is one the
 * voice has (words are redrawn otherwise). Pitch: the voice's F0 scaled 0.8-1.25 per utterance,
 * falling, rising or rise-fall. Deterministic from (seed, voice).
 * @param {MbrolaVoice} v
 * @param {number} n
 * @param {number} seed
 * @returns {{phones: Pho[], words: [number, number][]}[]} words: [first, last+1] phone indices
 */
export function utterancePlans(v, n, seed) {
  const rnd = seededRandom(seedOf(seed, v.voice));
  const pick = (a) => a[Math.floor(rnd() * a.length)];
  const missing = missingDiphones(v);
  const vowels = VOWELS.map((k) => v.vowels[k]);
  const labs = v.consonants.filter(isBilabial);
  const others = v.consonants.filter((c) => !isBilabial(c));
  const ok = (a, b) => !missing.has(`${a}-${b}`);
  const word = () => {
    for (;;) {
      const shape = pick(WORD_SHAPES);
      const out = [];
      for (const ch of shape) {
        // A third of the consonants bilabial: closures are what the mouth must show.
        if (ch === 'C') out.push(labs.length && rnd() < 0.35 ? pick(labs) : pick(others));
        else {
          let x = pick(vowels);
          while (out.length && x === out[out.length - 1]) x = pick(vowels);
          out.push(x);
        }
      }
      if (out.every((p, i) => i === 0 || ok(out[i - 1], p))) return out;
    }
  };
  const plans = [];
  for (let u = 0; u < n; u++) {
    const base = v.f0 * (0.8 + 0.45 * rnd());
    const contour = pick(['fall', 'rise', 'risefall', 'fall']);
    const seq = [{ phone: '_', ms: 200 }];
    const words = [];
    const nWords = 3 + Math.floor(rnd() * 4);
    for (let w = 0; w < nWords; w++) {
      let ph;
      let pause = false;
      for (let tries = 0; ; tries++) {
        ph = word();
        const prev = seq[seq.length - 1].phone;
        pause = w > 0 && (rnd() < 0.5 || !ok(prev, ph[0]));
        const before = pause ? '_' : prev;
        const last = w === nWords - 1;
        if ((!pause || ok(prev, '_')) && ok(before, ph[0]) && (!last || ok(ph[ph.length - 1], '_'))) break;
        if (tries > 500) throw new Error(`${v.voice}: cannot draw a word that fits its diphones`);
      }
      if (pause) seq.push({ phone: '_', ms: 50 + Math.floor(rnd() * 101) });
      const first = seq.length;
      ph.forEach((p, i) => {
        const vowel = vowels.includes(p);
        // Utterance-final vowels lengthen; vowels 60-200 ms, consonants 40-120 ms.
        const finalV = vowel && w === nWords - 1 && i === ph.length - 1;
        const ms = vowel ? (finalV ? 140 + Math.floor(rnd() * 61) : 60 + Math.floor(rnd() * 121)) : 40 + Math.floor(rnd() * 81);
        seq.push({ phone: p, ms });
      });
      words.push([first, seq.length]);
    }
    seq.push({ phone: '_', ms: 200 });
    // Pitch points at each voiced phone's middle, from the contour over the utterance's time.
    const total = seq.reduce((s, p) => s + p.ms, 0);
    let t = 0;
    for (const p of seq) {
      const x = (t + p.ms / 2) / total;
      t += p.ms;
      if (p.phone === '_') continue;
      const shape = contour === 'fall' ? 1.1 - 0.2 * x : contour === 'rise' ? 0.92 + 0.18 * x : 0.95 + 0.15 * Math.sin(Math.PI * x);
      p.pitch = [[50, base * shape * (0.97 + 0.06 * rnd())]];
    }
    plans.push({ phones: seq, words });
  }
  return plans;
}

/**
 * The enrolment phone list: 0.5 s pause, then a i u e o each held 0.7-0.9 s with 0.5 s pause
 * between and after, gently falling in pitch around the voice's F0.
 * @param {MbrolaVoice} v
 * @param {number} seed
 * @returns {Pho[]}
 */
export function enrolmentPlan(v, seed) {
  const rnd = seededRandom(seedOf(seed + 7919, v.voice));
  const seq = [{ phone: '_', ms: 500 }];
  VOWELS.forEach((k, i) => {
    const f = v.f0 * (1.04 - 0.02 * i);
    seq.push({ phone: v.vowels[k], ms: 700 + Math.floor(rnd() * 201), pitch: [[0, f * 1.03], [100, f * 0.95]] }, { phone: '_', ms: 500 });
  });
  return seq;
}

/**
 * Labelled phones in samples from a phone list (boundaries as MBROLA makes them, phoneSamples).
 * @returns {{start: number, end: number, phone: string, cls: string}[]}
 */
function labelPhones(v, phones, offset = 0) {
  const n = phoneSamples(v, phones);
  let at = offset;
  return phones.map((p, i) => ({ start: at, end: (at += n[i]), phone: p.phone, cls: clsOf(v, p.phone) }));
}

/**
 * One voice's corpus item (see mbrolaCorpus).
 * @param {MbrolaVoice} v
 * @param {number} utterances
 * @param {number} seed
 */
export function mbrolaItem(v, utterances = 12, seed = 1) {
  const en = enrolmentPlan(v, seed);
  const enroll = synth(v, en);
  const parts = [];
  const phones = [];
  const spans = [];
  let at = 0;
  let lengthErrorMs = Math.abs(enroll.lengthErrorMs);
  for (const plan of utterancePlans(v, utterances, seed)) {
    const s = synth(v, plan.phones);
    lengthErrorMs = Math.max(lengthErrorMs, Math.abs(s.lengthErrorMs));
    const lab = labelPhones(v, plan.phones, at);
    for (const [a, b] of plan.words) {
      for (let i = a; i < b; i++) {
        if (VOWELS.includes(lab[i].cls)) spans.push({ label: lab[i].cls, start: lab[i].start, end: lab[i].end, tokenStart: lab[a].start, tokenEnd: lab[b - 1].end });
      }
    }
    for (const p of lab) {
      // The trailing and leading pauses of two utterances make one 0.4 s 'sil' phone.
      const last = phones[phones.length - 1];
      if (last && last.cls === 'sil' && p.cls === 'sil' && last.end === p.start) last.end = p.end;
      else phones.push(p);
    }
    parts.push(s.samples);
    at += s.samples.length;
  }
  const test = new Float32Array(at);
  let p = 0;
  for (const s of parts) { test.set(s, p); p += s.length; }
  return {
    name: `mbrola-${v.voice}`, speaker: `mbrola-${v.voice}`, voice: v.voice, lang: v.lang, sex: v.sex, split: v.split, rateHz: v.rateHz,
    enroll: enroll.samples, enrollPhones: labelPhones(v, en), test, phones, spans, utterances, lengthErrorMs,
  };
}

/**
 * Builds the labelled corpus of one split: one item per voice, with
 * {name, speaker, voice, lang, sex, split, rateHz, enroll, enrollPhones, test, phones, spans,
 * utterances, lengthErrorMs}. `phones` label `test` in input samples ({start, end, phone, cls},
 * cls one of a i u e o sil lab cons; lab = m b p); `spans` are the vowels with the word around
 * each (tokenStart, tokenEnd), as in bench/voice/corpora.js. Voices that fail to install or
 * synthesise are reported on stderr (even when quiet) and listed in the array's `failed`.
 * @param {{split?: 'dev'|'eval'|'all', utterances?: number, seed?: number, quiet?: boolean}} [opts]
 * @returns {object[] & {failed: {voice: string, error: string}[]}}
 */
export function mbrolaCorpus({ split = 'dev', utterances = 12, seed = 1, quiet = false } = {}) {
  if (!['dev', 'eval', 'all'].includes(split)) throw new Error(`split must be dev, eval or all, not ${split}`);
  if (!(utterances >= 10)) throw new Error(`at least 10 utterances per voice (got ${utterances})`);
  const voices = MBROLA_VOICES.filter((v) => split === 'all' || v.split === split);
  const { failed } = installMbrola({ voices: voices.map((v) => v.voice), quiet });
  const out = [];
  for (const v of voices) {
    if (failed.some((f) => f.voice === v.voice)) continue;
    try {
      out.push(mbrolaItem(v, utterances, seed));
    } catch (e) {
      failed.push({ voice: v.voice, error: String(e.message ?? e) });
    }
  }
  for (const f of failed) console.error(`[mbrola] voice ${f.voice} skipped: ${f.error}`);
  return Object.assign(out, { failed });
}

// ---------------------------------------------------------------------------------------------
// Labels

const MARGIN_S = 0.02;
const HALF_WINDOW_S = 0.016;

/**
 * Frame labels from labelled phones. For a frame centred at t (its window t +- 16 ms):
 * t inside a vowel phone and more than 20 ms from both of its ends -> that vowel; else the whole
 * window inside a 'sil' phone and more than 20 ms from both of its ends -> 'closed'; else null
 * (not scored: consonants, and the edges where the phones blend).
 * @param {{start: number, end: number, cls: string}[]} phones sorted, in samples
 * @param {ArrayLike<number>} centresSec frame centres (s)
 * @param {number} rateHz
 * @returns {(string|null)[]}
 */
export function frameLabelsFromPhones(phones, centresSec, rateHz) {
  const m = MARGIN_S * rateHz;
  const h = HALF_WINDOW_S * rateHz;
  return Array.from(centresSec, (t) => {
    const x = t * rateHz;
    let lo = 0;
    let hi = phones.length - 1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (phones[mid].end <= x) lo = mid + 1;
      else if (phones[mid].start > x) hi = mid - 1;
      else {
        const p = phones[mid];
        if (VOWELS.includes(p.cls)) return x - p.start > m && p.end - x > m ? p.cls : null;
        if (p.cls === 'sil') return x - h - p.start > m && p.end - (x + h) > m ? 'closed' : null;
        return null;
      }
    }
    return null;
  });
}

/**
 * The bilabial phones (m b p: the lips closed) as sample spans.
 * @param {{start: number, end: number, cls: string}[]} phones
 * @returns {{start: number, end: number}[]}
 */
export function bilabialSpans(phones) {
  return phones.filter((p) => p.cls === 'lab').map(({ start, end }) => ({ start, end }));
}

/** Confusion columns of {@link scoreItem}: our five vowels, closed, and any other decision. */
export const SCORE_OUTPUTS = Object.freeze([...VOWELS, 'closed', 'other']);

/**
 * Scores one system's decisions on one labelled item, the one rule for ours and the peers:
 * every vowel frame (and its confusion), every silence frame (must be closed), and every
 * bilabial (m b p), which counts as closed when at least one frame inside it shows the lips closed.
 * @param {{t:number, vowel:string}[]} frames decisions, `t` the frame centre (s)
 * @param {{phones:object[], rateHz:number}} it
 * @param {object} [o]
 * @param {(f: object) => boolean} [o.closed] whether a frame shows the lips closed (default: `vowel` closed)
 * @returns {{ok:number, n:number, closedOk:number, closedN:number, labOk:number, labN:number, conf:Record<string, Record<string, number>>}}
 */
export function scoreItem(frames, it, { closed = (f) => f.vowel === 'closed' } = {}) {
  const labels = frameLabelsFromPhones(it.phones, frames.map((f) => f.t), it.rateHz);
  const s = emptyScore();
  frames.forEach((f, i) => {
    const l = labels[i];
    if (!l) return;
    if (l === 'closed') { s.closedN++; s.closedOk += f.vowel === 'closed'; return; }
    s.n++;
    s.ok += f.vowel === l;
    s.conf[l][SCORE_OUTPUTS.includes(f.vowel) ? f.vowel : 'other']++;
  });
  for (const b of bilabialSpans(it.phones)) {
    const a = b.start / it.rateHz;
    const e = b.end / it.rateHz;
    const inside = frames.filter((f) => f.t >= a && f.t < e);
    if (!inside.length) continue;
    s.labN++;
    s.labOk += inside.some(closed);
  }
  return s;
}

/** An empty {@link scoreItem} total. */
export function emptyScore() {
  return { ok: 0, n: 0, closedOk: 0, closedN: 0, labOk: 0, labN: 0, conf: Object.fromEntries(VOWELS.map((t) => [t, Object.fromEntries(SCORE_OUTPUTS.map((p) => [p, 0]))])) };
}

// ---------------------------------------------------------------------------------------------
// CLI: build and check

/**
 * Checks of one item, without listening: the labels cover the audio exactly, the mean energy
 * inside pauses (20 ms from their ends) is far below that inside vowels, and where a vowel meets
 * a pause the level falls 25 dB below the vowel's within a few ms of the label.
 * @param {object} it an item of mbrolaCorpus
 * @returns {{seconds: number, vowelFrames: number, closedFrames: number, labPhones: number, silDb: number, offsetMs: number}}
 */
export function checkItem(it) {
  const r = it.rateHz;
  if (it.phones[it.phones.length - 1].end !== it.test.length || it.phones[0].start !== 0) throw new Error(`${it.name}: labels do not cover the audio`);
  for (let i = 1; i < it.phones.length; i++) if (it.phones[i].start !== it.phones[i - 1].end) throw new Error(`${it.name}: gap in labels at ${i}`);
  const energy = (a, b) => { let s = 0; for (let i = a; i < b; i++) s += it.test[i] * it.test[i]; return s / Math.max(1, b - a); };
  const m = Math.round(MARGIN_S * r);
  let vE = 0, vN = 0, sE = 0, sN = 0;
  const offsets = [];
  it.phones.forEach((p, i) => {
    if (p.end - p.start <= 2 * m) return;
    if (VOWELS.includes(p.cls)) { vE += energy(p.start + m, p.end - m) * (p.end - p.start - 2 * m); vN += p.end - p.start - 2 * m; }
    if (p.cls === 'sil') { sE += energy(p.start + m, p.end - m) * (p.end - p.start - 2 * m); sN += p.end - p.start - 2 * m; }
    const next = it.phones[i + 1];
    if (VOWELS.includes(p.cls) && next?.cls === 'sil') {
      const ref = energy(p.start + m, p.end - m);
      const w = Math.round(0.005 * r);
      let k = p.end - m;
      while (k < next.end - w && energy(k, k + w) > ref * 10 ** -2.5) k += w >> 1;
      offsets.push((1000 * (k - p.end)) / r);
    }
  });
  offsets.sort((a, b) => a - b);
  const centres = Array.from({ length: Math.floor(it.test.length / r / 0.01) }, (_, i) => i * 0.01);
  const labels = frameLabelsFromPhones(it.phones, centres, r);
  return {
    seconds: it.test.length / r,
    vowelFrames: labels.filter((l) => l && l !== 'closed').length,
    closedFrames: labels.filter((l) => l === 'closed').length,
    labPhones: bilabialSpans(it.phones).length,
    silDb: 10 * Math.log10((sE / sN + 1e-20) / (vE / vN)),
    offsetMs: offsets.length ? offsets[offsets.length >> 1] : NaN,
  };
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const i = process.argv.indexOf('--split');
  const split = i > 0 ? process.argv[i + 1] : 'all';
  const t0 = Date.now();
  const items = mbrolaCorpus({ split });
  const secs = ((Date.now() - t0) / 1000).toFixed(1);
  console.log('voice  lang   sex split  rate   utts  test s  enrol s  vowel fr  closed fr  lab  sil dB  v>sil ms  len err ms');
  for (const it of items) {
    const c = checkItem(it);
    console.log([it.voice.padEnd(6), it.lang.padEnd(6), it.sex.padEnd(3), it.split.padEnd(5), String(it.rateHz).padEnd(6), String(it.utterances).padStart(4),
      c.seconds.toFixed(1).padStart(7), (it.enroll.length / it.rateHz).toFixed(1).padStart(8), String(c.vowelFrames).padStart(9), String(c.closedFrames).padStart(10),
      String(c.labPhones).padStart(4), c.silDb.toFixed(0).padStart(7), c.offsetMs.toFixed(1).padStart(9), it.lengthErrorMs.toFixed(1).padStart(11)].join(' '));
  }
  console.log(`${items.length} voices (${items.failed.length} failed) in ${secs} s; vowel/closed frames at 10 ms centres`);
  if (items.failed.length) process.exitCode = 1;
}
