// The classifiers of the feature-ceiling diagnostic (bench/voice/ceiling.js) on data whose answer
// is known, and its folds: each must hold out whole tokens and keep every vowel in training.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { knn, lda, mfcc, perSpeaker, perSpeakerFolds, solve } from '../../bench/voice/ceiling.js';
import { mulberry32 } from '../../bench/voice/formant-synth.js';

/** Frames of five classes around distinct means in 20 dimensions, with noise of `sd`; tokens of
 * four frames in the order of a syllable list (ba be bi bo bu ca ce ...: the class cycles). */
function frames(n, sd, seed = 3) {
  const rnd = mulberry32(seed);
  const gauss = () => Math.sqrt(-2 * Math.log(rnd() + 1e-12)) * Math.cos(2 * Math.PI * rnd());
  const centre = Array.from({ length: 5 }, (_, c) => Array.from({ length: 20 }, (_, k) => (k === c ? 1 : 0)));
  return Array.from({ length: n }, (_, i) => {
    const token = Math.floor(i / 4);
    const y = token % 5;
    return { x: centre[y].map((v) => v + sd * gauss()), y, token: `t${token}` };
  });
}

test('solve inverts a small system', () => {
  const x = solve([[4, 1, 0], [1, 3, 1], [0, 1, 2]], [1, 2, 3]);
  const back = [4 * x[0] + x[1], x[0] + 3 * x[1] + x[2], x[1] + 2 * x[2]];
  back.forEach((v, i) => assert.ok(Math.abs(v - [1, 2, 3][i]) < 1e-12, `row ${i}: ${v}`));
});

test('the linear discriminant and nearest neighbours separate separable classes and not noise', () => {
  const easy = frames(400, 0.1);
  const hard = frames(400, 3);
  for (const make of [lda, (t) => knn(t, 5)]) {
    const [okEasy, nEasy] = Object.values(perSpeaker(easy, { m: make }))[0];
    const [okHard, nHard] = Object.values(perSpeaker(hard, { m: make }))[0];
    assert.ok(okEasy / nEasy > 0.98, `separable: ${okEasy}/${nEasy}`);
    assert.ok(okHard / nHard < 0.5, `noise: ${okHard}/${nHard}`);
  }
});

test('five folds hold out consecutive tokens, so every vowel stays in training', () => {
  const fr = frames(400, 0.1);
  const seen = [];
  const r = perSpeakerFolds(fr, (train) => {
    seen.push(new Set(train.map((f) => f.y)).size);
    return lda(train);
  });
  assert.deepEqual(seen, [5, 5, 5, 5, 5]);
  assert.equal(r[1], 400);
  assert.ok(r[0] / r[1] > 0.98, `${r[0]}/${r[1]}`);
});

test('mfcc of a tone differs from that of another tone and is finite', () => {
  const rate = 16000;
  const tone = (f) => Float32Array.from({ length: rate }, (_, i) => Math.sin((2 * Math.PI * f * i) / rate));
  const a = mfcc(tone(300), rate, 0.5);
  const b = mfcc(tone(2500), rate, 0.5);
  assert.equal(a.length, 20);
  assert.ok(a.every(Number.isFinite) && b.every(Number.isFinite));
  assert.ok(a.reduce((s, v, k) => s + (v - b[k]) ** 2, 0) > 1);
});
