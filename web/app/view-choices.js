/**
 * The room page's view choices that outlive a reload: Walk or Fly Mode, whether the self-view
 * is shown and whether the room's quiet ambient sound plays (Audio settings), kept in localStorage
 * (STORAGE_KEYS.VIEW). A missing, unreadable or foreign value gives the defaults (Walk Mode,
 * self-view on, ambience off); storage that refuses to be written (private
 * browsing, quota) only means the choice is not kept.
 * @module web/app/view-choices
 */
import { STORAGE_KEYS, readStoredJson } from '../../protocol/storage-keys.js';

/** @typedef {{mode: 'walk'|'fly', selfView: boolean, ambience: boolean}} ViewChoices */

/** @type {Readonly<ViewChoices>} */
export const DEFAULT_VIEW = Object.freeze({ mode: 'walk', selfView: true, ambience: false });

/**
 * @param {Storage|null|undefined} storage
 * @returns {ViewChoices}
 */
export function loadViewChoices(storage) {
  const v = readStoredJson(storage, STORAGE_KEYS.VIEW);
  if (!v || typeof v !== 'object') return { ...DEFAULT_VIEW };
  return {
    mode: v.mode === 'fly' ? 'fly' : 'walk',
    selfView: typeof v.selfView === 'boolean' ? v.selfView : DEFAULT_VIEW.selfView,
    ambience: typeof v.ambience === 'boolean' ? v.ambience : DEFAULT_VIEW.ambience,
  };
}

/**
 * @param {Storage|null|undefined} storage
 * @param {ViewChoices} choices
 * @returns {boolean} whether they were kept
 */
export function saveViewChoices(storage, choices) {
  try {
    storage?.setItem(STORAGE_KEYS.VIEW, JSON.stringify({ mode: choices.mode, selfView: choices.selfView, ambience: Boolean(choices.ambience) }));
    return Boolean(storage);
  } catch {
    return false;
  }
}
