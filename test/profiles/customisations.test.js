import { test } from 'node:test';
import assert from 'node:assert/strict';
import { collectCustomisations } from '../../web/fit/customisations.js';
import { DEFAULT_PROFILE_LIMITS } from '../../protocol/profile-format.js';

const storage = (entries) => {
  const m = new Map(Object.entries(entries));
  return { getItem: (k) => (m.has(k) ? m.get(k) : null), setItem: (k, v) => m.set(k, String(v)), removeItem: (k) => m.delete(k) };
};

test('the emotion set and the voice enrolment travel with the profile', () => {
  const set = { version: 1, emotions: { anger: { key: 'F1', aus: { AU4: 1 }, balloon: { scale: 1.4 } } } };
  const s = storage({ 'cyberspace.emotions.v1': JSON.stringify(set), 'voice.profile.v1': JSON.stringify({ label: 'speaker 12', savedAt: 1, profile: btoa('\x01\x02\xff') }) });
  const { fields, notes } = collectCustomisations(s);
  assert.deepEqual(fields.expressions, set);
  assert.deepEqual(fields.speaker, { format: 'voice.profile.v1', label: 'speaker 12', profileBase64: btoa('\x01\x02\xff') });
  assert.deepEqual(notes, ['1 emotions', 'voice "speaker 12"']);
});

test('nothing saved: no fields; too big: left out with a note instead of failing the save', () => {
  assert.deepEqual(collectCustomisations(storage({})), { fields: {}, notes: [] });
  const big = { version: 1, emotions: { x: { pad: 'y'.repeat(DEFAULT_PROFILE_LIMITS.maxCustomBytes) } } };
  const { fields, notes } = collectCustomisations(storage({ 'cyberspace.emotions.v1': JSON.stringify(big) }));
  assert.equal(fields.expressions, undefined);
  assert.match(notes[0], /^1 emotions not saved: .*over 32768/);
});

test('the look picked in the lobby travels with the profile; an unreadable one is left out', () => {
  const { fields, notes } = collectCustomisations(storage({ 'cyberspace.look.v1': JSON.stringify({ balloonColor: '#E05A47', faceStyle: 'cartoon-blue' }) }));
  assert.deepEqual(fields.look, { balloonColor: '#e05a47', faceStyle: 'cartoon-blue' });
  assert.deepEqual(notes, ['your look']);
  const broken = collectCustomisations(storage({ 'cyberspace.look.v1': '{not json' }));
  assert.equal(broken.fields.look, undefined);
  assert.match(broken.notes[0], /unreadable/);
  assert.equal(collectCustomisations(storage({ 'cyberspace.look.v1': '{"balloonColor":"red"}' })).fields.look, undefined);
});
