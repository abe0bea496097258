/**
 * The port messages between VoiceCapture (main thread) and the voice AudioWorkletProcessor.
 * One definition, imported by both sides and by the tests.
 * @module web/audio/worklet-messages
 */

/** Name under which the processor is registered. */
export const PROCESSOR_NAME = 'voice-processor';

/** Message types. `TO_WORKLET` go main -> worklet, `FROM_WORKLET` worklet -> main. */
export const MSG = Object.freeze({
  // main -> worklet
  /** {type, vowel: 0..4 | -2 (one recording of all five) | -1 (stop)} */
  ENROLL_BEGIN: 'voice:enroll-begin',
  /** {type, finetuneSteps} */
  ENROLL_FINISH: 'voice:enroll-finish',
  /** {type, profile: ArrayBuffer} a one-set .vxw from a previous enrolment */
  LOAD_PROFILE: 'voice:load-profile',
  /** {type, index} weight-set index */
  SELECT_SET: 'voice:select-set',
  /** {type, alpha} smoothing coefficient (1 = none) */
  SET_SMOOTHING: 'voice:set-smoothing',
  /** {type} clear signal history */
  RESET: 'voice:reset',
  /** {type, port: MessagePort} also post each frame's {captureTime, mouth, vowel, levelDb, gate} there */
  FRAME_PORT: 'voice:frame-port',
  // worklet -> main
  /** {type, labels: string[], sampleRateHz, hop} */
  READY: 'voice:ready',
  /** {type, frame: WorkletFrame} one analysed frame */
  FRAME: 'voice:frame',
  /** {type, vowel, frames} voiced frames captured so far for the vowel being enrolled */
  ENROLL_PROGRESS: 'voice:enroll-progress',
  /** {type, result, profile: ArrayBuffer} */
  ENROLL_RESULT: 'voice:enroll-result',
  /** {type, code, errorName, message, during} */
  ERROR: 'voice:error',
});

/**
 * @typedef {object} WorkletFrame
 * @property {number} index frame number since start/reset
 * @property {number} captureTime AudioContext time (s) of the frame centre at the microphone
 * @property {number} rms
 * @property {number} gate 0..1
 * @property {string} vowel a i u e o closed
 * @property {number} levelDb
 * @property {Float32Array} mouth 13 values, mm
 * @property {Float32Array} cepstrum 20 values
 */

/**
 * Builds an error message.
 * @param {Error & {code?:number, errorName?:string}} e
 * @param {string} during what the worklet was doing
 */
export function errorMessage(e, during) {
  return { type: MSG.ERROR, code: e.code ?? -1, errorName: e.errorName ?? 'ERR_WORKLET', message: String(e.message), detail: e.detail ?? null, during };
}
