/**
 * The messages between the room page and the camera worker (web/camera/camera-worker.js): one
 * definition, imported by both. Only landmark-derived numbers come back; frames go one way (page
 * to worker, as transferred ImageBitmaps) and never leave the browser.
 * @module web/camera/camera-messages
 */

/** Message types, page -> worker and worker -> page. */
export const CameraMsg = Object.freeze({
  /** page -> worker: `{type, bitmap: ImageBitmap, timeS}`; the bitmap is transferred and closed by the worker. */
  FRAME: 'frame',
  /** page -> worker: `{type, timeS}` starts the one-second "look neutral" step. */
  CALIBRATE: 'calibrate',
  /** worker -> page: `{type, loadMs, backend}` once the face mesh is loaded. */
  READY: 'ready',
  /**
   * worker -> page, one per FRAME: `{type, timeS, aus, head, calibrating, calibrated,
   * calibrationProgress, face, detectMs, estimateMs}` (web/camera/au-from-landmarks.js AuEstimator.update
   * plus the time the face mesh and the estimate took, ms).
   */
  ESTIMATE: 'estimate',
  /** worker -> page: `{type, code, message}`: the worker cannot go on (codes: CAMERA_ERRORS). */
  ERROR: 'error',
});

/** Why the camera expression stopped, as the panel says it. */
export const CAMERA_ERRORS = Object.freeze({
  ERR_CAMERA_REFUSED: 'The browser was not allowed to use the camera.',
  ERR_CAMERA_NOT_FOUND: 'No camera was found.',
  ERR_CAMERA_FAILED: 'The camera could not be started.',
  ERR_CAMERA_MODEL: 'The face tracker could not be loaded.',
});
