import test from 'node:test';
import assert from 'node:assert/strict';
import { deviceOptions } from '../../../web/ui/audio-settings.js';

const dev = (kind, deviceId, label = '') => ({ kind, deviceId, label, groupId: '' });

test('device lists: the system default first, then each device by its name', () => {
  const devices = [
    dev('audioinput', 'default', 'Default - Desk Microphone'), dev('audioinput', 'communications', 'Communications - Desk Microphone'),
    dev('audioinput', 'aa', 'Desk Microphone'), dev('audioinput', 'bb', 'Headset'), dev('videoinput', 'cc', 'Camera'),
    dev('audiooutput', 'default', 'Fake Default Audio Output'), dev('audiooutput', 'dd', 'Speakers'),
  ];
  assert.deepEqual(deviceOptions(devices, 'audioinput', 'Microphone'), [
    { id: '', label: 'System default (Desk Microphone)' }, { id: 'aa', label: 'Desk Microphone' }, { id: 'bb', label: 'Headset' },
  ]);
  assert.deepEqual(deviceOptions(devices, 'audiooutput', 'Speaker'), [
    { id: '', label: 'System default (Fake Default Audio Output)' }, { id: 'dd', label: 'Speakers' },
  ]);
});

test('before the microphone is allowed the browser hides names and ids: numbered names, no empty ids', () => {
  const hidden = [dev('audioinput', ''), dev('audioinput', 'x1'), dev('audioinput', 'x2'), dev('audiooutput', '')];
  assert.deepEqual(deviceOptions(hidden, 'audioinput', 'Microphone'), [
    { id: '', label: 'System default' }, { id: 'x1', label: 'Microphone 1' }, { id: 'x2', label: 'Microphone 2' },
  ]);
  assert.deepEqual(deviceOptions([], 'audiooutput', 'Speaker'), [{ id: '', label: 'System default' }]);
});
