import { CAPTURE_CLOCK_HZ, VOWELS } from '../../protocol/wire.js';
import { PlayoutClock } from './playout-clock.js';
import { dequantiseMouth, dequantiseLevel, dequantisePitch, nearestVowel } from './mouth-codec.js';
import { PLAYOUT_PROCESSOR } from '../../protocol/thread-messages.js';
import { VoiceLiveliness } from '../world/voice-liveliness.js';

/** A mouth frame older than this (capture time) with nothing newer means the speaker went quiet. */
const MOUTH_HOLD_S = 0.15;
/** Audio counts as flowing while the playout worklet received a packet this recently (s). */
const AUDIO_RECENT_S = 0.5;

/**
 * One remote speaker at this listener (main-thread side): the playout AudioWorklet node (its
 * jitter buffer, fed with decoded packets by the media worker; web/voice-chat/playout-worklet.js)
 * through a distance gain and an HRTF panner, and the mouth frames to draw in sync with the sound.
 */
export class SpeakerStream {
  /**
   * @param {object} opts
   * @param {AudioContext} opts.context the playback context (with the voice-playout module loaded)
   * @param {AudioNode} opts.destination the mix
   * @param {{rest:number[], keyShapes:Record<string, number[]>}} opts.mouthModel static/models/mouth.json
   */
  constructor({ context, destination, mouthModel }) {
    this.context = context;
    this.mouthModel = mouthModel;
    /** Drives the mouth when no audio arrives (a speaker beyond hearing, still in view). */
    this.mouthClock = new PlayoutClock();
    this.node = new AudioWorkletNode(context, PLAYOUT_PROCESSOR, { numberOfInputs: 0, numberOfOutputs: 1, outputChannelCount: [1] });
    /** The playout worklet's latest report: offsetS, bufferDelayS, transit spread, counters. */
    this.playout = { offsetS: NaN, bufferDelayS: NaN, received: 0, late: 0, concealed: 0 };
    this.node.port.onmessage = (ev) => this.playoutOnReport(ev.data);
    this.gain = context.createGain();
    this.gain.gain.value = 0;
    this.panner = new PannerNode(context, {
      panningModel: 'HRTF', distanceModel: 'inverse', rolloffFactor: 0, refDistance: 1,
    });
    this.node.connect(this.gain).connect(this.panner).connect(destination);
    this.mouthFrames = []; // {captureS, mouth: Float32Array, level, vowel, pitch: {on, f0Hz}}
    /** The speaker's prosody as heard (issue 19): fed the frames up to the capture time heard. */
    this.liveliness = new VoiceLiveliness();
    this.prosodyFedS = -Infinity;
    /** Whether the latest frame heard carried the speaker's pitch (the speaker shares its prosody). */
    this.prosodyOn = false;
    /** Counters of this speaker's Opus decoder in the media worker. */
    this.decoderStats = { packets: 0, decoded: 0, decodeErrors: 0 };
    this.lastAudioArrivalS = -Infinity;
    this.distanceGain = 0;
    /** The listener's own volume for this speaker (people panel: volume, "mute for me"), 0..1. */
    this.userGain = 1;
  }

  /**
   * A new MessagePort whose other end is this speaker's playout worklet: the media worker posts
   * the decoded packets to it.
   * @returns {MessagePort}
   */
  createPlayoutPort() {
    const channel = new MessageChannel();
    this.node.port.postMessage({ port: channel.port1 }, [channel.port1]);
    return channel.port2;
  }

  playoutOnReport(r) {
    if (r.received > this.playout.received) this.lastAudioArrivalS = this.context.currentTime;
    this.playout = r;
  }

  /** Playback-context time minus capture time of what is heard now (audio's, else the mouth's). */
  get offsetS() {
    return this.receivingAudio && Number.isFinite(this.playout.offsetS) ? this.playout.offsetS : this.mouthClock.offsetS;
  }

  /** Jitter-buffer delay beyond the fastest transit seen, seconds. */
  get bufferDelayS() {
    return this.receivingAudio ? this.playout.bufferDelayS : this.mouthClock.bufferDelayS;
  }

  /** Counters for state(): decoder (worker) and playout (worklet). */
  get stats() {
    const { offsetS, bufferDelayS, ...rest } = this.playout;
    return { ...this.decoderStats, ...rest };
  }

  /** @param {{captureSample:number, values:Uint8Array, vowel:number, level:number, pitch:number}} m */
  onMouth(m) {
    const captureS = m.captureSample / CAPTURE_CLOCK_HZ;
    // Without audio (out of hearing range), the mouth frames themselves drive the clock.
    if (this.context.currentTime - this.lastAudioArrivalS > 1) this.mouthClock.observe(captureS + 0.016, this.context.currentTime);
    const frame = { captureS, mouth: dequantiseMouth(m.values, this.mouthModel.rest), level: dequantiseLevel(m.level), vowel: VOWELS[m.vowel], pitch: dequantisePitch(m.pitch) };
    const frames = this.mouthFrames;
    if (frames.length && captureS <= frames[frames.length - 1].captureS) {
      if (captureS < frames[frames.length - 1].captureS - 5) {
        // the speaker's clock restarted
        frames.length = 0;
        this.liveliness.reset();
        this.prosodyFedS = -Infinity;
      } else return;
    }
    frames.push(frame);
    if (frames.length > 64) frames.shift();
  }

  /**
   * The mouth to draw now: the frames around the capture time being heard.
   * @param {number} heardS playback-context time reaching the listener's ears now
   * @returns {{mouth:Float32Array, vowel:string, level:number, captureS:number}}
   */
  mouthAt(heardS) {
    const rest = this.mouthModel.rest;
    const frames = this.mouthFrames;
    const t = heardS - this.offsetS;
    if (!frames.length || !Number.isFinite(t)) return { mouth: Float32Array.from(rest), vowel: 'closed', level: -90, captureS: t };
    let i = frames.length - 1;
    while (i > 0 && frames[i].captureS > t) i--;
    const a = frames[i];
    const b = frames[i + 1];
    let mouth;
    let level = a.level;
    if (t < a.captureS) {
      mouth = Float32Array.from(rest); // before the first frame: at rest
    } else if (b) {
      const f = (t - a.captureS) / (b.captureS - a.captureS);
      mouth = a.mouth.map((v, k) => v + (b.mouth[k] - v) * f);
      level = a.level + (b.level - a.level) * f;
    } else if (t - a.captureS > MOUTH_HOLD_S) {
      mouth = Float32Array.from(rest);
      level = -90;
    } else {
      mouth = a.mouth;
    }
    return { mouth, vowel: nearestVowel(mouth, this.mouthModel.keyShapes), level, captureS: t };
  }

  /**
   * The speaker's prosody and the motion it gives, at the capture time being heard: the frames up
   * to it are fed to the prosody tracker first (each once), so the brows rise with the stressed
   * syllable the listener hears, not with the one on the network.
   * @param {number} heardS as for mouthAt
   * @returns {{on: boolean, frame: import('../world/voice-liveliness.js').LivelinessFrame, report: () => object}}
   */
  prosodyAt(heardS) {
    const t = heardS - this.offsetS;
    if (Number.isFinite(t)) {
      for (const f of this.mouthFrames) {
        if (f.captureS <= this.prosodyFedS) continue;
        if (f.captureS > t) break;
        this.prosodyFedS = f.captureS;
        this.prosodyOn = f.pitch.on;
        // A speaker who does not share its prosody sends none: nothing to follow (it calms down).
        if (f.pitch.on) this.liveliness.push({ t: f.captureS, levelDb: f.level, f0Hz: f.pitch.f0Hz });
      }
    }
    const frame = this.liveliness.sample(Number.isFinite(t) ? t : this.liveliness.lastS ?? 0);
    return { on: this.prosodyOn, frame, report: () => ({ on: this.prosodyOn, ...this.liveliness.report(frame) }) };
  }

  /**
   * Places the speaker and sets its gain, the distance gain times the listener's own volume for
   * this speaker, continuously (no clicks).
   * @param {number[]} position speaker's mouth position, metres
   * @param {number} gain distance gain 0..1
   * @param {number} [userGain=1] the listener's volume for this speaker, 0..1 (0: muted for me)
   */
  setSpatial(position, gain, userGain = 1) {
    const t = this.context.currentTime;
    this.panner.positionX.setTargetAtTime(position[0], t, 0.03);
    this.panner.positionY.setTargetAtTime(position[1], t, 0.03);
    this.panner.positionZ.setTargetAtTime(position[2], t, 0.03);
    this.gain.gain.setTargetAtTime(gain * userGain, t, 0.05);
    this.distanceGain = gain;
    this.userGain = userGain;
  }

  /** The gain applied now: distance gain times the listener's own volume for this speaker. */
  get appliedGain() {
    return this.distanceGain * this.userGain;
  }

  /** Whether audio from this speaker arrived recently. */
  get receivingAudio() {
    return this.context.currentTime - this.lastAudioArrivalS < AUDIO_RECENT_S;
  }

  close() {
    this.node.port.close();
    this.node.disconnect();
    this.gain.disconnect();
    this.panner.disconnect();
  }
}
