/**
 * Browser client of the profile API (docs/profiles.md): create / update / delete own profiles
 * (the secret token stays in this browser's localStorage), list them for the lobby, and load a
 * peer's face and texture by profile id for the room. No three.js here: the room page turns the
 * result into an avatar with web/render/face/.
 * @module web/fit/profile-client
 */
import { validateFace, PROFILE_ERRORS, DEFAULT_PROFILE_LIMITS } from '../../protocol/profile-format.js';
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';
import { personalModel } from './profile-face.js';

const API = '/api/profiles';

/** An error answered by the profile API (`code` as in PROFILE_ERRORS, or ERR_NETWORK). */
export class ProfileApiError extends Error {
  /**
   * @param {string} code
   * @param {string} message
   * @param {number} status HTTP status (0 for network errors)
   */
  constructor(code, message, status) {
    super(message);
    this.code = code;
    this.status = status;
  }
}

async function call(url, init = {}) {
  let res;
  try {
    res = await fetch(url, init);
  } catch (e) {
    throw new ProfileApiError('ERR_NETWORK', `network error: ${e.message}`, 0);
  }
  if (res.ok) return res;
  let body = null;
  try { body = await res.json(); } catch { /* non-JSON error page: use the status below */ }
  const code = body?.error ?? 'ERR_HTTP';
  throw new ProfileApiError(code, body?.message ?? PROFILE_ERRORS[code]?.message ?? `HTTP ${res.status}`, res.status);
}

function tokens(storage = localStorage) {
  try {
    const t = JSON.parse(storage.getItem(STORAGE_KEYS.PROFILE_TOKENS) ?? '{}');
    return t && typeof t === 'object' ? t : {};
  } catch {
    return {};
  }
}

/**
 * The token this browser holds for a profile.
 * @param {string} id
 * @param {Storage} [storage=localStorage]
 * @returns {string|null}
 */
export function tokenFor(id, storage = localStorage) {
  return tokens(storage)[id] ?? null;
}

/**
 * Chooses the profile the room page sends in JOIN ('' or null clears it).
 * @param {string|null} id
 * @param {Storage} [storage=localStorage]
 */
export function chooseProfile(id, storage = localStorage) {
  if (id) storage.setItem(STORAGE_KEYS.PROFILE_ID, id);
  else storage.removeItem(STORAGE_KEYS.PROFILE_ID);
}

/**
 * @param {Storage} [storage=localStorage]
 * @returns {string|null} the chosen profile id
 */
export function chosenProfile(storage = localStorage) {
  return storage.getItem(STORAGE_KEYS.PROFILE_ID) || null;
}

const jsonInit = (method, body, token, headers = {}) => ({
  method,
  headers: { 'Content-Type': 'application/json', ...(token ? { Authorization: `Bearer ${token}` } : {}), ...headers },
  body: JSON.stringify(body),
});

/**
 * Creates a profile and keeps its token in this browser.
 * @param {{name: string, avatar?: object, face?: object, texture?: {type?: string, base64: string},
 *   expressions?: object, balloon?: object, speaker?: object}} body
 * @param {Storage} [storage=localStorage]
 * @returns {Promise<{id: string, token: string, version: number, urls: object}>}
 * @throws {ProfileApiError}
 */
export async function createProfile(body, storage = localStorage) {
  const created = await (await call(API, jsonInit('POST', body))).json();
  storage.setItem(STORAGE_KEYS.PROFILE_TOKENS, JSON.stringify({ ...tokens(storage), [created.id]: created.token }));
  return created;
}

/**
 * Stores a VRM avatar with an own profile (PUT /api/profiles/<id>/vrm, issue 21). A file over the
 * server's size limit is refused here, before any upload; the server checks the rest
 * (signaling-server/profiles/vrm-check.js) and stores nothing it refuses.
 * @param {string} id
 * @param {Blob} file the .vrm file
 * @param {{storage?: Storage, maxBytes?: number}} [o]
 * @returns {Promise<{id: string, version: number, vrm: {specVersion: string, vertices: number, images: object[], bytes: number, name: string|null, url: string}}>}
 * @throws {ProfileApiError} ERR_VRM_TOO_LARGE, the server's ERR_VRM_* codes, ERR_UNAUTHORIZED
 */
export async function uploadVrm(id, file, { storage = localStorage, maxBytes = DEFAULT_PROFILE_LIMITS.maxVrmBytes } = {}) {
  if (file.size > maxBytes) throw new ProfileApiError('ERR_VRM_TOO_LARGE', `${PROFILE_ERRORS.ERR_VRM_TOO_LARGE.message}: ${file.size} bytes, limit ${maxBytes}`, 413);
  const token = tokenFor(id, storage);
  if (!token) throw new ProfileApiError('ERR_UNAUTHORIZED', 'this browser does not hold the token of that profile', 401);
  const init = { method: 'PUT', headers: { 'Content-Type': 'model/gltf-binary', Authorization: `Bearer ${token}` }, body: file };
  return (await call(`${API}/${id}/vrm`, init)).json();
}

/**
 * Removes an own profile's VRM avatar.
 * @param {string} id
 * @param {{storage?: Storage}} [o]
 * @returns {Promise<{id: string, version: number, vrm: null}>}
 */
export async function removeVrm(id, { storage = localStorage } = {}) {
  const init = { method: 'DELETE', headers: { Authorization: `Bearer ${tokenFor(id, storage) ?? ''}` } };
  return (await call(`${API}/${id}/vrm`, init)).json();
}

/**
 * Changes fields of an own profile.
 * @param {string} id
 * @param {object} body fields to change (as createProfile; null clears)
 * @param {{ifVersion?: number, storage?: Storage}} [o]
 * @returns {Promise<{id: string, version: number, urls: object}>}
 * @throws {ProfileApiError} ERR_UNAUTHORIZED when this browser has no token for it
 */
export async function updateProfile(id, body, { ifVersion, storage = localStorage } = {}) {
  const headers = ifVersion === undefined ? {} : { 'If-Match': `"v${ifVersion}"` };
  return (await call(`${API}/${id}`, jsonInit('PATCH', body, tokenFor(id, storage), headers))).json();
}

/**
 * Deletes an own profile and forgets its token.
 * @param {string} id
 * @param {Storage} [storage=localStorage]
 */
export async function deleteProfile(id, storage = localStorage) {
  await call(`${API}/${id}`, { method: 'DELETE', headers: { Authorization: `Bearer ${tokenFor(id, storage)}` } });
  const t = tokens(storage);
  delete t[id];
  storage.setItem(STORAGE_KEYS.PROFILE_TOKENS, JSON.stringify(t));
  if (chosenProfile(storage) === id) chooseProfile(null, storage);
}

/**
 * Profiles for the lobby picker, most recently changed first.
 * @param {{limit?: number, offset?: number}} [o]
 * @returns {Promise<{total: number, profiles: {id, name, avatar, version, updatedAt, hasFace, urls}[]}>}
 */
export async function listProfiles({ limit = 50, offset = 0 } = {}) {
  return (await call(`${API}?limit=${limit}&offset=${offset}`)).json();
}

/**
 * Metadata and customisations of one profile.
 * @param {string} id
 * @returns {Promise<object>}
 */
export async function getProfile(id) {
  return (await call(`${API}/${encodeURIComponent(id)}`)).json();
}

async function decodeImage(blob) {
  if (typeof createImageBitmap === 'function') return createImageBitmap(blob);
  const img = new Image();
  img.src = URL.createObjectURL(blob);
  await img.decode();
  return img;
}

/**
 * Loads what peers need to draw a profile's face: the fitted face and its texture (versioned URLs,
 * cached by the browser), and, given the standard model, the personal positions and uvs for
 * createFaceAvatar / computeFaceFields.
 * @param {string} profileId
 * @param {object} [o]
 * @param {number} [o.version] a known version (from GET /api/profiles/<id>): immutable cached URLs
 * @param {object} [o.model] static/models/face-model.json: adds `positions` and `uvs` (667 vertices)
 * @returns {Promise<{profile: object, avatar: object, face: object|null, texture: ImageBitmap|HTMLImageElement|null,
 *   normalisation: object|null, positions?: Float32Array, uvs?: Float32Array}>} face and texture are null
 *   for a cartoon profile (draw `avatar.style` with createFaceTexture)
 * @throws {ProfileApiError} ERR_NOT_FOUND for an unknown id; ERR_FACE_SCHEMA if the face fails validation
 */
export async function loadProfileFace(profileId, { version, model } = {}) {
  const profile = await getProfile(profileId);
  const v = version ?? profile.version;
  if (!profile.hasFace) return { profile, avatar: profile.avatar, face: null, texture: null, normalisation: null };
  const [face, blob] = await Promise.all([
    call(`${API}/${profileId}/face?v=${v}`).then((r) => r.json()),
    call(`${API}/${profileId}/texture?v=${v}`).then((r) => r.blob()),
  ]);
  try {
    validateFace(face);
  } catch (e) {
    throw new ProfileApiError(e.code ?? 'ERR_FACE_SCHEMA', e.message, 200);
  }
  const texture = await decodeImage(blob);
  const out = { profile, avatar: profile.avatar, face, texture, normalisation: face.normalisation };
  if (model) Object.assign(out, personalModel(model, face));
  return out;
}
