/**
 * /fit/profiles.html: the lobby picker (web/fit/lobby-picker.js) on a page of its own, so it is
 * usable and tested before the lobby mounts it.
 * @module web/fit/profiles-main
 */
import { mountProfilePicker } from './lobby-picker.js';

const status = document.getElementById('status');
mountProfilePicker(document.getElementById('profile-picker'), {
  onChange: (id) => { status.textContent = id ? `Rooms will show profile ${id}.` : 'Rooms will show the standard face.'; },
}).then(({ profiles }) => {
  status.textContent = `${profiles.length} profile(s) of yours in this browser.`;
  document.body.dataset.ready = 'true';
}).catch((e) => {
  status.textContent = `Could not list profiles: ${e.message}`;
});
