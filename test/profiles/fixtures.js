/**
 * Test data for the profile tests: the standard model, a valid fitted face, and small valid or
 * deliberately broken images built byte by byte (no image library).
 * @module test/profiles/fixtures
 */
import { readFileSync } from 'node:fs';
import { deflateSync, deflateRawSync, constants as zlibConstants } from 'node:zlib';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { standard2d, fitSimilarityMatrix, applySimilarity, buildProfileFace } from '../../web/fit/profile-face.js';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const model = JSON.parse(readFileSync(path.join(ROOT, 'static/models/face-model.json'), 'utf8'));

/** CRC-32 of PNG chunks (independent of the server's implementation). */
function crc32(buf) {
  let c = ~0;
  for (const byte of buf) {
    c ^= byte;
    for (let k = 0; k < 8; k++) c = c & 1 ? (c >>> 1) ^ 0xedb88320 : c >>> 1;
  }
  return ~c >>> 0;
}

function chunk(type, data) {
  const out = Buffer.alloc(12 + data.length);
  out.writeUInt32BE(data.length, 0);
  out.write(type, 4, 'ascii');
  data.copy(out, 8);
  out.writeUInt32BE(crc32(out.subarray(4, 8 + data.length)), 8 + data.length);
  return out;
}

/** A valid RGB PNG (a grey gradient) of the given size. */
export function makePng(width, height) {
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0);
  ihdr.writeUInt32BE(height, 4);
  ihdr[8] = 8; ihdr[9] = 2; ihdr[10] = 0; ihdr[11] = 0; ihdr[12] = 0;
  const raw = Buffer.alloc(height * (1 + width * 3));
  for (let y = 0; y < height; y++) for (let x = 0; x < width * 3; x++) raw[y * (1 + width * 3) + 1 + x] = (x + y) & 0xff;
  return Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), chunk('IHDR', ihdr), chunk('IDAT', deflateSync(raw)), chunk('IEND', Buffer.alloc(0))]);
}

/**
 * A PNG decompression bomb: a valid IHDR of `width` x `height` (RGB, 8 bits) whose one IDAT holds
 * a well-formed zlib stream of `inflatedBytes` zero bytes (filter 0 rows, correct Adler-32), made
 * by repeating one flushed deflate block of 1 MiB of zeros: about 1 KiB per MiB inflated, built in
 * milliseconds without ever holding the inflated bytes.
 * @param {number} width
 * @param {number} height
 * @param {number} inflatedBytes a multiple of 1 MiB
 */
export function makePngBomb(width, height, inflatedBytes) {
  const MIB = 1 << 20;
  if (inflatedBytes % MIB !== 0) throw new RangeError('inflatedBytes must be a multiple of 1 MiB');
  // A full flush ends the block on a byte boundary and forgets the window: the next copy of the
  // same bytes is again a valid block.
  const block = deflateRawSync(Buffer.alloc(MIB), { level: 9, finishFlush: zlibConstants.Z_FULL_FLUSH });
  const copies = inflatedBytes / MIB;
  const adler = Buffer.alloc(4);
  adler.writeUInt32BE((((inflatedBytes % 65521) << 16) | 1) >>> 0); // Adler-32 of n zeros: a = 1, b = n
  const stream = Buffer.concat([Buffer.from([0x78, 0xda]), ...Array(copies).fill(block), Buffer.from([0x03, 0x00]), adler]);
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0);
  ihdr.writeUInt32BE(height, 4);
  ihdr[8] = 8; ihdr[9] = 2;
  return Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), chunk('IHDR', ihdr), chunk('IDAT', stream), chunk('IEND', Buffer.alloc(0))]);
}

/** A structurally valid baseline JPEG header + scan (not decodable pixels: the server does not decode). */
export function makeJpeg(width, height, { eoi = true } = {}) {
  const seg = (marker, data) => Buffer.concat([Buffer.from([0xff, marker, (data.length + 2) >> 8, (data.length + 2) & 0xff]), data]);
  const sof = Buffer.from([8, height >> 8, height & 0xff, width >> 8, width & 0xff, 1, 1, 0x11, 0]);
  const parts = [Buffer.from([0xff, 0xd8]), seg(0xe0, Buffer.from('JFIF\0\x01\x01\0\0\x01\0\x01\0\0', 'binary')),
    seg(0xdb, Buffer.alloc(65)), seg(0xc0, sof), seg(0xda, Buffer.from([1, 1, 0, 0, 63, 0])), Buffer.from([0x12, 0x34, 0x56])];
  if (eoi) parts.push(Buffer.from([0xff, 0xd9]));
  return Buffer.concat(parts);
}

/**
 * A valid face for a texture of the given size: the standard mesh, scaled/rotated into the image
 * and perturbed a little (so it is a fit, not the standard).
 */
export function makeFace({ width = 256, height = 256, scale = 1.2, rotation = 0.05, jitter = 0.5 } = {}) {
  const std = standard2d(model);
  const T = { a: scale * Math.cos(rotation), b: scale * Math.sin(rotation), tx: width / 2, ty: height / 2 };
  let seed = 7;
  const rnd = () => ((seed = (seed * 16807) % 2147483647) / 2147483647 - 0.5) * 2 * jitter;
  const points = applySimilarity(T, std).map(([x, y]) => [x + rnd(), y + rnd()]);
  return buildProfileFace({ model, points, texture: { width, height }, fit: { method: 'test' } });
}

export { fitSimilarityMatrix };
