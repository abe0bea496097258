// Small VRM files built in code for the tests (test/profiles/vrm-upload.test.js, e2e/vrm-export.test.js).
import { buildGlb } from '../../protocol/glb.js';
import { makePng } from './fixtures.js';

/**
 * A small VRM 1.0 file: one triangle mesh of `vertices` vertices (stored, or only claimed when
 * `claimVertices` is set: an accessor without data), the given embedded images.
 */
export function makeVrm({ vertices = 3, claimVertices = null, images = [makePng(64, 64)], vrm = true, imageUri = null, bufferUri = null } = {}) {
  const positions = new Float32Array(vertices * 3).map((_, i) => (i % 7) / 7);
  const parts = [new Uint8Array(positions.buffer)];
  const json = {
    asset: { version: '2.0' },
    buffers: [{ byteLength: 0, ...(bufferUri ? { uri: bufferUri } : {}) }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: positions.byteLength }],
    accessors: [claimVertices
      ? { componentType: 5126, type: 'VEC3', count: claimVertices }
      : { bufferView: 0, componentType: 5126, type: 'VEC3', count: vertices, min: [0, 0, 0], max: [1, 1, 1] }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }],
    nodes: [{ name: 'head', mesh: 0 }],
    scenes: [{ nodes: [0] }],
    images: [],
    ...(vrm ? { extensions: { VRMC_vrm: { specVersion: '1.0', meta: { name: 'Test avatar', authors: ['t'], licenseUrl: 'https://vrm.dev/licenses/1.0/' }, humanoid: { humanBones: { head: { node: 0 } } } } }, extensionsUsed: ['VRMC_vrm'] } : {}),
  };
  let offset = positions.byteLength;
  for (const img of images) {
    const pad = (4 - (offset % 4)) % 4;
    parts.push(new Uint8Array(pad));
    offset += pad;
    json.bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: img.byteLength });
    json.images.push({ mimeType: 'image/png', bufferView: json.bufferViews.length - 1 });
    parts.push(new Uint8Array(img));
    offset += img.byteLength;
  }
  if (imageUri) json.images.push({ uri: imageUri });
  const bin = new Uint8Array(offset);
  let at = 0;
  for (const p of parts) { bin.set(p, at); at += p.byteLength; }
  return buildGlb(json, bin);
}

