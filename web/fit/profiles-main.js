/**
 * /fit/profiles.html: the lobby picker (web/fit/lobby-picker.js) on a page of its own, so it is
 * usable and tested before the lobby mounts it.
 * @module web/fit/profiles-main
 */
import { mountProfilePicker } from './lobby-picker.js';

const status = document.getElementById('status');
mountProfilePicker(document.getElementById('profile-picker'), {
  onChange: (id, profile) => { status.textContent = id ? `Rooms will show your face "${profile.name}".` : 'Rooms will show the standard face.'; },
}).then(({ profiles }) => {
  status.textContent = profiles.length === 1 ? 'One face of yours is saved in this browser.' : `${profiles.length || 'No'} faces of yours are saved in this browser.`;
  document.body.dataset.ready = 'true';
}).catch((e) => {
  status.textContent = `Your saved faces could not be listed (${e.message}): reload the page to try again.`;
});
