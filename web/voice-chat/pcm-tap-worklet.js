/**
 * AudioWorkletProcessor that hands the microphone's samples to the main thread in 20 ms chunks,
 * each stamped with the context frame of its first sample: the same audio clock that stamps the
 * mouth frames, so audio and mouth share one capture timeline.
 */
const CHUNK_SECONDS = 0.02;

class PcmTapProcessor extends AudioWorkletProcessor {
  constructor() {
    super();
    this.chunk = Math.round(sampleRate * CHUNK_SECONDS);
    this.buffer = new Float32Array(this.chunk);
    this.fill = 0;
    this.startFrame = -1;
  }

  process(inputs) {
    const input = inputs[0]?.[0];
    if (!input) return true;
    for (let i = 0; i < input.length; i++) {
      if (this.fill === 0) this.startFrame = currentFrame + i;
      this.buffer[this.fill++] = input[i];
      if (this.fill === this.chunk) {
        this.port.postMessage({ startFrame: this.startFrame, samples: this.buffer }, [this.buffer.buffer]);
        this.buffer = new Float32Array(this.chunk);
        this.fill = 0;
      }
    }
    return true;
  }
}

registerProcessor('pcm-tap', PcmTapProcessor);
