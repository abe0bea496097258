import { MsgType, encodeMessage, encodeAudio, encodeMouth, decodeAudio, decodeMouth, CAPTURE_CLOCK_HZ } from '../../protocol/wire.js';
import { VoiceSender } from './voice-sender.js';
import { SpeakerStream } from './speaker-stream.js';
import { distanceGain } from './spatial.js';
import { quantiseMouth, quantiseLevel, vowelIndex } from './mouth-codec.js';

/** While quiet, a mouth frame goes out at most this often (keeps silent users under 4 kbit/s). */
const QUIET_MOUTH_INTERVAL_MS = 500;
/** Mouth frames wait at most this long for an audio packet to share a WebSocket frame with. */
const MOUTH_BUNDLE_WAIT_MS = 20;
/** Height of a speaker's mouth above its avatar's feet, metres (balloon face). */
const MOUTH_HEIGHT_M = 1.25;
const EAR_HEIGHT_M = 1.55;

/**
 * Loads static/models/mouth.json as {rest, keyShapes, names}.
 * @returns {Promise<{rest:number[], keyShapes:Record<string,number[]>, names:string[]}>}
 */
export async function loadMouthModel(url = '/static/models/mouth.json') {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  const m = await r.json();
  return { rest: m.parameters.map((p) => p.rest), names: m.parameters.map((p) => p.name), keyShapes: m.keyShapes };
}

/**
 * Voice in the room: the microphone analysed (mouth) and encoded (Opus) and sent; every audible
 * speaker decoded, placed in space and mixed; each speaker's mouth read at the playout clock.
 */
export class VoiceSession extends EventTarget {
  /**
   * @param {object} opts
   * @param {import('../net/room-connection.js').RoomConnection} opts.conn
   * @param {{rest:number[], keyShapes:object}} opts.mouthModel
   * @param {number} [opts.hearingRadiusM=25] must match the server's limit
   * @param {(id:number) => boolean} [opts.isPeer] whether an id is someone in the room now: media
   *   that arrives after its sender left is dropped instead of opening a new stream
   */
  constructor({ conn, mouthModel, hearingRadiusM = 25, isPeer = () => true }) {
    super();
    this.conn = conn;
    this.isPeer = isPeer;
    this.mouthModel = mouthModel;
    this.hearingRadiusM = hearingRadiusM;
    this.playback = new AudioContext({ latencyHint: 'interactive' });
    this.master = this.playback.createGain();
    this.analyser = this.playback.createAnalyser();
    this.analyser.fftSize = 2048;
    this.master.connect(this.playback.destination);
    this.master.connect(this.analyser);
    this.tapBuffer = new Float32Array(this.analyser.fftSize);
    /** @type {Map<number, SpeakerStream>} */
    this.speakers = new Map();
    this.capture = null;
    this.sender = null;
    this.muted = false;
    this.pushToTalk = false;
    this.talkKeyDown = false;
    this.micError = null;
    this.pendingMouth = [];
    this.mouthTimer = null;
    this.lastMouthSentMs = -Infinity;
    /** The latest own analysed frame: drives your own avatar at once. */
    this.localFrame = null;
    this.localSpeaking = false;
    this.stats = { audioBytesSent: 0, mouthBytesSent: 0, framesSent: 0, startedMs: performance.now() };
    conn.on('audio', ({ id, payload }) => this.connOnAudio(id, payload));
    conn.on('mouth', ({ id, payload }) => this.connOnMouth(id, payload));
    conn.on('peerLeft', (id) => this.removeSpeaker(id));
  }

  /** Opens the microphone and starts sending. Resolves even when the microphone is refused. */
  async start() {
    try {
      const { VoiceCapture } = await import('../audio/voice-capture.js');
      const { loadSavedProfile } = await import('../audio/enrolment-panel.js');
      const saved = loadSavedProfile();
      this.voiceLabel = saved?.label ?? 'generic';
      this.capture = new VoiceCapture({ profile: saved?.profile ?? null });
      this.capture.addEventListener('frame', (e) => this.captureOnFrame(e.detail));
      await this.capture.start();
      this.sender = new VoiceSender({ context: this.capture.context, source: this.capture.source, onPacket: (s, o) => this.senderOnPacket(s, o) });
      await this.sender.start();
      this.updateTransmitting();
    } catch (err) {
      this.micError = err.name === 'NotAllowedError' ? 'microphone access was refused: others cannot hear you'
        : err.name === 'NotFoundError' ? 'no microphone found: others cannot hear you (you still hear them)'
          : `microphone unavailable (${err.message}): others cannot hear you`;
      console.warn(this.micError);
    }
    this.dispatchEvent(new Event('change'));
  }

  /** True while the browser holds audio back until a user gesture. */
  get needsGesture() {
    return this.playback.state === 'suspended' || this.capture?.context?.state === 'suspended';
  }

  /** Resumes audio after a click (autoplay policy). */
  async resume() {
    await this.playback.resume();
    await this.capture?.context?.resume();
    this.dispatchEvent(new Event('change'));
  }

  /** @param {boolean} muted */
  setMuted(muted) { this.muted = muted; this.updateTransmitting(); }
  /** @param {boolean} on push-to-talk mode: transmit only while the talk key is held */
  setPushToTalk(on) { this.pushToTalk = on; this.updateTransmitting(); }
  /** @param {boolean} down */
  setTalkKey(down) { this.talkKeyDown = down; this.updateTransmitting(); }

  get transmitting() {
    return !this.muted && (!this.pushToTalk || this.talkKeyDown);
  }

  updateTransmitting() {
    this.sender?.setTransmitting(this.transmitting);
    this.dispatchEvent(new Event('change'));
  }

  captureOnFrame(f) {
    this.localFrame = f;
    this.localSpeaking = this.transmitting && f.vowel !== 'closed';
    if (!this.transmitting) return;
    const now = performance.now();
    const quiet = f.vowel === 'closed' && f.gate < 0.5;
    if (quiet && now - this.lastMouthSentMs < QUIET_MOUTH_INTERVAL_MS) return;
    this.lastMouthSentMs = now;
    const payload = encodeMouth({
      captureSample: Math.round(f.captureTime * CAPTURE_CLOCK_HZ),
      values: quantiseMouth(f.mouth, this.mouthModel.rest),
      vowel: vowelIndex(f.vowel),
      level: quantiseLevel(f.levelDb),
    });
    this.stats.mouthBytesSent += payload.length + 3;
    this.pendingMouth.push(encodeMessage(MsgType.MOUTH, payload));
    this.mouthTimer ??= setTimeout(() => this.flush([]), MOUTH_BUNDLE_WAIT_MS);
  }

  senderOnPacket(captureSample, opus) {
    const payload = encodeAudio({ captureSample, opus });
    this.stats.audioBytesSent += payload.length + 3;
    this.flush([encodeMessage(MsgType.AUDIO, payload)]);
  }

  /** Sends audio and waiting mouth frames in one WebSocket frame. */
  flush(messages) {
    clearTimeout(this.mouthTimer);
    this.mouthTimer = null;
    const all = this.pendingMouth.length ? [...this.pendingMouth, ...messages] : messages;
    this.pendingMouth = [];
    if (all.length && this.conn.sendMessages(all)) this.stats.framesSent++;
  }

  speaker(id) {
    let s = this.speakers.get(id);
    if (!s) {
      s = new SpeakerStream({ context: this.playback, destination: this.master, mouthModel: this.mouthModel });
      this.speakers.set(id, s);
    }
    return s;
  }

  /** Closes the streams of everyone not in `ids` (after a re-join, ids are new). */
  retainSpeakers(ids) {
    for (const id of [...this.speakers.keys()]) if (!ids.has(id)) this.removeSpeaker(id);
  }

  connOnAudio(id, payload) {
    if (!this.isPeer(id)) return;
    const { captureSample, opus } = decodeAudio(payload);
    this.speaker(id).onAudio(captureSample, opus.slice());
  }

  connOnMouth(id, payload) {
    if (!this.isPeer(id)) return;
    this.speaker(id).onMouth(decodeMouth(payload));
  }

  removeSpeaker(id) {
    this.speakers.get(id)?.close();
    this.speakers.delete(id);
  }

  /** Playback-context time reaching the listener's ears now. */
  heardTime() {
    const ts = this.playback.getOutputTimestamp?.();
    if (ts && ts.contextTime > 0) return ts.contextTime + (performance.now() - ts.performanceTime) / 1000;
    return this.playback.currentTime - (this.playback.outputLatency || this.playback.baseLatency || 0);
  }

  /**
   * Called every frame: the listener follows your avatar; each speaker is placed where its avatar
   * is drawn, with its distance gain.
   * @param {{position:number[], heading:number}} self
   * @param {Map<number, {position:number[]}>} shown peers' drawn positions by id
   */
  update(self, shown) {
    const l = this.playback.listener;
    const t = this.playback.currentTime;
    const [x, y, z] = self.position;
    if (l.positionX) {
      l.positionX.setTargetAtTime(x, t, 0.03);
      l.positionY.setTargetAtTime(y + EAR_HEIGHT_M, t, 0.03);
      l.positionZ.setTargetAtTime(z, t, 0.03);
      l.forwardX.setTargetAtTime(-Math.sin(self.heading), t, 0.03);
      l.forwardY.setTargetAtTime(0, t, 0.03);
      l.forwardZ.setTargetAtTime(-Math.cos(self.heading), t, 0.03);
      l.upX.value = 0;
      l.upY.value = 1;
      l.upZ.value = 0;
    }
    for (const [id, s] of this.speakers) {
      const p = shown.get(id);
      if (!p) continue;
      const d = Math.hypot(p.position[0] - x, p.position[2] - z);
      s.setSpatial([p.position[0], p.position[1] + MOUTH_HEIGHT_M, p.position[2]], distanceGain(d, { hearingRadiusM: this.hearingRadiusM }));
    }
  }

  /**
   * What a peer sounds and looks like now, for rendering and for state().
   * @param {number} id
   * @param {number} [heardS]
   */
  peerVoice(id, heardS = this.heardTime()) {
    const s = this.speakers.get(id);
    if (!s) return { audible: false, gain: 0, mouth: this.mouthModel.rest.slice(), vowel: 'closed', playoutDelayMs: null, speaking: false };
    const m = s.mouthAt(heardS);
    return {
      audible: s.receivingAudio && s.distanceGain > 0,
      gain: s.distanceGain,
      mouth: Array.from(m.mouth),
      vowel: m.vowel,
      playoutDelayMs: Number.isFinite(s.clock.bufferDelayS) ? s.clock.bufferDelayS * 1000 : null,
      speaking: m.level > -45 && m.vowel !== 'closed',
      stats: { ...s.stats, ...s.clock.summary() },
    };
  }

  /** RMS of the mix being played, dBFS (a tap on the output, for tests and the level meter). */
  outputLevelDb() {
    this.analyser.getFloatTimeDomainData(this.tapBuffer);
    let sum = 0;
    for (const v of this.tapBuffer) sum += v * v;
    return 10 * Math.log10(sum / this.tapBuffer.length + 1e-12);
  }

  /** Upstream bitrate since start, kbit/s (payloads + message headers). */
  upstreamKbps() {
    const s = (performance.now() - this.stats.startedMs) / 1000;
    return ((this.stats.audioBytesSent + this.stats.mouthBytesSent + this.stats.framesSent) * 8) / 1000 / s;
  }
}
