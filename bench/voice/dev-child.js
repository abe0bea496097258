#!/usr/bin/env node
/**
 * Development child — NOT the evaluation: the Czech boy's diphone voice (Festival czech_krb, a
 * real boy's recordings) speaking 200 nonsense words of a word list of its own (seed 7, not the
 * training list), once at his own pitch and once at a young child's pitch (each word falling
 * from 280-460 Hz). Enrolment: his bare a, i, u, e, o; test: every other word, labelled with
 * Festival's phone timings. Scores are only meaningful for weights trained without czech_krb
 * (`node tools/lipsync/train.js --diphone DIR` with a corpus that leaves him out).
 * Usage: node bench/voice/dev-child.js [WEIGHTS.vxw ...]
 * @module bench/voice/dev-child
 */
import { readFileSync, readdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { DIPHONE_VOICES, buildCorpus } from '../../tools/lipsync/diphone-corpus.js';
import { DEFAULTS } from '../../tools/lipsync/analysis.js';
import { join } from './corpora.js';
import { evaluate } from './eval.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const OUT = path.join(ROOT, 'var/voice-dev/child');
const V = ['a', 'i', 'u', 'e', 'o'];
const RATE = 16000;
const BOY = DIPHONE_VOICES.find((v) => v.voice === 'czech_krb');
const SETS = [
  { ...BOY, dir: 'own-pitch', words: 200, seed: 7 },
  { ...BOY, dir: 'child-pitch', words: 200, seed: 7, pitch: { lo: 280, hi: 460 } },
];

function readWords(dir) {
  return readdirSync(dir).filter((f) => f.endsWith('.lab')).sort().map((f) => {
    const phones = readFileSync(path.join(dir, f), 'utf8').trim().split('\n').map((l) => {
      const [s, e, c] = l.split(' ');
      return { s: Number(s), e: Number(e), c };
    });
    const b = readFileSync(path.join(dir, f.replace('.lab', '.f32')));
    return { phones, audio: new Float32Array(b.buffer, b.byteOffset, b.length / 4) };
  });
}

/** A word cut to its phones (40 ms margins) as a segment for {@link join}, one span per vowel. */
function segment(w) {
  const voiced = w.phones.filter((p) => p.c !== 'sil');
  const a = Math.max(0, Math.floor((voiced[0].s - 0.04) * RATE));
  const z = Math.min(w.audio.length, Math.ceil((voiced[voiced.length - 1].e + 0.04) * RATE));
  const vowels = w.phones.filter((p) => V.includes(p.c)).map((p) => ({ label: p.c, start: p.s * RATE - a, end: p.e * RATE - a }));
  return { label: vowels[0]?.label, samples: w.audio.subarray(a, z), vowels };
}

function item(name, dir) {
  const words = readWords(dir);
  const bare = V.map((v) => words.find((w) => {
    const voiced = w.phones.filter((p) => p.c !== 'sil');
    return voiced.length === 1 && voiced[0].c === v;
  }));
  if (bare.some((w) => !w)) throw new Error(`${dir}: a bare vowel is missing`);
  const test = join(words.filter((w) => !bare.includes(w) && w.phones.some((p) => V.includes(p.c))).map(segment), RATE, 0.3);
  return { name, rateHz: RATE, enroll: join(bare.map(segment), RATE, 0.35).samples, test: test.samples, spans: test.spans };
}

buildCorpus({ out: OUT, voices: SETS, quiet: true });
const items = SETS.map((s) => item(s.dir, path.join(OUT, s.dir)));
const args = process.argv.slice(2);
for (const file of args.length ? args : [DEFAULTS.weights]) {
  const weights = new Uint8Array(readFileSync(file));
  const parts = items.map((it) => {
    const { res } = evaluate([it], { weights });
    const pct = (k) => (100 * res[k].vowelOk / res[k].vowelN).toFixed(1);
    return `${it.name} ${pct('generic')} / ${pct('select')} / ${pct('finetune')} % (${res.generic.vowelN} frames)`;
  });
  console.log(`${file}: development child (generic / select / fine-tune): ${parts.join('; ')}`);
}
