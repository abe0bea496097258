/**
 * The avatar's look (balloon colour and face style, protocol/look.js), kept in localStorage
 * (STORAGE_KEYS.LOOK) so that a reload or a reconnect never changes it. A first visit gets a
 * starter look (never the clown), saved at once; an unreadable or foreign stored value gives a
 * new starter look; storage that refuses a write only means the choice is not kept.
 * @module web/app/look-choice
 */
import { STORAGE_KEYS, readStoredJson } from '../../protocol/storage-keys.js';
import { normaliseLook, starterLook } from '../../protocol/look.js';

/**
 * The stored look, or a starter look (then stored).
 * @param {Storage|null|undefined} storage
 * @param {() => number} [random]
 * @returns {import('../../protocol/look.js').Look}
 */
export function loadLook(storage, random = Math.random) {
  const look = normaliseLook(readStoredJson(storage, STORAGE_KEYS.LOOK));
  if (look) return look;
  const fresh = starterLook(random);
  saveLook(storage, fresh);
  return fresh;
}

/**
 * @param {Storage|null|undefined} storage
 * @param {import('../../protocol/look.js').Look} look
 * @returns {boolean} whether it was kept
 */
export function saveLook(storage, look) {
  const v = normaliseLook(look);
  if (!v) throw new RangeError(`not a look: ${JSON.stringify(look)}`);
  try {
    storage?.setItem(STORAGE_KEYS.LOOK, JSON.stringify(v));
    return Boolean(storage);
  } catch {
    return false;
  }
}
