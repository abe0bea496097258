/**
 * AudioWorkletProcessor running the voice core on the microphone. Loaded with
 * `audioContext.audioWorklet.addModule(...)`; created by VoiceCapture with processorOptions
 * `{module: WebAssembly.Module, weights: ArrayBuffer, hop?: 512|256, profile?: ArrayBuffer,
 * onset?: boolean}`.
 * The module is compiled on the main thread (AudioWorkletGlobalScope has no fetch) and
 * instantiated here synchronously. Each analysed frame is posted as MSG.FRAME, with the pitch of
 * the window around its centre (`f0Hz`, 0 when unvoiced; protocol/prosody.js PitchTracker, about
 * 20 µs a frame, on the samples the core already has: no added delay).
 * @module web/audio/voice-worklet
 */
import { VoiceCore } from '../../protocol/voice-core.js';
import { PitchTracker } from '../../protocol/prosody.js';
import { ENROLLED_MEAN_WEIGHT, HOP_DEFAULT } from '../../protocol/voice-constants.js';
import { MSG, PROCESSOR_NAME, errorMessage } from '../../protocol/thread-messages.js';

class VoiceProcessor extends AudioWorkletProcessor {
  constructor(options) {
    super();
    const o = options.processorOptions ?? {};
    this.hop = o.hop ?? HOP_DEFAULT;
    this.enrolVowel = -1;
    /** Enrolment captures to begin at a context time ({vowel, at}, by time). */
    this.enrolPlan = [];
    this.mono = new Float32Array(128);
    this.samplesIn = 0;
    this.startTime = -1;
    this.pitch = new PitchTracker(sampleRate);
    try {
      this.core = VoiceCore.fromModule(o.module, { sampleRateHz: sampleRate, hop: this.hop });
      this.core.loadWeights(new Uint8Array(o.weights));
      if (o.onset === false) this.core.setOnset(false);
      if (o.profile) this.loadProfile(o.profile);
      this.port.postMessage({ type: MSG.READY, labels: this.core.labels(), sampleRateHz: sampleRate, hop: this.core.hop });
    } catch (e) {
      this.core = null;
      this.port.postMessage(errorMessage(e, 'init'));
    }
    this.port.onmessage = (ev) => this.portOnMessage(ev.data);
  }

  beginEnrol(vowel) {
    this.core.enrollBegin(vowel);
    this.enrolVowel = vowel;
  }

  loadProfile(buffer) {
    this.core.loadWeights(new Uint8Array(buffer));
    this.core.setMeanWeight(ENROLLED_MEAN_WEIGHT);
  }

  portOnMessage(m) {
    if (!this.core) return;
    try {
      switch (m.type) {
        case MSG.ENROLL_BEGIN:
          // With `at` (context time, s): at the first render quantum from then on (the guided
          // take's windows, exact on the audio clock however late the main thread is). Without
          // it: now, and any scheduled ones are dropped (a cancel wins over what was planned).
          if (typeof m.at === 'number' && m.at > currentTime) {
            this.enrolPlan.push({ vowel: m.vowel, at: m.at });
            this.enrolPlan.sort((x, y) => x.at - y.at);
          } else {
            if (typeof m.at !== 'number') this.enrolPlan = [];
            this.beginEnrol(m.vowel);
          }
          break;
        case MSG.ENROLL_FINISH: {
          this.enrolPlan = [];
          this.core.enrollBegin(-1);
          this.enrolVowel = -1;
          const result = this.core.enrollFinish(m.finetuneSteps ?? 0);
          const profile = this.core.exportActive();
          this.core.setMeanWeight(ENROLLED_MEAN_WEIGHT);
          this.port.postMessage({ type: MSG.ENROLL_RESULT, result, profile: profile.buffer }, [profile.buffer]);
          break;
        }
        case MSG.LOAD_PROFILE:
          this.loadProfile(m.profile);
          break;
        case MSG.SELECT_SET:
          this.core.select(m.index);
          break;
        case MSG.SET_SMOOTHING:
          this.core.setSmoothing(m.alpha);
          break;
        case MSG.FRAME_PORT:
          this.framePort = m.port;
          break;
        case MSG.RESET:
          this.core.reset();
          this.pitch.reset();
          this.samplesIn = 0;
          this.startTime = -1;
          break;
        default:
          break;
      }
    } catch (e) {
      this.port.postMessage(errorMessage(e, m.type));
    }
  }

  process(inputs) {
    const input = inputs[0];
    if (!this.core || !input || input.length === 0) return true;
    const n = input[0].length;
    if (this.mono.length < n) this.mono = new Float32Array(n);
    const x = this.mono.subarray(0, n);
    x.set(input[0]);
    for (let c = 1; c < input.length; c++) for (let i = 0; i < n; i++) x[i] += input[c][i];
    if (input.length > 1) for (let i = 0; i < n; i++) x[i] /= input.length;
    // Frames are stamped against this block's clock, not an anchor taken once: quanta the
    // processor never sees (no input channels, a late audio thread) would otherwise stamp every
    // later frame early by the time lost, and the listener's mouth would fall behind the voice the
    // PCM tap stamps block by block. `startTime` is the context time of analysed sample 0 as
    // seen from this block.
    this.startTime = currentTime - this.samplesIn / sampleRate;
    this.samplesIn += n;
    try {
      while (this.enrolPlan.length && this.enrolPlan[0].at <= currentTime) this.beginEnrol(this.enrolPlan.shift().vowel);
      let produced = 0;
      this.pitch.push(x);
      this.core.push(x, (f) => {
        f.captureTime = this.startTime + f.t;
        // The speaker model decides a frame 32 ms after its centre: the window around it is here.
        f.f0Hz = this.pitch.at(f.t).f0Hz;
        this.port.postMessage({ type: MSG.FRAME, frame: f });
        // The media worker gets the frame straight from the audio thread, to send with the voice.
        this.framePort?.postMessage({ captureTime: f.captureTime, mouth: f.mouth, vowel: f.vowel, levelDb: f.levelDb, gate: f.gate, f0Hz: f.f0Hz });
        produced++;
      });
      if (produced > 0 && this.enrolVowel !== -1) {
        this.port.postMessage({ type: MSG.ENROLL_PROGRESS, vowel: this.enrolVowel, frames: this.core.enrollCount(this.enrolVowel) });
      }
    } catch (e) {
      // Report once and stop analysing rather than flood the port 375 times a second.
      this.port.postMessage(errorMessage(e, 'process'));
      this.core = null;
    }
    return true;
  }
}

registerProcessor(PROCESSOR_NAME, VoiceProcessor);
