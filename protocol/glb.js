/**
 * The binary glTF container (GLB, glTF 2.0 §4.4): a 12-byte header (magic `glTF`, version 2,
 * total length), a JSON chunk (padded with spaces to 4 bytes) and an optional BIN chunk (padded
 * with zeros). Read and written here so the VRM exporter can add what three.js's GLTFExporter does
 * not write (the VRMC_vrm extension, a thumbnail image) to the file it produced, and so that the
 * server and the browser read an uploaded VRM the same way. Plain data, no DOM: runs in the
 * browser and in Node.
 * @module protocol/glb
 */

/** `glTF` as a little-endian u32. */
export const GLB_MAGIC = 0x46546c67;
/** Chunk types: `JSON` and `BIN\0`. */
export const CHUNK_JSON = 0x4e4f534a;
export const CHUNK_BIN = 0x004e4942;

/** A file that is not a GLB this module can read, with a stable code. */
export class GlbError extends Error {
  /** @param {'ERR_GLB_MAGIC'|'ERR_GLB_VERSION'|'ERR_GLB_LENGTH'|'ERR_GLB_CHUNK'|'ERR_GLB_JSON'} code @param {string} message */
  constructor(code, message) {
    super(message);
    this.code = code;
  }
}

/**
 * Splits a GLB into its JSON and its binary chunk.
 * @param {ArrayBuffer|Uint8Array} glb
 * @returns {{json: object, bin: Uint8Array}} bin is empty when the file has no BIN chunk
 * @throws {GlbError}
 */
export function parseGlb(glb) {
  const bytes = glb instanceof Uint8Array ? glb : new Uint8Array(glb);
  if (bytes.byteLength < 20) throw new GlbError('ERR_GLB_LENGTH', `a GLB has at least 20 bytes, this file has ${bytes.byteLength}`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (view.getUint32(0, true) !== GLB_MAGIC) throw new GlbError('ERR_GLB_MAGIC', 'a GLB starts with "glTF"');
  const version = view.getUint32(4, true);
  if (version !== 2) throw new GlbError('ERR_GLB_VERSION', `GLB version must be 2, got ${version}`);
  const length = view.getUint32(8, true);
  if (length !== bytes.byteLength) throw new GlbError('ERR_GLB_LENGTH', `the header says ${length} bytes, the file has ${bytes.byteLength}`);
  let json = null;
  let bin = new Uint8Array(0);
  for (let at = 12; at < length;) {
    if (at + 8 > length) throw new GlbError('ERR_GLB_CHUNK', `chunk header at byte ${at} runs past the end`);
    const chunkLength = view.getUint32(at, true);
    const type = view.getUint32(at + 4, true);
    const start = at + 8;
    if (start + chunkLength > length) throw new GlbError('ERR_GLB_CHUNK', `chunk at byte ${at} (${chunkLength} bytes) runs past the end`);
    const data = bytes.subarray(start, start + chunkLength);
    if (json === null) {
      if (type !== CHUNK_JSON) throw new GlbError('ERR_GLB_CHUNK', 'the first chunk must be JSON');
      try {
        json = JSON.parse(new TextDecoder().decode(data));
      } catch (e) {
        throw new GlbError('ERR_GLB_JSON', `the JSON chunk does not parse: ${e.message}`);
      }
    } else if (type === CHUNK_BIN) {
      bin = data;
    }
    at = start + chunkLength;
  }
  if (json === null) throw new GlbError('ERR_GLB_CHUNK', 'no JSON chunk');
  return { json, bin };
}

const pad4 = (n) => (n + 3) & ~3;

/**
 * Packs JSON and a binary chunk into a GLB; `json.buffers[0].byteLength` is set to the binary's
 * length (a GLB's BIN chunk is buffer 0, with no uri).
 * @param {object} json the glTF JSON
 * @param {Uint8Array} [bin] the binary chunk's content (unpadded)
 * @returns {Uint8Array}
 */
export function buildGlb(json, bin = new Uint8Array(0)) {
  if (bin.byteLength) {
    json.buffers ??= [{}];
    json.buffers[0].byteLength = bin.byteLength;
    delete json.buffers[0].uri;
  }
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jsonLength = pad4(text.byteLength);
  const binLength = bin.byteLength ? pad4(bin.byteLength) : 0;
  const total = 12 + 8 + jsonLength + (bin.byteLength ? 8 + binLength : 0);
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, GLB_MAGIC, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonLength, true);
  view.setUint32(16, CHUNK_JSON, true);
  out.set(text, 20);
  out.fill(0x20, 20 + text.byteLength, 20 + jsonLength);
  if (bin.byteLength) {
    const at = 20 + jsonLength;
    view.setUint32(at, binLength, true);
    view.setUint32(at + 4, CHUNK_BIN, true);
    out.set(bin, at + 8);
  }
  return out;
}

/**
 * Appends bytes to the binary chunk as a new buffer view (aligned to 4 bytes, as accessors and
 * images need nothing stricter) and returns the view's index and the new binary.
 * @param {object} json changed in place: a bufferView is added
 * @param {Uint8Array} bin the binary so far
 * @param {Uint8Array} bytes
 * @returns {{bufferView: number, bin: Uint8Array}}
 */
export function appendBufferView(json, bin, bytes) {
  const offset = pad4(bin.byteLength);
  const next = new Uint8Array(offset + bytes.byteLength);
  next.set(bin);
  next.set(bytes, offset);
  json.buffers ??= [{ byteLength: 0 }];
  json.bufferViews ??= [];
  json.bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: bytes.byteLength });
  return { bufferView: json.bufferViews.length - 1, bin: next };
}

/**
 * Adds an image stored in the binary chunk (not referenced by any texture: e.g. VRM's thumbnail).
 * @param {object} json changed in place
 * @param {Uint8Array} bin
 * @param {Uint8Array} bytes PNG or JPEG bytes
 * @param {'image/png'|'image/jpeg'} mimeType
 * @param {string} [name]
 * @returns {{image: number, bin: Uint8Array}}
 */
export function appendImage(json, bin, bytes, mimeType, name) {
  const { bufferView, bin: next } = appendBufferView(json, bin, bytes);
  json.images ??= [];
  json.images.push({ ...(name ? { name } : {}), mimeType, bufferView });
  return { image: json.images.length - 1, bin: next };
}

/**
 * The bytes of an image of the file (one stored in a buffer view of the BIN chunk).
 * @param {object} json
 * @param {Uint8Array} bin
 * @param {number} index image index
 * @returns {{mimeType: string, bytes: Uint8Array}}
 */
export function imageBytes(json, bin, index) {
  const img = json.images?.[index];
  const view = img && json.bufferViews?.[img.bufferView];
  if (!view) throw new GlbError('ERR_GLB_CHUNK', `image ${index} is not stored in the binary chunk`);
  const start = view.byteOffset ?? 0;
  return { mimeType: img.mimeType, bytes: bin.subarray(start, start + view.byteLength) };
}
