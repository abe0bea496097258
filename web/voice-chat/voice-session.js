import { MsgType, decodeMouth, HEARING_RADIUS_M } from '../../protocol/wire.js';
import { MSG } from '../../protocol/thread-messages.js';
import { SpeakerStream } from './speaker-stream.js';
import { distanceGain } from './spatial.js';
import { SAMPLE_RATE_HZ } from '../../protocol/voice-constants.js';
import { MEDIA_FROM_WORKER, MEDIA_TO_WORKER, PCM_TAP_PROCESSOR } from '../../protocol/thread-messages.js';
import { clampVolume } from '../audio/audio-choices.js';
import { VoiceCapture } from '../audio/voice-capture.js';
import { MicrophoneKeeper, MIC_STATE } from '../audio/microphone-keeper.js';
import { VoiceLiveliness, STILL } from '../world/voice-liveliness.js';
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
 * The audio path never touches the main thread: capture worklets -> media worker (Opus, its own
 * WebSocket attached to the session) -> relay -> media worker (decoders) -> one playout worklet per
 * speaker. This class wires them up and keeps what rendering needs: mouths, gains, offsets.
 */
export class VoiceSession extends EventTarget {
  /**
   * @param {object} opts
   * @param {import('../net/room-connection.js').RoomConnection} opts.conn
   * @param {{rest:number[], keyShapes:object}} opts.mouthModel
   * @param {(id:number) => boolean} [opts.isPeer] whether an id is someone in the room now: media
   *   that arrives after its sender left is dropped instead of opening a new stream
   * @param {(id:number) => number} [opts.userGain] the listener's own volume for a speaker, 0..1
   *   (the people panel's slider and "mute for me"; 0 silences that speaker for this listener
   *   only), multiplied into the distance gain every frame
   * @param {{microphoneId?: string|null, speakerId?: string|null, outputVolume?: number, voiceMotion?: boolean}} [opts.audio]
   *   the Audio settings (web/audio/audio-choices.js) to start with; voiceMotion: share the
   *   voice's prosody (setVoiceMotion)
   */
  constructor({ conn, mouthModel, isPeer = () => true, userGain = () => 1, audio = {} }) {
    super();
    this.conn = conn;
    this.isPeer = isPeer;
    this.userGain = userGain;
    this.mouthModel = mouthModel;
    // Playback at the voice's own rate (16 kHz): the playout worklets write decoded samples as they
    // are, and the browser resamples once, for the device.
    try {
      this.playback = new AudioContext({ latencyHint: 'interactive', sampleRate: SAMPLE_RATE_HZ });
    } catch {
      this.playback = new AudioContext({ latencyHint: 'interactive' });
    }
    this.playoutModule = this.playback.audioWorklet.addModule(new URL('./playout-worklet.js', import.meta.url));
    // Every voice goes through `master`, whose gain is the output volume (Audio settings); the
    // ambient sound has its own bus at the same volume, left out of the output level tap.
    this.outputVolume = clampVolume(audio.outputVolume);
    this.master = this.playback.createGain();
    this.master.gain.value = this.outputVolume;
    this.ambienceBus = this.playback.createGain();
    this.ambienceBus.gain.value = this.outputVolume;
    this.ambienceBus.connect(this.playback.destination);
    /** @type {import('../audio/ambience.js').Ambience|null} */
    this.ambience = null;
    this.analyser = this.playback.createAnalyser();
    this.analyser.fftSize = 2048;
    this.master.connect(this.playback.destination);
    this.master.connect(this.analyser);
    this.microphoneId = audio.microphoneId ?? null;
    /** The output device chosen (null: the system default) and what the browser made of it (not `speaker(id)`, a voice's stream). */
    this.speakerChoice = { id: audio.speakerId ?? null, supported: typeof this.playback.setSinkId === 'function', applied: null, error: null };
    if (this.speakerChoice.id) this.setSpeaker(this.speakerChoice.id);
    this.tapBuffer = new Float32Array(this.analyser.fftSize);
    /** @type {Map<number, SpeakerStream>} */
    this.speakers = new Map();
    this.capture = null;
    /** @type {import('../audio/microphone-keeper.js').MicrophoneKeeper|null} keeps the capture fed */
    this.mic = null;
    /** Set once sending works: `{stats}` of the Opus encoder in the media worker. */
    this.sender = null;
    this.muted = false;
    this.pushToTalk = false;
    this.talkKeyDown = false;
    /** The latest own analysed frame: drives your own avatar at once. */
    this.localFrame = null;
    this.localSpeaking = false;
    /** Whether the voice's prosody moves this user's balloon, here and for the others (setVoiceMotion). */
    this.voiceMotion = Boolean(audio.voiceMotion);
    /** This user's own prosody and the motion it gives (fed while voiceMotion is on and transmitting). */
    this.selfLiveliness = new VoiceLiveliness();
    /** Whether the media connection of the worker is attached (else media use the main one). */
    this.mediaAttached = false;
    this.sent = { audioBytes: 0, mouthBytes: 0, frames: 0, viaMain: 0 };
    this.startedMs = performance.now();
    this.worker = new Worker(new URL('./media-worker.js', import.meta.url), { type: 'module' });
    this.worker.onmessage = (ev) => this.workerOnMessage(ev.data);
    this.worker.onerror = (ev) => console.error(`media worker: ${ev.message}`);
    this.worker.postMessage({ type: MEDIA_TO_WORKER.INIT, rest: mouthModel.rest });
    this.worker.postMessage({ type: MEDIA_TO_WORKER.PROSODY, on: this.voiceMotion });
    // The media token of the latest WELCOME (single use: the worker gets the next ones from MEDIA_READY).
    const attach = () => this.worker.postMessage({ type: MEDIA_TO_WORKER.CONNECT, url: new URL(conn.url, location.href).href, token: conn.mediaToken });
    if (conn.mediaToken) attach();
    conn.on('welcome', attach);
    // Media on the main connection (before the media connection attached, or without one).
    conn.on('audio', ({ id, payload }) => { if (this.isPeer(id)) this.worker.postMessage({ type: MEDIA_TO_WORKER.MEDIA, msgType: MsgType.AUDIO, id, payload }); });
    conn.on('mouth', ({ id, payload }) => this.onMouth(id, payload));
    conn.on('peerLeft', (id) => this.removeSpeaker(id));
  }

  /** The hearing radius in force, metres: the server's, from its WELCOME (see RoomConnection). */
  get hearingRadiusM() {
    return this.conn.hearingRadiusM ?? HEARING_RADIUS_M;
  }

  workerOnMessage(m) {
    switch (m.type) {
      case MEDIA_FROM_WORKER.SPEAKER:
        if (this.isPeer(m.id)) {
          this.speaker(m.id).then((s) => {
            const port = s.createPlayoutPort();
            this.worker.postMessage({ type: MEDIA_TO_WORKER.SPEAKER_PORT, id: m.id, port }, [port]);
          }).catch((err) => console.error(`playout: ${err.message}`));
        }
        else this.worker.postMessage({ type: MEDIA_TO_WORKER.DROP_SPEAKER, id: m.id });
        break;
      case MEDIA_FROM_WORKER.MOUTH:
        this.onMouth(m.id, m.payload);
        break;
      case MEDIA_FROM_WORKER.SEND:
        this.conn.sendMessages(m.messages);
        break;
      case MEDIA_FROM_WORKER.STATUS:
        this.mediaAttached = m.attached;
        break;
      case MEDIA_FROM_WORKER.STATS:
        this.mediaAttached = m.attached;
        this.sent = m.sent;
        if (m.sender && this.sender) this.sender.stats = m.sender;
        for (const [id, st] of Object.entries(m.speakers)) {
          const s = this.speakers.get(Number(id));
          if (s) s.decoderStats = st;
        }
        break;
      case MEDIA_FROM_WORKER.TRACE:
        this.traceResolve?.(m.trace);
        break;
      case MEDIA_FROM_WORKER.CAPTURE_STARTED:
        this.captureStarted?.(m.error);
        break;
      default:
        break;
    }
  }

  /**
   * For benchmarks: wall-clock times at which the media worker sent, received and decoded its
   * recent packets, as [captureSample, wallMs] pairs.
   * @returns {Promise<{sent:number[][], received:number[][], decoded:number[][]}>}
   */
  trace() {
    return new Promise((resolve) => {
      this.traceResolve = resolve;
      this.worker.postMessage({ type: MEDIA_TO_WORKER.TRACE });
    });
  }

  onMouth(id, payload) {
    if (!this.isPeer(id)) return;
    const s = this.speakers.get(id);
    if (s) s.onMouth(decodeMouth(payload));
    else this.speaker(id).then((sp) => sp.onMouth(decodeMouth(payload))).catch(() => {});
  }

  /**
   * Opens the microphone and starts sending. Resolves even when the microphone is refused or
   * missing: `mic` then says why, and sending starts once it works (Retry, a device plugged in,
   * the permission given).
   */
  async start() {
    const { loadSavedProfile } = await import('../audio/enrolment-panel.js');
    const saved = loadSavedProfile();
    this.voiceLabel = saved?.label ?? 'generic';
    this.capture = new VoiceCapture({ profile: saved?.profile ?? null });
    this.mic = new MicrophoneKeeper({ capture: this.capture, deviceId: this.microphoneId });
    this.mic.addEventListener('frame', (e) => this.captureOnFrame(e.detail));
    this.mic.addEventListener('change', () => {
      // No microphone, no mouth: your avatar's mouth rests instead of freezing mid-word.
      if (this.mic.state !== MIC_STATE.CAPTURING) {
        this.localFrame = null;
        this.localSpeaking = false;
      } else if (!this.sending) this.sending = this.startSending().then(() => this.updateTransmitting()).catch((err) => {
        console.error(`voice sending failed: ${err.message}`);
        this.sending = null;
      });
      this.dispatchEvent(new Event('change'));
    });
    await this.mic.start();
    await this.sending;
    this.dispatchEvent(new Event('change'));
  }

  /** What the user is told about the microphone (plain words), or null while it works. */
  get micError() {
    return this.mic?.problem?.message ?? null;
  }

  /** True while a microphone feeds the analysis and the sender. */
  get micWorks() {
    return this.mic?.state === MIC_STATE.CAPTURING;
  }

  /**
   * Uses another microphone (null: the system default); the analysis, the sender and the mute
   * state carry on.
   * @param {string|null} deviceId
   */
  async setMicrophone(deviceId) {
    this.microphoneId = deviceId || null;
    await this.mic?.useDevice(this.microphoneId);
  }

  /** @param {number} volume 0..1, every voice and the ambient sound */
  setOutputVolume(volume) {
    this.outputVolume = clampVolume(volume);
    const t = this.playback.currentTime;
    this.master.gain.setTargetAtTime(this.outputVolume, t, 0.02);
    this.ambienceBus.gain.setTargetAtTime(this.outputVolume, t, 0.02);
    this.dispatchEvent(new Event('change'));
  }

  /**
   * Plays every voice on another output device (AudioContext.setSinkId, where the browser has
   * it; elsewhere the system's default speaker plays, as before).
   * @param {string|null} deviceId null: the system default
   */
  async setSpeaker(deviceId) {
    this.speakerChoice.id = deviceId || null;
    if (!this.speakerChoice.supported) return;
    try {
      await this.playback.setSinkId(this.speakerChoice.id ?? '');
      this.speakerChoice.applied = this.speakerChoice.id;
      this.speakerChoice.error = null;
    } catch (err) {
      // A speaker unplugged since it was chosen: the default plays, and the choice stays for later.
      console.warn(`speaker ${String(this.speakerChoice.id).slice(0, 8)}…: ${err.name} ${err.message}`);
      this.speakerChoice.error = err.name;
      if (this.speakerChoice.applied !== null) await this.playback.setSinkId('').catch(() => {});
      this.speakerChoice.applied = null;
    }
    this.dispatchEvent(new Event('change'));
  }

  /**
   * Turns the room's quiet ambient sound (web/audio/ambience.js) on or off.
   * @param {boolean} on
   */
  async setAmbience(on) {
    if (!on) {
      this.ambience?.stop();
      this.ambience = null;
    } else if (!this.ambience) {
      const { startAmbience } = await import('../audio/ambience.js');
      this.ambience ??= startAmbience(this.playback, this.ambienceBus);
    }
    this.dispatchEvent(new Event('change'));
  }

  /**
   * Connects the capture worklets straight to the media worker: the 20 ms PCM chunks (pcm-tap) and
   * the analysed frames (voice worklet), each through its own MessagePort.
   */
  async startSending() {
    const ctx = this.capture.context;
    await ctx.audioWorklet.addModule(new URL('./pcm-tap-worklet.js', import.meta.url));
    this.tap = new AudioWorkletNode(ctx, PCM_TAP_PROCESSOR, { numberOfInputs: 1, numberOfOutputs: 0, channelCount: 1, channelCountMode: 'explicit' });
    const pcm = new MessageChannel();
    const frames = new MessageChannel();
    this.tap.port.postMessage({ port: pcm.port1 }, [pcm.port1]);
    this.capture.post({ type: MSG.FRAME_PORT, port: frames.port1 }, [frames.port1]);
    const started = new Promise((resolve, reject) => {
      this.captureStarted = (error) => (error ? reject(new Error(error)) : resolve());
    });
    this.worker.postMessage({ type: MEDIA_TO_WORKER.CAPTURE, pcmPort: pcm.port2, framePort: frames.port2 }, [pcm.port2, frames.port2]);
    await started;
    this.capture.source.connect(this.tap);
    this.sender = { stats: { packets: 0, bytes: 0 } };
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
    this.worker.postMessage({ type: MEDIA_TO_WORKER.TRANSMITTING, on: this.transmitting });
    this.dispatchEvent(new Event('change'));
  }

  /** Your own analysed frame: drives your avatar at once (the media worker sends it). */
  captureOnFrame(f) {
    this.localFrame = f;
    this.localSpeaking = this.transmitting && f.vowel !== 'closed';
    if (this.voiceMotion && this.transmitting) this.selfLiveliness.push({ t: f.captureTime, levelDb: f.levelDb, f0Hz: f.f0Hz ?? 0 });
  }

  /**
   * Lets the voice's prosody (pitch, its range, loudness, pace: protocol/prosody.js) move this
   * user's balloon and brows, for everyone: each mouth frame then carries the voice's pitch
   * (one byte, MOUTH_PITCH of protocol/wire.js); off, it carries MOUTH_PITCH.OFF and receivers
   * show no motion from the voice. Off unless the user turns it on (Audio settings).
   * @param {boolean} on
   */
  setVoiceMotion(on) {
    this.voiceMotion = Boolean(on);
    this.worker.postMessage({ type: MEDIA_TO_WORKER.PROSODY, on: this.voiceMotion });
    if (!this.voiceMotion) this.selfLiveliness.reset();
    this.dispatchEvent(new Event('change'));
  }

  /**
   * The own prosody's motion now (nothing while voiceMotion is off).
   * @returns {{on: boolean, frame: import('../world/voice-liveliness.js').LivelinessFrame, report: () => object}}
   */
  selfProsody() {
    if (!this.voiceMotion) return { on: false, frame: STILL, report: () => ({ on: false }) };
    const t = this.capture?.context?.currentTime ?? 0;
    const frame = this.selfLiveliness.sample(t);
    return { on: true, frame, report: () => ({ on: true, ...this.selfLiveliness.report(frame) }) };
  }

  /**
   * The stream of speaker `id`, created on first use (once the playout module has loaded).
   * @returns {Promise<SpeakerStream>}
   */
  async speaker(id) {
    let s = this.speakers.get(id);
    if (s) return s;
    await this.playoutModule;
    s = this.speakers.get(id);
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

  removeSpeaker(id) {
    this.speakers.get(id)?.close();
    this.speakers.delete(id);
    this.worker.postMessage({ type: MEDIA_TO_WORKER.DROP_SPEAKER, id });
  }

  /** Playback-context time reaching the listener's ears now. */
  heardTime() {
    const ts = this.playback.getOutputTimestamp?.();
    if (ts && ts.contextTime > 0) return ts.contextTime + (performance.now() - ts.performanceTime) / 1000;
    return this.playback.currentTime - (this.playback.outputLatency || this.playback.baseLatency || 0);
  }

  /**
   * Called every frame: the listener follows your avatar; each speaker is placed where its avatar
   * is drawn, with its distance gain times the listener's own volume for it (opts.userGain).
   * @param {{position:number[], heading:number}} self
   * @param {Map<number, {position:number[]}>} shown peers' drawn positions by id
   */
  update(self, shown) {
    const l = this.playback.listener;
    const t = this.playback.currentTime;
    const [x, y, z] = self.position;
    this.ambience?.setListener(x, z);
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
      s.setSpatial([p.position[0], p.position[1] + MOUTH_HEIGHT_M, p.position[2]], distanceGain(d, { hearingRadiusM: this.hearingRadiusM }), this.userGain(id));
    }
  }

  /**
   * What a peer sounds and looks like now, for rendering and for state().
   * @param {number} id
   * @param {number} [heardS]
   */
  peerVoice(id, heardS = this.heardTime()) {
    const s = this.speakers.get(id);
    if (!s) return { audible: false, gain: 0, distanceGain: 0, mouth: this.mouthModel.rest.slice(), vowel: 'closed', playoutDelayMs: null, speaking: false, prosody: null };
    const m = s.mouthAt(heardS);
    return {
      audible: s.receivingAudio && s.appliedGain > 0,
      gain: s.appliedGain,
      distanceGain: s.distanceGain,
      mouth: Array.from(m.mouth),
      vowel: m.vowel,
      playoutDelayMs: Number.isFinite(s.bufferDelayS) ? s.bufferDelayS * 1000 : null,
      speaking: m.level > -45 && m.vowel !== 'closed',
      stats: s.stats,
      prosody: s.prosodyAt(heardS),
    };
  }

  /** RMS of the mix being played, dBFS (a tap on the output, for tests and the level meter). */
  outputLevelDb() {
    this.analyser.getFloatTimeDomainData(this.tapBuffer);
    let sum = 0;
    for (const v of this.tapBuffer) sum += v * v;
    return 10 * Math.log10(sum / this.tapBuffer.length + 1e-12);
  }

  /** Upstream bitrate since start, kbit/s (payloads + message headers, one byte per frame). */
  upstreamKbps() {
    const s = (performance.now() - this.startedMs) / 1000;
    const { audioBytes, mouthBytes, frames, viaMain } = this.sent;
    return ((audioBytes + mouthBytes + frames + viaMain) * 8) / 1000 / s;
  }
}
