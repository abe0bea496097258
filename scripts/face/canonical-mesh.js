/**
 * Reads MediaPipe's canonical face mesh (Apache-2.0) out of the npm package
 * `@mediapipe/face_mesh@0.4.1657299874`, where it is packed inside
 * `face_mesh_solution_packed_assets.data` as the protobuf
 * `geometry_pipeline_metadata_landmarks.binarypb` (byte range listed by the package's loader .js).
 *
 * Protobuf layout (mediapipe/modules/face_geometry/protos):
 *   GeometryPipelineMetadata { 1: Mesh3d canonical_mesh, 2: repeated WeightedLandmarkRef, 3: input_source enum }
 *   Mesh3d { 1: vertex_type enum (0 = VERTEX_PT: x,y,z,u,v), 2: primitive_type enum (0 = TRIANGLE),
 *            3: repeated float vertex_buffer, 4: repeated uint32 index_buffer }
 * (this file stores the repeated fields unpacked; packed is accepted too).
 *
 * @module scripts/face/canonical-mesh
 */
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';

const require = createRequire(import.meta.url);
const ASSET_NAME = 'geometry_pipeline_metadata_landmarks.binarypb';

/** Locates the byte range of the packed asset by reading the package's loader script. */
function findAssetRange(pkgDir) {
  const loader = readFileSync(join(pkgDir, 'face_mesh_solution_packed_assets_loader.js'), 'utf8');
  const re = new RegExp(`"filename":\\s*"[^"]*/${ASSET_NAME.replace('.', '\\.')}",\\s*"start":\\s*(\\d+),\\s*"end":\\s*(\\d+)`);
  const m = loader.match(re);
  if (!m) throw new Error(`${ASSET_NAME} not listed in the face_mesh loader`);
  return { start: Number(m[1]), end: Number(m[2]) };
}

function readVarint(buf, pos) {
  let value = 0;
  let shift = 0;
  for (;;) {
    const b = buf[pos++];
    value += (b & 0x7f) * 2 ** shift;
    if (b < 0x80) return [value, pos];
    shift += 7;
  }
}

/** Iterates the fields of one protobuf message: yields {field, wire, value|bytes}. */
function* fields(buf) {
  let pos = 0;
  while (pos < buf.length) {
    let key;
    [key, pos] = readVarint(buf, pos);
    const field = Math.floor(key / 8);
    const wire = key & 7;
    if (wire === 0) {
      let v;
      [v, pos] = readVarint(buf, pos);
      yield { field, wire, value: v };
    } else if (wire === 2) {
      let len;
      [len, pos] = readVarint(buf, pos);
      yield { field, wire, bytes: buf.subarray(pos, pos + len) };
      pos += len;
    } else if (wire === 5) {
      yield { field, wire, bytes: buf.subarray(pos, pos + 4) };
      pos += 4;
    } else if (wire === 1) {
      yield { field, wire, bytes: buf.subarray(pos, pos + 8) };
      pos += 8;
    } else {
      throw new Error(`unsupported protobuf wire type ${wire}`);
    }
  }
}

/**
 * Loads the canonical mesh.
 * @returns {{positions: Float64Array, uvs: Float64Array, triangles: Uint32Array, vertexCount: number,
 *   source: {package: string, version: string, file: string, start: number, end: number}}}
 *   positions in cm (x right, y up, z toward the viewer), uvs with v growing downwards (as stored).
 */
export function loadCanonicalMesh() {
  const pkgJson = require.resolve('@mediapipe/face_mesh/package.json');
  const pkgDir = dirname(pkgJson);
  const version = JSON.parse(readFileSync(pkgJson, 'utf8')).version;
  const { start, end } = findAssetRange(pkgDir);
  const data = readFileSync(join(pkgDir, 'face_mesh_solution_packed_assets.data'));
  const msg = new Uint8Array(data.buffer, data.byteOffset + start, end - start);
  let mesh = null;
  for (const f of fields(msg)) if (f.field === 1 && f.wire === 2) mesh = f.bytes;
  if (!mesh) throw new Error('canonical_mesh field missing');
  const floats = [];
  const indices = [];
  for (const f of fields(mesh)) {
    if (f.field === 1 && f.wire === 0 && f.value !== 0) throw new Error('vertex_type is not VERTEX_PT');
    if (f.field === 3) {
      const b = f.bytes;
      const dv = new DataView(b.buffer, b.byteOffset, b.byteLength);
      for (let i = 0; i < b.byteLength; i += 4) floats.push(dv.getFloat32(i, true));
    } else if (f.field === 4) {
      if (f.wire === 2) {
        let p = 0;
        while (p < f.bytes.length) {
          let v;
          [v, p] = readVarint(f.bytes, p);
          indices.push(v);
        }
      } else {
        indices.push(f.value);
      }
    }
  }
  const n = floats.length / 5;
  const positions = new Float64Array(n * 3);
  const uvs = new Float64Array(n * 2);
  for (let i = 0; i < n; i++) {
    positions[i * 3] = floats[i * 5];
    positions[i * 3 + 1] = floats[i * 5 + 1];
    positions[i * 3 + 2] = floats[i * 5 + 2];
    uvs[i * 2] = floats[i * 5 + 3];
    uvs[i * 2 + 1] = floats[i * 5 + 4];
  }
  return {
    positions, uvs, triangles: Uint32Array.from(indices), vertexCount: n,
    source: { package: '@mediapipe/face_mesh', version, file: `face_mesh_solution_packed_assets.data#${ASSET_NAME}`, start, end },
  };
}

/**
 * Loads the open-mouth/open-eye triangle list of the same mesh from
 * `@tensorflow-models/face-landmarks-detection` dist/constants.js
 * (MEDIAPIPE_FACE_MESH_CONNECTED_KEYPOINTS_PAIRS: consecutive pairs, three per triangle).
 * @returns {Uint32Array} triangle indices (852 triangles)
 */
export function loadOpenTriangles() {
  // dist/constants.js is a CommonJS module with no side effects beyond its exports.
  const pairs = require('@tensorflow-models/face-landmarks-detection/dist/constants.js')
    .MEDIAPIPE_FACE_MESH_CONNECTED_KEYPOINTS_PAIRS;
  if (!Array.isArray(pairs)) throw new Error('MEDIAPIPE_FACE_MESH_CONNECTED_KEYPOINTS_PAIRS not found');
  if (pairs.length % 3 !== 0) throw new Error(`pair count ${pairs.length} is not a multiple of 3`);
  const tris = [];
  for (let i = 0; i < pairs.length; i += 3) tris.push(pairs[i][0], pairs[i + 1][0], pairs[i + 2][0]);
  return Uint32Array.from(tris);
}
