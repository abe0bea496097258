/**
 * Computes a face model's displacement fields (one per Action Unit, one per mouth parameter) with the
 * `face` wasm module. Computed once per face model (standard or personal); the result feeds
 * createFaceAvatar as morph targets. No three.js here.
 * @module web/render/face/face-fields
 */
import { buildRigBlob, mouthChannels, auChannels } from '../../../protocol/rig-blob.js';

/**
 * @typedef {object} FaceFields
 * @property {string[]} auNames AU keys in field order, e.g. ["AU1", "AU2", ...]
 * @property {Float32Array[]} au displacement per AU at intensity 1, `vertices x 3` mm each
 * @property {string[]} mouthNames the 13 mouth parameter names (mouth.json order)
 * @property {Float32Array[]} mouth displacement per +1 mm of each mouth parameter
 * @property {number} vertexCount
 */

/**
 * @param {object} o
 * @param {import('./face-wasm.js').FaceWasm} o.wasm loaded face wasm
 * @param {object} o.model static/models/face-model.json
 * @param {object} o.au static/models/au.json
 * @param {ArrayLike<number>} [o.positions] a personal model's positions (mm); the standard face if omitted
 * @returns {FaceFields}
 */
export function computeFaceFields({ wasm, model, au, positions = model.positions }) {
  const n = model.counts.vertices;
  const split = (flat, count) => Array.from({ length: count }, (_, c) => flat.subarray(c * n * 3, (c + 1) * n * 3));
  const a = auChannels(model, au);
  const m = mouthChannels(model);
  const auFlat = wasm.fields(buildRigBlob({ model, positions, ...a }));
  const mouthFlat = wasm.fields(buildRigBlob({ model, positions, ...m }));
  return { auNames: a.names, au: split(auFlat, a.names.length), mouthNames: m.names, mouth: split(mouthFlat, m.names.length), vertexCount: n };
}

/**
 * Fetches the model files and the wasm, then computes the fields (browser helper).
 * @param {object} [o]
 * @param {string} [o.base='/static/models/'] where face-model.json, au.json, mouth.json, emotions.json live
 * @param {string} [o.wasmUrl='/static/wasm/face.wasm']
 * @returns {Promise<{model: object, au: object, mouth: object, emotions: object, fields: FaceFields, setupMs: number}>}
 */
export async function loadStandardFace({ base = '/static/models/', wasmUrl = '/static/wasm/face.wasm' } = {}) {
  const { loadFaceWasm } = await import('./face-wasm.js');
  const get = async (name) => {
    const r = await fetch(base + name);
    if (!r.ok) throw new Error(`fetching ${base + name}: HTTP ${r.status}`);
    return r.json();
  };
  const [model, au, mouth, emotions, wasm] = await Promise.all([
    get('face-model.json'), get('au.json'), get('mouth.json'), get('emotions.json'), loadFaceWasm(wasmUrl),
  ]);
  checkModel(model);
  const t0 = performance.now();
  const fields = computeFaceFields({ wasm, model, au });
  return { model, au, mouth, emotions, fields, setupMs: performance.now() - t0 };
}

/**
 * Checks the face model's format tag and version.
 * @param {object} model
 * @throws {Error} on another format or version
 */
export function checkModel(model) {
  if (model?.format !== 'cyberspace.face-model') throw new Error(`not a face model: format ${model?.format}`);
  if (model.version !== 1) throw new Error(`face model version ${model.version} not supported (expected 1)`);
}
