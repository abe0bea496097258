/**
 * Every key this site keeps in the browser's Web Storage, in one place: the lobby, the room page,
 * the fitting tool, the AU editor and the voice enrolment read and write them through this module,
 * never through a string literal of their own (test/protocol/contracts.test.js fails on one).
 *
 * The values are a contract with what users already saved: changing one loses their name, their
 * profile tokens, their emotion set or their enrolled voice. Give a changed format a new key (the
 * `.v1` suffixes) and read the old one once, instead of renaming.
 * @module protocol/storage-keys
 */

/** Keys and key prefixes, by what they hold. */
export const STORAGE_KEYS = Object.freeze({
  /**
   * localStorage. The display name last used (lobby, room page, fitting tool): a plain string,
   * trimmed; the room page normalises it as on the wire (protocol/wire.js normaliseName).
   */
  NAME: 'cyberspace.name',
  /**
   * localStorage. The id of the profile chosen for joining rooms (web/fit/lobby-picker.js), sent in
   * JOIN: a plain string of [A-Za-z0-9_-]; absent for the standard face.
   */
  PROFILE_ID: 'cyberspace.profileId',
  /**
   * localStorage. The owner tokens of the profiles made in this browser (web/fit/profile-client.js):
   * JSON `{[profileId]: token}`. Whoever holds a token may change, delete and wear that profile.
   */
  PROFILE_TOKENS: 'cyberspace.profileTokens',
  /**
   * localStorage. The emotion set of the AU editor (web/world/emotion-set.js): JSON
   * `{version: 1, emotions: {[name]: {key, aus: {AUn: weight}, balloon, standard?}}}`.
   */
  EMOTIONS: 'cyberspace.emotions.v1',
  /**
   * localStorage. The enrolled voice (web/audio/enrolment-panel.js saveProfile): JSON
   * `{label, savedAt, profile}`, savedAt in ms since the epoch, profile a VOXW file
   * (docs/weights-format.md) in base64.
   */
  VOICE_PROFILE: 'voice.profile.v1',
  /**
   * localStorage. The room page's view choices (web/app/view-choices.js): JSON
   * `{mode: 'walk'|'fly', selfView: boolean, ambience: boolean}` (ambience absent before it
   * existed: off).
   */
  VIEW: 'cyberspace.view.v1',
  /**
   * localStorage. The avatar's look chosen in the lobby (web/app/look-choice.js): JSON
   * `{balloonColor: '#rrggbb', faceStyle}` (protocol/look.js), sent in JOIN.
   */
  LOOK: 'cyberspace.look.v1',
  /**
   * localStorage. The audio settings (web/audio/audio-choices.js): JSON `{microphoneId, speakerId,
   * outputVolume}`, the two ids MediaDeviceInfo.deviceId strings or null for the system default,
   * outputVolume 0..1 applied to every voice.
   */
  AUDIO: 'cyberspace.audio.v1',
  /**
   * localStorage. Your volume and "mute for me" for the people you met (web/app/listening-prefs.js),
   * by their display name: JSON `{[name]: {volume: 0..1, mutedForMe: boolean, at: ms since the
   * epoch}}`, the most recent LISTENING_PREFS_MAX names only.
   */
  LISTENING: 'cyberspace.listening.v1',
  /**
   * sessionStorage, a prefix: `PASSCODE_PREFIX + room` holds the passcode typed in the lobby for
   * that room, a plain string (kept for the tab only, never put in the URL). Use {@link passcodeKey}.
   */
  PASSCODE_PREFIX: 'cyberspace.passcode.',
});

/**
 * The sessionStorage key of a room's passcode.
 * @param {string} room a room name ([A-Za-z0-9_-]+)
 * @returns {string}
 */
export function passcodeKey(room) {
  return `${STORAGE_KEYS.PASSCODE_PREFIX}${room}`;
}

/**
 * The JSON value stored under `key`: null when there is none, no storage, it is unreadable (not
 * JSON) or the browser refuses access. Every reader then checks the value's shape itself.
 * @param {Storage|null|undefined} storage
 * @param {string} key one of STORAGE_KEYS
 * @returns {unknown}
 */
export function readStoredJson(storage, key) {
  try {
    return JSON.parse(storage?.getItem(key) ?? 'null');
  } catch {
    return null;
  }
}
