/**
 * The room page's view choices that outlive a reload: Walk or Fly Mode and whether the self-view
 * is shown, kept in localStorage (STORAGE_KEYS.VIEW). A missing, unreadable or foreign value
 * gives the defaults (Walk Mode, self-view on); storage that refuses to be written (private
 * browsing, quota) only means the choice is not kept.
 * @module web/app/view-choices
 */
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';

/** @typedef {{mode: 'walk'|'fly', selfView: boolean}} ViewChoices */

/** @type {Readonly<ViewChoices>} */
export const DEFAULT_VIEW = Object.freeze({ mode: 'walk', selfView: true });

/**
 * @param {Storage|null|undefined} storage
 * @returns {ViewChoices}
 */
export function loadViewChoices(storage) {
  let v = null;
  try {
    v = JSON.parse(storage?.getItem(STORAGE_KEYS.VIEW) ?? 'null');
  } catch {
    v = null;
  }
  if (!v || typeof v !== 'object') return { ...DEFAULT_VIEW };
  return {
    mode: v.mode === 'fly' ? 'fly' : 'walk',
    selfView: typeof v.selfView === 'boolean' ? v.selfView : DEFAULT_VIEW.selfView,
  };
}

/**
 * @param {Storage|null|undefined} storage
 * @param {ViewChoices} choices
 * @returns {boolean} whether they were kept
 */
export function saveViewChoices(storage, choices) {
  try {
    storage?.setItem(STORAGE_KEYS.VIEW, JSON.stringify({ mode: choices.mode, selfView: choices.selfView }));
    return Boolean(storage);
  } catch {
    return false;
  }
}
