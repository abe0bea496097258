/**
 * The camera side of camera-driven expression on the page (issue 19): opens the camera only when
 * the user switches it on, shows it in a <video> (the panel's self-view), hands the camera's frames
 * to the camera worker and receives AU weights and head angles. Where the browser has
 * MediaStreamTrackProcessor (Chromium), the worker gets the track's frames as a transferred stream
 * and takes the newest whenever it is free, with no turn of the page's main thread per frame (the
 * room's rendering keeps that thread busy); elsewhere the page grabs the newest video frame as an
 * ImageBitmap each time an estimate comes back. No frame leaves the browser: frames go to the
 * worker only, and only the numbers come back.
 * @module web/camera/camera-expression
 */
import { CAMERA_MSG as CameraMsg } from '../../protocol/thread-messages.js';

/** Why the camera expression stopped, as the panel says it. */
export const CAMERA_ERRORS = Object.freeze({
  ERR_CAMERA_REFUSED: 'The browser was not allowed to use the camera.',
  ERR_CAMERA_NOT_FOUND: 'No camera was found.',
  ERR_CAMERA_FAILED: 'The camera could not be started.',
  ERR_CAMERA_MODEL: 'The face tracker could not be loaded.',
});

/** What the controller is doing. */
export const CAMERA_STATE = Object.freeze({ OFF: 'off', STARTING: 'starting', CALIBRATING: 'calibrating', RUNNING: 'running', ERROR: 'error' });

/** A getUserMedia failure as one of CAMERA_ERRORS' codes. @param {any} err */
export function cameraErrorCode(err) {
  if (err?.name === 'NotAllowedError' || err?.name === 'SecurityError') return 'ERR_CAMERA_REFUSED';
  if (err?.name === 'NotFoundError' || err?.name === 'OverconstrainedError') return 'ERR_CAMERA_NOT_FOUND';
  return 'ERR_CAMERA_FAILED';
}

/** One user's camera expression: camera, worker, latest estimate, rate. */
export class CameraExpression {
  /**
   * @param {object} [o]
   * @param {(e: object) => void} [o.onEstimate] each estimate from the worker (CameraMsg.ESTIMATE's fields)
   * @param {(state: string) => void} [o.onState] the state changed (CAMERA_STATE)
   * @param {number} [o.frameWidth=320] frames are scaled to this width for the worker (the face
   *   mesh works on 256 px crops; smaller bitmaps cost less to make and to hand over)
   */
  constructor({ onEstimate = () => {}, onState = () => {}, frameWidth = 320 } = {}) {
    this.onEstimate = onEstimate;
    this.onStateChange = onState;
    this.frameWidth = frameWidth;
    this.state = CAMERA_STATE.OFF;
    this.error = null;
    /** The self-view: the camera's own video, shown by the panel. */
    this.video = Object.assign(document.createElement('video'), { muted: true, playsInline: true, autoplay: true });
    this.video.id = 'camera-video';
    this.stream = null;
    /** the clone of the camera track whose frames the worker reads (stream mode), or null */
    this.workerTrack = null;
    /** 'stream' (frames read by the worker) or 'bitmap' (frames sent by the page) once running */
    this.frameSource = null;
    this.worker = null;
    this.latest = null;
    this.backend = null;
    this.loadMs = null;
    this.frames = 0;
    this.times = []; // arrival times of the last estimates (s), for the rate
    this.detectMs = [];
    this.generation = 0;
    /** a test's probe rectangle (setProbe), or null */
    this.probe = null;
    /** with a probe: the last estimates, {timeS, arrivedS, probe, face, aus} (times on this page's clock, s) */
    this.trace = [];
  }

  /**
   * For tests: the worker reports the mean green level of this part of each frame with the
   * frame's estimate (CameraMsg.PROBE), and the estimates are kept in `trace` (the last 600).
   * @param {{x: number, y: number, w: number, h: number}|null} rect fractions of the frame
   */
  setProbe(rect) {
    this.probe = rect;
    this.trace = [];
    this.worker?.postMessage({ type: CameraMsg.PROBE, rect });
  }

  setState(s) {
    if (s === this.state) return;
    this.state = s;
    this.onStateChange(s);
  }

  /** Opens the camera and the worker, then calibrates. @returns {Promise<boolean>} whether it runs */
  async start() {
    if (this.state !== CAMERA_STATE.OFF && this.state !== CAMERA_STATE.ERROR) return true;
    const gen = ++this.generation;
    this.error = null;
    this.setState(CAMERA_STATE.STARTING);
    try {
      this.stream = await navigator.mediaDevices.getUserMedia({ video: { width: { ideal: 640 }, height: { ideal: 480 } }, audio: false });
    } catch (err) {
      return this.fail(cameraErrorCode(err), err);
    }
    if (gen !== this.generation) { this.stopTracks(); return false; }
    this.video.srcObject = this.stream;
    await this.video.play().catch(() => {});
    this.worker = new Worker(new URL('./camera-worker.js', import.meta.url), { type: 'module' });
    const ready = new Promise((resolve) => {
      this.worker.onmessage = (ev) => this.workerOnMessage(ev.data, resolve);
      this.worker.onerror = (ev) => { resolve(false); this.fail('ERR_CAMERA_MODEL', ev.message ?? 'worker error'); };
    });
    if (!(await ready) || gen !== this.generation) return false;
    if (this.probe) this.worker.postMessage({ type: CameraMsg.PROBE, rect: this.probe });
    this.calibrate();
    if (!this.streamFrames()) {
      this.frameSource = 'bitmap';
      this.sendFrame(gen);
    }
    return true;
  }

  /**
   * Hands the worker the camera track's frames as a stream (a clone of the track, so the self-view
   * keeps its own; a buffer of one frame, so the worker always gets the newest).
   * @returns {boolean} false where the browser cannot (no MediaStreamTrackProcessor, or streams
   *   not transferable): the page sends bitmaps instead
   */
  streamFrames() {
    const track = this.stream?.getVideoTracks()[0];
    if (typeof MediaStreamTrackProcessor !== 'function' || !track) return false;
    let clone = null;
    try {
      clone = track.clone();
      const { readable } = new MediaStreamTrackProcessor({ track: clone, maxBufferSize: 1 });
      this.worker.postMessage({ type: CameraMsg.STREAM, readable, frameWidth: this.frameWidth, timeOrigin: performance.timeOrigin }, [readable]);
    } catch {
      clone?.stop();
      return false;
    }
    this.workerTrack = clone;
    this.frameSource = 'stream';
    return true;
  }

  /** Starts the one-second "look neutral" step again. */
  calibrate() {
    if (!this.worker) return;
    this.worker.postMessage({ type: CameraMsg.CALIBRATE, timeS: performance.now() / 1000 });
    this.setState(CAMERA_STATE.CALIBRATING);
  }

  /** Switches the camera off: the tracks stop (the browser's camera light goes out), the worker ends. */
  stop() {
    this.generation++;
    this.stopTracks();
    this.worker?.terminate();
    this.worker = null;
    this.latest = null;
    this.times = [];
    this.detectMs = [];
    this.setState(CAMERA_STATE.OFF);
  }

  stopTracks() {
    for (const t of this.stream?.getTracks() ?? []) t.stop();
    this.workerTrack?.stop();
    this.workerTrack = null;
    this.frameSource = null;
    this.stream = null;
    this.video.srcObject = null;
  }

  fail(code, err) {
    this.error = { code, message: CAMERA_ERRORS[code] ?? String(err?.message ?? err) };
    if (err) console.info(`camera: ${code} ${err?.message ?? err}`);
    this.generation++;
    this.stopTracks();
    this.worker?.terminate();
    this.worker = null;
    this.setState(CAMERA_STATE.ERROR);
    return false;
  }

  workerOnMessage(m, ready) {
    if (m.type === CameraMsg.READY) {
      this.backend = m.backend;
      this.loadMs = m.loadMs;
      ready(true);
    } else if (m.type === CameraMsg.ERROR) {
      ready(false);
      this.fail(m.code, new Error(m.message));
    } else if (m.type === CameraMsg.ESTIMATE) {
      const nowS = performance.now() / 1000;
      this.frames++;
      this.times.push(nowS);
      while (this.times.length > 1 && nowS - this.times[0] > 2) this.times.shift();
      this.detectMs.push(m.detectMs + m.estimateMs);
      if (this.detectMs.length > 30) this.detectMs.shift();
      this.latest = { ...m, latencyMs: (nowS - m.timeS) * 1000 };
      if (this.probe) {
        this.trace.push({ timeS: m.timeS, arrivedS: nowS, probe: m.probe, face: m.face, calibrated: m.calibrated && !m.calibrating, aus: m.aus, head: m.head, detected: m.detected, workerMs: m.detectMs + m.estimateMs });
        if (this.trace.length > 2000) this.trace.shift();
      }
      if (this.state !== CAMERA_STATE.OFF && this.state !== CAMERA_STATE.ERROR) this.setState(m.calibrating ? CAMERA_STATE.CALIBRATING : CAMERA_STATE.RUNNING);
      this.onEstimate(this.latest);
      if (this.frameSource === 'bitmap') this.sendFrame(this.generation);
    }
  }

  /** Grabs the newest video frame and hands it to the worker (one in flight at a time). */
  async sendFrame(gen) {
    const v = this.video;
    // wait for a frame we have not sent (requestVideoFrameCallback), or at least for the video to play
    if (v.requestVideoFrameCallback) await new Promise((resolve) => v.requestVideoFrameCallback(() => resolve()));
    else await new Promise((resolve) => setTimeout(resolve, 16));
    if (gen !== this.generation || !this.worker) return;
    if (!v.videoWidth) { this.sendFrame(gen); return; }
    const w = Math.min(this.frameWidth, v.videoWidth);
    const h = Math.round((v.videoHeight * w) / v.videoWidth);
    const timeS = performance.now() / 1000;
    let bitmap;
    try {
      bitmap = await createImageBitmap(v, { resizeWidth: w, resizeHeight: h, resizeQuality: 'medium' });
    } catch {
      this.sendFrame(gen); // the video had no frame just then
      return;
    }
    if (gen !== this.generation || !this.worker) { bitmap.close(); return; }
    this.worker.postMessage({ type: CameraMsg.FRAME, bitmap, timeS, frameWidth: this.frameWidth }, [bitmap]);
  }

  /** Estimates a second over the last 2 s. */
  rateHz() {
    const t = this.times;
    return t.length > 1 ? (t.length - 1) / (t[t.length - 1] - t[0]) : 0;
  }

  /**
   * Plain data for the panel and window.cyberspace.state().camera (docs/testing.md).
   * @returns {object}
   */
  report() {
    const l = this.latest;
    const ms = this.detectMs;
    return {
      on: this.state !== CAMERA_STATE.OFF && this.state !== CAMERA_STATE.ERROR,
      state: this.state,
      error: this.error,
      aus: l?.aus ?? {},
      head: l?.head ?? null,
      face: l?.face ?? false,
      calibrated: l?.calibrated ?? false,
      calibrationProgress: l?.calibrationProgress ?? 0,
      frames: this.frames,
      rateHz: Math.round(this.rateHz() * 10) / 10,
      workerMs: ms.length ? Math.round((ms.reduce((a, b) => a + b, 0) / ms.length) * 10) / 10 : null,
      latencyMs: l ? Math.round(l.latencyMs) : null,
      backend: this.backend,
      frameSource: this.frameSource,
      loadMs: this.loadMs === null ? null : Math.round(this.loadMs),
      videoTracks: this.stream?.getVideoTracks().filter((t) => t.readyState === 'live').length ?? 0,
      // every live camera track of the page: the stream's own and the worker's clone
      liveTracks: [...(this.stream?.getVideoTracks() ?? []), ...(this.workerTrack ? [this.workerTrack] : [])].filter((t) => t.readyState === 'live').length,
    };
  }
}
