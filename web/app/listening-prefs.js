/**
 * Your own volume and "mute for me" for each person, kept across reloads and visits: someone you
 * turned down stays turned down when you come back. Kept by the person's display name (their
 * relay id changes with every connection); only settings that differ from the default are kept,
 * the most recent LISTENING_PREFS_MAX of them.
 * @module web/app/listening-prefs
 */
import { STORAGE_KEYS, readStoredJson } from '../../protocol/storage-keys.js';

/** How many people's settings are kept (the least recently changed go first). */
export const LISTENING_PREFS_MAX = 200;
/** What someone you never changed is heard at. */
export const DEFAULT_LISTENING = Object.freeze({ volume: 1, mutedForMe: false });

/**
 * @param {Storage|null} storage localStorage, or null where there is none
 * @param {() => number} [now]
 * @returns {{get: (name: string) => {volume: number, mutedForMe: boolean}, set: (name: string, prefs: {volume: number, mutedForMe: boolean}) => void}}
 */
export function listeningPrefs(storage, now = Date.now) {
  const read = () => {
    const v = readStoredJson(storage, STORAGE_KEYS.LISTENING);
    return v && typeof v === 'object' && !Array.isArray(v) ? v : {};
  };
  const clean = (p) => ({
    volume: Number.isFinite(p?.volume) ? Math.min(1, Math.max(0, p.volume)) : 1,
    mutedForMe: p?.mutedForMe === true,
  });
  return {
    get(name) {
      const p = read()[name];
      return p ? clean(p) : { ...DEFAULT_LISTENING };
    },
    set(name, prefs) {
      const all = read();
      const p = clean(prefs);
      if (p.volume === DEFAULT_LISTENING.volume && p.mutedForMe === DEFAULT_LISTENING.mutedForMe) delete all[name];
      else all[name] = { ...p, at: now() };
      const kept = Object.entries(all).sort((a, b) => (b[1].at ?? 0) - (a[1].at ?? 0)).slice(0, LISTENING_PREFS_MAX);
      try {
        storage?.setItem(STORAGE_KEYS.LISTENING, JSON.stringify(Object.fromEntries(kept)));
      } catch {
        // Storage full or refused: the setting holds for this visit only.
      }
    },
  };
}
