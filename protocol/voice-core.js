/**
 * Thin wrapper over the raw `extern "C"` exports of static/wasm/voice.wasm: the JavaScript side of
 * the voice core's ABI (export names, the per-frame record layout, error codes), shared by the
 * browser's worklet and the CLI, hence here with the other contracts and not under web/. Runs
 * unchanged in Node (CLI, tests, bench), on the main thread and inside the AudioWorklet (it needs
 * neither TextDecoder nor fetch: strings are ASCII and decoded by hand).
 * @module protocol/voice-core
 */
import {
  CEPSTRUM_LEN, ENROL_RESULT_HEAD, ENROL_VOWELS, HOP_DEFAULT, KEY_COUNT, MAX_BLOCK, MOUTH_LEN, RECORD_LEN, REC, SAMPLE_RATE_HZ, SPEAKER_HOP, SPEAKER_VERSION, VOWELS, isSpeakerModel,
} from './voice-constants.js';

/** Error raised by the core, with its stable code (see docs/voice.md). */
export class VoiceCoreError extends Error {
  /**
   * @param {number} code negative error code from the core
   * @param {string} message rule that was broken
   * @param {{expected:number, got:number}} detail values recorded with the error
   */
  constructor(code, message, detail) {
    super(message);
    this.name = 'VoiceCoreError';
    /** @type {number} */
    this.code = code;
    /** Stable string code, e.g. `ERR_WEIGHTS_MAGIC`. */
    this.errorName = message.split(':')[0];
    this.detail = detail;
  }
}

function ascii(bytes) {
  let s = '';
  for (const b of bytes) {
    if (b === 0) break;
    s += String.fromCharCode(b);
  }
  return s;
}

/**
 * @typedef {object} VoiceFrame
 * @property {number} index frame number since start/reset (0-based)
 * @property {number} t frame centre (of its 512-sample window) in seconds of input time since
 *   start/reset, from the core: frames are every hop except that an onset frame (voice starting
 *   while the mouth is closed) comes at once and restarts the schedule
 * @property {boolean} onset whether this is an onset frame
 * @property {number} rms RMS of the 16 kHz frame (full scale 1)
 * @property {number} gate voice-activity gate 0..1
 * @property {string} vowel nearest key shape: a i u e o closed
 * @property {number} levelDb frame level, dBFS
 * @property {Float32Array} mouth 13 mouth parameters, mm
 * @property {Float32Array} cepstrum 20 LPC cepstrum coefficients
 */

/** One analyzer in one instance of the voice core. */
export class VoiceCore {
  /**
   * Instantiates the module synchronously (allowed in the AudioWorklet) and creates an analyzer.
   * @param {WebAssembly.Module} module compiled static/wasm/voice.wasm
   * @param {object} [options]
   * @param {number} [options.sampleRateHz=16000] input sample rate
   * @param {number} [options.hop=512] hop at 16 kHz: 512 (32 ms) or 256 (16 ms)
   * @returns {VoiceCore}
   */
  static fromModule(module, { sampleRateHz = SAMPLE_RATE_HZ, hop = HOP_DEFAULT } = {}) {
    const instance = new WebAssembly.Instance(module, {});
    return new VoiceCore(instance, { sampleRateHz, hop });
  }

  /**
   * @param {WebAssembly.Instance} instance instance of voice.wasm
   * @param {{sampleRateHz:number, hop:number}} options
   */
  constructor(instance, { sampleRateHz = SAMPLE_RATE_HZ, hop = HOP_DEFAULT } = {}) {
    this.x = instance.exports;
    this.sampleRateHz = sampleRateHz;
    this.hop = hop;
    this.handle = this.check(this.x.voice_create(sampleRateHz >>> 0, hop >>> 0));
    this.framesSeen = 0;
  }

  /** Throws a {@link VoiceCoreError} for a negative return value; returns it otherwise. */
  check(rc) {
    if (rc >= 0) return rc;
    const ptr = this.x.voice_error_message_ptr(rc);
    const len = this.x.voice_error_message_len(rc);
    const msg = ptr ? ascii(new Uint8Array(this.x.memory.buffer, ptr, len)) : `voice core error ${rc}`;
    throw new VoiceCoreError(rc, msg, { expected: this.x.voice_error_expected(), got: this.x.voice_error_got() });
  }

  /** Core constant by id (see voice_constant in wasm-dsp/voice/src/ffi.rs). */
  constant(id) { return this.x.voice_constant(id); }

  /**
   * Loads a weights file (.vxw): the speaker model (format 2; frames then come every 16 ms) or
   * the paper's network bank (format 1; selects set 0).
   * @param {Uint8Array} bytes
   * @returns {number} number of weight sets
   */
  loadWeights(bytes) {
    const ptr = this.x.voice_alloc(bytes.length);
    if (!ptr) throw new VoiceCoreError(-6, 'ERR_BAD_POINTER: allocation failed', { expected: bytes.length, got: 0 });
    new Uint8Array(this.x.memory.buffer, ptr, bytes.length).set(bytes);
    try {
      const n = this.check(this.x.voice_load_weights(this.handle, ptr, bytes.length));
      // The speaker model runs at its own hop whatever the analyzer was created with.
      if (isSpeakerModel(bytes)) this.hop = SPEAKER_HOP;
      return n;
    } finally {
      this.x.voice_free(ptr, bytes.length);
    }
  }

  /** @returns {1|2} format version of the loaded weights: 1 the paper's network, 2 the speaker model */
  modelVersion() { return this.check(this.x.voice_model_version(this.handle)); }

  /** @returns {boolean} whether the loaded speaker model holds an enrolment */
  enrolled() { return this.check(this.x.voice_enrolled(this.handle)) === 1; }

  /** @returns {string[]} labels of the loaded sets */
  labels() {
    const n = this.check(this.x.voice_set_count(this.handle));
    const out = [];
    for (let i = 0; i < n; i++) {
      out.push(ascii(new Uint8Array(this.x.memory.buffer, this.x.voice_label_ptr(this.handle, i), 16)));
    }
    return out;
  }

  /** @returns {number[][]} key shapes a i u e o closed (6 x 13, mm) of the loaded weights */
  keys() {
    const p = this.x.voice_keys_ptr(this.handle);
    if (!p) this.check(-20);
    const f = new Float32Array(this.x.memory.buffer, p, KEY_COUNT * MOUTH_LEN);
    return Array.from({ length: KEY_COUNT }, (_, k) => Array.from(f.subarray(k * MOUTH_LEN, (k + 1) * MOUTH_LEN)));
  }

  /** Selects weight set `index` and its stored cepstral mean. */
  select(index) { this.check(this.x.voice_select(this.handle, index)); }

  /** @returns {number} index of the active set */
  activeIndex() { return this.check(this.x.voice_active_index(this.handle)); }

  /** Smoothing coefficient 0.05..1 (1 = none). */
  setSmoothing(alpha) { this.check(this.x.voice_set_smoothing(this.handle, alpha)); }

  /** Running cepstral-mean rate per voiced frame (0 freezes the speaker mean). */
  setMeanRate(rate) { this.check(this.x.voice_set_mean_rate(this.handle, rate)); }

  /**
   * Sets how many voiced frames the speaker mean stands for. After loading an enrolled profile
   * call `setMeanWeight(ENROLLED_MEAN_WEIGHT)` so the enrolment mean is only slowly updated.
   * @param {number} frames
   */
  setMeanWeight(frames) { this.check(this.x.voice_set_mean_weight(this.handle, frames)); }

  /**
   * Enables or disables onset frames (default on): with them, voice that starts while the mouth
   * is closed gets a frame within one 8 ms block instead of at the next hop.
   * @param {boolean} enabled
   */
  setOnset(enabled) { this.check(this.x.voice_set_onset(this.handle, enabled ? 1 : 0)); }

  /** Clears signal history (weights and enrolment stay). */
  reset() {
    this.check(this.x.voice_reset(this.handle));
    this.framesSeen = 0;
  }

  /**
   * Analyses samples at the input rate. Blocks longer than 8192 samples are split.
   * @param {Float32Array} samples
   * @param {(frame: VoiceFrame) => void} [onFrame] called per frame; if omitted frames are returned
   * @returns {VoiceFrame[]} the frames (empty when `onFrame` is given)
   */
  push(samples, onFrame) {
    const out = [];
    for (let off = 0; off < samples.length; off += MAX_BLOCK) {
      const block = samples.subarray(off, Math.min(samples.length, off + MAX_BLOCK));
      // Views are re-created after every call that may grow memory.
      new Float32Array(this.x.memory.buffer, this.x.voice_input_ptr(this.handle), block.length).set(block);
      const n = this.check(this.x.voice_push(this.handle, block.length));
      const rec = new Float32Array(this.x.memory.buffer, this.x.voice_records_ptr(this.handle), n * RECORD_LEN);
      // Per frame: window centre (16 kHz samples since start/reset) and flags. Frames are not
      // evenly spaced: an onset frame comes off the hop schedule, which restarts from it.
      const info = new Float64Array(this.x.memory.buffer, this.x.voice_frame_info_ptr(this.handle), n * 2);
      for (let i = 0; i < n; i++) {
        const r = rec.subarray(i * RECORD_LEN, (i + 1) * RECORD_LEN);
        const index = this.framesSeen++;
        const frame = {
          index,
          t: info[2 * i] / SAMPLE_RATE_HZ,
          onset: info[2 * i + 1] === 1,
          rms: r[REC.RMS],
          gate: r[REC.GATE],
          vowel: VOWELS[r[REC.VOWEL]] ?? 'closed',
          levelDb: r[REC.LEVEL_DB],
          mouth: r.slice(REC.MOUTH, REC.MOUTH + MOUTH_LEN),
          cepstrum: r.slice(REC.CEPSTRUM, REC.CEPSTRUM + CEPSTRUM_LEN),
        };
        if (onFrame) onFrame(frame); else out.push(frame);
      }
    }
    return out;
  }

  /**
   * Starts enrolment capture: 0..4 one vowel (a i u e o; restarting a vowel replaces it),
   * -2 one recording of all five separated by silence, -1 stop.
   */
  enrollBegin(vowel) { this.check(this.x.voice_enroll_begin(this.handle, vowel)); }

  /** @returns {number} voiced frames captured for `vowel` (auto mode: total) */
  enrollCount(vowel) { return this.check(this.x.voice_enroll_count(this.handle, vowel)); }

  /**
   * Ends enrolment and returns the result. The speaker model takes the five vowels as the
   * speaker's own Gaussians (refusing, with ERR_ENROL_CONFUSED, a take whose vowels are not
   * separable: `detail.expected` is the vowel to redo, `detail.got` the one it sounds like);
   * the paper's network picks the best stored set, installs the enrolment cepstral mean and
   * optionally fine-tunes.
   * @param {number} [finetuneSteps=0] full-batch Adam steps on the enrolment frames (paper only)
   * @returns {{model:'speaker'|'paper', index:number, label:string, separation?:number, rmsMm?:number, perVowel:{vowel:string, frames:number, accuracy:number, separation?:number, rmsMm?:number}[], rmsAfterFinetuneMm?:number, setRmsMm?:number[]}}
   *   `separation`: distance, in pooled standard deviations, to the nearest other vowel;
   *   `accuracy`: share of the vowel's frames nearest its own mean (speaker) or key shape (paper)
   */
  enrollFinish(finetuneSteps = 0) {
    const index = this.check(this.x.voice_enroll_finish(this.handle, finetuneSteps >>> 0));
    const len = this.check(this.x.voice_enroll_result_len(this.handle));
    const r = Array.from(new Float32Array(this.x.memory.buffer, this.x.voice_enroll_result_ptr(this.handle), len));
    if (this.modelVersion() === SPEAKER_VERSION) {
      return {
        model: 'speaker', index, label: this.labels()[index], separation: r[1],
        perVowel: ENROL_VOWELS.map((vowel, v) => ({ vowel, frames: r[7 + v], separation: r[2 + v], accuracy: r[12 + v] })),
      };
    }
    const perVowel = ENROL_VOWELS.map((vowel, v) => ({
      vowel, rmsMm: r[2 + v], frames: r[7 + v], accuracy: r[12 + v],
    }));
    return {
      model: 'paper', index, label: this.labels()[index], rmsMm: r[1], perVowel,
      rmsAfterFinetuneMm: r[17], setRmsMm: r.slice(ENROL_RESULT_HEAD),
    };
  }

  /**
   * @returns {Uint8Array} the profile to store (a copy): the speaker model with its enrolment,
   *   or the paper's active network + speaker mean as a one-set .vxw file
   */
  exportActive() {
    const n = this.check(this.x.voice_export_active(this.handle));
    return new Uint8Array(this.x.memory.buffer, this.x.voice_export_ptr(this.handle), n).slice();
  }

  /** @returns {Float32Array} current speaker cepstral mean (a copy) */
  speakerMean() {
    return new Float32Array(this.x.memory.buffer, this.x.voice_speaker_mean_ptr(this.handle), CEPSTRUM_LEN).slice();
  }

  /** Frees the analyzer; the object must not be used afterwards. */
  destroy() {
    if (this.handle > 0) this.x.voice_destroy(this.handle);
    this.handle = 0;
  }
}
