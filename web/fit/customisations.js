/**
 * The customisations a profile carries besides the face, gathered from where their owners keep them
 * in this browser: the emotion set of the AU editor (web/world/emotion-set.js, with each
 * emotion's AUs, key and balloon reaction), the speaker-adaptation result of the voice
 * enrolment (web/audio/enrolment-panel.js) and the look picked in the lobby (protocol/look.js). Saved with the profile so they follow the user to
 * another browser; each is left out (with a note) if it would break the profile's limits.
 * @module web/fit/customisations
 */
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';
import { loadSavedProfile } from '../audio/enrolment-panel.js';
import { validateCustom, DEFAULT_PROFILE_LIMITS } from '../../protocol/profile-format.js';
import { normaliseLook } from '../../protocol/look.js';

/**
 * @param {Storage} [storage=localStorage]
 * @param {typeof DEFAULT_PROFILE_LIMITS} [limits]
 * @returns {{fields: {expressions?: object, speaker?: object, look?: object}, notes: string[]}}
 */
export function collectCustomisations(storage = localStorage, limits = DEFAULT_PROFILE_LIMITS) {
  const fields = {};
  const notes = [];
  const take = (field, value, what) => {
    try {
      validateCustom(field, value, limits);
      fields[field] = value;
      notes.push(what);
    } catch (e) {
      notes.push(`${what} not saved: ${e.message}`);
    }
  };
  try {
    const set = JSON.parse(storage.getItem(STORAGE_KEYS.EMOTIONS) ?? 'null');
    if (set && typeof set === 'object') take('expressions', set, `${Object.keys(set.emotions ?? {}).length} emotions`);
  } catch {
    notes.push('the saved emotion set is unreadable and was not saved');
  }
  // The look picked in the lobby (balloon colour, face style), when one was picked.
  try {
    const look = normaliseLook(JSON.parse(storage.getItem(STORAGE_KEYS.LOOK) ?? 'null'));
    if (look) {
      fields.look = look;
      notes.push('your look');
    }
  } catch {
    notes.push('the saved look is unreadable and was not saved');
  }
  const voice = loadSavedProfile(storage);
  if (voice) {
    const bytes = new Uint8Array(voice.profile);
    let s = '';
    for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    take('speaker', { format: 'voice.profile.v1', label: voice.label, profileBase64: btoa(s) }, `voice "${voice.label}"`);
  }
  return { fields, notes };
}
