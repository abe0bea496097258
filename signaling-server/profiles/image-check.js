/**
 * Checks an uploaded texture without decoding it into pixels: the type is sniffed from the magic
 * bytes (the client's word is not trusted), the dimensions are read from the header, and the
 * structure is verified (PNG: every chunk's CRC, IHDR first, IEND last, the IDAT stream inflates to
 * exactly the bytes the header implies; JPEG: SOI, one frame header, markers well formed up to the
 * scan, EOI at the end; WebP: RIFF length matches, VP8/VP8L/VP8X header). A browser that decodes
 * what passes here sees the same dimensions.
 *
 * Nothing is decoded or inflated before the dimensions in the header are within the limits, and a
 * PNG's image data is inflated with an output cap of exactly the size its header implies: a
 * decompression bomb (1 MB inflating to 1 GB) is refused after inflating at most that many bytes
 * (issue 16 item 2; it took 4 s and 2 GB before).
 * @module signaling-server/profiles/image-check
 */
import { inflateSync, crc32 as zlibCrc32 } from 'node:zlib';
import { ProfileError, DEFAULT_PROFILE_LIMITS } from '../../protocol/profile-format.js';

const corrupt = (detail) => new ProfileError('ERR_IMAGE_CORRUPT', detail);

/** CRC-32 (zlib.crc32 exists from Node 20.15/22.2; a table fallback for older 20.x). */
const crc32 = zlibCrc32 ?? (() => {
  const table = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    table[n] = c >>> 0;
  }
  return (buf) => {
    let c = 0xffffffff;
    for (let i = 0; i < buf.length; i++) c = table[(c ^ buf[i]) & 0xff] ^ (c >>> 8);
    return (c ^ 0xffffffff) >>> 0;
  };
})();

/**
 * Sniffs the image type from its first bytes.
 * @param {Uint8Array} b
 * @returns {'image/png'|'image/jpeg'|'image/webp'|null}
 */
export function sniffImageType(b) {
  if (b.length >= 8 && b[0] === 0x89 && b[1] === 0x50 && b[2] === 0x4e && b[3] === 0x47 && b[4] === 0x0d && b[5] === 0x0a && b[6] === 0x1a && b[7] === 0x0a) return 'image/png';
  if (b.length >= 3 && b[0] === 0xff && b[1] === 0xd8 && b[2] === 0xff) return 'image/jpeg';
  if (b.length >= 12 && String.fromCharCode(...b.subarray(0, 4)) === 'RIFF' && String.fromCharCode(...b.subarray(8, 12)) === 'WEBP') return 'image/webp';
  return null;
}

const PNG_CHANNELS = { 0: 1, 2: 3, 3: 1, 4: 2, 6: 4 };
/** Adam7 passes: [x start, y start, x step, y step]. */
const ADAM7 = [[0, 0, 8, 8], [4, 0, 8, 8], [0, 4, 4, 8], [2, 0, 4, 4], [0, 2, 2, 4], [1, 0, 2, 2], [0, 1, 1, 2]];

/**
 * Bytes a PNG's image data inflates to: a filter byte per row plus the packed pixels, per Adam7
 * pass when interlaced (PNG spec §8.2; an empty pass has no rows).
 */
export function pngInflatedBytes({ width, height, bitsPerPixel, interlace }) {
  const rows = (w, h) => (w === 0 || h === 0 ? 0 : h * (1 + Math.ceil((w * bitsPerPixel) / 8)));
  if (!interlace) return rows(width, height);
  let total = 0;
  for (const [x0, y0, dx, dy] of ADAM7) total += rows(Math.ceil(Math.max(0, width - x0) / dx), Math.ceil(Math.max(0, height - y0) / dy));
  return total;
}

/** Refuses a side outside the limits, before any further work on the image. */
function checkSides(width, height, { minTextureSide: lo, maxTextureSide: hi }) {
  if (width < lo || height < lo || width > hi || height > hi) {
    throw new ProfileError('ERR_IMAGE_DIMENSIONS', `${width}x${height}, each side must be ${lo}..${hi} px`);
  }
}

function checkPng(buf, limits) {
  const dv = new DataView(buf.buffer, buf.byteOffset, buf.byteLength);
  let off = 8;
  let width = 0;
  let height = 0;
  let bitDepth = 0;
  let colour = 0;
  let interlace = 0;
  const idat = [];
  let first = true;
  let ended = false;
  while (off < buf.length) {
    if (off + 12 > buf.length) throw corrupt(`PNG chunk header truncated at byte ${off}`);
    const len = dv.getUint32(off);
    const type = String.fromCharCode(...buf.subarray(off + 4, off + 8));
    if (off + 12 + len > buf.length) throw corrupt(`PNG chunk ${type} at byte ${off} runs past the end`);
    const data = buf.subarray(off + 8, off + 8 + len);
    const crc = dv.getUint32(off + 8 + len);
    if (crc32(buf.subarray(off + 4, off + 8 + len)) !== crc) throw corrupt(`PNG chunk ${type} at byte ${off} has a bad CRC`);
    if (first && type !== 'IHDR') throw corrupt('PNG must start with IHDR');
    if (type === 'IHDR') {
      if (len !== 13) throw corrupt('PNG IHDR must be 13 bytes');
      width = dv.getUint32(off + 8);
      height = dv.getUint32(off + 12);
      bitDepth = data[8];
      colour = data[9];
      interlace = data[12];
      if (!(colour in PNG_CHANNELS) || ![1, 2, 4, 8, 16].includes(bitDepth)) throw corrupt(`PNG colour type ${colour} / bit depth ${bitDepth} invalid`);
      if (interlace > 1) throw corrupt(`PNG interlace method ${interlace} invalid`);
    } else if (type === 'IDAT') idat.push(data);
    else if (type === 'IEND') { ended = true; off += 12 + len; break; }
    first = false;
    off += 12 + len;
  }
  if (!ended) throw corrupt('PNG has no IEND chunk (truncated)');
  if (!idat.length) throw corrupt('PNG has no image data (IDAT)');
  // The structure is sound (every CRC, IHDR to IEND); now the sides, so that what may be inflated
  // is at most 2048 rows of 2048 16-bit RGBA pixels (32 MiB); inflating stops one byte past it.
  checkSides(width, height, limits);
  const expect = pngInflatedBytes({ width, height, bitsPerPixel: PNG_CHANNELS[colour] * bitDepth, interlace });
  let raw;
  try {
    raw = inflateSync(Buffer.concat(idat), { maxOutputLength: expect + 1 });
  } catch (e) {
    if (e.code === 'ERR_BUFFER_TOO_LARGE') throw corrupt(`PNG image data inflates to more than the ${expect} bytes its header implies (stopped there)`);
    throw corrupt(`PNG image data does not inflate (${e.code ?? e.message})`);
  }
  if (raw.length !== expect) throw corrupt(`PNG image data inflates to ${raw.length} bytes, header implies ${expect}`);
  return { width, height };
}

const SOF = new Set([0xc0, 0xc1, 0xc2, 0xc3, 0xc5, 0xc6, 0xc7, 0xc9, 0xca, 0xcb, 0xcd, 0xce, 0xcf]);

function checkJpeg(buf, limits) {
  let off = 2;
  let dims = null;
  while (off < buf.length) {
    if (buf[off] !== 0xff) throw corrupt(`JPEG marker expected at byte ${off}`);
    while (buf[off] === 0xff) off++;
    const marker = buf[off++];
    if (marker === 0xd8 || marker === 0x01 || (marker >= 0xd0 && marker <= 0xd7)) continue;
    if (marker === 0xd9) throw corrupt('JPEG ends before its scan');
    if (off + 2 > buf.length) throw corrupt('JPEG segment length truncated');
    const len = (buf[off] << 8) | buf[off + 1];
    if (len < 2 || off + len > buf.length) throw corrupt(`JPEG segment 0x${marker.toString(16)} runs past the end`);
    if (SOF.has(marker)) {
      if (len < 8) throw corrupt('JPEG frame header too short');
      // one frame: the dimensions checked are the ones a decoder allocates for
      if (dims) throw corrupt('JPEG has more than one frame header');
      dims = { height: (buf[off + 3] << 8) | buf[off + 4], width: (buf[off + 5] << 8) | buf[off + 6] };
      if (dims.width === 0 || dims.height === 0) throw corrupt('JPEG frame has a zero dimension');
      checkSides(dims.width, dims.height, limits);
    }
    if (marker === 0xda) {
      if (!dims) throw corrupt('JPEG scan before its frame header');
      // the entropy-coded data runs to EOI; a complete file ends with it (padding zeros tolerated)
      let end = buf.length;
      while (end > off && buf[end - 1] === 0) end--;
      if (end < off + len + 2 || buf[end - 2] !== 0xff || buf[end - 1] !== 0xd9) throw corrupt('JPEG has no end-of-image marker (truncated)');
      return dims;
    }
    off += len;
  }
  throw corrupt('JPEG has no image scan');
}

function checkWebp(buf, limits) {
  const dv = new DataView(buf.buffer, buf.byteOffset, buf.byteLength);
  const riff = dv.getUint32(4, true);
  if (riff + 8 !== buf.length && riff + 9 !== buf.length) throw corrupt(`WebP RIFF size ${riff + 8} differs from the ${buf.length} bytes sent`);
  if (buf.length < 30) throw corrupt('WebP too short');
  const chunk = String.fromCharCode(...buf.subarray(12, 16));
  let width;
  let height;
  if (chunk === 'VP8 ') {
    if (buf[23] !== 0x9d || buf[24] !== 0x01 || buf[25] !== 0x2a) throw corrupt('WebP VP8 start code missing');
    width = dv.getUint16(26, true) & 0x3fff;
    height = dv.getUint16(28, true) & 0x3fff;
  } else if (chunk === 'VP8L') {
    if (buf[20] !== 0x2f) throw corrupt('WebP VP8L signature missing');
    const bits = dv.getUint32(21, true);
    width = (bits & 0x3fff) + 1;
    height = ((bits >>> 14) & 0x3fff) + 1;
  } else if (chunk === 'VP8X') {
    width = 1 + (buf[24] | (buf[25] << 8) | (buf[26] << 16));
    height = 1 + (buf[27] | (buf[28] << 8) | (buf[29] << 16));
  } else throw corrupt(`WebP chunk ${JSON.stringify(chunk)} unknown`);
  checkSides(width, height, limits);
  return { width, height };
}

/**
 * Validates a texture upload.
 * @param {Uint8Array} bytes the decoded image file
 * @param {typeof DEFAULT_PROFILE_LIMITS} [limits]
 * @returns {{type: string, width: number, height: number}}
 * @throws {ProfileError} ERR_IMAGE_TOO_LARGE, ERR_IMAGE_TYPE, ERR_IMAGE_CORRUPT, ERR_IMAGE_DIMENSIONS
 */
export function checkImage(bytes, limits = DEFAULT_PROFILE_LIMITS) {
  if (bytes.length > limits.maxTextureBytes) {
    throw new ProfileError('ERR_IMAGE_TOO_LARGE', `${bytes.length} bytes, limit ${limits.maxTextureBytes}`);
  }
  const type = sniffImageType(bytes);
  if (!type) throw new ProfileError('ERR_IMAGE_TYPE', `first bytes ${Buffer.from(bytes.subarray(0, 8)).toString('hex')}`);
  const info = type === 'image/png' ? checkPng(bytes, limits) : type === 'image/jpeg' ? checkJpeg(bytes, limits) : checkWebp(bytes, limits);
  return { type, width: info.width, height: info.height };
}
