/**
 * WAV reader for the lipsync CLI: PCM 16-bit or IEEE float (32/64-bit), any rate, mono or
 * stereo (mixed to mono). Everything else is rejected with a {@link WavError} naming the problem.
 * @module tools/lipsync/wav
 */

/** Error for an unreadable or unsupported WAV file, with a stable code. */
export class WavError extends Error {
  /**
   * @param {string} code stable code, e.g. `ERR_WAV_FORMAT`
   * @param {string} message what is wrong, in words
   */
  constructor(code, message) {
    super(`${code}: ${message}`);
    this.name = 'WavError';
    this.code = code;
  }
}

const FORMAT_PCM = 1;
const FORMAT_FLOAT = 3;
const FORMAT_EXTENSIBLE = 0xfffe;

/**
 * @typedef {object} Wav
 * @property {number} sampleRateHz
 * @property {number} channels channels in the file (1 or 2)
 * @property {'pcm16'|'float32'|'float64'} encoding
 * @property {Float32Array} samples mono samples, full scale +-1
 */

/**
 * Parses a WAV file.
 * @param {Uint8Array} bytes whole file
 * @returns {Wav}
 * @throws {WavError}
 */
export function parseWav(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const tag = (o) => String.fromCharCode(bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]);
  if (bytes.length < 12 || tag(0) !== 'RIFF') {
    throw new WavError('ERR_WAV_NOT_RIFF', bytes.length < 12 ? `file is ${bytes.length} bytes, too short for a WAV header` : `file does not start with "RIFF" (got "${tag(0)}"); only RIFF/WAVE files are read`);
  }
  if (tag(8) !== 'WAVE') throw new WavError('ERR_WAV_NOT_WAVE', `RIFF type is "${tag(8)}", expected "WAVE"`);
  let fmt = null;
  let data = null;
  let off = 12;
  while (off + 8 <= bytes.length) {
    const id = tag(off);
    let size = dv.getUint32(off + 4, true);
    const body = off + 8;
    if (id === 'fmt ') {
      if (size < 16 || body + 16 > bytes.length) throw new WavError('ERR_WAV_TRUNCATED', `fmt chunk is ${size} bytes, needs at least 16`);
      let format = dv.getUint16(body, true);
      if (format === FORMAT_EXTENSIBLE && size >= 40) format = dv.getUint16(body + 24, true);
      fmt = {
        format,
        channels: dv.getUint16(body + 2, true),
        sampleRateHz: dv.getUint32(body + 4, true),
        bits: dv.getUint16(body + 14, true),
      };
    } else if (id === 'data') {
      // Streamed files may carry 0 or 0xFFFFFFFF as size: read to the end of the file.
      if (size === 0 || size === 0xffffffff || body + size > bytes.length) size = bytes.length - body;
      data = { offset: body, size };
      if (fmt) break;
    }
    off = body + size + (size & 1);
  }
  if (!fmt) throw new WavError('ERR_WAV_NO_FMT', 'no "fmt " chunk before the end of the file');
  if (!data) throw new WavError('ERR_WAV_NO_DATA', 'no "data" chunk');
  let encoding;
  if (fmt.format === FORMAT_PCM && fmt.bits === 16) encoding = 'pcm16';
  else if (fmt.format === FORMAT_FLOAT && fmt.bits === 32) encoding = 'float32';
  else if (fmt.format === FORMAT_FLOAT && fmt.bits === 64) encoding = 'float64';
  else if (fmt.format === FORMAT_PCM) throw new WavError('ERR_WAV_BITS', `${fmt.bits}-bit PCM is not supported; use 16-bit PCM or 32-bit float`);
  else if (fmt.format === FORMAT_FLOAT) throw new WavError('ERR_WAV_BITS', `${fmt.bits}-bit float is not supported; use 32- or 64-bit float`);
  else throw new WavError('ERR_WAV_FORMAT', `audio format ${fmt.format} (compressed or unknown) is not supported; use 16-bit PCM or float`);
  if (fmt.channels !== 1 && fmt.channels !== 2) throw new WavError('ERR_WAV_CHANNELS', `${fmt.channels} channels; only mono or stereo are read`);
  if (fmt.sampleRateHz < 1) throw new WavError('ERR_WAV_RATE', `sample rate ${fmt.sampleRateHz} Hz is invalid`);
  const bytesPer = fmt.bits / 8;
  const frameBytes = bytesPer * fmt.channels;
  const n = Math.floor(data.size / frameBytes);
  const samples = new Float32Array(n);
  for (let i = 0; i < n; i++) {
    let s = 0;
    for (let c = 0; c < fmt.channels; c++) {
      const p = data.offset + i * frameBytes + c * bytesPer;
      s += encoding === 'pcm16' ? dv.getInt16(p, true) / 32768 : encoding === 'float32' ? dv.getFloat32(p, true) : dv.getFloat64(p, true);
    }
    samples[i] = s / fmt.channels;
  }
  return { sampleRateHz: fmt.sampleRateHz, channels: fmt.channels, encoding, samples };
}

/**
 * Writes a mono WAV (for tests and the evaluation).
 * @param {Float32Array|number[]} samples full scale +-1
 * @param {number} sampleRateHz
 * @param {object} [options]
 * @param {'pcm16'|'float32'} [options.encoding='pcm16']
 * @param {number} [options.channels=1] 1 or 2 (stereo duplicates the signal)
 * @returns {Uint8Array}
 */
export function encodeWav(samples, sampleRateHz, { encoding = 'pcm16', channels = 1 } = {}) {
  const bytesPer = encoding === 'pcm16' ? 2 : 4;
  const dataSize = samples.length * bytesPer * channels;
  const out = new Uint8Array(44 + dataSize);
  const dv = new DataView(out.buffer);
  const put = (o, s) => { for (let i = 0; i < 4; i++) out[o + i] = s.charCodeAt(i); };
  put(0, 'RIFF'); dv.setUint32(4, 36 + dataSize, true); put(8, 'WAVE');
  put(12, 'fmt '); dv.setUint32(16, 16, true);
  dv.setUint16(20, encoding === 'pcm16' ? FORMAT_PCM : FORMAT_FLOAT, true);
  dv.setUint16(22, channels, true); dv.setUint32(24, sampleRateHz, true);
  dv.setUint32(28, sampleRateHz * bytesPer * channels, true); dv.setUint16(32, bytesPer * channels, true);
  dv.setUint16(34, bytesPer * 8, true);
  put(36, 'data'); dv.setUint32(40, dataSize, true);
  let p = 44;
  for (const v of samples) {
    for (let c = 0; c < channels; c++) {
      if (encoding === 'pcm16') { dv.setInt16(p, Math.max(-32768, Math.min(32767, Math.round(v * 32767))), true); p += 2; }
      else { dv.setFloat32(p, v, true); p += 4; }
    }
  }
  return out;
}
