import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseWav, encodeWav, WavError } from '../../tools/lipsync/wav.js';

function header({ format = 1, channels = 1, rate = 16000, bits = 16, dataBytes = 8, riff = 'RIFF', wave = 'WAVE', fmtSize = 16 } = {}) {
  const b = new Uint8Array(12 + 8 + fmtSize + 8 + dataBytes);
  const dv = new DataView(b.buffer);
  const put = (o, s) => { for (let i = 0; i < 4; i++) b[o + i] = s.charCodeAt(i); };
  put(0, riff); dv.setUint32(4, b.length - 8, true); put(8, wave);
  put(12, 'fmt '); dv.setUint32(16, fmtSize, true);
  dv.setUint16(20, format, true); dv.setUint16(22, channels, true); dv.setUint32(24, rate, true);
  dv.setUint16(34, bits, true);
  put(20 + fmtSize, 'data'); dv.setUint32(24 + fmtSize, dataBytes, true);
  return b;
}

test('PCM16 mono round trip', () => {
  const w = parseWav(encodeWav([0, 0.5, -0.5, 1], 22050));
  assert.equal(w.sampleRateHz, 22050);
  assert.equal(w.encoding, 'pcm16');
  // Quantisation to 16 bits: within one step (1/32768) of the input.
  [0, 0.5, -0.5, 1].forEach((v, i) => assert.ok(Math.abs(w.samples[i] - v) <= 1 / 32768, `sample ${i}: ${w.samples[i]}`));
});

test('float32 stereo is mixed to mono', () => {
  const w = parseWav(encodeWav([0.25, -0.75], 48000, { encoding: 'float32', channels: 2 }));
  assert.equal(w.channels, 2);
  assert.equal(w.encoding, 'float32');
  assert.deepEqual(Array.from(w.samples), [0.25, -0.75]);
});

test('WAVE_FORMAT_EXTENSIBLE with a PCM subformat is read', () => {
  const b = header({ format: 0xfffe, fmtSize: 40, dataBytes: 4 });
  new DataView(b.buffer).setUint16(20 + 24, 1, true);
  new DataView(b.buffer).setInt16(20 + 40 + 8, 16384, true);
  assert.deepEqual(Array.from(parseWav(b).samples), [0.5, 0]);
});

test('unknown data size (streamed WAV) reads to the end of the file', () => {
  const b = encodeWav([0.5, 0.5, 0.5], 16000);
  new DataView(b.buffer).setUint32(40, 0xffffffff, true);
  assert.equal(parseWav(b).samples.length, 3);
});

const bad = [
  ['too short', new Uint8Array(5), 'ERR_WAV_NOT_RIFF', /5 bytes/],
  ['not RIFF', header({ riff: 'RIFX' }), 'ERR_WAV_NOT_RIFF', /"RIFX"/],
  ['not WAVE', header({ wave: 'AVI ' }), 'ERR_WAV_NOT_WAVE', /"AVI "/],
  ['8-bit PCM', header({ bits: 8 }), 'ERR_WAV_BITS', /8-bit PCM/],
  ['24-bit PCM', header({ bits: 24 }), 'ERR_WAV_BITS', /24-bit PCM/],
  ['16-bit float', header({ format: 3, bits: 16 }), 'ERR_WAV_BITS', /16-bit float/],
  ['mu-law', header({ format: 7, bits: 8 }), 'ERR_WAV_FORMAT', /audio format 7/],
  ['MP3', header({ format: 0x55 }), 'ERR_WAV_FORMAT', /audio format 85/],
  ['3 channels', header({ channels: 3, dataBytes: 12 }), 'ERR_WAV_CHANNELS', /3 channels/],
  ['rate 0', header({ rate: 0 }), 'ERR_WAV_RATE', /0 Hz/],
];
for (const [name, bytes, code, re] of bad) {
  test(`rejects ${name} with ${code}`, () => {
    assert.throws(() => parseWav(bytes), (e) => e instanceof WavError && e.code === code && re.test(e.message));
  });
}

test('no data chunk / no fmt chunk', () => {
  const b = header();
  assert.throws(() => parseWav(b.slice(0, 36)), (e) => e.code === 'ERR_WAV_NO_DATA');
  const c = new Uint8Array(20);
  c.set([82, 73, 70, 70, 12, 0, 0, 0, 87, 65, 86, 69, 106, 117, 110, 107, 0, 0, 0, 0]);
  assert.throws(() => parseWav(c), (e) => e.code === 'ERR_WAV_NO_FMT');
});
