import { test } from 'node:test';
import assert from 'node:assert/strict';
import { STORAGE_KEYS, passcodeKey } from '../../protocol/storage-keys.js';

test('the storage keys keep the values users\' saved data is under', () => {
  // Changing one of these loses what browsers already saved (their name, profile tokens, emotion
  // set, enrolled voice): a new format gets a new key instead.
  assert.deepEqual({ ...STORAGE_KEYS }, {
    NAME: 'cyberspace.name',
    PROFILE_ID: 'cyberspace.profileId',
    PROFILE_TOKENS: 'cyberspace.profileTokens',
    EMOTIONS: 'cyberspace.emotions.v1',
    VOICE_PROFILE: 'voice.profile.v1',
    VIEW: 'cyberspace.view.v1',
    LOOK: 'cyberspace.look.v1',
    AUDIO: 'cyberspace.audio.v1',
    LISTENING: 'cyberspace.listening.v1',
    PASSCODE_PREFIX: 'cyberspace.passcode.',
  });
  assert.ok(Object.isFrozen(STORAGE_KEYS));
  assert.equal(new Set(Object.values(STORAGE_KEYS)).size, Object.keys(STORAGE_KEYS).length, 'no two share a key');
  assert.equal(passcodeKey('my-room_1'), 'cyberspace.passcode.my-room_1');
});
