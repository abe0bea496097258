import test from 'node:test';
import assert from 'node:assert/strict';
import { DEFAULT_AUDIO, clampVolume, loadAudioChoices, saveAudioChoices } from '../../../web/audio/audio-choices.js';
import { STORAGE_KEYS } from '../../../protocol/storage-keys.js';

function memoryStorage(initial = {}) {
  const m = new Map(Object.entries(initial));
  return { getItem: (k) => (m.has(k) ? m.get(k) : null), setItem: (k, v) => m.set(k, String(v)), map: m };
}

test('audio choices survive a save and a load under STORAGE_KEYS.AUDIO', () => {
  const s = memoryStorage();
  assert.deepEqual(loadAudioChoices(s), { microphoneId: null, speakerId: null, outputVolume: 1, voiceMotion: false }, 'nothing saved yet: the system devices at full volume, no motion from the voice');
  const mic = 'cb00fbbf'.repeat(8);
  assert.equal(saveAudioChoices(s, { microphoneId: mic, speakerId: 'default', outputVolume: 0.3, voiceMotion: true }), true);
  assert.deepEqual(JSON.parse(s.map.get(STORAGE_KEYS.AUDIO)), { microphoneId: mic, speakerId: 'default', outputVolume: 0.3, voiceMotion: true });
  assert.deepEqual(loadAudioChoices(s), { microphoneId: mic, speakerId: 'default', outputVolume: 0.3, voiceMotion: true });
  // choices saved before the switch existed: off
  s.map.set(STORAGE_KEYS.AUDIO, JSON.stringify({ microphoneId: mic, speakerId: null, outputVolume: 0.5 }));
  assert.equal(loadAudioChoices(s).voiceMotion, false);
  s.map.set(STORAGE_KEYS.AUDIO, JSON.stringify({ voiceMotion: 'yes' }));
  assert.equal(loadAudioChoices(s).voiceMotion, false, 'only true turns it on');
});

test('unreadable or foreign audio choices give the defaults, field by field', () => {
  for (const bad of ['{', '"x"', 'null', '[]', '7']) {
    assert.deepEqual(loadAudioChoices(memoryStorage({ [STORAGE_KEYS.AUDIO]: bad })), DEFAULT_AUDIO, bad);
  }
  const odd = JSON.stringify({ microphoneId: 42, speakerId: 'x'.repeat(201), outputVolume: 'loud' });
  assert.deepEqual(loadAudioChoices(memoryStorage({ [STORAGE_KEYS.AUDIO]: odd })), DEFAULT_AUDIO);
  assert.deepEqual(loadAudioChoices(memoryStorage({ [STORAGE_KEYS.AUDIO]: '{"outputVolume":4,"microphoneId":""}' })), { ...DEFAULT_AUDIO, outputVolume: 1 }, 'a volume above 1 is full volume');
  assert.deepEqual(loadAudioChoices(memoryStorage({ [STORAGE_KEYS.AUDIO]: '{"outputVolume":-1}' })), { ...DEFAULT_AUDIO, outputVolume: 0 });
  assert.deepEqual(loadAudioChoices(null), DEFAULT_AUDIO, 'no storage at all');
  assert.equal(clampVolume(0.25), 0.25);
  assert.equal(clampVolume(Number.NaN), 1);
  const refusing = { getItem: () => { throw new Error('SecurityError'); }, setItem: () => { throw new Error('QuotaExceededError'); } };
  assert.deepEqual(loadAudioChoices(refusing), DEFAULT_AUDIO);
  assert.equal(saveAudioChoices(refusing, DEFAULT_AUDIO), false, 'not kept, no throw');
});
