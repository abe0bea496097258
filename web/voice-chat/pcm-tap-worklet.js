/**
 * AudioWorkletProcessor that hands the microphone's samples on in 20 ms chunks, each stamped with
 * the context frame of its first sample: the same audio clock that stamps the mouth frames, so
 * audio and mouth share one capture timeline. The chunks go to the MessagePort posted to it as
 * `{port}` (the media worker's), straight from the audio thread; until then to its own port.
 */
import { PCM_TAP_PROCESSOR } from '../../protocol/thread-messages.js';
const CHUNK_SECONDS = 0.02;

class PcmTapProcessor extends AudioWorkletProcessor {
  constructor() {
    super();
    this.chunk = Math.round(sampleRate * CHUNK_SECONDS);
    this.buffer = new Float32Array(this.chunk);
    this.fill = 0;
    this.startFrame = -1;
    this.out = this.port;
    this.port.onmessage = (ev) => { if (ev.data?.port) this.out = ev.data.port; };
  }

  process(inputs) {
    const input = inputs[0]?.[0];
    if (!input) return true;
    for (let i = 0; i < input.length; i++) {
      if (this.fill === 0) this.startFrame = currentFrame + i;
      this.buffer[this.fill++] = input[i];
      if (this.fill === this.chunk) {
        this.out.postMessage({ startFrame: this.startFrame, samples: this.buffer, sampleRate }, [this.buffer.buffer]);
        this.buffer = new Float32Array(this.chunk);
        this.fill = 0;
      }
    }
    return true;
  }
}

registerProcessor(PCM_TAP_PROCESSOR, PcmTapProcessor);
