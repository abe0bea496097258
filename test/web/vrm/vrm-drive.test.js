// Driving a VRM avatar from the built-in face's inputs (web/vrm/vrm-drive.js): vowel weights back
// from mouths made of key shapes, emotion presets back from scaled emotions, the others landing on
// the presets their AUs resemble, blinks beyond what sadness closes.
import test from 'node:test';
import assert from 'node:assert/strict';
import { nnls, vowelWeights, emotionWeights, vrmExpressionWeights } from '../../../web/vrm/vrm-drive.js';
import { mouthFromKeyShapes } from '../../../web/render/face/expression.js';
import { standardSet } from '../../../web/world/emotion-set.js';
import { mouth, emotions } from '../../face/standard-face.js';

const set = standardSet(emotions);
const near = (a, b, tol, what) => assert.ok(Math.abs(a - b) <= tol, `${what}: ${a} vs ${b}`);
const scale = (aus, k) => Object.fromEntries(Object.entries(aus).map(([a, w]) => [a, w * k]));

test('nnls: exact for a non-negative combination, never negative', () => {
  const cols = [[1, 0, 0], [0, 1, 0], [1, 1, 1]];
  const w = nnls(cols, [1.5, 2.5, 1]);
  [0.5, 1.5, 1].forEach((x, i) => near(w[i], x, 1e-6, `w${i}`));
  assert.deepEqual(nnls([[1, 0], [0, 1]], [-1, 2]).map((x) => Math.round(x * 1e6) / 1e6), [0, 2], 'a negative part is clipped to 0');
});

test('vowel weights: the key shapes\' weights come back from the mouth they make', () => {
  const cases = [{ a: 1 }, { i: 1 }, { u: 0.5 }, { e: 0.8 }, { o: 1 }, { a: 0.6, o: 0.3 }, { i: 0.4, e: 0.4 }];
  const key = { a: 'aa', i: 'ih', u: 'ou', e: 'ee', o: 'oh' };
  for (const posterior of cases) {
    const w = vowelWeights(mouthFromKeyShapes(posterior, mouth), mouth);
    for (const [k, name] of Object.entries(key)) near(w[name], posterior[k] ?? 0, 2e-3, `${JSON.stringify(posterior)} ${name}`);
  }
  assert.deepEqual(vowelWeights(mouth.keyShapes.closed, mouth), { aa: 0, ih: 0, ou: 0, ee: 0, oh: 0 });
  // a mouth wider open than /a/ is clamped at 1
  const wide = mouthFromKeyShapes({ a: 1.8 }, mouth);
  assert.equal(vowelWeights(wide, mouth).aa, 1);
});

test('emotion weights: the four presets back at their intensity; the others on look-alike presets', () => {
  const map = { happiness: 'happy', anger: 'angry', sadness: 'sad', surprise: 'surprised' };
  for (const [emotion, preset] of Object.entries(map)) {
    for (const e of [1, 0.4]) {
      const w = emotionWeights(scale(emotions.emotions[emotion].aus, e), set);
      for (const p of Object.values(map)) near(w[p], p === preset ? e : 0, 2e-3, `${emotion} x${e} -> ${p}`);
    }
  }
  // fear (brows up and drawn, eyes wide, mouth stretched) reads mostly as surprise
  const fear = emotionWeights(emotions.emotions.fear.aus, set);
  assert.ok(fear.surprised > 0.5 && fear.surprised > fear.happy && fear.surprised > fear.sad, JSON.stringify(fear));
  // disgust (nose wrinkle, raised upper lip, corners down) lands on anger and sadness, not on happiness
  const disgust = emotionWeights(emotions.emotions.disgust.aus, set);
  assert.ok(disgust.angry + disgust.sad > 0.3 && disgust.happy < disgust.angry + disgust.sad, JSON.stringify(disgust));
  assert.deepEqual(emotionWeights({}, set), { happy: 0, angry: 0, sad: 0, surprised: 0, blink: 0 });
});

test('blink: AU43 beyond what sadness already closes', () => {
  near(emotionWeights({ AU43: 1 }, set).blink, 1, 1e-9, 'a blink on the rest face');
  const sad = emotionWeights(emotions.emotions.sadness.aus, set);
  near(sad.blink, 0, 2e-3, 'sadness\'s own lowered lids are not a blink');
  const sadBlink = emotionWeights({ ...emotions.emotions.sadness.aus, AU43: 1 }, set);
  near(sadBlink.blink, 0.8, 2e-3, 'a blink while sad');
  const all = vrmExpressionWeights({ aus: emotions.emotions.happiness.aus, mouth: mouthFromKeyShapes({ a: 0.5 }, mouth) }, { mouthJson: mouth, emotionSet: set });
  near(all.happy, 1, 2e-3, 'happy');
  near(all.aa, 0.5, 2e-3, 'aa');
  assert.deepEqual(Object.keys(all).sort(), ['aa', 'angry', 'blink', 'ee', 'happy', 'ih', 'oh', 'ou', 'sad', 'surprised']);
});
