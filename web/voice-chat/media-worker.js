/**
 * The media worker: the whole voice path between the audio threads and the network, off the main
 * thread (whose rendering would otherwise delay packets by tens of milliseconds, and with them the
 * jitter buffer and every mouth).
 *
 *   capture AudioWorklets --MessagePort--> [this worker: Opus encoder, mouth quantiser]
 *        --media WebSocket--> relay --media WebSocket--> [worker: Opus decoder per speaker]
 *        --MessagePort--> that speaker's playout AudioWorklet (web/voice-chat/playout-worklet.js)
 *
 * The media WebSocket is a second connection attached to the room session with MEDIA_ATTACH
 * (docs/protocol.md). Until it is attached (or if it cannot be), media goes through the main
 * connection instead: outgoing frames are handed to the main thread ('send'), incoming media is
 * handed here ('media').
 *
 * Messages from the main thread: see `onmessage` below; to the main thread: 'speaker' (media from
 * a new speaker: please send its playout port), 'mouth', 'send', 'status', 'stats'.
 * @module web/voice-chat/media-worker
 */
import {
  MsgType, ErrorCode, encodeFrame, encodeMessage, decodeFrame, decodeRelayed, decodeAudio, decodeError,
  encodeMediaAttach, decodeMediaReady, encodeAudio, encodeMouth, CAPTURE_CLOCK_HZ,
} from '../../protocol/wire.js';
import { VoiceSender } from './voice-sender.js';
import { quantiseMouth, quantiseLevel, quantisePitch, vowelIndex } from './mouth-codec.js';
import { SAMPLE_RATE_HZ } from '../../protocol/voice-constants.js';
import { MEDIA_FROM_WORKER, MEDIA_TO_WORKER } from '../../protocol/thread-messages.js';

/** While quiet, a mouth frame goes out at most this often (keeps silent users under 4 kbit/s). */
const QUIET_MOUTH_INTERVAL_MS = 500;
/** Mouth frames wait at most this long for an audio packet to share a WebSocket frame with. */
const MOUTH_BUNDLE_WAIT_MS = 20;
/** Packets kept for a speaker whose playout port has not arrived yet. */
const MAX_PENDING = 16;
const RECONNECT_MS = 1000;

const media = {
  ws: null,
  url: '',
  token: '',
  attached: false,
  reconnectTimer: null,
};
let rest = null;
let sender = null;
let transmitting = true;
/** Whether this user shares its voice's prosody: each mouth frame then carries its pitch (issue 19). */
let prosody = false;
let pendingMouth = [];
let mouthTimer = null;
let lastMouthSentMs = -Infinity;
const sent = { audioBytes: 0, mouthBytes: 0, frames: 0, viaMain: 0 };
/**
 * For benchmarks: wall-clock times (ms) at which the last TRACE_LEN packets were sent / received /
 * decoded, as [captureSample, wallMs] pairs in rings (constant work per packet).
 */
const TRACE_LEN = 2000;
const ring = () => ({ items: [], next: 0 });
const trace = { sent: ring(), received: ring(), decoded: ring() };
const note = (r, captureSample) => {
  const item = [captureSample, performance.timeOrigin + performance.now()];
  if (r.items.length < TRACE_LEN) r.items.push(item);
  else r.items[r.next] = item;
  r.next = (r.next + 1) % TRACE_LEN;
};
/** A ring's items, oldest first. */
const ordered = (r) => (r.items.length < TRACE_LEN ? r.items : [...r.items.slice(r.next), ...r.items.slice(0, r.next)]);
/** @type {Map<number, Speaker>} */
const speakers = new Map();

/** One remote speaker: its Opus decoder and the port of its playout worklet. */
class Speaker {
  constructor(id) {
    this.id = id;
    this.port = null;
    this.pending = [];
    /** Capture times (16 kHz samples) of packets inside the decoder, oldest first. */
    this.inFlight = [];
    this.stats = { packets: 0, decoded: 0, decodeErrors: 0 };
    this.decoder = null;
  }

  ensureDecoder() {
    if (this.decoder && this.decoder.state !== 'closed') return;
    this.decoder = new AudioDecoder({
      output: (data) => this.decoderOnOutput(data),
      error: (e) => {
        console.warn(`Opus decoder (speaker ${this.id}): ${e.message}`);
        this.stats.decodeErrors++;
        this.inFlight = [];
      },
    });
    this.decoder.configure({ codec: 'opus', sampleRate: SAMPLE_RATE_HZ, numberOfChannels: 1 });
  }

  onAudio(captureSample, opus) {
    this.stats.packets++;
    note(trace.received, captureSample);
    this.ensureDecoder();
    // Outputs come back one per packet, in order; their own timestamps are not trusted (Chromium
    // derives them by counting, which the gaps of skipped silence would shift).
    this.inFlight.push(captureSample);
    this.decoder.decode(new EncodedAudioChunk({ type: 'key', timestamp: Math.round((captureSample / CAPTURE_CLOCK_HZ) * 1e6), data: opus }));
  }

  decoderOnOutput(data) {
    const captureSample = this.inFlight.shift();
    if (captureSample === undefined) {
      data.close();
      return;
    }
    const pcm = new Float32Array(data.numberOfFrames);
    data.copyTo(pcm, { planeIndex: 0, format: 'f32-planar' });
    const packet = { captureSample, pcm, sampleRate: data.sampleRate };
    data.close();
    this.stats.decoded++;
    note(trace.decoded, captureSample);
    if (this.port) this.port.postMessage(packet, [pcm.buffer]);
    else {
      this.pending.push(packet);
      if (this.pending.length > MAX_PENDING) this.pending.shift();
    }
  }

  setPort(port) {
    this.port = port;
    for (const p of this.pending) port.postMessage(p, [p.pcm.buffer]);
    this.pending = [];
  }

  close() {
    if (this.decoder && this.decoder.state !== 'closed') this.decoder.close();
    this.port?.close();
  }
}

function speaker(id) {
  let s = speakers.get(id);
  if (!s) {
    s = new Speaker(id);
    speakers.set(id, s);
    postMessage({ type: MEDIA_FROM_WORKER.SPEAKER, id });
  }
  return s;
}

/** Media from `id` (relayed AUDIO or MOUTH payload), from either connection. */
function onMedia(type, id, payload) {
  if (type === MsgType.AUDIO) {
    const { captureSample, opus } = decodeAudio(payload);
    speaker(id).onAudio(captureSample, opus.slice());
  } else if (type === MsgType.MOUTH) {
    postMessage({ type: MEDIA_FROM_WORKER.MOUTH, id, payload });
  }
}

function connect() {
  clearTimeout(media.reconnectTimer);
  media.ws?.close();
  media.attached = false;
  if (!media.url || !media.token) return;
  const ws = new WebSocket(media.url);
  ws.binaryType = 'arraybuffer';
  media.ws = ws;
  ws.onopen = () => ws.send(encodeFrame([encodeMessage(MsgType.MEDIA_ATTACH, encodeMediaAttach(media.token))]));
  ws.onmessage = (ev) => {
    let messages;
    try {
      messages = decodeFrame(new Uint8Array(ev.data));
    } catch (err) {
      console.warn(`media connection: ${err.message}`);
      return;
    }
    for (const { type, payload } of messages) {
      if (type === MsgType.MEDIA_READY) {
        // The token just used is spent; a re-attach after a lost media connection uses this one.
        media.token = decodeMediaReady(payload).nextMediaToken;
        media.attached = true;
        postMessage({ type: MEDIA_FROM_WORKER.STATUS, attached: true });
      } else if (type === MsgType.AUDIO || type === MsgType.MOUTH) {
        const { senderId, payload: p } = decodeRelayed(payload);
        onMedia(type, senderId, p);
      } else if (type === MsgType.ERROR) {
        const e = decodeError(payload);
        console.warn(`media connection: ${e.code} ${e.message}`);
      }
    }
  };
  ws.onclose = (ev) => {
    if (media.ws !== ws) return;
    const was = media.attached;
    media.attached = false;
    media.ws = null;
    if (was) postMessage({ type: MEDIA_FROM_WORKER.STATUS, attached: false });
    // A token the server no longer knows waits for the next WELCOME's ('connect'); anything else
    // may be a moment's loss: try again.
    if (ev.code !== ErrorCode.ERR_MEDIA_TOKEN.status) media.reconnectTimer = setTimeout(connect, RECONNECT_MS);
  };
}

/** Sends encoded messages as one frame: on the media connection, else through the main thread. */
function send(messages) {
  if (media.attached && media.ws?.readyState === 1) {
    media.ws.send(encodeFrame(messages));
    sent.frames++;
  } else {
    postMessage({ type: MEDIA_FROM_WORKER.SEND, messages });
    sent.viaMain++;
  }
}

function flush(messages) {
  clearTimeout(mouthTimer);
  mouthTimer = null;
  const all = pendingMouth.length ? [...pendingMouth, ...messages] : messages;
  pendingMouth = [];
  if (all.length) send(all);
}

function senderOnPacket(captureSample, opus) {
  note(trace.sent, captureSample);
  const payload = encodeAudio({ captureSample, opus });
  sent.audioBytes += payload.length + 3;
  flush([encodeMessage(MsgType.AUDIO, payload)]);
}

/** One analysed frame from the voice worklet. */
function onFrame(f) {
  if (!transmitting || !rest) return;
  const now = performance.now();
  const quiet = f.vowel === 'closed' && f.gate < 0.5;
  if (quiet && now - lastMouthSentMs < QUIET_MOUTH_INTERVAL_MS) return;
  lastMouthSentMs = now;
  const payload = encodeMouth({
    captureSample: Math.round(f.captureTime * CAPTURE_CLOCK_HZ),
    values: quantiseMouth(f.mouth, rest),
    vowel: vowelIndex(f.vowel),
    level: quantiseLevel(f.levelDb),
    pitch: quantisePitch(f.f0Hz, prosody),
  });
  sent.mouthBytes += payload.length + 3;
  pendingMouth.push(encodeMessage(MsgType.MOUTH, payload));
  mouthTimer ??= setTimeout(() => flush([]), MOUTH_BUNDLE_WAIT_MS);
}

setInterval(() => {
  const perSpeaker = {};
  for (const [id, s] of speakers) perSpeaker[id] = s.stats;
  postMessage({ type: MEDIA_FROM_WORKER.STATS, sender: sender ? { ...sender.stats } : null, sent: { ...sent }, speakers: perSpeaker, attached: media.attached });
}, 250);

onmessage = async (ev) => {
  const m = ev.data;
  switch (m.type) {
    case MEDIA_TO_WORKER.INIT:
      rest = m.rest;
      break;
    case MEDIA_TO_WORKER.CONNECT:
      media.url = m.url;
      media.token = m.token;
      connect();
      break;
    case MEDIA_TO_WORKER.CAPTURE:
      try {
        sender = new VoiceSender({ onPacket: senderOnPacket });
        sender.setTransmitting(transmitting);
        await sender.start();
        m.pcmPort.onmessage = (e) => sender.push(e.data);
        m.framePort.onmessage = (e) => onFrame(e.data);
        postMessage({ type: MEDIA_FROM_WORKER.CAPTURE_STARTED });
      } catch (err) {
        sender = null;
        postMessage({ type: MEDIA_FROM_WORKER.CAPTURE_STARTED, error: err.message });
      }
      break;
    case MEDIA_TO_WORKER.TRANSMITTING:
      transmitting = m.on;
      sender?.setTransmitting(m.on);
      break;
    case MEDIA_TO_WORKER.PROSODY:
      prosody = Boolean(m.on);
      break;
    case MEDIA_TO_WORKER.SPEAKER_PORT:
      speaker(m.id).setPort(m.port);
      break;
    case MEDIA_TO_WORKER.DROP_SPEAKER:
      speakers.get(m.id)?.close();
      speakers.delete(m.id);
      break;
    case MEDIA_TO_WORKER.MEDIA:
      onMedia(m.msgType, m.id, m.payload);
      break;
    case MEDIA_TO_WORKER.TRACE:
      postMessage({ type: MEDIA_FROM_WORKER.TRACE, trace: { sent: ordered(trace.sent), received: ordered(trace.received), decoded: ordered(trace.decoded) } });
      break;
    case MEDIA_TO_WORKER.STOP:
      clearTimeout(media.reconnectTimer);
      media.url = '';
      media.ws?.close();
      sender?.stop();
      for (const s of speakers.values()) s.close();
      speakers.clear();
      break;
    default:
      break;
  }
};
