import { test } from 'node:test';
import assert from 'node:assert/strict';
import { frameLabels } from '../../bench/voice/eval.js';
import { existsSync, readFileSync, readdirSync } from 'node:fs';
import path from 'node:path';
import { ASTERISK_WORDS, KLETTRES_DIR, KLETTRES_VOICES, cvVowel, vowelNuclei, wordVowels, join, klettresPlan, parseKlettresSounds, trimSilence } from '../../bench/voice/corpora.js';

test('join places segments between gaps and reports their spans', () => {
  const { samples, spans } = join([{ label: 'a', samples: new Float32Array(10).fill(1) }, { label: 'o', samples: new Float32Array(5).fill(2) }], 100, 0.03);
  assert.equal(samples.length, 3 + 10 + 3 + 5 + 3);
  assert.deepEqual(spans, [{ label: 'a', start: 3, end: 13, tokenStart: 3 }, { label: 'o', start: 16, end: 21, tokenStart: 16 }]);
  assert.equal(samples[2], 0);
  assert.equal(samples[3], 1);
  assert.equal(samples[16], 2);
});

test('frame labels: inside a vowel (30 ms clear) -> vowel; clear silence -> closed; edges unscored', () => {
  // 16 kHz: frame i covers samples [512 i, 512 i + 512). Vowel from 1 s to 2 s.
  const spans = [{ label: 'e', start: 16000, end: 32000 }];
  const labels = frameLabels(spans, 80, 16000);
  // The 30 ms margin is 480 samples: inside means [a, b) within [16480, 31520].
  assert.equal(labels[0], 'closed');
  assert.equal(labels[29], 'closed'); // 14848..15360 ends before 15520
  assert.equal(labels[30], null); // 15360..15872 enters the margin
  assert.equal(labels[32], null); // 16384..16896 starts before 16480
  assert.equal(labels[33], 'e'); // 16896..17408
  assert.equal(labels[60], 'e'); // 30720..31232
  assert.equal(labels[61], null); // 31232..31744 ends after 31520
  assert.equal(labels[63], null); // 32256..32768 starts before 32480
  assert.equal(labels[64], 'closed'); // 32768..33280
});

test('trimSilence cuts quiet ends only', () => {
  const x = new Float32Array(1000);
  for (let i = 300; i < 700; i++) x[i] = 0.5;
  const y = trimSilence(x, 1000);
  assert.equal(y.length, 400);
});

test('cvVowel: consonant letters + one of our vowel letters, by script', () => {
  assert.equal(cvVowel('BA'), 'a');
  assert.equal(cvVowel('ŘE'), 'e'); // accents stripped in Latin script
  assert.equal(cvVowel('MÁ'), 'a');
  assert.equal(cvVowel('GLI'), 'i');
  assert.equal(cvVowel('ya'), 'a'); // y before the vowel is a consonant letter
  for (const t of ['QUE', 'GÜE', 'LL', 'A', 'ly', 'bah', 'ai']) assert.equal(cvVowel(t), null, t);
  assert.equal(cvVowel('LE', { vowels: 'aio' }), null); // French e is not our e
  assert.equal(cvVowel('LA', { vowels: 'aio' }), 'a');
  assert.equal(cvVowel('ТЬСЯ', { script: 'ru' }), 'a');
  assert.equal(cvVowel('ЛЮ', { script: 'ru' }), 'u');
  assert.equal(cvVowel('НЕ', { script: 'ru' }), 'e');
  assert.equal(cvVowel('ЧТО', { script: 'ru' }), 'o');
  for (const t of ['ВЫ', 'МАЙ', 'НЕТ', 'КO' /* Latin O */]) assert.equal(cvVowel(t, { script: 'ru' }), null, t);
  assert.equal(cvVowel('ЖИ', { script: 'ru', exclude: ['жи'] }), null);
  assert.equal(cvVowel('БІ', { script: 'uk' }), 'i');
  assert.equal(cvVowel('ЛИ', { script: 'uk' }), null); // Ukrainian и is not our i
  assert.equal(cvVowel('ЙО', { script: 'uk' }), 'o'); // й is a consonant letter, not и + breve
});

test('KLettres plan: enrol on the five vowel letters, test on CV syllables and letter names', () => {
  const xml = `<klettres><language code="xx"><alphabet>
    <sound name="A" file="xx/alpha/a.ogg" /><sound name="B" file="xx/alpha/b.ogg" />
    <sound name="E" file="xx/alpha/e.ogg" /><sound name="I" file="xx/alpha/i.ogg" />
    <sound name="O" file="xx/alpha/o.ogg" /><sound name="U" file="xx/alpha/u.ogg" />
    </alphabet><syllables>
    <sound name="BA"   file="xx/syllab/ba.ogg" /><sound name="QUE" file="xx/syllab/que.ogg" />
    <sound name="ŘE" file="xx/syllab/re.ogg" /><sound name="LL" file="xx/syllab/ll.ogg" />
    <sound name="BA" file="xx/syllab/ba.ogg" />
    </syllables></language></klettres>`;
  const sounds = parseKlettresSounds(xml);
  assert.equal(sounds.alphabet.length, 6);
  assert.equal(sounds.syllables.length, 5);
  const latin = { a: 'A', i: 'I', u: 'U', e: 'E', o: 'O' };
  const plan = klettresPlan({ voice: 'x', lang: 'xx', enrol: latin, syllables: {}, letters: { B: 'e' } }, sounds);
  assert.deepEqual(plan.enrol.map((e) => `${e.label}:${e.file}`), ['a:xx/alpha/a.ogg', 'i:xx/alpha/i.ogg', 'u:xx/alpha/u.ogg', 'e:xx/alpha/e.ogg', 'o:xx/alpha/o.ogg']);
  assert.deepEqual(plan.test, [
    { label: 'a', file: 'xx/syllab/ba.ogg', cv: true },
    { label: 'e', file: 'xx/syllab/re.ogg', cv: true },
    { label: 'e', file: 'xx/alpha/b.ogg', cv: true },
  ]);
  // No enrolment: the vowel letters themselves are test tokens (whole token = vowel).
  const gen = klettresPlan({ voice: 'y', lang: 'xx', enrol: null, letters: { A: 'a', B: 'e' } }, sounds);
  assert.equal(gen.enrol, null);
  assert.deepEqual(gen.test, [{ label: 'a', file: 'xx/alpha/a.ogg', cv: false }, { label: 'e', file: 'xx/alpha/b.ogg', cv: true }]);
  // Every configured voice names its five enrolment letters (or none, and then has letters to test).
  for (const v of KLETTRES_VOICES) {
    if (v.enrol) assert.deepEqual(Object.keys(v.enrol).sort(), ['a', 'e', 'i', 'o', 'u'], v.voice);
    else assert.ok(Object.keys(v.letters).length > 0, v.voice);
  }
});

test('KLettres plan on the installed klettres-data: files exist, enrolment and test apart', { skip: !existsSync(path.join(KLETTRES_DIR, 'es', 'sounds.xml')) && 'klettres-data not installed' }, () => {
  for (const v of KLETTRES_VOICES) {
    const sounds = parseKlettresSounds(readFileSync(path.join(KLETTRES_DIR, v.lang, 'sounds.xml'), 'utf8'));
    const dir = path.join(KLETTRES_DIR, v.lang, 'syllab');
    const plan = klettresPlan(v, sounds, existsSync(dir) ? readdirSync(dir) : []);
    for (const f of [...(plan.enrol ?? []), ...plan.test]) assert.ok(existsSync(path.join(KLETTRES_DIR, f.file)), f.file);
    if (plan.enrol) assert.ok(plan.test.every((t) => !plan.enrol.some((e) => e.file === t.file)), v.voice);
    assert.ok(plan.test.length >= 10, v.voice);
  }
});

test('wordVowels: vowel letters in order; words with adjacent vowel letters or y are not used', () => {
  assert.deepEqual(wordVowels('sessanta'), ['e', 'a', 'a']);
  assert.deepEqual(wordVowels('dos'), ['o']);
  for (const w of ['cuatro', 'seis', 'quince', 'giovedi', 'dieci', 'mayo', 'due']) assert.equal(wordVowels(w), null, w);
  for (const words of Object.values(ASTERISK_WORDS)) for (const w of Object.values(words)) assert.match(w, /^[a-z]+$/);
});

test('vowelNuclei: one nucleus per loud run, trimmed to within 6 dB of its peak; a wrong count gives null', () => {
  const r = 8000;
  const x = new Float32Array(r); // 1 s
  const tone = (a, b, amp) => { for (let i = a * r; i < b * r; i++) x[Math.floor(i)] = amp * Math.sin(i * 0.3); };
  tone(0.00, 0.05, 0.1); // consonant 20 dB down: not part of a vowel
  tone(0.05, 0.25, 1.0); // vowel 1
  tone(0.25, 0.30, 0.3); // nasal ~10 dB down: same run (above -15 dB) but outside the vowel
  // 0.30-0.40 closure (silence)
  tone(0.40, 0.60, 0.7); // vowel 2, 3 dB down
  const n = vowelNuclei(x, r, 2);
  assert.equal(n.length, 2);
  const near = (got, want) => assert.ok(Math.abs(got / r - want) <= 0.021, `${got / r} vs ${want}`);
  near(n[0].start, 0.05); near(n[0].end, 0.25); near(n[1].start, 0.40); near(n[1].end, 0.60);
  assert.equal(vowelNuclei(x, r, 3), null);
});

test('join + frameLabels with a word of several vowels: consonants inside and after the word are not closed', () => {
  const r = 16000;
  const word = { label: 'otto', samples: new Float32Array(0.6 * r).fill(0.5), vowels: [{ label: 'o', start: 0, end: 0.2 * r }, { label: 'o', start: 0.35 * r, end: 0.5 * r }] };
  const { spans } = join([word], r, 0.3);
  assert.equal(spans.length, 2);
  assert.deepEqual(spans[1], { label: 'o', start: 0.65 * r, end: 0.8 * r, tokenStart: 0.3 * r, tokenEnd: 0.9 * r });
  const labels = frameLabels(spans, 80, r);
  const at = (t) => labels[Math.floor((t * r) / 512)];
  assert.equal(at(0.4), 'o'); // inside vowel 1
  assert.equal(at(0.58), null); // the closure between the vowels
  assert.equal(at(0.72), 'o'); // inside vowel 2
  assert.equal(at(0.86), null); // after the last vowel, still the word
  assert.equal(at(1.1), 'closed');
});
