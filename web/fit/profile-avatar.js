/**
 * One call from a profile id to a face avatar, for the room page: fetches the profile's face and
 * texture (profile-client.js), computes the personal deformation fields, and creates the
 * web/render/face avatar with the photo texture, or the chosen cartoon face. The textures are made
 * with the three.js namespace passed in (as createFaceTexture takes it), so this module has no
 * import of three.js itself; it does load three.js, though, through web/render/face/face-avatar.js,
 * which creates the avatar's meshes and materials.
 * @module web/fit/profile-avatar
 */
import { loadProfileFace } from './profile-client.js';
import { computeFaceFields } from '../render/face/face-fields.js';
import { loadFaceWasm } from '../render/face/face-wasm.js';
import { createFaceAvatar } from '../render/face/face-avatar.js';
import { createFaceTexture } from '../render/face/face-texture.js';
import { paintNeutralLips } from '../render/face/photo-lips.js';

let wasmPromise = null;

/**
 * What a face avatar of a profile is made of: the texture (photo or painted cartoon style) and,
 * for a photo, the personal positions, uvs and deformation fields.
 * @param {object} o
 * @param {typeof import('three')} o.THREE
 * @param {{model: object, au: object, mouth: object, fields: object}} o.standard loadStandardFace() result
 * @param {string} o.profileId
 * @returns {Promise<{kind: 'photo'|'cartoon', style: string|null, texture: import('three').Texture|null,
 *   positions: Float32Array|null, uvs: Float32Array|null, fields: object, profile: object,
 *   textureSize: {width: number, height: number}|null, normalisation: object|null, lipsPainted?: boolean}>}
 *   lipsPainted: the photo's open or smiling mouth is drawn over with closed lips
 * @throws {import('./profile-client.js').ProfileApiError} e.g. ERR_NOT_FOUND (draw the default face then)
 */
export async function loadProfileFaceParts({ THREE, standard, profileId }) {
  const { model, au } = standard;
  const p = await loadProfileFace(profileId, { model });
  if (!p.face) {
    return { kind: 'cartoon', style: p.avatar.style ?? 'cartoon', texture: null, positions: null, uvs: null, fields: standard.fields, profile: p.profile, textureSize: null, normalisation: null };
  }
  wasmPromise ??= loadFaceWasm();
  const wasm = await wasmPromise;
  const canvas = document.createElement('canvas');
  canvas.width = p.texture.width;
  canvas.height = p.texture.height;
  canvas.getContext('2d').drawImage(p.texture, 0, 0);
  p.texture.close?.();
  // An open or smiling mouth in the photo is drawn over with closed lips (web/render/face/photo-lips.js).
  const lipsPainted = p.photoMouth.open || p.photoMouth.smiling;
  const texture = new THREE.CanvasTexture(lipsPainted ? paintNeutralLips(canvas, p.face.points) : canvas); // flipY on upload matches the uvs' v-up
  texture.colorSpace = THREE.SRGBColorSpace;
  const fields = computeFaceFields({ wasm, model, au, positions: p.positions });
  return { kind: 'photo', style: null, texture, positions: p.positions, uvs: p.uvs, fields, profile: p.profile, textureSize: { width: canvas.width, height: canvas.height }, normalisation: p.normalisation, lipsPainted };
}

/**
 * One call from a profile id to a face avatar (see loadProfileFaceParts).
 * @param {object} o
 * @param {typeof import('three')} o.THREE
 * @param {{model: object, au: object, mouth: object, fields: object}} o.standard loadStandardFace() result
 * @param {string} o.profileId
 * @param {object} [o.avatarOptions] passed to createFaceAvatar (deform, shading, metresPerMm)
 * @returns {Promise<{avatar: import('../render/face/face-avatar.js').FaceAvatar, profile: object,
 *   kind: 'photo'|'cartoon', texture: {width: number, height: number}|null, normalisation: object|null}>}
 */
export async function createProfileFaceAvatar({ THREE, standard, profileId, avatarOptions = {} }) {
  const { model, mouth } = standard;
  const parts = await loadProfileFaceParts({ THREE, standard, profileId });
  const texture = parts.texture ?? createFaceTexture(THREE, model, { style: parts.style });
  const avatar = createFaceAvatar({ ...avatarOptions, model, fields: parts.fields, mouth, texture, positions: parts.positions ?? undefined, uvs: parts.uvs ?? undefined });
  return { avatar, profile: parts.profile, kind: parts.kind, texture: parts.textureSize, normalisation: parts.normalisation };
}
