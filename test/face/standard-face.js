// The standard face as the face tests use it: model files from static/models, the face wasm, and
// the fields computed once per test file.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { loadFaceWasm } from '../../web/render/face/face-wasm.js';
import { computeFaceFields } from '../../web/render/face/face-fields.js';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
/** @param {string} file a JSON file of static/models/ */
export const loadModelFile = (file) => JSON.parse(readFileSync(join(ROOT, 'static/models', file), 'utf8'));
export const model = loadModelFile('face-model.json');
export const au = loadModelFile('au.json');
export const mouth = loadModelFile('mouth.json');
export const emotions = loadModelFile('emotions.json');
export const wasm = await loadFaceWasm(readFileSync(join(ROOT, 'static/wasm/face.wasm')));
export const fields = computeFaceFields({ wasm, model, au });
