import test from 'node:test';
import assert from 'node:assert/strict';
import { listeningPrefs, LISTENING_PREFS_MAX } from '../../../web/app/listening-prefs.js';
import { STORAGE_KEYS } from '../../../protocol/storage-keys.js';

const memory = () => {
  const m = new Map();
  return { getItem: (k) => m.get(k) ?? null, setItem: (k, v) => m.set(k, String(v)), raw: m };
};

test('a person turned down or muted for me stays so for the next visit', () => {
  const s = memory();
  listeningPrefs(s).set('Aiko', { volume: 0.3, mutedForMe: false });
  listeningPrefs(s).set('Ben', { volume: 1, mutedForMe: true });
  const again = listeningPrefs(s);
  assert.deepEqual(again.get('Aiko'), { volume: 0.3, mutedForMe: false });
  assert.deepEqual(again.get('Ben'), { volume: 1, mutedForMe: true });
  assert.deepEqual(again.get('Carol'), { volume: 1, mutedForMe: false });
  // Back to the default: nothing kept for her.
  again.set('Aiko', { volume: 1, mutedForMe: false });
  assert.deepEqual(Object.keys(JSON.parse(s.raw.get(STORAGE_KEYS.LISTENING))), ['Ben']);
});

test('bad stored data reads as the default; the list keeps the most recent people only', () => {
  const s = memory();
  s.setItem(STORAGE_KEYS.LISTENING, '{"Aiko": {"volume": "loud", "mutedForMe": 1}, "x": null}');
  assert.deepEqual(listeningPrefs(s).get('Aiko'), { volume: 1, mutedForMe: false });
  s.setItem(STORAGE_KEYS.LISTENING, '[not json');
  assert.deepEqual(listeningPrefs(s).get('Aiko'), { volume: 1, mutedForMe: false });
  let t = 0;
  const p = listeningPrefs(s, () => ++t);
  for (let i = 0; i < LISTENING_PREFS_MAX + 5; i++) p.set(`p${i}`, { volume: 0.5, mutedForMe: false });
  const kept = JSON.parse(s.raw.get(STORAGE_KEYS.LISTENING));
  assert.equal(Object.keys(kept).length, LISTENING_PREFS_MAX);
  assert.equal(kept.p0, undefined, 'the oldest went first');
  assert.equal(p.get(`p${LISTENING_PREFS_MAX + 4}`).volume, 0.5);
  // No storage at all: settings hold for the visit, nothing throws.
  listeningPrefs(null).set('Aiko', { volume: 0.2, mutedForMe: true });
  assert.deepEqual(listeningPrefs(null).get('Aiko'), { volume: 1, mutedForMe: false });
});
