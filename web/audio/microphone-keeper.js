/**
 * Keeps a {@link VoiceCapture} fed by a working microphone and says, at once and in plain words,
 * when it is not: the track ended (unplugged, switched off, taken by the system), the site's
 * permission was taken away, access was refused, no microphone exists. It reconnects by itself
 * when a microphone comes back (`devicechange`) or the permission is given again (the Permissions
 * API's `change`, where the browser has it), and on Retry. Switching microphones keeps the
 * analysis (and what is connected to `capture.source`) running: only the stream is replaced.
 *
 *   const mic = new MicrophoneKeeper({ capture, deviceId: saved.microphoneId });
 *   mic.addEventListener('change', () => show(mic.state, mic.problem));
 *   mic.addEventListener('frame', (e) => meter(e.detail)); // only while capturing
 *   await mic.start();
 *
 * @module web/audio/microphone-keeper
 */
import { micConstraints } from './voice-capture.js';

/** What the keeper is doing: `capturing` is the only state with sound. */
export const MIC_STATE = Object.freeze({
  OFF: 'off',
  STARTING: 'starting',
  CAPTURING: 'capturing',
  /** It worked and stopped, or no microphone could be opened: it reconnects by itself. */
  LOST: 'lost',
  /** The browser (or the user) does not allow this site the microphone. */
  REFUSED: 'refused',
});

/**
 * Why there is no sound: stable codes for logs and the test API (state().audio.mic.problem).
 * Users see {@link MIC_MESSAGES} instead.
 */
export const MIC_PROBLEM = Object.freeze({
  /** getUserMedia: NotAllowedError or SecurityError. */
  REFUSED: 'MIC_REFUSED',
  /** The permission became "denied" while the microphone was in use. */
  REVOKED: 'MIC_REVOKED',
  /** The track ended by itself ('ended' event). */
  ENDED: 'MIC_ENDED',
  /** getUserMedia: NotFoundError (or OverconstrainedError with no device left). */
  NOT_FOUND: 'MIC_NOT_FOUND',
  /** getUserMedia: NotReadableError or AbortError (in use elsewhere, a driver failure). */
  BUSY: 'MIC_BUSY',
  /** Anything else, e.g. the analysis could not load. */
  FAILED: 'MIC_FAILED',
});

/** Where a browser keeps a site's microphone permission: what the refusal messages point to. */
const HOW_TO_ALLOW = 'click the site-settings icon left of the address (a padlock or ⓘ), set Microphone to Allow';

/** What the user is told for each problem: what happened, what it means, what to do. */
export const MIC_MESSAGES = Object.freeze({
  [MIC_PROBLEM.REFUSED]: `The microphone is blocked for this site, so others cannot hear you (you still hear them). To allow it, ${HOW_TO_ALLOW}, then press Retry.`,
  [MIC_PROBLEM.REVOKED]: `Your microphone stopped: this site is no longer allowed to use it, so others cannot hear you. To allow it again, ${HOW_TO_ALLOW}; it comes back by itself, or press Retry.`,
  [MIC_PROBLEM.ENDED]: 'Your microphone stopped: it was unplugged, switched off or taken by another program, so others cannot hear you. It reconnects by itself when a microphone is back, or press Retry.',
  [MIC_PROBLEM.NOT_FOUND]: 'No microphone found, so others cannot hear you (you still hear them). Plug one in: it connects by itself, or press Retry.',
  [MIC_PROBLEM.BUSY]: 'Your microphone could not be opened: another program may be using it. Close that program, then press Retry.',
  [MIC_PROBLEM.FAILED]: 'Your microphone could not be started. Press Retry, or choose another microphone in Audio settings.',
});

/** A frame older than this means the analysis is not running: the level reads zero (s). */
const FRAME_STALE_MS = 500;

/** The problem of each getUserMedia failure (DOMException names); any other is MIC_PROBLEM.FAILED. */
const PROBLEM_OF_ERROR = Object.freeze({
  NotAllowedError: MIC_PROBLEM.REFUSED,
  SecurityError: MIC_PROBLEM.REFUSED,
  NotFoundError: MIC_PROBLEM.NOT_FOUND,
  OverconstrainedError: MIC_PROBLEM.NOT_FOUND,
  NotReadableError: MIC_PROBLEM.BUSY,
  AbortError: MIC_PROBLEM.BUSY,
});

/**
 * The problem code of a getUserMedia (or capture start) failure.
 * @param {{name?: string}} err
 * @returns {string} one of MIC_PROBLEM
 */
export function problemOf(err) {
  return Object.hasOwn(PROBLEM_OF_ERROR, err?.name ?? '') ? PROBLEM_OF_ERROR[err.name] : MIC_PROBLEM.FAILED;
}

/** Keeps a capture fed by a working microphone; see the module's description. */
export class MicrophoneKeeper extends EventTarget {
  /**
   * @param {object} opts
   * @param {import('./voice-capture.js').VoiceCapture} opts.capture not started yet, or started
   *   on a microphone (then only its stream is replaced)
   * @param {string|null} [opts.deviceId=null] the microphone wanted (null: the system default);
   *   while it is missing the default is used, and the wanted one is taken when it appears
   * @param {MediaDevices} [opts.mediaDevices=navigator.mediaDevices]
   * @param {Permissions|null} [opts.permissions=navigator.permissions]
   */
  constructor({ capture, deviceId = null, mediaDevices = globalThis.navigator?.mediaDevices, permissions = globalThis.navigator?.permissions ?? null }) {
    super();
    this.capture = capture;
    this.mediaDevices = mediaDevices;
    this.permissions = permissions;
    /** The microphone wanted; null for the system default. */
    this.wantedId = deviceId;
    /** One of MIC_STATE. */
    this.state = MIC_STATE.OFF;
    /** @type {{code: string, message: string, errorName: string|null}|null} why there is no sound */
    this.problem = null;
    /** The id and label of the microphone in use (from its track's settings), else null. */
    this.deviceId = null;
    this.label = null;
    /** Whether the wanted microphone was missing and the default is used instead. */
    this.usingFallback = false;
    this.latest = null;
    this.latestAtMs = -Infinity;
    this.pending = null;
    this.track = null;
    this.permissionStatus = null;
    this.trackOnEnded = () => this.lose(this.permissionStatus?.state === 'denied' ? MIC_PROBLEM.REVOKED : MIC_PROBLEM.ENDED);
    this.devicesOnChange = () => this.onDeviceChange();
    this.permissionOnChange = () => this.onPermissionChange();
    this.captureOnFrame = (e) => {
      if (this.state !== MIC_STATE.CAPTURING) return;
      this.latest = e.detail;
      this.latestAtMs = performance.now();
      this.dispatchEvent(new CustomEvent('frame', { detail: e.detail }));
    };
    capture.addEventListener('frame', this.captureOnFrame);
    mediaDevices?.addEventListener?.('devicechange', this.devicesOnChange);
  }

  /**
   * The latest frame's level (dBFS) while the microphone works and the analysis runs; -Infinity
   * otherwise (a lost microphone never leaves the last loud frame on a meter).
   */
  get levelDb() {
    return this.state === MIC_STATE.CAPTURING && performance.now() - this.latestAtMs < FRAME_STALE_MS ? this.latest.levelDb : -Infinity;
  }

  /** Opens the microphone and starts (or re-feeds) the capture. Never rejects: see state/problem. */
  start() {
    this.watchPermission();
    return this.open();
  }

  /** Tries again now (the Retry button). */
  retry() { return this.open(); }

  /**
   * Uses another microphone from now on (null: the system default), keeping the analysis running.
   * @param {string|null} deviceId
   */
  useDevice(deviceId) {
    this.wantedId = deviceId || null;
    return this.open();
  }

  /** Releases the microphone and stops listening for devices; the capture is stopped too. */
  async stop() {
    this.mediaDevices?.removeEventListener?.('devicechange', this.devicesOnChange);
    this.permissionStatus?.removeEventListener?.('change', this.permissionOnChange);
    this.capture.removeEventListener('frame', this.captureOnFrame);
    this.unwatchTrack();
    this.setState(MIC_STATE.OFF, null);
    await this.pending?.catch(() => {});
    await this.capture.stop();
  }

  /** One getUserMedia at a time: a Retry while one is under way waits for that one. */
  open() {
    if (this.pending) return this.pending;
    this.pending = this.openNow().finally(() => { this.pending = null; });
    return this.pending;
  }

  async openNow() {
    if (this.state !== MIC_STATE.CAPTURING) this.setState(MIC_STATE.STARTING, this.problem);
    let stream;
    try {
      stream = await this.getStream();
    } catch (err) {
      return this.fail(err);
    }
    try {
      if (this.capture.streamSource) this.capture.replaceStream(stream);
      else await this.capture.start({ stream });
    } catch (err) {
      stream.getTracks().forEach((t) => t.stop());
      return this.fail(err);
    }
    this.watchTrack(stream.getAudioTracks()[0] ?? null);
    this.setState(MIC_STATE.CAPTURING, null);
    return undefined;
  }

  /** The wanted microphone, or the default one while the wanted one is missing. */
  async getStream() {
    this.usingFallback = false;
    try {
      return await this.mediaDevices.getUserMedia(micConstraints(this.wantedId));
    } catch (err) {
      if (!this.wantedId || (err?.name !== 'OverconstrainedError' && err?.name !== 'NotFoundError')) throw err;
      console.warn(`microphone ${this.wantedId.slice(0, 8)}… missing (${err.name}): using the default one`);
      const stream = await this.mediaDevices.getUserMedia(micConstraints(null));
      this.usingFallback = true;
      return stream;
    }
  }

  fail(err) {
    const code = problemOf(err);
    console.warn(`microphone: ${code} (${err?.name ?? 'Error'}: ${err?.message ?? err})`);
    this.unwatchTrack();
    this.setState(code === MIC_PROBLEM.REFUSED ? MIC_STATE.REFUSED : MIC_STATE.LOST, this.problemFor(code, err?.name ?? null));
  }

  /** The microphone stopped while in use. */
  lose(code) {
    if (this.state !== MIC_STATE.CAPTURING) return;
    console.warn(`microphone: ${code} (${this.label ?? 'unknown device'})`);
    this.unwatchTrack();
    this.setState(code === MIC_PROBLEM.REVOKED ? MIC_STATE.REFUSED : MIC_STATE.LOST, this.problemFor(code, null));
  }

  problemFor(code, errorName) {
    return { code, message: MIC_MESSAGES[code], errorName };
  }

  watchTrack(track) {
    this.unwatchTrack();
    this.track = track;
    const settings = track?.getSettings?.() ?? {};
    this.deviceId = settings.deviceId ?? null;
    this.label = track?.label || null;
    track?.addEventListener('ended', this.trackOnEnded);
    // A track that ended between getUserMedia and here fires no event.
    if (track?.readyState === 'ended') queueMicrotask(this.trackOnEnded);
  }

  unwatchTrack() {
    this.track?.removeEventListener('ended', this.trackOnEnded);
    this.track = null;
    this.deviceId = null;
    this.label = null;
  }

  async watchPermission() {
    if (this.permissionStatus || !this.permissions?.query) return;
    try {
      this.permissionStatus = await this.permissions.query({ name: 'microphone' });
      this.permissionStatus.addEventListener('change', this.permissionOnChange);
    } catch (err) {
      // Firefox before 131 and others do not know the name: 'ended' and Retry still work.
      console.info(`microphone permission changes cannot be watched here (${err.message})`);
    }
  }

  onPermissionChange() {
    const p = this.permissionStatus.state;
    if (p === 'denied') {
      // The track's 'ended' may have come first and been taken for an unplugged microphone.
      if (this.state === MIC_STATE.LOST) this.setState(MIC_STATE.REFUSED, this.problemFor(MIC_PROBLEM.REVOKED, null));
      else this.lose(MIC_PROBLEM.REVOKED);
    }
    else if (p === 'granted' && (this.state === MIC_STATE.LOST || this.state === MIC_STATE.REFUSED)) this.open();
  }

  /** A microphone came or went: reconnect a lost one; take the wanted one when it is back. */
  async onDeviceChange() {
    if (this.state === MIC_STATE.LOST) {
      const inputs = await this.inputs();
      if (inputs.length > 0 && this.state === MIC_STATE.LOST) this.open();
    } else if (this.state === MIC_STATE.CAPTURING && this.usingFallback) {
      const inputs = await this.inputs();
      if (inputs.some((d) => d.deviceId === this.wantedId)) this.open();
    }
  }

  async inputs() {
    try {
      return (await this.mediaDevices.enumerateDevices()).filter((d) => d.kind === 'audioinput');
    } catch {
      return [];
    }
  }

  setState(state, problem) {
    const changed = state !== this.state || problem?.code !== this.problem?.code;
    this.state = state;
    this.problem = problem;
    if (state !== MIC_STATE.CAPTURING) {
      this.latest = null;
      this.latestAtMs = -Infinity;
    }
    if (changed) this.dispatchEvent(new Event('change'));
  }
}
