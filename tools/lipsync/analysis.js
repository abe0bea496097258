/**
 * Node-side use of the voice core: load the wasm and weights from the repository, enrol from a
 * WAV, analyse a WAV. Shared by the CLI, the evaluation and the tests.
 * @module tools/lipsync/analysis
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';
import { VoiceCore } from '../../web/audio/voice-core.js';
import { ENROLLED_MEAN_WEIGHT, VOWELS } from '../../web/audio/voice-constants.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
/** Default paths, relative to the repository root. */
export const DEFAULTS = Object.freeze({
  wasm: path.join(ROOT, 'static/wasm/voice.wasm'),
  weights: path.join(ROOT, 'static/models/voice/voices.vxw'),
  mouth: path.join(ROOT, 'static/models/mouth.json'),
});

let cachedModule = null;

/**
 * Compiles static/wasm/voice.wasm once per process.
 * @param {string} [wasmPath]
 * @returns {WebAssembly.Module}
 */
export function loadModule(wasmPath = DEFAULTS.wasm) {
  if (cachedModule && cachedModule.path === wasmPath) return cachedModule.module;
  let bytes;
  try {
    bytes = readFileSync(wasmPath);
  } catch (e) {
    throw new Error(`cannot read ${wasmPath} (${e.code}); build it with: bash scripts/build-wasm.sh`);
  }
  const module = new WebAssembly.Module(bytes);
  cachedModule = { path: wasmPath, module };
  return module;
}

/**
 * Reads the key shapes of static/models/mouth.json as 6 x 13 numbers (a i u e o closed).
 * @param {string} [mouthPath]
 * @returns {number[][]}
 */
export function loadKeyShapes(mouthPath = DEFAULTS.mouth) {
  const m = JSON.parse(readFileSync(mouthPath, 'utf8'));
  return VOWELS.map((v) => {
    const k = m.keyShapes?.[v];
    if (!Array.isArray(k) || k.length !== 13) throw new Error(`${mouthPath}: keyShapes.${v} must be 13 numbers`);
    return k;
  });
}

/**
 * Index of the nearest key shape (Euclidean, ties to the lower index), as in the core.
 * @param {ArrayLike<number>} mouth
 * @param {number[][]} keys
 * @returns {number}
 */
export function nearestKey(mouth, keys) {
  let best = 0;
  let bestD = Infinity;
  keys.forEach((k, i) => {
    let d = 0;
    for (let j = 0; j < k.length; j++) d += (k[j] - mouth[j]) ** 2;
    if (d < bestD) { bestD = d; best = i; }
  });
  return best;
}

/**
 * Creates an analyzer with the shipped weights.
 * @param {number} sampleRateHz
 * @param {object} [o]
 * @param {number} [o.hop=512]
 * @param {Uint8Array} [o.weights] weights bytes (default static/models/voice/voices.vxw)
 * @param {string} [o.wasmPath]
 * @param {boolean} [o.onset=true] onset frames (see VoiceCore.setOnset)
 * @returns {VoiceCore}
 */
export function createCore(sampleRateHz, { hop = 512, weights, wasmPath, onset = true } = {}) {
  const core = VoiceCore.fromModule(loadModule(wasmPath), { sampleRateHz, hop });
  core.loadWeights(weights ?? readFileSync(DEFAULTS.weights));
  if (!onset) core.setOnset(false);
  return core;
}

/**
 * Enrols from one recording of a, i, u, e, o separated by silence.
 * @param {{sampleRateHz:number, samples:Float32Array}} wav
 * @param {object} [o]
 * @param {number} [o.finetuneSteps=0]
 * @param {Uint8Array} [o.weights]
 * @returns {{result: ReturnType<VoiceCore['enrollFinish']>, profile: Uint8Array}} result and the
 *   one-set weights file holding the chosen (and fine-tuned) network with the speaker mean
 */
export function enrollFromWav(wav, { finetuneSteps = 0, weights } = {}) {
  const core = createCore(wav.sampleRateHz, { weights });
  try {
    core.enrollBegin(-2);
    core.push(wav.samples);
    core.enrollBegin(-1);
    const result = core.enrollFinish(finetuneSteps);
    return { result, profile: core.exportActive() };
  } finally {
    core.destroy();
  }
}

/**
 * Analyses a recording.
 * @param {{sampleRateHz:number, samples:Float32Array}} wav
 * @param {object} [o]
 * @param {Uint8Array} [o.profile] weights from {@link enrollFromWav} (default: generic set)
 * @param {number} [o.hop=512]
 * @param {number} [o.meanRate] running cepstral-mean rate (default the core's)
 * @param {boolean} [o.onset=true] onset frames
 * @param {(keys: number[][]) => void} [o.onKeys] receives the key shapes stored in the weights
 * @returns {import('../../web/audio/voice-core.js').VoiceFrame[]}
 */
export function analyzeWav(wav, { profile, hop = 512, meanRate, onset = true, onKeys } = {}) {
  const core = createCore(wav.sampleRateHz, { hop, weights: profile, onset });
  try {
    onKeys?.(core.keys());
    if (profile) core.setMeanWeight(ENROLLED_MEAN_WEIGHT);
    if (meanRate !== undefined) core.setMeanRate(meanRate);
    return core.push(wav.samples);
  } finally {
    core.destroy();
  }
}
