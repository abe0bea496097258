/**
 * Constants of the voice core, shared by the AudioWorklet, the main thread, the CLI and the tests.
 * The Rust core defines the same values in wasm-dsp/voice/src/consts.rs and exports them through
 * `voice_constant(id)`; test/voice/constants.test.js checks that the two agree.
 * @module protocol/voice-constants
 */

/** Analysis sample rate, Hz. */
export const SAMPLE_RATE_HZ = 16000;
/** Analysis frame length, samples at 16 kHz (32 ms). */
export const FRAME_LEN = 512;
/** Default hop, samples at 16 kHz (32 ms, as in the paper); 256 is the other option. */
export const HOP_DEFAULT = 512;
/** LPC order. */
export const LPC_ORDER = 16;
/** LPC cepstrum coefficients per frame. */
export const CEPSTRUM_LEN = 20;
/** Hidden units of the network. */
export const HIDDEN_LEN = 20;
/** Mouth parameters (static/models/mouth.json). */
export const MOUTH_LEN = 13;
/** Key shapes a, i, u, e, o, closed. */
export const KEY_COUNT = 6;
/** Floats per frame record: rms, gate, vowel, level dB, mouth x13, cepstrum x20. */
export const RECORD_LEN = 37;
/** Largest input block per push, samples. */
export const MAX_BLOCK = 8192;
/** Most frame records one push returns. */
export const MAX_FRAMES_PER_PUSH = 257;
/** Weights format version of the paper's 20-20-13 network (`--model paper`, voices.vxw). */
export const WEIGHTS_VERSION = 1;
/** Weights format version of the speaker model (the default, speaker.vxw). */
export const SPEAKER_VERSION = 2;
/** Classes of the speaker model: a i u e o, lip closure, other consonants, silence. */
export const SPEAKER_CLASSES = 8;
/** Frames of context of the speaker model (the centre and two on each side: 32 ms look-ahead). */
export const SPEAKER_CONTEXT = 5;
/** Hop of the speaker model at 16 kHz (16 ms). */
export const SPEAKER_HOP = 256;
/** Most analyzers per wasm instance. */
export const MAX_INSTANCES = 16;
/** Floats before the per-set errors in the enrolment result. */
export const ENROL_RESULT_HEAD = 18;
/** Weight (voiced frames) given to an enrolled profile's cepstral mean when it is loaded. */
export const ENROLLED_MEAN_WEIGHT = 300;
/**
 * Adam steps of fine-tuning on the enrolment frames used by the browser and the evaluation
 * (JavaScript only). Chosen on the real development voices (bench/voice/dev.js --real
 * --finetune N, three seeds of the shipped training, 2026-12-13): 5 steps 74.3%, 10 73.4%,
 * 15 72.1%, 30 68.9%; selection alone 73.4%. The isolated enrolment vowels differ from vowels in
 * words, and longer fine-tuning fits the network to them.
 */
export const FINETUNE_STEPS_DEFAULT = 5;
/** Key-shape names in index order. */
export const VOWELS = Object.freeze(['a', 'i', 'u', 'e', 'o', 'closed']);
/** The enrolment vowels in prompt order. */
export const ENROL_VOWELS = Object.freeze(VOWELS.slice(0, 5));
/** Record field offsets. */
export const REC = Object.freeze({ RMS: 0, GATE: 1, VOWEL: 2, LEVEL_DB: 3, MOUTH: 4, CEPSTRUM: 4 + MOUTH_LEN });
/** The ids accepted by `voice_constant`, in order, with the JS value each must equal. */
export const CONSTANT_IDS = Object.freeze([
  SAMPLE_RATE_HZ, FRAME_LEN, HOP_DEFAULT, LPC_ORDER, CEPSTRUM_LEN, HIDDEN_LEN, MOUTH_LEN,
  KEY_COUNT, RECORD_LEN, MAX_BLOCK, MAX_FRAMES_PER_PUSH, WEIGHTS_VERSION, MAX_INSTANCES, ENROL_RESULT_HEAD,
  SPEAKER_VERSION, SPEAKER_CLASSES, SPEAKER_CONTEXT, SPEAKER_HOP,
]);

/**
 * Whether a weights file is the speaker model (format version 2) rather than the paper's network.
 * @param {Uint8Array} bytes
 * @returns {boolean}
 */
export function isSpeakerModel(bytes) {
  return bytes.length >= 6 && bytes[4] === SPEAKER_VERSION && bytes[5] === 0;
}
