/**
 * Main-thread microphone capture for the voice core: opens the microphone (echo cancellation,
 * noise suppression and auto gain off), compiles static/wasm/voice.wasm, starts the AudioWorklet
 * and re-emits its analysed frames as `frame` events, at once, stamped with the capture time.
 *
 *   const capture = new VoiceCapture();
 *   capture.addEventListener('frame', (e) => avatar.setMouth(e.detail.mouth));
 *   await capture.start();
 *
 * @module web/audio/voice-capture
 */
import { FINETUNE_STEPS_DEFAULT, HOP_DEFAULT, SAMPLE_RATE_HZ } from '../../protocol/voice-constants.js';
import { MSG, PROCESSOR_NAME } from '../../protocol/thread-messages.js';

/**
 * @typedef {object} VoiceFrameEvent detail of the `frame` event
 * @property {number} captureTime AudioContext time (s) at which the frame centre reached the microphone
 * @property {number} captureTimeMs the same moment on the performance.now() clock (estimate)
 * @property {Float32Array} mouth 13 mouth parameters (mm; static/models/mouth.json order)
 * @property {string} vowel a i u e o closed (nearest key shape)
 * @property {number} rms frame RMS (full scale 1)
 * @property {Float32Array} cepstrum 20 LPC cepstrum coefficients
 * @property {number} gate voice-activity gate 0..1
 * @property {number} levelDb frame level, dBFS
 * @property {number} f0Hz the voice's pitch around the frame centre, Hz (0: unvoiced; protocol/prosody.js)
 * @property {number} index frame number
 */

/**
 * What the analysis asks of the microphone: the raw signal, mono. Echo cancellation, noise
 * suppression and auto gain would alter the vowels the core analyses (docs/voice.md).
 * @type {Readonly<MediaTrackConstraints>}
 */
export const MIC_CONSTRAINTS = Object.freeze({ echoCancellation: false, noiseSuppression: false, autoGainControl: false, channelCount: 1 });

/**
 * getUserMedia constraints for one microphone.
 * @param {string|null} [deviceId] MediaDeviceInfo.deviceId; null or absent: the system default
 * @returns {MediaStreamConstraints}
 */
export function micConstraints(deviceId = null) {
  return { audio: deviceId ? { ...MIC_CONSTRAINTS, deviceId: { exact: deviceId } } : { ...MIC_CONSTRAINTS } };
}

/** Microphone -> AudioWorklet -> voice core -> `frame` events. */
export class VoiceCapture extends EventTarget {
  /**
   * @param {object} [options]
   * @param {string} [options.wasmUrl='/static/wasm/voice.wasm']
   * @param {string} [options.weightsUrl='/static/models/voice/speaker.vxw'] the speaker model (the
   *   default, its own 16 ms hop) or the paper's network (voices.vxw, at `hop`)
   * @param {string|URL} [options.workletUrl] URL of voice-worklet.js (default: next to this file)
   * @param {number} [options.hop=512] the paper's network: 512 (32 ms) or 256 (16 ms)
   * @param {ArrayBuffer|null} [options.profile=null] enrolled profile from a previous `enrolled` event
   * @param {AudioContext} [options.audioContext] use this context instead of creating one
   * @param {boolean} [options.onset=true] onset frames: voice starting while the mouth is closed
   *   gets a frame within 8 ms instead of at the next hop (frame times stay each window's centre)
   */
  constructor({ wasmUrl = '/static/wasm/voice.wasm', weightsUrl = '/static/models/voice/speaker.vxw', workletUrl = new URL('./voice-worklet.js', import.meta.url), hop = HOP_DEFAULT, profile = null, audioContext, onset = true } = {}) {
    super();
    this.options = { wasmUrl, weightsUrl, workletUrl, hop, profile, onset };
    /** @type {AudioContext|null} */
    this.context = audioContext ?? null;
    this.ownsContext = !audioContext;
    /** @type {AudioWorkletNode|null} the analysing worklet node */
    this.node = null;
    /** @type {MediaStream|null} the microphone stream (null when a sourceNode was given) */
    this.stream = null;
    /**
     * @type {AudioNode|null} the node feeding the analyser; other consumers may connect from it.
     * With a microphone it is a gain node that stays when the microphone is changed (replaceStream).
     */
    this.source = null;
    /** @type {MediaStreamAudioSourceNode|null} the microphone's own node, into `source` */
    this.streamSource = null;
    /** Labels of the weight sets, after `ready`. */
    this.labels = [];
    /** @type {VoiceFrameEvent|null} the latest frame */
    this.latest = null;
    this.pendingEnrol = null;
  }

  /**
   * Opens the microphone (or uses `stream`, or an AudioNode of `audioContext`) and starts
   * analysis. Resolves once the worklet has loaded the weights.
   * @param {{stream?: MediaStream, sourceNode?: AudioNode}} [o] an existing stream, or a node
   *   (of the context given to the constructor) to analyse instead of the microphone
   * @returns {Promise<void>}
   */
  async start({ stream, sourceNode } = {}) {
    if (!sourceNode) {
      this.stream = stream ?? await navigator.mediaDevices.getUserMedia(micConstraints());
    }
    // A 16 kHz context lets the browser resample; the core then skips its own resampler
    // (2.6 us instead of 7.7 us per frame, bench/voice/speed.bench.js).
    this.context ??= new AudioContext({ sampleRate: SAMPLE_RATE_HZ });
    const [module, weights] = await Promise.all([
      fetch(this.options.wasmUrl).then((r) => { if (!r.ok) throw new Error(`${this.options.wasmUrl}: HTTP ${r.status}`); return r.arrayBuffer(); }).then((b) => WebAssembly.compile(b)),
      fetch(this.options.weightsUrl).then((r) => { if (!r.ok) throw new Error(`${this.options.weightsUrl}: HTTP ${r.status}`); return r.arrayBuffer(); }),
      this.context.audioWorklet.addModule(this.options.workletUrl),
    ]);
    this.node = new AudioWorkletNode(this.context, PROCESSOR_NAME, {
      numberOfInputs: 1,
      numberOfOutputs: 1,
      channelCount: 1,
      channelCountMode: 'explicit',
      processorOptions: { module, weights, hop: this.options.hop, profile: this.options.profile, onset: this.options.onset },
    });
    const ready = new Promise((resolve, reject) => {
      this.readyResolve = resolve;
      this.readyReject = reject;
    });
    this.node.port.onmessage = (ev) => this.portOnMessage(ev.data);
    if (sourceNode) this.source = sourceNode;
    else {
      this.source = this.context.createGain();
      this.streamSource = this.context.createMediaStreamSource(this.stream);
      this.streamSource.connect(this.source);
    }
    this.source.connect(this.node);
    // A silent sink keeps the node pulled by the graph.
    this.sink = this.context.createGain();
    this.sink.gain.value = 0;
    this.node.connect(this.sink).connect(this.context.destination);
    if (this.context.state === 'suspended') await this.context.resume();
    await ready;
  }

  portOnMessage(m) {
    switch (m.type) {
      case MSG.READY:
        this.labels = m.labels;
        this.readyResolve?.();
        this.dispatchEvent(new CustomEvent('ready', { detail: m }));
        break;
      case MSG.FRAME: {
        const f = m.frame;
        const ctx = this.context;
        const nowMs = performance.now();
        const detail = {
          captureTime: f.captureTime,
          captureTimeMs: nowMs - (ctx.currentTime - f.captureTime) * 1000,
          mouth: f.mouth, vowel: f.vowel, rms: f.rms, cepstrum: f.cepstrum,
          gate: f.gate, levelDb: f.levelDb, f0Hz: f.f0Hz ?? 0, index: f.index,
        };
        this.latest = detail;
        this.dispatchEvent(new CustomEvent('frame', { detail }));
        break;
      }
      case MSG.ENROLL_PROGRESS:
        this.dispatchEvent(new CustomEvent('enrolprogress', { detail: { vowel: m.vowel, frames: m.frames } }));
        break;
      case MSG.ENROLL_RESULT:
        this.pendingEnrol?.resolve({ result: m.result, profile: m.profile });
        this.pendingEnrol = null;
        this.dispatchEvent(new CustomEvent('enrolled', { detail: { result: m.result, profile: m.profile } }));
        break;
      case MSG.ERROR: {
        const err = Object.assign(new Error(m.message), { code: m.code, errorName: m.errorName, detail: m.detail, during: m.during });
        if (m.during === 'init') this.readyReject?.(err);
        if (m.during === MSG.ENROLL_FINISH && this.pendingEnrol) { this.pendingEnrol.reject(err); this.pendingEnrol = null; }
        this.dispatchEvent(new CustomEvent('error', { detail: err }));
        break;
      }
      default:
        break;
    }
  }

  post(m, transfer) {
    if (!this.node) throw new Error('VoiceCapture not started');
    this.node.port.postMessage(m, transfer ?? []);
  }

  /**
   * Starts capturing enrolment frames for one vowel (0..4 = a i u e o; restarting a vowel
   * replaces its frames), -2 for one recording of all five, -1 to pause. With `at` (a time of
   * `context`, s) the worklet does it at that moment of the audio, however late this thread is;
   * without it at once, and it drops those still planned.
   * @param {number} vowel
   * @param {number} [at]
   */
  enrollBegin(vowel, at) { this.post(at === undefined ? { type: MSG.ENROLL_BEGIN, vowel } : { type: MSG.ENROLL_BEGIN, vowel, at }); }

  /**
   * Ends enrolment in the worklet: chooses the best stored set, installs the enrolment mean.
   * @param {number} [finetuneSteps=FINETUNE_STEPS_DEFAULT] Adam steps of fine-tuning on the enrolment frames
   * @returns {Promise<{result: object, profile: ArrayBuffer}>} profile: keep it for the user
   */
  enrollFinish(finetuneSteps = FINETUNE_STEPS_DEFAULT) {
    return new Promise((resolve, reject) => {
      this.pendingEnrol = { resolve, reject };
      this.post({ type: MSG.ENROLL_FINISH, finetuneSteps });
    });
  }

  /** Loads a saved profile (from an `enrolled` event). @param {ArrayBuffer} profile */
  loadProfile(profile) {
    const copy = profile.slice(0);
    this.post({ type: MSG.LOAD_PROFILE, profile: copy }, [copy]);
  }

  /** Selects a stored weight set by index (0 = generic). @param {number} index */
  selectSet(index) { this.post({ type: MSG.SELECT_SET, index }); }

  /** Clears the analyser's signal history and running speaker mean (weights stay). */
  reset() { this.post({ type: MSG.RESET }); }

  /** Smoothing coefficient (1 = none; default 0.65). @param {number} alpha */
  setSmoothing(alpha) { this.post({ type: MSG.SET_SMOOTHING, alpha }); }

  /**
   * Feeds the analysis (and whatever is connected to `source`) from another microphone stream, at
   * once: the worklet, its weights and enrolled voice stay. The old stream's tracks are stopped.
   * @param {MediaStream} stream
   */
  replaceStream(stream) {
    if (!this.node || !this.streamSource) throw new Error('VoiceCapture not started on a microphone');
    this.streamSource.disconnect();
    if (this.stream !== stream) this.stream?.getTracks().forEach((t) => t.stop());
    this.stream = stream;
    this.streamSource = this.context.createMediaStreamSource(stream);
    this.streamSource.connect(this.source);
  }

  /** Stops analysis and releases the microphone. */
  async stop() {
    if (this.streamSource) {
      this.streamSource.disconnect();
      this.source?.disconnect();
    } else this.source?.disconnect(this.node);
    this.node?.disconnect();
    this.stream?.getTracks().forEach((t) => t.stop());
    this.node = null;
    if (this.ownsContext && this.context) await this.context.close();
  }
}
