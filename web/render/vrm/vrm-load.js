/**
 * Reads a VRM file with @pixiv/three-vrm (served from node_modules at /vendor/three-vrm/ through
 * the page's import map) and describes what it holds: meta, humanoid bones, lookAt, every
 * expression with what its morph targets move, the meshes' vertex and morph target counts, and
 * the textures. The file is parsed, never executed (glTF is data). Used by the VRM viewer page
 * (/fit/vrm.html) to check an exported avatar, and the start of issue 21's import.
 * @module web/render/vrm/vrm-load
 */
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { VRMLoaderPlugin, VRMMetaLoaderPlugin, VRMUtils } from '@pixiv/three-vrm';
import { parseGlb } from '../../../protocol/glb.js';

/** Largest file the viewer opens (bytes). */
export const MAX_VRM_BYTES = 64 * 1024 * 1024;

/** A file that cannot be shown, with a stable code. */
export class VrmLoadError extends Error {
  /** @param {'ERR_VRM_TOO_LARGE'|'ERR_VRM_PARSE'|'ERR_VRM_NOT_VRM'} code @param {string} message */
  constructor(code, message) {
    super(message);
    this.code = code;
  }
}

/**
 * The largest distance (m) a morph-target expression moves any vertex at weight 1.
 * @param {import('@pixiv/three-vrm').VRMExpression} expression
 */
function largestMove(expression) {
  let most = 0;
  for (const bind of expression.binds) {
    for (const mesh of bind.primitives ?? []) {
      const target = mesh.geometry.morphAttributes.position?.[bind.index];
      if (!target) continue;
      const relative = mesh.geometry.morphTargetsRelative;
      const base = mesh.geometry.attributes.position;
      for (let i = 0; i < target.count; i++) {
        const dx = target.getX(i) - (relative ? 0 : base.getX(i));
        const dy = target.getY(i) - (relative ? 0 : base.getY(i));
        const dz = target.getZ(i) - (relative ? 0 : base.getZ(i));
        most = Math.max(most, Math.hypot(dx, dy, dz) * bind.weight);
      }
    }
  }
  return most;
}

/**
 * Parses a VRM (or glTF) file.
 * @param {ArrayBuffer} buffer the file's bytes
 * @returns {Promise<{vrm: import('@pixiv/three-vrm').VRM|null, scene: THREE.Group, summary: object}>}
 *   vrm is null for a glTF without VRM data
 * @throws {VrmLoadError}
 */
export async function loadVrm(buffer) {
  if (buffer.byteLength > MAX_VRM_BYTES) throw new VrmLoadError('ERR_VRM_TOO_LARGE', `that file is ${(buffer.byteLength / 1048576).toFixed(1)} MB, more than the ${MAX_VRM_BYTES / 1048576} MB this page opens`);
  let json;
  try {
    ({ json } = parseGlb(buffer));
  } catch (e) {
    throw new VrmLoadError('ERR_VRM_PARSE', `that is not a binary glTF or VRM file (${e.message})`);
  }
  const loader = new GLTFLoader();
  loader.register((parser) => {
    // Images stored in the file reach the loader as blob: URLs. Chromium's default here,
    // ImageBitmapLoader, fetch()es them, which the pages' CSP refuses (connect-src 'self'); an
    // <img> may show them (img-src blob:), so textures load through TextureLoader instead.
    parser.textureLoader = new THREE.TextureLoader(parser.options.manager);
    return new VRMLoaderPlugin(parser, { metaPlugin: new VRMMetaLoaderPlugin(parser, { needThumbnailImage: true }) });
  });
  let gltf;
  try {
    gltf = await loader.parseAsync(buffer, '');
  } catch (e) {
    throw new VrmLoadError('ERR_VRM_PARSE', `the file could not be read (${e.message})`);
  }
  const vrm = gltf.userData.vrm ?? null;
  const meshes = [];
  gltf.scene.traverse((o) => {
    if (!o.isMesh) return;
    const morphs = o.geometry.morphAttributes.position ?? [];
    const material = Array.isArray(o.material) ? o.material : [o.material];
    meshes.push({
      name: o.name,
      vertices: o.geometry.attributes.position.count,
      morphTargets: morphs.length,
      morphTargetVertexCounts: [...new Set(morphs.map((m) => m.count))],
      textures: material.filter((m) => m.map?.image).map((m) => ({ width: m.map.image.width, height: m.map.image.height })),
    });
  });
  const images = json.images ?? [];
  const summary = {
    vrm: Boolean(vrm),
    specVersion: json.extensions?.VRMC_vrm?.specVersion ?? null,
    meshes,
    images: images.length,
    imagesEmbedded: images.every((img) => img.bufferView !== undefined && img.uri === undefined),
    meta: null, expressions: [], humanBones: [], lookAt: null,
  };
  if (vrm) {
    const m = vrm.meta;
    summary.meta = {
      name: m.name, authors: m.authors, licenseUrl: m.licenseUrl, avatarPermission: m.avatarPermission,
      commercialUsage: m.commercialUsage, allowRedistribution: m.allowRedistribution, modification: m.modification,
      thumbnail: m.thumbnailImage ? { width: m.thumbnailImage.width, height: m.thumbnailImage.height } : null,
    };
    const presets = new Set(Object.keys(vrm.expressionManager?.presetExpressionMap ?? {}));
    summary.expressions = (vrm.expressionManager?.expressions ?? []).map((e) => ({
      name: e.expressionName, preset: presets.has(e.expressionName), binds: e.binds.length, largestMoveM: largestMove(e),
    }));
    summary.humanBones = Object.keys(vrm.humanoid?.humanBones ?? {}).filter((b) => vrm.humanoid.getRawBoneNode(b));
    summary.lookAt = vrm.lookAt ? { type: vrm.lookAt.applier?.constructor?.type ?? null, offsetFromHeadBone: vrm.lookAt.offsetFromHeadBone.toArray() } : null;
    VRMUtils.rotateVRM0(vrm); // a VRM 0.x file faces -z; 1.0 files are left as they are
  }
  return { vrm, scene: gltf.scene, summary };
}

export { THREE };
