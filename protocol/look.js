/**
 * An avatar's look, chosen by its user in the lobby: the balloon's colour and the painted face's
 * style. It is kept in local storage (STORAGE_KEYS.LOOK), sent in JOIN and PRESENCE, and carried
 * in every user record (protocol/wire.js), so a reload or a reconnect never changes it.
 * @module protocol/look
 */

/** Face styles in wire order (the style byte indexes it). */
export const FACE_STYLES = Object.freeze(['neutral', 'cartoon', 'cartoon-blue', 'cartoon-clown']);
/** Styles a first visit may be given without choosing: the clown is only ever chosen. */
export const STARTER_FACE_STYLES = Object.freeze(['neutral', 'cartoon']);
/** Balloon colours the lobby offers (any #rrggbb is valid on the wire). */
export const BALLOON_COLOURS = Object.freeze([
  '#e8716d', '#f2a65a', '#f0d35b', '#8fcf6e', '#4fc1a6', '#5aa9e6', '#7d83e8', '#b57be0', '#e88ac0', '#9aa4b2',
]);

const HEX_RE = /^#[0-9a-f]{6}$/;

/**
 * @typedef {object} Look
 * @property {string} balloonColor '#rrggbb', lower case
 * @property {string} faceStyle one of FACE_STYLES
 */

/**
 * A valid look from untrusted input, or null.
 * @param {unknown} v
 * @returns {Look|null}
 */
export function normaliseLook(v) {
  if (!v || typeof v !== 'object') return null;
  const colour = typeof v.balloonColor === 'string' ? v.balloonColor.toLowerCase() : '';
  if (!HEX_RE.test(colour) || !FACE_STYLES.includes(v.faceStyle)) return null;
  return { balloonColor: colour, faceStyle: v.faceStyle };
}

/**
 * A look for someone who has not chosen one: a lobby colour and a starter style.
 * @param {() => number} [random]
 * @returns {Look}
 */
export function starterLook(random = Math.random) {
  const pick = (list) => list[Math.min(list.length - 1, Math.floor(random() * list.length))];
  return { balloonColor: pick(BALLOON_COLOURS), faceStyle: pick(STARTER_FACE_STYLES) };
}

/** The look a record without one is drawn with (older stored data). */
export const DEFAULT_LOOK = Object.freeze({ balloonColor: BALLOON_COLOURS[5], faceStyle: 'cartoon' });
