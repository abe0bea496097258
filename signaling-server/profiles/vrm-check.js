/**
 * Checks an uploaded VRM avatar (issue 21) before anything is stored: the file is parsed as data
 * and never executed. Cheap checks come first and nothing is decoded beyond what the limits allow:
 * the size, the GLB container (protocol/glb.js), the JSON chunk's size and nesting, the VRM
 * extension (VRMC_vrm 1.0 or VRM 0.x), no outside references (every buffer and image inside the
 * file), every buffer view and accessor within the binary chunk, the vertices of all meshes
 * together, and each embedded texture with the profile textures' own checker (image-check.js:
 * sniffed type, header dimensions before any inflating, structure). Limits and codes are
 * protocol/profile-format.js's (DEFAULT_PROFILE_LIMITS maxVrm*, PROFILE_ERRORS ERR_VRM_*).
 * @module signaling-server/profiles/vrm-check
 */
import { parseGlb } from '../../protocol/glb.js';
import { ProfileError, DEFAULT_PROFILE_LIMITS } from '../../protocol/profile-format.js';
import { checkImage } from './image-check.js';

const COMPONENT_BYTES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const TYPE_COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
/** Nesting of the glTF JSON a VRM needs (extensions inside materials inside ...) with room to spare. */
const MAX_JSON_DEPTH = 64;

const format = (detail) => new ProfileError('ERR_VRM_FORMAT', detail);
const count = (v) => Number.isInteger(v) && v >= 0;

/** Refuses JSON nested deeper than `maxDepth`, without recursion. */
function checkDepth(value, maxDepth) {
  const stack = [[value, 1]];
  while (stack.length) {
    const [v, depth] = stack.pop();
    if (depth > maxDepth) throw format(`JSON nested more than ${maxDepth} levels deep`);
    for (const x of Object.values(v)) if (x !== null && typeof x === 'object') stack.push([x, depth + 1]);
  }
}

/**
 * Validates a VRM file.
 * @param {Uint8Array} bytes the whole file
 * @param {typeof DEFAULT_PROFILE_LIMITS} [limits]
 * @returns {{specVersion: string, vertices: number, images: {type: string, width: number, height: number}[], bytes: number, name: string|null}}
 *   specVersion: '1.0' (VRMC_vrm) or '0.x' (the VRM extension)
 * @throws {ProfileError} ERR_VRM_TOO_LARGE, ERR_VRM_FORMAT, ERR_VRM_NOT_VRM, ERR_VRM_EXTERNAL,
 *   ERR_VRM_VERTICES, ERR_VRM_TEXTURE
 */
export function checkVrm(bytes, limits = DEFAULT_PROFILE_LIMITS) {
  if (bytes.byteLength > limits.maxVrmBytes) throw new ProfileError('ERR_VRM_TOO_LARGE', `${bytes.byteLength} bytes, limit ${limits.maxVrmBytes}`);
  if (bytes.byteLength >= 20) {
    // the JSON chunk's length, before its text is decoded
    const jsonLength = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(12, true);
    if (jsonLength > limits.maxVrmJsonBytes) throw format(`JSON chunk of ${jsonLength} bytes, limit ${limits.maxVrmJsonBytes}`);
  }
  let json;
  let bin;
  try {
    ({ json, bin } = parseGlb(bytes));
  } catch (e) {
    throw format(e.message);
  }
  if (json === null || typeof json !== 'object' || Array.isArray(json)) throw format('the JSON chunk is not an object');
  checkDepth(json, MAX_JSON_DEPTH);
  const ext = json.extensions ?? {};
  const specVersion = ext.VRMC_vrm ? String(ext.VRMC_vrm.specVersion ?? '') : ext.VRM ? '0.x' : null;
  if (!specVersion) throw new ProfileError('ERR_VRM_NOT_VRM', 'no VRMC_vrm or VRM extension');
  if (ext.VRMC_vrm && !['1.0', '1.0-beta'].includes(specVersion)) throw new ProfileError('ERR_VRM_NOT_VRM', `VRMC_vrm specVersion "${specVersion}"`);

  const list = (name) => {
    const v = json[name] ?? [];
    if (!Array.isArray(v)) throw format(`${name} is not an array`);
    return v;
  };
  const buffers = list('buffers');
  buffers.forEach((b, i) => {
    if (b?.uri !== undefined) throw new ProfileError('ERR_VRM_EXTERNAL', `buffers[${i}] has a uri`);
    if (i > 0) throw format('a .vrm file has one buffer, its binary chunk');
  });
  const views = list('bufferViews');
  views.forEach((v, i) => {
    const offset = v?.byteOffset ?? 0;
    if (v?.buffer !== 0 || !count(offset) || !count(v.byteLength) || offset + v.byteLength > bin.byteLength) {
      throw format(`bufferViews[${i}] is not within the binary chunk (${bin.byteLength} bytes)`);
    }
  });
  const accessors = list('accessors');
  accessors.forEach((a, i) => {
    const size = COMPONENT_BYTES[a?.componentType] * TYPE_COMPONENTS[a?.type];
    if (!size || !count(a.count)) throw format(`accessors[${i}] has no valid componentType, type and count`);
    if (a.bufferView === undefined) return; // zeros (or sparse): counted by the vertex limit below
    const view = views[a.bufferView];
    if (!view) throw format(`accessors[${i}] refers to bufferViews[${a.bufferView}], which does not exist`);
    const stride = view.byteStride ?? size;
    const need = (a.byteOffset ?? 0) + (a.count ? (a.count - 1) * stride + size : 0);
    if (!count(a.byteOffset ?? 0) || need > view.byteLength) throw format(`accessors[${i}] needs ${need} bytes, its view has ${view.byteLength}`);
  });
  // every vertex of every mesh, each POSITION accessor counted once
  const positions = new Set();
  list('meshes').forEach((m, i) => {
    if (!Array.isArray(m?.primitives)) throw format(`meshes[${i}] has no primitives`);
    for (const p of m.primitives) {
      const a = p?.attributes?.POSITION;
      if (a === undefined) continue;
      if (!accessors[a]) throw format(`meshes[${i}] refers to accessors[${a}], which does not exist`);
      positions.add(a);
    }
  });
  let vertices = 0;
  for (const a of positions) vertices += accessors[a].count;
  if (vertices > limits.maxVrmVertices) throw new ProfileError('ERR_VRM_VERTICES', `${vertices} vertices, limit ${limits.maxVrmVertices}`);

  const imageLimits = { ...limits, maxTextureBytes: limits.maxVrmBytes, minTextureSide: 1, maxTextureSide: limits.maxVrmTextureSide };
  const images = list('images').map((img, i) => {
    if (img?.uri !== undefined) throw new ProfileError('ERR_VRM_EXTERNAL', `images[${i}] has a uri${String(img.uri).startsWith('data:') ? ' (data: URIs are not taken either)' : ''}`);
    const view = views[img?.bufferView];
    if (!view) throw format(`images[${i}] has no bufferView`);
    const start = view.byteOffset ?? 0;
    try {
      const info = checkImage(bin.subarray(start, start + view.byteLength), imageLimits);
      if (info.type === 'image/webp') throw new ProfileError('ERR_IMAGE_TYPE', 'WebP needs EXT_texture_webp, which VRM apps do not read');
      return info;
    } catch (e) {
      if (!(e instanceof ProfileError)) throw e;
      throw new ProfileError('ERR_VRM_TEXTURE', `images[${i}]: ${e.code}: ${e.message}`);
    }
  });
  const name = ext.VRMC_vrm?.meta?.name ?? ext.VRM?.meta?.title ?? null;
  return { specVersion, vertices, images, bytes: bytes.byteLength, name: typeof name === 'string' ? name.slice(0, 64) : null };
}
