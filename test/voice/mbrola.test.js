// The MBROLA corpus's labelling and voice table (bench/voice/mbrola.js), on hand-made phone
// lists: nothing here needs MBROLA, its voices or the network.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MBROLA_VOICES, VOWELS, bilabialSpans, frameLabelsFromPhones, isBilabial, phoText, phoneSamples } from '../../bench/voice/mbrola.js';

// The voices that may be used (the real-voices issue); every other MBROLA voice is reserved.
const ALLOWED = 'af1 br1 br3 br4 ca1 cz2 de1 de2 de3 de5 de6 de7 ee1 es3 es4 fr2 fr3 fr4 fr5 fr6 fr7 gr2 hu1 it1 it2 mx1 mx2 nl2 nl3 pl1 pt1 ro1 sw1 sw2 tr1 tr2'.split(' ');

// At 1000 Hz one sample is one ms: the 20 ms margin is 20 samples, the half window 16.
const PHONES = [
  { start: 0, end: 300, phone: '_', cls: 'sil' },
  { start: 300, end: 400, phone: 'a', cls: 'a' },
  { start: 400, end: 450, phone: 'm', cls: 'lab' },
  { start: 450, end: 700, phone: 'i:', cls: 'i' },
  { start: 700, end: 760, phone: 't', cls: 'cons' },
  { start: 760, end: 800, phone: 'o', cls: 'o' },
  { start: 800, end: 860, phone: 'b', cls: 'lab' },
  { start: 860, end: 1000, phone: '_', cls: 'sil' },
];

test('frame labels: vowels more than 20 ms inside, silence whose whole window is 20 ms inside', () => {
  const cases = [
    [0.036, null], // window starts at 20: not more than 20 ms from the start
    [0.037, 'closed'],
    [0.15, 'closed'],
    [0.263, 'closed'], // window ends at 279, 21 before the end
    [0.264, null],
    [0.31, null], // 10 ms into the vowel
    [0.32, null], // exactly 20 ms: not more than
    [0.321, 'a'],
    [0.379, 'a'],
    [0.38, null],
    [0.42, null], // the bilabial: not scored
    [0.6, 'i'],
    [0.73, null], // consonant
    [0.78, null], // a 40 ms vowel has no frame more than 20 ms from both ends
    [0.9, 'closed'], // 0.884..0.916 within 0.88..0.98
    [0.97, null],
    [1.2, null], // past the end
    [-0.1, null],
  ];
  assert.deepEqual(frameLabelsFromPhones(PHONES, cases.map((c) => c[0]), 1000), cases.map((c) => c[1]));
});

test('frame labels scale with the rate and accept a typed array of centres', () => {
  const at16k = PHONES.map((p) => ({ ...p, start: p.start * 16, end: p.end * 16 }));
  assert.deepEqual(frameLabelsFromPhones(at16k, Float64Array.of(0.15, 0.35, 0.6, 0.42), 16000), ['closed', 'a', 'i', null]);
  assert.deepEqual(frameLabelsFromPhones([], [0.1], 16000), [null]);
});

test('bilabial spans are the lab phones, in samples', () => {
  assert.deepEqual(bilabialSpans(PHONES), [{ start: 400, end: 450 }, { start: 800, end: 860 }]);
  assert.deepEqual(bilabialSpans([{ start: 0, end: 5, cls: 'cons' }]), []);
  assert.ok(['m', 'b', 'p', 'M', 'B', 'P'].every(isBilabial));
  assert.ok(!['n', 'ph', 'mm', 'f', 'v', 'R'].some(isBilabial));
});

test('phone lengths truncate to whole samples per phone, as MBROLA does', () => {
  const v = { rateHz: 22050 };
  assert.deepEqual(phoneSamples(v, [{ ms: 99 }, { ms: 101 }, { ms: 100 }]), [2182, 2227, 2205]);
  assert.deepEqual(phoneSamples({ rateHz: 16000 }, [{ ms: 99 }, { ms: 7 }]), [1584, 112]);
  assert.equal(phoText([{ phone: '_', ms: 200 }, { phone: 'a:', ms: 80, pitch: [[0, 123.4], [100, 110.6]] }]), '_ 200\na: 80 0 123 100 111\n');
});

test('voice table: only allowed voices, fixed halves with mixed languages and sexes', () => {
  const names = MBROLA_VOICES.map((v) => v.voice);
  assert.ok(names.every((n) => ALLOWED.includes(n)), names.filter((n) => !ALLOWED.includes(n)).join(' '));
  assert.equal(new Set(names).size, names.length);
  assert.ok(Object.isFrozen(MBROLA_VOICES) && MBROLA_VOICES.every((v) => Object.isFrozen(v) && Object.isFrozen(v.vowels)));
  for (const split of ['dev', 'eval']) {
    const half = MBROLA_VOICES.filter((v) => v.split === split);
    assert.ok(half.length >= 8, `${split}: ${half.length} voices`);
    assert.ok(new Set(half.map((v) => v.lang)).size >= 5, `${split}: few languages`);
    assert.ok(half.filter((v) => v.sex === 'f').length >= 3 && half.filter((v) => v.sex === 'm').length >= 3, `${split}: sexes`);
  }
  // Within a language the voices alternate dev, eval, ... in table order.
  const byLang = new Map();
  for (const v of MBROLA_VOICES) byLang.set(v.lang, [...(byLang.get(v.lang) ?? []), v]);
  for (const [lang, vs] of byLang) if (vs.length > 1) vs.forEach((v, i) => assert.equal(v.split, i % 2 ? 'eval' : 'dev', `${lang} ${v.voice}`));
});

test('voice table: every voice maps all five vowels and has bilabials among its consonants', () => {
  for (const v of MBROLA_VOICES) {
    assert.deepEqual(Object.keys(v.vowels).sort(), [...VOWELS].sort(), v.voice);
    const ph = VOWELS.map((k) => v.vowels[k]);
    assert.ok(ph.every((p) => typeof p === 'string' && p.length > 0 && p !== '_'), v.voice);
    assert.equal(new Set(ph).size, 5, `${v.voice}: two vowels share a phone`);
    assert.ok(v.consonants.length >= 8 && v.consonants.every((c) => !ph.includes(c) && c !== '_'), v.voice);
    assert.deepEqual(v.consonants.filter(isBilabial).map((c) => c.toLowerCase()).sort(), ['b', 'm', 'p'], v.voice);
    assert.ok([16000, 22050].includes(v.rateHz), v.voice);
    assert.ok(v.sex === 'm' ? v.f0 >= 100 && v.f0 <= 135 : v.f0 >= 185 && v.f0 <= 225, `${v.voice} f0 ${v.f0}`);
  }
});
