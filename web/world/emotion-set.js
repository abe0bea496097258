/**
 * The user's emotion set: the six standard emotions (static/models/emotions.json), possibly
 * redefined, plus custom ones, each with AU weights, a key binding and balloon reaction parameters.
 * Edited on the AU editor page (web/editor/) and read by the room client (web/app/room-faces.js).
 * Stored in localStorage under STORAGE_KEYS.EMOTIONS (protocol/storage-keys.js); plain data so the
 * room client can read it and send custom AU weights on the wire. No DOM beyond the `storage`
 * object passed in.
 * @module web/world/emotion-set
 */
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';

/** Keys an emotion can be bound to. */
export const BINDABLE_KEYS = ['F1', 'F2', 'F3', 'F4', 'F5', 'F6', 'F7', 'F8', 'F9', 'F10', 'F11', 'F12'];
/** The standard six, in function-key order of the paper's client. */
export const STANDARD_EMOTIONS = ['anger', 'sadness', 'happiness', 'disgust', 'surprise', 'fear'];

const NAME_RE = /^[a-z][a-z0-9 _-]{0,31}$/i;

/**
 * @typedef {{key: string|null, aus: Record<string, number>, balloon: object, standard?: boolean}} EmotionDef
 * @typedef {{version: 1, emotions: Record<string, EmotionDef>}} EmotionSet
 */

/**
 * The standard set from emotions.json.
 * @param {object} emotionsJson
 * @returns {EmotionSet}
 */
export function standardSet(emotionsJson) {
  const emotions = {};
  for (const [name, e] of Object.entries(emotionsJson.emotions)) {
    emotions[name] = { key: e.key, aus: { ...e.aus }, balloon: { ...e.balloon }, standard: true };
  }
  return { version: 1, emotions };
}

/**
 * Checks an emotion definition.
 * @param {string} name
 * @param {EmotionDef} def
 * @param {object} auJson to check AU names
 * @throws {Error} with a message stating the rule
 */
export function validateEmotion(name, def, auJson) {
  if (!NAME_RE.test(name)) throw new Error(`emotion name must be 1-32 letters, digits, space, _ or -, starting with a letter: "${name}"`);
  if (def.key !== null && !BINDABLE_KEYS.includes(def.key)) throw new Error(`key must be one of F1..F12 or null, got "${def.key}"`);
  for (const [au, w] of Object.entries(def.aus)) {
    if (!auJson.actionUnits[au]) throw new Error(`unknown action unit "${au}"`);
    if (!(w >= 0 && w <= 1)) throw new Error(`${au} intensity must be within 0..1, got ${w}`);
  }
}

/**
 * Loads the saved set, falling back to the standard one (and reporting why) when nothing valid is
 * saved.
 * @param {Storage} storage e.g. window.localStorage
 * @param {object} emotionsJson
 * @param {object} auJson
 * @returns {{set: EmotionSet, warning: string|null}}
 */
export function loadEmotionSet(storage, emotionsJson, auJson) {
  const raw = storage.getItem(STORAGE_KEYS.EMOTIONS);
  if (raw === null) return { set: standardSet(emotionsJson), warning: null };
  try {
    const set = JSON.parse(raw);
    if (set?.version !== 1 || typeof set.emotions !== 'object') throw new Error('not a version 1 emotion set');
    for (const [name, def] of Object.entries(set.emotions)) validateEmotion(name, def, auJson);
    return { set, warning: null };
  } catch (e) {
    return { set: standardSet(emotionsJson), warning: `saved emotions ignored: ${e.message}` };
  }
}

/**
 * Saves the set.
 * @param {Storage} storage
 * @param {EmotionSet} set
 */
export function saveEmotionSet(storage, set) {
  storage.setItem(STORAGE_KEYS.EMOTIONS, JSON.stringify(set));
}

/**
 * Returns a new set with `name` defined (added or redefined). A key already bound to another emotion
 * moves to this one.
 * @param {EmotionSet} set
 * @param {string} name
 * @param {EmotionDef} def
 * @param {object} auJson
 * @returns {EmotionSet}
 */
export function defineEmotion(set, name, def, auJson) {
  validateEmotion(name, def, auJson);
  const emotions = {};
  for (const [n, d] of Object.entries(set.emotions)) emotions[n] = d.key === def.key && def.key !== null && n !== name ? { ...d, key: null } : d;
  const aus = Object.fromEntries(Object.entries(def.aus).filter(([, w]) => w > 0));
  emotions[name] = { key: def.key, aus, balloon: { ...def.balloon }, standard: STANDARD_EMOTIONS.includes(name) };
  return { version: 1, emotions };
}

/**
 * Removes a custom emotion; a standard one is reset to its standard definition instead.
 * @param {EmotionSet} set
 * @param {string} name
 * @param {object} emotionsJson
 * @returns {EmotionSet}
 */
export function removeEmotion(set, name, emotionsJson) {
  const emotions = { ...set.emotions };
  if (STANDARD_EMOTIONS.includes(name)) emotions[name] = standardSet(emotionsJson).emotions[name];
  else delete emotions[name];
  return { version: 1, emotions };
}

/**
 * The emotion bound to a key, if any.
 * @param {EmotionSet} set
 * @param {string} key e.g. 'F3'
 * @returns {string|null}
 */
export function emotionForKey(set, key) {
  for (const [name, d] of Object.entries(set.emotions)) if (d.key === key) return name;
  return null;
}
