/**
 * The profile contract, one definition for the browser (fitting page, profile client), the server
 * (signaling-server/profiles/) and the tests: the face JSON format and its validator, the upload
 * limits and the error codes of the profile API. Pure JS, no DOM, no Node built-ins.
 * @module protocol/profile-format
 */
import { normaliseName } from './wire.js';
import { FACE_STYLES, normaliseLook } from './look.js';

/** Format tag and version of a fitted face (GET /api/profiles/<id>/face). */
export const FACE_FORMAT = 'cyberspace.profile-face';
export const FACE_VERSION = 1;
/** Skin vertices of the standard model (MediaPipe canonical indices 0..467) that a fit places. */
export const SKIN_VERTICES = 468;
/** Standard face size landmarks (vertex indices, as face-model.json `rig.sizeLandmarks`). */
export const SIZE_LANDMARKS = { right: 234, left: 454, top: 10, bottom: 152 };

/** Upload limits (defaults; the server takes overrides). */
export const DEFAULT_PROFILE_LIMITS = Object.freeze({
  maxBodyBytes: 2 * 1024 * 1024, // one JSON request (texture base64 inside)
  maxTextureBytes: 1024 * 1024, // decoded image bytes
  minTextureSide: 64, // px
  maxTextureSide: 2048, // px
  maxNameChars: 32,
  maxCustomBytes: 32 * 1024, // each of expressions / balloon / speaker, as JSON text
  maxCustomDepth: 8,
  maxJsonDepth: 32, // levels of arrays and objects in a request body (the body itself is level 1)
  maxListLimit: 200,
  // Creation per address (token bucket: a burst, then this many an hour; issue 16 item 8: 200
  // uploads of 1 MB took 12 s and 219 MB of database, anonymously)
  createsBurstPerAddress: 10,
  createsPerHourPerAddress: 20,
  // What the whole store may hold: profiles, and bytes of images and JSON together
  maxProfiles: 100000,
  maxTotalBytes: 4 * 1024 * 1024 * 1024,
  // A VRM avatar (PUT /api/profiles/<id>/vrm, issue 21): the file, its JSON chunk, the vertices of
  // all its meshes together, and each embedded texture's sides (a VRoid avatar has 20-70 k
  // vertices and 2048 px textures)
  maxVrmBytes: 16 * 1024 * 1024,
  maxVrmJsonBytes: 4 * 1024 * 1024,
  maxVrmVertices: 200000,
  maxVrmTextureSide: 4096,
});

/** Image types a texture may have (sniffed from the bytes, never trusted from the client). */
export const TEXTURE_TYPES = ['image/jpeg', 'image/png', 'image/webp'];
/** Cartoon face styles (web/render/face/face-texture.js FACE_TEXTURE_STYLES minus the photo-like one). */
export const CARTOON_STYLES = ['cartoon', 'cartoon-blue', 'cartoon-clown', 'neutral'];

/**
 * Every error of the profile API: code -> HTTP status and the rule it states. Listed in
 * docs/profiles.md; the server answers `{error: code, message, detail?}`.
 */
export const PROFILE_ERRORS = Object.freeze({
  ERR_BAD_URL: { status: 400, message: 'the request target is not a URL path' },
  ERR_NOT_FOUND: { status: 404, message: 'no such profile or route' },
  ERR_METHOD: { status: 405, message: 'method not allowed on this route' },
  ERR_UNAUTHORIZED: { status: 401, message: 'this change needs "Authorization: Bearer <token>"' },
  ERR_FORBIDDEN: { status: 403, message: 'the token does not own this profile' },
  ERR_CONTENT_TYPE: { status: 415, message: 'request body must be application/json (a VRM upload: model/gltf-binary)' },
  ERR_BODY_TOO_LARGE: { status: 413, message: 'request body is larger than the limit' },
  ERR_JSON: { status: 400, message: 'request body is not valid JSON' },
  ERR_JSON_DEPTH: { status: 400, message: 'request body is nested deeper than the limit' },
  ERR_FIELD: { status: 400, message: 'unknown or malformed field' },
  ERR_NAME: { status: 400, message: 'name must be 1..32 characters, no control characters' },
  ERR_AVATAR: { status: 400, message: 'avatar must be {kind: "photo"} or {kind: "cartoon", style}' },
  ERR_FACE_SCHEMA: { status: 422, message: 'face JSON does not match the cyberspace.profile-face v1 schema' },
  ERR_FACE_RANGE: { status: 422, message: 'face vertices out of the sane range' },
  ERR_FACE_MISSING: { status: 422, message: 'a photo avatar needs both a face and a texture' },
  ERR_IMAGE_TYPE: { status: 415, message: 'texture is not a JPEG, PNG or WebP image' },
  ERR_IMAGE_TOO_LARGE: { status: 413, message: 'texture is larger than the byte limit' },
  ERR_IMAGE_DIMENSIONS: { status: 422, message: 'texture width/height out of range' },
  ERR_IMAGE_CORRUPT: { status: 422, message: 'texture image data is corrupt or truncated' },
  ERR_TEXTURE_MISMATCH: { status: 422, message: 'face.texture width/height differ from the texture image' },
  ERR_CUSTOM: { status: 422, message: 'expressions/balloon/speaker must be JSON objects within the size limit' },
  ERR_LOOK: { status: 422, message: 'look must be {balloonColor: "#rrggbb", faceStyle: one of the face styles}' },
  ERR_VERSION_CONFLICT: { status: 412, message: 'If-Match version is not the current version' },
  ERR_RATE_LIMITED: { status: 429, message: 'too many profiles created from this address; try again later (Retry-After)' },
  ERR_VRM_TOO_LARGE: { status: 413, message: 'VRM file is larger than the limit' },
  ERR_VRM_FORMAT: { status: 422, message: 'not a well-formed binary glTF (.vrm) file' },
  ERR_VRM_NOT_VRM: { status: 422, message: 'the glTF file has no VRM data (VRMC_vrm 1.0 or VRM 0.x)' },
  ERR_VRM_EXTERNAL: { status: 422, message: 'the VRM file refers to other files or URLs; only self-contained files are taken' },
  ERR_VRM_VERTICES: { status: 422, message: 'the VRM has more vertices than the limit' },
  ERR_VRM_TEXTURE: { status: 422, message: 'a texture of the VRM is too large, damaged, or not PNG or JPEG' },
  ERR_QUOTA: { status: 507, message: 'the server holds as many profiles, or bytes of profiles, as it may; no new ones for now' },
});

/** A profile API error with a stable code (see PROFILE_ERRORS). */
export class ProfileError extends Error {
  /**
   * @param {keyof typeof PROFILE_ERRORS} code
   * @param {string} [detail] what exactly broke the rule
   */
  constructor(code, detail) {
    const def = PROFILE_ERRORS[code];
    if (!def) throw new Error(`unknown profile error code ${code}`);
    super(detail ? `${def.message}: ${detail}` : def.message);
    this.code = code;
    this.status = def.status;
    this.detail = detail ?? null;
  }
}

const isObj = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);
const finite = (v) => typeof v === 'number' && Number.isFinite(v);
const schema = (detail) => new ProfileError('ERR_FACE_SCHEMA', detail);
const range = (detail) => new ProfileError('ERR_FACE_RANGE', detail);

function checkPointList(list, name, dims) {
  if (!Array.isArray(list) || list.length !== SKIN_VERTICES) {
    throw schema(`${name} must be an array of ${SKIN_VERTICES} entries, got ${Array.isArray(list) ? list.length : typeof list}`);
  }
  for (let i = 0; i < list.length; i++) {
    const p = list[i];
    if (!Array.isArray(p) || p.length !== dims || !p.every(finite)) {
      throw schema(`${name}[${i}] must be [${dims === 2 ? 'x, y' : 'x, y, z'}] of finite numbers`);
    }
  }
}

/** Sane ranges of a personal model (mm, model frame; the standard face spans x ±77, y -94..83, z -24..76). */
export const FACE_RANGES = Object.freeze({ xMm: 250, yMm: 250, zMinMm: -150, zMaxMm: 200, sizeRatioMin: 0.5, sizeRatioMax: 2 });

/**
 * Validates a fitted face (the body of GET /face). Checks the schema and the sanity of the numbers:
 * 468 texture points within the texture (a margin of half its size around it is tolerated: a jaw
 * may leave the photo), 468 positions within FACE_RANGES, a face size within 0.5..2x the standard
 * and a normalisation that matches the positions (1 %).
 * @param {unknown} face parsed JSON
 * @param {{standardWidthMm?: number, standardHeightMm?: number}} [o]
 * @returns {object} the face, unchanged
 * @throws {ProfileError} ERR_FACE_SCHEMA or ERR_FACE_RANGE
 */
export function validateFace(face, { standardWidthMm = 153.28, standardHeightMm = 176.65 } = {}) {
  if (!isObj(face)) throw schema('face must be a JSON object');
  if (face.format !== FACE_FORMAT) throw schema(`format must be "${FACE_FORMAT}", got ${JSON.stringify(face.format)}`);
  if (face.version !== FACE_VERSION) throw schema(`version must be ${FACE_VERSION}, got ${JSON.stringify(face.version)}`);
  if (!isObj(face.texture) || !Number.isInteger(face.texture.width) || !Number.isInteger(face.texture.height)) {
    throw schema('texture must be {width, height} (integers, pixels of the stored texture)');
  }
  checkPointList(face.points, 'points', 2);
  checkPointList(face.positions, 'positions', 3);
  const n = face.normalisation;
  if (!isObj(n) || !['widthMm', 'heightMm', 'standardWidthMm', 'standardHeightMm'].every((k) => finite(n[k]))
    || !Array.isArray(n.scale) || n.scale.length !== 3 || !n.scale.every(finite)) {
    throw schema('normalisation must be {widthMm, heightMm, standardWidthMm, standardHeightMm, scale: [sx, sy, sz]}');
  }
  if (face.fit !== undefined && !isObj(face.fit)) throw schema('fit must be an object when present');
  if (face.source !== undefined && !isObj(face.source)) throw schema('source must be an object when present');

  const { width: w, height: h } = face.texture;
  for (let i = 0; i < SKIN_VERTICES; i++) {
    const [x, y] = face.points[i];
    if (x < -w / 2 || x > 1.5 * w || y < -h / 2 || y > 1.5 * h) {
      throw range(`points[${i}] = (${x.toFixed(1)}, ${y.toFixed(1)}) is far outside the ${w}x${h} texture`);
    }
    const [px, py, pz] = face.positions[i];
    if (Math.abs(px) > FACE_RANGES.xMm || Math.abs(py) > FACE_RANGES.yMm || pz < FACE_RANGES.zMinMm || pz > FACE_RANGES.zMaxMm) {
      throw range(`positions[${i}] = (${px.toFixed(1)}, ${py.toFixed(1)}, ${pz.toFixed(1)}) mm is outside the sane face box`);
    }
  }
  const P = face.positions;
  const L = SIZE_LANDMARKS;
  const widthMm = P[L.left][0] - P[L.right][0];
  const heightMm = P[L.top][1] - P[L.bottom][1];
  const rw = widthMm / standardWidthMm;
  const rh = heightMm / standardHeightMm;
  if (!(rw >= FACE_RANGES.sizeRatioMin && rw <= FACE_RANGES.sizeRatioMax && rh >= FACE_RANGES.sizeRatioMin && rh <= FACE_RANGES.sizeRatioMax)) {
    throw range(`face size ${widthMm.toFixed(1)} x ${heightMm.toFixed(1)} mm is not within 0.5..2x the standard ${standardWidthMm} x ${standardHeightMm} mm (mirrored or collapsed fit?)`);
  }
  if (Math.abs(n.widthMm - widthMm) > 0.01 * widthMm || Math.abs(n.heightMm - heightMm) > 0.01 * heightMm) {
    throw range(`normalisation ${n.widthMm} x ${n.heightMm} mm does not match the positions (${widthMm.toFixed(2)} x ${heightMm.toFixed(2)} mm)`);
  }
  return face;
}

/**
 * Validates a customisation field (expressions, balloon, speaker): a JSON object, bounded in size
 * and depth. Its inner structure belongs to the modules that use it (the AU editor, the voice
 * adaptation).
 * @param {string} field name for the message
 * @param {unknown} value
 * @param {typeof DEFAULT_PROFILE_LIMITS} [limits]
 * @returns {string} the canonical JSON text to store
 * @throws {ProfileError} ERR_CUSTOM
 */
export function validateCustom(field, value, limits = DEFAULT_PROFILE_LIMITS) {
  if (!isObj(value)) throw new ProfileError('ERR_CUSTOM', `${field} must be a JSON object`);
  const depth = (v, d) => {
    if (d > limits.maxCustomDepth) throw new ProfileError('ERR_CUSTOM', `${field} is nested deeper than ${limits.maxCustomDepth}`);
    if (v !== null && typeof v === 'object') for (const x of Object.values(v)) depth(x, d + 1);
  };
  depth(value, 1);
  const text = JSON.stringify(value);
  if (text.length > limits.maxCustomBytes) throw new ProfileError('ERR_CUSTOM', `${field} is ${text.length} bytes of JSON, over ${limits.maxCustomBytes}`);
  return text;
}

/**
 * Validates a look (balloon colour and face style, protocol/look.js).
 * @param {unknown} value
 * @returns {import('./look.js').Look} the look, colour in lower case
 * @throws {ProfileError} ERR_LOOK
 */
export function validateLook(value) {
  const look = normaliseLook(value);
  if (!look || Object.keys(value).length !== 2) {
    throw new ProfileError('ERR_LOOK', `look must be {balloonColor: "#rrggbb", faceStyle: ${FACE_STYLES.map((s) => `"${s}"`).join(' | ')}}`);
  }
  return look;
}

/**
 * Validates a display name: the one rule of the room (protocol/wire.js `normaliseName`: trimmed,
 * NFC, 1..maxNameChars characters, no C0 or C1 control characters).
 * @param {unknown} name
 * @param {typeof DEFAULT_PROFILE_LIMITS} [limits]
 * @returns {string} trimmed and NFC-normalised
 * @throws {ProfileError} ERR_NAME
 */
export function validateName(name, limits = DEFAULT_PROFILE_LIMITS) {
  if (typeof name !== 'string') throw new ProfileError('ERR_NAME', 'name must be a string');
  const n = normaliseName(name, limits.maxNameChars);
  if (n === null) throw new ProfileError('ERR_NAME', JSON.stringify(name));
  return n;
}

/**
 * Validates the avatar choice.
 * @param {unknown} avatar
 * @returns {{kind: 'photo'} | {kind: 'cartoon', style: string}}
 * @throws {ProfileError} ERR_AVATAR
 */
export function validateAvatar(avatar) {
  if (isObj(avatar) && avatar.kind === 'photo' && Object.keys(avatar).length === 1) return { kind: 'photo' };
  if (isObj(avatar) && avatar.kind === 'cartoon' && CARTOON_STYLES.includes(avatar.style) && Object.keys(avatar).length === 2) {
    return { kind: 'cartoon', style: avatar.style };
  }
  throw new ProfileError('ERR_AVATAR', JSON.stringify(avatar)?.slice(0, 80));
}
