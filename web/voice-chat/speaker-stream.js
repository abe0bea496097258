import { CAPTURE_CLOCK_HZ, VOWELS } from '../../protocol/wire.js';
import { PlayoutClock } from './playout-clock.js';
import { dequantiseMouth, dequantiseLevel, nearestVowel } from './mouth-codec.js';

/** A mouth frame older than this (capture time) with nothing newer means the speaker went quiet. */
const MOUTH_HOLD_S = 0.15;
/** Gaps up to this long in a talk-spurt are concealed by repeating the last audio faded out. */
const CONCEAL_MAX_S = 0.06;
const PACKET_S = 0.02;

/**
 * One remote speaker at this listener: Opus decoding, jitter-buffered playout through a distance
 * gain and an HRTF panner, packet-loss concealment, and the mouth frames to draw in sync with the
 * sound.
 */
export class SpeakerStream {
  /**
   * @param {object} opts
   * @param {AudioContext} opts.context the playback context
   * @param {AudioNode} opts.destination the mix
   * @param {{rest:number[], keyShapes:Record<string, number[]>}} opts.mouthModel static/models/mouth.json
   */
  constructor({ context, destination, mouthModel }) {
    this.context = context;
    this.mouthModel = mouthModel;
    this.clock = new PlayoutClock();
    this.gain = context.createGain();
    this.gain.gain.value = 0;
    this.panner = new PannerNode(context, {
      panningModel: 'HRTF', distanceModel: 'inverse', rolloffFactor: 0, refDistance: 1,
    });
    this.gain.connect(this.panner).connect(destination);
    this.decoder = null;
    this.mouthFrames = []; // {captureS, mouth: Float32Array, level}
    this.expectedNextS = -Infinity;
    /** Capture times of packets inside the decoder, oldest first. */
    this.inFlight = [];
    this.lastBuffer = null;
    this.stats = { packets: 0, late: 0, concealed: 0, decoded: 0, decodeErrors: 0 };
    this.lastAudioArrivalS = -Infinity;
    this.distanceGain = 0;
  }

  ensureDecoder() {
    if (this.decoder && this.decoder.state !== 'closed') return;
    this.decoder = new AudioDecoder({
      output: (data) => this.decoderOnOutput(data),
      error: (e) => {
        console.warn(`Opus decoder: ${e.message}`);
        this.stats.decodeErrors++;
        this.inFlight = [];
      },
    });
    this.decoder.configure({ codec: 'opus', sampleRate: 16000, numberOfChannels: 1 });
  }

  /**
   * @param {number} captureSample speaker's capture clock, 16 kHz samples
   * @param {Uint8Array} opus
   */
  onAudio(captureSample, opus) {
    const captureS = captureSample / CAPTURE_CLOCK_HZ;
    const now = this.context.currentTime;
    this.lastAudioArrivalS = now;
    this.stats.packets++;
    this.ensureDecoder();
    // Outputs come back one per packet, in order; their own timestamps are not trusted (Chromium
    // derives them by counting, which the gaps of skipped silence would shift).
    this.inFlight.push(captureS);
    this.decoder.decode(new EncodedAudioChunk({ type: 'key', timestamp: Math.round(captureS * 1e6), data: opus }));
  }

  decoderOnOutput(data) {
    const captureS = this.inFlight.shift();
    if (captureS === undefined) {
      data.close();
      return;
    }
    const samples = new Float32Array(data.numberOfFrames);
    data.copyTo(samples, { planeIndex: 0, format: 'f32-planar' });
    const rate = data.sampleRate;
    data.close();
    this.stats.decoded++;
    const buffer = new AudioBuffer({ length: samples.length, numberOfChannels: 1, sampleRate: rate });
    buffer.copyToChannel(samples, 0);
    const now = this.context.currentTime;
    // Observed once decoded, when the packet is really ready to play: a 20 ms packet is complete
    // 20 ms after its first sample was captured.
    const offset = this.clock.observe(captureS + buffer.duration, now);
    const at = captureS + offset;
    if (at < now + 0.003) {
      this.stats.late++;
      return;
    }
    // Concealment: a short hole inside a talk-spurt gets the previous packet again, fading out.
    const gap = captureS - this.expectedNextS;
    if (this.lastBuffer && gap > PACKET_S / 2 && gap <= CONCEAL_MAX_S) {
      const fade = this.context.createGain();
      fade.gain.setValueAtTime(0.6, this.expectedNextS + offset);
      fade.gain.linearRampToValueAtTime(0, captureS + offset);
      const src = new AudioBufferSourceNode(this.context, { buffer: this.lastBuffer });
      src.connect(fade).connect(this.gain);
      src.start(this.expectedNextS + offset);
      src.stop(captureS + offset);
      this.stats.concealed++;
    }
    const src = new AudioBufferSourceNode(this.context, { buffer });
    src.connect(this.gain);
    src.start(at);
    this.lastBuffer = buffer;
    this.expectedNextS = captureS + buffer.duration;
  }

  /** @param {{captureSample:number, values:Uint8Array, vowel:number, level:number}} m */
  onMouth(m) {
    const captureS = m.captureSample / CAPTURE_CLOCK_HZ;
    // Without audio (out of hearing range), the mouth frames themselves drive the clock.
    if (this.context.currentTime - this.lastAudioArrivalS > 1) this.clock.observe(captureS + 0.016, this.context.currentTime);
    const frame = { captureS, mouth: dequantiseMouth(m.values, this.mouthModel.rest), level: dequantiseLevel(m.level), vowel: VOWELS[m.vowel] };
    const frames = this.mouthFrames;
    if (frames.length && captureS <= frames[frames.length - 1].captureS) {
      if (captureS < frames[frames.length - 1].captureS - 5) frames.length = 0; // the speaker's clock restarted
      else return;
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
    const t = heardS - this.clock.offsetS;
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
   * Places the speaker and sets the distance gain, continuously (no clicks).
   * @param {number[]} position speaker's mouth position, metres
   * @param {number} gain distance gain 0..1
   */
  setSpatial(position, gain) {
    const t = this.context.currentTime;
    this.panner.positionX.setTargetAtTime(position[0], t, 0.03);
    this.panner.positionY.setTargetAtTime(position[1], t, 0.03);
    this.panner.positionZ.setTargetAtTime(position[2], t, 0.03);
    this.gain.gain.setTargetAtTime(gain, t, 0.05);
    this.distanceGain = gain;
  }

  /** Whether audio from this speaker arrived recently. */
  get receivingAudio() {
    return this.context.currentTime - this.lastAudioArrivalS < 0.5;
  }

  close() {
    if (this.decoder && this.decoder.state !== 'closed') this.decoder.close();
    this.gain.disconnect();
    this.panner.disconnect();
  }
}
