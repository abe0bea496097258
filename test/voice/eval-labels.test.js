import { test } from 'node:test';
import assert from 'node:assert/strict';
import { frameLabels } from '../../bench/voice/eval.js';
import { join, trimSilence } from '../../bench/voice/corpora.js';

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
