/**
 * The messages between the browser's threads, one definition imported by both ends and the tests:
 * VoiceCapture (main thread) <-> the voice AudioWorkletProcessor (`MSG`), VoiceSession (main
 * thread) <-> the media worker (`MEDIA_TO_WORKER`, `MEDIA_FROM_WORKER`), and the names under which
 * the audio processors are registered.
 * @module protocol/thread-messages
 */

/** Name under which the voice analysis processor is registered (web/audio/voice-worklet.js). */
export const PROCESSOR_NAME = 'voice-processor';
/** The per-speaker playout processor (web/voice-chat/playout-worklet.js). */
export const PLAYOUT_PROCESSOR = 'voice-playout';
/** The microphone PCM tap that feeds the media worker (web/voice-chat/pcm-tap-worklet.js). */
export const PCM_TAP_PROCESSOR = 'pcm-tap';

/** Main thread -> media worker (web/voice-chat/voice-session.js -> media-worker.js). */
export const MEDIA_TO_WORKER = Object.freeze({
  /** {type, rest} the mouth model's rest values */
  INIT: 'init',
  /** {type, url, token} open the media WebSocket */
  CONNECT: 'connect',
  /** {type, pcmPort, framePort} start encoding the microphone */
  CAPTURE: 'capture',
  /** {type, on} push-to-talk / mute */
  TRANSMITTING: 'transmitting',
  /** {type, id, port} the playout node's port for a speaker */
  SPEAKER_PORT: 'speakerPort',
  /** {type, id} forget a speaker */
  DROP_SPEAKER: 'dropSpeaker',
  /** {type, msgType, ...} a relayed media message from the main connection */
  MEDIA: 'media',
  /** {type} ask for the trace */
  TRACE: 'trace',
  /** {type} stop everything */
  STOP: 'stop',
  /** {type, on} send the voice's pitch with each mouth frame (prosody shared, issue 19) or not */
  PROSODY: 'prosody',
});

/** Media worker -> main thread. */
export const MEDIA_FROM_WORKER = Object.freeze({
  /** {type, id} media from a new speaker: send its playout port */
  SPEAKER: 'speaker',
  /** {type, id, payload} a speaker's mouth frame */
  MOUTH: 'mouth',
  /** {type, attached} the media connection's state */
  STATUS: 'status',
  /** {type, messages} frames for the main connection to send */
  SEND: 'send',
  /** {type, sender, sent, speakers} statistics */
  STATS: 'stats',
  /** {type, trace} the trace asked for */
  TRACE: 'trace',
  /** {type, error?} capture started (or failed with error) */
  CAPTURE_STARTED: 'captureStarted',
});

/** Message types. `TO_WORKLET` go main -> worklet, `FROM_WORKLET` worklet -> main. */
export const MSG = Object.freeze({
  // main -> worklet
  /** {type, vowel: 0..4 | -2 (one recording of all five) | -1 (stop), at?: context time (s) to do it at} */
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

/**
 * The room page <-> the camera worker (web/camera/camera-expression.js <-> camera-worker.js,
 * issue 19). Frames go one way, page to worker, as a transferred stream of the camera's frames or
 * as transferred ImageBitmaps; only numbers come back.
 */
export const CAMERA_MSG = Object.freeze({
  /**
   * page -> worker: {type, readable: ReadableStream<VideoFrame>, frameWidth, timeOrigin}: the camera
   * track's frames (MediaStreamTrackProcessor, transferred); the worker reads them until the stream
   * ends. timeOrigin: the page's performance.timeOrigin (ESTIMATE's timeS are on the page's clock)
   */
  STREAM: 'stream',
  /** page -> worker: {type, bitmap: ImageBitmap, timeS, frameWidth}; the bitmap is transferred, the worker closes it */
  FRAME: 'frame',
  /** page -> worker: {type, timeS} starts the one-second "look neutral" step */
  CALIBRATE: 'calibrate',
  /**
   * page -> worker: {type, rect: {x, y, w, h} | null}: a test's probe (fractions of the frame): the
   * mean green level (0-255) of that part of each frame comes back as ESTIMATE's `probe` (the e2e
   * reads the clip's segment marker from the very frame each estimate was made from)
   */
  PROBE: 'probe',
  /** worker -> page: {type, loadMs, backend} once the face mesh is loaded */
  READY: 'ready',
  /**
   * worker -> page, one per frame: {type, timeS, aus, head, calibrating, calibrated,
   * calibrationProgress, face, detectMs, estimateMs, detected, probe} (AuEstimator.update,
   * web/camera/au-from-landmarks.js, plus the ms the face mesh and the estimate took; detected: the
   * face detector ran on this frame (web/camera/face-tracker.js); probe: see PROBE, null without one)
   */
  ESTIMATE: 'estimate',
  /** worker -> page: {type, code, message}: the worker cannot go on (ERR_CAMERA_MODEL) */
  ERROR: 'error',
});
