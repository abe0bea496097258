import { normaliseName, isValidRoomName, DEFAULT_LIMITS } from '../../protocol/wire.js';
import { mountProfilePicker } from '../fit/lobby-picker.js';
import { STORAGE_KEYS, passcodeKey } from '../../protocol/storage-keys.js';
import { mountLookPicker } from './lobby-look.js';

// Returning users pick their saved profile (face, customisations); the room sends its id in JOIN.
mountProfilePicker(document.getElementById('profile-picker')).catch((err) => console.warn(`profiles: ${err.message}`));

// The avatar's balloon colour and face style, with a live preview; kept as soon as it changes.
const storage = (() => { try { return window.localStorage; } catch { return null; } })();
const lookPicker = mountLookPicker(document.getElementById('look-picker'), storage);
window.cyberspace = { ...(window.cyberspace ?? {}), lobby: { look: () => lookPicker.look(), previewReady: () => lookPicker.preview.then((p) => Boolean(p)) } };

const form = document.getElementById('join-form');
const nameInput = document.getElementById('name');
const roomInput = document.getElementById('room');
const error = document.getElementById('join-error');

const params = new URLSearchParams(location.search);
nameInput.value = localStorage.getItem(STORAGE_KEYS.NAME) ?? '';
if (params.get('room')) roomInput.value = params.get('room');
(nameInput.value ? roomInput : nameInput).focus();

form.addEventListener('submit', (ev) => {
  ev.preventDefault();
  const name = normaliseName(nameInput.value);
  const room = roomInput.value.trim();
  if (name === null) return showError(`Please enter a name of 1 to ${DEFAULT_LIMITS.maxNameLength} characters.`);
  if (!isValidRoomName(room)) return showError('Room names use letters, digits, _ and - (up to 64).');
  const passcode = document.getElementById('passcode').value;
  if (passcode && DEFAULT_LIMITS.publicRooms.includes(room)) return showError(`The room "${room}" is always public: leave the passcode empty, or choose another room name for a private room.`);
  localStorage.setItem(STORAGE_KEYS.NAME, name);
  if (passcode) sessionStorage.setItem(passcodeKey(room), passcode);
  else sessionStorage.removeItem(passcodeKey(room));
  location.href = `/r/${encodeURIComponent(room)}?name=${encodeURIComponent(name)}`;
});

function showError(text) {
  error.textContent = text;
  error.hidden = false;
}
