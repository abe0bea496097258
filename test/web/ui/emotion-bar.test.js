import test from 'node:test';
import assert from 'node:assert/strict';
import { emotionChoices, emotionIcon } from '../../../web/ui/emotion-bar.js';

test('the bar offers the six and neutral in key order, then the user\'s own emotions', () => {
  const standard = emotionChoices(null);
  assert.deepEqual(standard.map((c) => c.name), ['anger', 'sadness', 'happiness', 'disgust', 'surprise', 'fear', 'neutral']);
  assert.deepEqual(standard[0].keys, ['F1', '1']);
  assert.deepEqual(standard[6].keys, ['F7', '0']);
  const own = emotionChoices({ emotions: { anger: { key: null }, happiness: { key: 'F3' }, wink: { key: 'F8' }, shrug: { key: null } } });
  assert.deepEqual(own.map((c) => c.name), ['anger', 'sadness', 'happiness', 'disgust', 'surprise', 'fear', 'neutral', 'wink', 'shrug']);
  assert.deepEqual(own[0].keys, ['1'], 'anger unbound from F1 keeps its digit');
  assert.deepEqual(own.at(-2), { name: 'wink', keys: ['F8'], custom: true });
  assert.deepEqual(own.at(-1).keys, []);
  assert.equal(emotionIcon('happiness'), '😊');
  assert.equal(emotionIcon('wink'), '✨');
});
