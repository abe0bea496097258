/**
 * Node-side use of the voice core: load the wasm and weights from the repository, enrol from a
 * WAV, analyse a WAV. Shared by the CLI, the evaluation and the tests.
 * @module tools/lipsync/analysis
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';
import { VoiceCore } from '../../protocol/voice-core.js';
import { ENROLLED_MEAN_WEIGHT, HOP_DEFAULT, MOUTH_LEN, SPEAKER_HOP, VOWELS, isSpeakerModel } from '../../protocol/voice-constants.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
/** Default paths, relative to the repository root. */
export const DEFAULTS = Object.freeze({
  wasm: path.join(ROOT, 'static/wasm/voice.wasm'),
  weights: path.join(ROOT, 'static/models/voice/voices.vxw'),
  speaker: path.join(ROOT, 'static/models/voice/speaker.vxw'),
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
    if (!Array.isArray(k) || k.length !== MOUTH_LEN) throw new Error(`${mouthPath}: keyShapes.${v} must be ${MOUTH_LEN} numbers`);
    return k;
  });
}

/**
 * Index of each mouth parameter by name (static/models/mouth.json order).
 * @param {string} [mouthPath]
 * @returns {Record<string, number>}
 */
export function loadMouthIndex(mouthPath = DEFAULTS.mouth) {
  const m = JSON.parse(readFileSync(mouthPath, 'utf8'));
  return Object.fromEntries(m.parameters.map((p, i) => [p.name, i]));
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

/** The models the CLI and the tools can run: the default speaker model, or the paper's network. */
export const MODELS = Object.freeze(['speaker', 'paper']);

/**
 * Creates an analyzer with the shipped weights of `model`, or with `weights` (either format:
 * the core tells v1 from v2 by the version in the file).
 * @param {number} sampleRateHz
 * @param {object} [o]
 * @param {'speaker'|'paper'} [o.model='speaker'] which shipped weights to load without `weights`
 * @param {number} [o.hop=512] hop of the paper's network (the speaker model always runs at 256)
 * @param {Uint8Array} [o.weights] weights bytes (default static/models/voice/speaker.vxw or voices.vxw)
 * @param {string} [o.wasmPath]
 * @param {boolean} [o.onset=true] onset frames of the paper's network (see VoiceCore.setOnset)
 * @returns {VoiceCore}
 */
export function createCore(sampleRateHz, { model = 'speaker', hop = HOP_DEFAULT, weights, wasmPath, onset = true } = {}) {
  if (!MODELS.includes(model)) throw new Error(`unknown model "${model}" (expected ${MODELS.join(' or ')})`);
  const bytes = weights ?? readFileSync(model === 'paper' ? DEFAULTS.weights : DEFAULTS.speaker);
  const v2 = isSpeakerModel(bytes);
  const core = VoiceCore.fromModule(loadModule(wasmPath), { sampleRateHz, hop: v2 ? SPEAKER_HOP : hop });
  core.loadWeights(bytes);
  if (!onset) core.setOnset(false);
  return core;
}

/**
 * Enrols from one recording of a, i, u, e, o separated by silence.
 * @param {{sampleRateHz:number, samples:Float32Array}} wav
 * @param {object} [o]
 * @param {number} [o.finetuneSteps=0]
 * @param {Uint8Array} [o.weights]
 * @param {'speaker'|'paper'} [o.model='speaker']
 * @returns {{result: ReturnType<VoiceCore['enrollFinish']>, profile: Uint8Array}} result and the
 *   profile: the speaker model with the enrolment, or for the paper's network the one-set
 *   weights file holding the chosen (and fine-tuned) network with the speaker mean
 */
export function enrollFromWav(wav, { finetuneSteps = 0, weights, model } = {}) {
  const core = createCore(wav.sampleRateHz, { weights, model });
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
 * @param {'speaker'|'paper'} [o.model='speaker'] without a profile: which shipped weights
 * @returns {import('../../protocol/voice-core.js').VoiceFrame[]}
 */
export function analyzeWav(wav, { profile, hop = HOP_DEFAULT, meanRate, onset = true, onKeys, model } = {}) {
  const core = createCore(wav.sampleRateHz, { hop, weights: profile, onset, model });
  try {
    onKeys?.(core.keys());
    // A paper-network profile's mean stands for many frames; the speaker model's file says its own.
    if (profile && !isSpeakerModel(profile)) core.setMeanWeight(ENROLLED_MEAN_WEIGHT);
    if (meanRate !== undefined) core.setMeanRate(meanRate);
    return core.push(wav.samples);
  } finally {
    core.destroy();
  }
}
