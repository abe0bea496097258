import { normaliseName, normaliseRoomName, DEFAULT_LIMITS } from '../../protocol/wire.js';
import { mountProfilePicker } from '../fit/lobby-picker.js';
import { mountVrmUpload } from '../fit/vrm-upload.js';
import { STORAGE_KEYS, passcodeKey } from '../../protocol/storage-keys.js';
import { mountLookPicker } from './lobby-look.js';
import { mountMicTest } from './lobby-mic-test.js';

// The avatar's balloon colour and face style, with a live preview; kept as soon as it changes.
const storage = (() => { try { return window.localStorage; } catch { return null; } })();
const lookPicker = mountLookPicker(document.getElementById('look-picker'), storage);

// Returning users pick their saved profile (face, customisations; the room sends its id in JOIN),
// and with it the look they saved in it.
// Those who have a profile may wear a VRM avatar with it instead of the balloon (issue 21).
let vrmUpload = null;
mountProfilePicker(document.getElementById('profile-picker'), {
  onChange: (id, profile) => { if (profile?.look) lookPicker.set(profile.look); vrmUpload?.refresh(); },
}).then(({ profiles }) => {
  if (profiles.length) vrmUpload = mountVrmUpload(document.getElementById('vrm-upload-host'));
}).catch((err) => console.warn(`profiles: ${err.message}`));
// The microphone test (its level, the preview's mouth) and the Audio settings, before joining.
const micTest = mountMicTest(document.getElementById('mic-test'), { storage, preview: lookPicker.preview });
window.cyberspace = {
  ...(window.cyberspace ?? {}),
  lobby: { look: () => lookPicker.look(), previewReady: () => lookPicker.preview.then((p) => Boolean(p)), micTest: () => micTest.state(), audioSettings: () => micTest.settings() },
};

const form = document.getElementById('join-form');
const nameInput = document.getElementById('name');
const roomInput = document.getElementById('room');
const error = document.getElementById('join-error');

const params = new URLSearchParams(location.search);
nameInput.value = localStorage.getItem(STORAGE_KEYS.NAME) ?? '';
if (params.get('room')) roomInput.value = params.get('room');
(nameInput.value ? roomInput : nameInput).focus();
// A link that led nowhere (a room name the room page could not use) comes back here with the
// name kept and the reason shown.
if (params.get('room') !== null && params.get('problem') === 'room') {
  const r = normaliseRoomName(params.get('room'));
  showError('error' in r ? `That link's room name cannot be used. ${r.error}` : 'That link\'s room name cannot be used.');
}
const notice = document.getElementById('join-notice');
roomInput.addEventListener('input', () => { notice.hidden = true; });

form.addEventListener('submit', (ev) => {
  ev.preventDefault();
  const name = normaliseName(nameInput.value);
  if (name === null) return showError(`Please enter a name of 1 to ${DEFAULT_LIMITS.maxNameLength} characters.`);
  const checked = normaliseRoomName(roomInput.value);
  if ('error' in checked) return showError(checked.error);
  const { room } = checked;
  if (checked.shortened) {
    // Say so before going in: the room joined is the shortened name.
    roomInput.value = room;
    notice.textContent = `Room names are at most ${DEFAULT_LIMITS.maxRoomNameLength} characters: shortened to "${room}". Press Join again to go in.`;
    notice.hidden = false;
    error.hidden = true;
    return;
  }
  const passcode = document.getElementById('passcode').value;
  if (passcode && DEFAULT_LIMITS.publicRooms.includes(room)) return showError(`The room "${room}" is always public: leave the passcode empty, or choose another room name for a private room.`);
  localStorage.setItem(STORAGE_KEYS.NAME, name);
  if (passcode) sessionStorage.setItem(passcodeKey(room), passcode);
  else sessionStorage.removeItem(passcodeKey(room));
  // The room opens the microphone itself: the test lets go of it first.
  micTest.stop();
  location.href = `/r/${encodeURIComponent(room)}?name=${encodeURIComponent(name)}`;
});

function showError(text) {
  error.textContent = text;
  error.hidden = false;
}
