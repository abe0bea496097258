import test from 'node:test';
import assert from 'node:assert/strict';
import { DEFAULT_VIEW, loadViewChoices, saveViewChoices } from '../../../web/app/view-choices.js';
import { STORAGE_KEYS } from '../../../protocol/storage-keys.js';

function memoryStorage(initial = {}) {
  const m = new Map(Object.entries(initial));
  return { getItem: (k) => (m.has(k) ? m.get(k) : null), setItem: (k, v) => m.set(k, String(v)), map: m };
}

test('view choices survive a save and a load; anything else gives the defaults', () => {
  const s = memoryStorage();
  assert.deepEqual(loadViewChoices(s), DEFAULT_VIEW, 'nothing saved yet');
  assert.equal(saveViewChoices(s, { mode: 'fly', selfView: false }), true);
  assert.deepEqual(loadViewChoices(s), { mode: 'fly', selfView: false, ambience: false });
  assert.equal(saveViewChoices(s, { mode: 'walk', selfView: true, ambience: true }), true);
  assert.deepEqual(loadViewChoices(s), { mode: 'walk', selfView: true, ambience: true }, 'the ambient sound switch is kept');
  for (const bad of ['{', '"fly"', 'null', '[]', '{"mode":"swim","selfView":"no"}']) {
    assert.deepEqual(loadViewChoices(memoryStorage({ [STORAGE_KEYS.VIEW]: bad })), DEFAULT_VIEW, bad);
  }
  assert.deepEqual(loadViewChoices(memoryStorage({ [STORAGE_KEYS.VIEW]: '{"mode":"fly"}' })), { mode: 'fly', selfView: true, ambience: false }, 'saved before the ambience existed: off');
  assert.equal(DEFAULT_VIEW.ambience, false, 'the ambient sound is off until the user turns it on');
  assert.deepEqual(loadViewChoices(null), DEFAULT_VIEW, 'no storage at all');
  const refusing = { getItem: () => { throw new Error('SecurityError'); }, setItem: () => { throw new Error('QuotaExceededError'); } };
  assert.deepEqual(loadViewChoices(refusing), DEFAULT_VIEW);
  assert.equal(saveViewChoices(refusing, { mode: 'fly', selfView: true }), false, 'not kept, no throw');
});
