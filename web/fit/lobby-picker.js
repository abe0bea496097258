/**
 * Profile picker for the lobby: the profiles this browser owns (it holds their tokens), each with
 * its face thumbnail, plus "no profile"; choosing one stores its id under STORAGE_KEYS.PROFILE_ID
 * (protocol/storage-keys.js), which the room page sends in JOIN. Links to the fitting tool to make
 * or edit one. Mount it with `mountProfilePicker(document.getElementById('profile-picker'))`.
 * @module web/fit/lobby-picker
 */
import { getProfile, chooseProfile, chosenProfile } from './profile-client.js';
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';

/**
 * Renders the picker into `host` (replacing its content).
 * @param {HTMLElement} host
 * @param {object} [o]
 * @param {(id: string|null, profile: object|null) => void} [o.onChange] called after the choice
 *   changed, with the chosen profile (GET /api/profiles/<id>: name, look, …), null for none
 * @param {Storage} [o.storage=localStorage]
 * @returns {Promise<{profiles: object[], chosen: string|null}>} what was listed
 */
export async function mountProfilePicker(host, { onChange = () => {}, storage = localStorage } = {}) {
  let owned = {};
  try { owned = JSON.parse(storage.getItem(STORAGE_KEYS.PROFILE_TOKENS) ?? '{}') ?? {}; } catch { owned = {}; }
  const profiles = [];
  for (const id of Object.keys(owned)) {
    try {
      profiles.push(await getProfile(id));
    } catch (e) {
      if (e.code !== 'ERR_NOT_FOUND') throw e; // deleted elsewhere: leave it out
    }
  }
  let chosen = chosenProfile(storage);
  if (chosen && !profiles.some((p) => p.id === chosen)) chosen = null;

  const fieldset = document.createElement('fieldset');
  fieldset.className = 'profile-picker';
  const legend = document.createElement('legend');
  legend.textContent = 'Your face';
  fieldset.append(legend);
  const option = (id, label, thumbUrl, profile = null) => {
    const l = document.createElement('label');
    l.style.cssText = 'display: flex; align-items: center; gap: 6px; margin: 4px 0;';
    const input = document.createElement('input');
    Object.assign(input, { type: 'radio', name: 'profile', value: id ?? '', checked: (id ?? null) === chosen });
    input.addEventListener('change', () => { chooseProfile(id, storage); onChange(id, profile); });
    l.append(input);
    if (thumbUrl) {
      const img = document.createElement('img');
      Object.assign(img, { src: thumbUrl, alt: '', width: 32, height: 32 });
      img.style.objectFit = 'cover';
      l.append(img);
    }
    l.append(document.createTextNode(` ${label}`));
    if (id) {
      const edit = document.createElement('a');
      edit.href = `/fit/index.html?profile=${encodeURIComponent(id)}`;
      edit.textContent = 'edit';
      l.append(' ', edit);
    }
    return l;
  };
  fieldset.append(option(null, 'No profile (standard face)', null));
  for (const p of profiles) {
    const kind = p.avatar.kind === 'photo' ? 'photo' : p.avatar.style;
    fieldset.append(option(p.id, `${p.name} (${kind})`, p.urls?.texture ?? null, p));
  }
  const make = document.createElement('a');
  make.href = '/fit/index.html?new';
  make.style.cssText = 'display: block; margin-top: 6px;';
  make.textContent = profiles.length ? 'Fit another face from a photo' : 'Fit your face from a photo';
  fieldset.append(make);
  host.replaceChildren(fieldset);
  return { profiles, chosen };
}
