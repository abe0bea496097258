/**
 * The audio settings that outlive a reload: which microphone and which speaker to use, the
 * output volume of every voice and whether the voice's prosody moves the own balloon, kept in localStorage (STORAGE_KEYS.AUDIO). A missing, unreadable
 * or foreign value gives the defaults (the system's own devices, full volume); storage that
 * refuses to be written (private browsing, quota) only means the choice is not kept. The ambient
 * sound switch is a view choice of the room (web/app/view-choices.js).
 * @module web/audio/audio-choices
 */
import { STORAGE_KEYS, readStoredJson } from '../../protocol/storage-keys.js';

/**
 * @typedef {object} AudioChoices
 * @property {string|null} microphoneId MediaDeviceInfo.deviceId of the microphone, null: the default
 * @property {string|null} speakerId MediaDeviceInfo.deviceId of the speaker, null: the default
 * @property {number} outputVolume 0..1, multiplies every voice (and the ambient sound)
 * @property {boolean} voiceMotion the voice's prosody moves this user's balloon and brows, for
 *   everyone (issue 19; off unless turned on)
 */

/** @type {Readonly<AudioChoices>} */
export const DEFAULT_AUDIO = Object.freeze({ microphoneId: null, speakerId: null, outputVolume: 1, voiceMotion: false });

/** Longest device id kept (Chromium's are 64 hex digits, Firefox's 44): anything longer is not one. */
const MAX_DEVICE_ID_LENGTH = 200;

const deviceId = (v) => (typeof v === 'string' && v.length > 0 && v.length <= MAX_DEVICE_ID_LENGTH ? v : null);

/**
 * The output volume as kept: a number clamped to 0..1, the default for anything else.
 * @param {unknown} v
 * @returns {number}
 */
export function clampVolume(v) {
  return typeof v === 'number' && Number.isFinite(v) ? Math.min(1, Math.max(0, v)) : DEFAULT_AUDIO.outputVolume;
}

/**
 * @param {Storage|null|undefined} storage
 * @returns {AudioChoices}
 */
export function loadAudioChoices(storage) {
  const v = readStoredJson(storage, STORAGE_KEYS.AUDIO);
  if (!v || typeof v !== 'object' || Array.isArray(v)) return { ...DEFAULT_AUDIO };
  return { microphoneId: deviceId(v.microphoneId), speakerId: deviceId(v.speakerId), outputVolume: clampVolume(v.outputVolume), voiceMotion: v.voiceMotion === true };
}

/**
 * @param {Storage|null|undefined} storage
 * @param {AudioChoices} choices
 * @returns {boolean} whether they were kept
 */
export function saveAudioChoices(storage, choices) {
  try {
    storage?.setItem(STORAGE_KEYS.AUDIO, JSON.stringify({
      microphoneId: deviceId(choices.microphoneId), speakerId: deviceId(choices.speakerId), outputVolume: clampVolume(choices.outputVolume),
      voiceMotion: choices.voiceMotion === true,
    }));
    return Boolean(storage);
  } catch {
    return false;
  }
}
