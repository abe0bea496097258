import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { resolveEmotion, resolveEmotionNamed } from '../../../web/app/room-input.js';
import { standardSet } from '../../../web/world/emotion-set.js';

const emotionsJson = JSON.parse(readFileSync(new URL('../../../static/models/emotions.json', import.meta.url), 'utf8'));

function setWith(changes) {
  const set = standardSet(emotionsJson);
  Object.assign(set.emotions, changes(set.emotions));
  return { set, standard: standardSet(emotionsJson) };
}

test('an emotion bar button sends what its key sends', () => {
  const es = setWith((e) => ({
    wink: { key: 'F8', aus: { AU6: 0.6, AU12: 0.7 }, balloon: { ...e.happiness.balloon } },
    anger: { ...e.anger, aus: { AU4: 1 } },
  }));
  assert.deepEqual(resolveEmotionNamed('anger', es), resolveEmotion('anger', 'F1', es), 'a redefined anger');
  assert.deepEqual(resolveEmotionNamed('happiness', es), resolveEmotion('happiness', 'F3', es));
  assert.deepEqual(resolveEmotionNamed('wink', es), resolveEmotion(null, 'F8', es), 'her own, on F8');
  assert.deepEqual(resolveEmotionNamed('neutral', es), resolveEmotion('neutral', 'F7', es));
  const wink = resolveEmotionNamed('wink', es);
  assert.equal(wink.name, 'custom7');
  assert.equal(wink.choice, 'wink');
  assert.equal(resolveEmotionNamed('anger', es).aus.AU4, 1);
  assert.deepEqual(resolveEmotionNamed('happiness', es).aus, {}, 'a standard emotion sends no AU weights');
});

test('before the set has loaded the standard emotions work; unknown names do nothing', () => {
  assert.equal(resolveEmotionNamed('surprise', null).id, 5);
  assert.equal(resolveEmotionNamed('neutral', null).id, 0);
  assert.equal(resolveEmotionNamed('wink', null), null);
});
