import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { checkImage, sniffImageType, pngInflatedBytes } from '../../signaling-server/profiles/image-check.js';
import { DEFAULT_PROFILE_LIMITS, ProfileError } from '../../protocol/profile-format.js';
import { makePng, makeJpeg, makePngBomb, ROOT } from './fixtures.js';

const code = (c, re) => (e) => e instanceof ProfileError && e.code === c && (!re || re.test(e.message));

test('valid PNG and JPEG: type sniffed, dimensions read from the header', () => {
  assert.deepEqual(checkImage(makePng(200, 120)), { type: 'image/png', width: 200, height: 120 });
  assert.deepEqual(checkImage(makeJpeg(640, 480)), { type: 'image/jpeg', width: 640, height: 480 });
  const astronaut = readFileSync(path.join(ROOT, 'e2e/fixtures/astronaut.png'));
  assert.deepEqual(checkImage(astronaut, { ...DEFAULT_PROFILE_LIMITS, maxTextureBytes: 1e6 }), { type: 'image/png', width: 512, height: 512 });
});

test('not an image: ERR_IMAGE_TYPE', () => {
  assert.equal(sniffImageType(Buffer.from('GIF89a....')), null);
  assert.throws(() => checkImage(Buffer.from('<html>hello</html>')), code('ERR_IMAGE_TYPE', /first bytes 3c68746d6c3e6865/));
});

test('too many bytes: ERR_IMAGE_TOO_LARGE before anything else', () => {
  const big = Buffer.alloc(DEFAULT_PROFILE_LIMITS.maxTextureBytes + 1);
  assert.throws(() => checkImage(big), code('ERR_IMAGE_TOO_LARGE', /1048577 bytes, limit 1048576/));
});

test('dimensions outside 64..2048: ERR_IMAGE_DIMENSIONS', () => {
  assert.throws(() => checkImage(makePng(32, 200)), code('ERR_IMAGE_DIMENSIONS', /32x200, each side must be 64..2048 px/));
  assert.throws(() => checkImage(makeJpeg(4000, 300)), code('ERR_IMAGE_DIMENSIONS', /4000x300/));
});

test('corrupt images: ERR_IMAGE_CORRUPT with the reason', () => {
  const png = makePng(100, 100);
  assert.throws(() => checkImage(png.subarray(0, png.length - 20)), code('ERR_IMAGE_CORRUPT'));
  const flipped = Buffer.from(png); flipped[40] ^= 0xff; // inside IDAT: CRC no longer matches
  assert.throws(() => checkImage(flipped), code('ERR_IMAGE_CORRUPT', /bad CRC/));
  // header says 100x100 but the data is for 100x50: CRCs fixed up, the size check catches it
  const lying = makePng(100, 50); lying.writeUInt32BE(100, 20);
  const { crc32 } = pngCrc();
  lying.writeUInt32BE(crc32(lying.subarray(12, 29)), 29);
  assert.throws(() => checkImage(lying), code('ERR_IMAGE_CORRUPT', /inflates to 15050 bytes, header implies 30100/));
  assert.throws(() => checkImage(makeJpeg(100, 100, { eoi: false })), code('ERR_IMAGE_CORRUPT', /no end-of-image/));
  assert.throws(() => checkImage(Buffer.from([0xff, 0xd8, 0xff, 0xd9])), code('ERR_IMAGE_CORRUPT', /ends before its scan/));
});

function pngCrc() {
  return {
    crc32(buf) {
      let c = ~0;
      for (const byte of buf) { c ^= byte; for (let k = 0; k < 8; k++) c = c & 1 ? (c >>> 1) ^ 0xedb88320 : c >>> 1; }
      return ~c >>> 0;
    },
  };
}

// Issue 16 item 2: a 1 MB PNG inflating to 1 GB took 4 s and 2 GB of memory (inflateSync, no cap).
test('a PNG decompression bomb is refused after inflating no more than its header implies', (t) => {
  const bomb = makePngBomb(256, 256, 1000 << 20); // 1,037,065 bytes inflating to 1000 MiB
  assert.ok(bomb.length <= DEFAULT_PROFILE_LIMITS.maxTextureBytes, `${bomb.length} bytes: within the upload limit`);
  const rssBefore = process.resourceUsage().maxRSS;
  const t0 = performance.now();
  assert.throws(() => checkImage(bomb), code('ERR_IMAGE_CORRUPT', /inflates to more than the 196864 bytes its header implies/));
  const ms = performance.now() - t0;
  const grewMiB = (process.resourceUsage().maxRSS - rssBefore) / 1024;
  t.diagnostic(`refused in ${ms.toFixed(1)} ms; peak memory grew by ${grewMiB.toFixed(0)} MiB`);
  // the cap is 196,865 bytes; before the fix it inflated all 1000 MiB (~4 s, ~2 GB here)
  assert.ok(grewMiB < 100, `peak memory grew by ${grewMiB.toFixed(0)} MiB`);
  assert.ok(ms < 1000, `${ms.toFixed(0)} ms`);
});

test('a PNG or JPEG claiming huge dimensions is refused from its header, before any inflating', () => {
  // 65535 x 65535 would be 12 GB of pixels: refused at IHDR, before the (bomb) data is touched
  assert.throws(() => checkImage(makePngBomb(65535, 65535, 64 << 20)), code('ERR_IMAGE_DIMENSIONS', /65535x65535/));
  assert.throws(() => checkImage(makeJpeg(65535, 65535)), code('ERR_IMAGE_DIMENSIONS', /65535x65535/));
  // a second frame header could carry other dimensions than the one checked
  const twoFrames = makeJpeg(256, 256);
  const sof = twoFrames.indexOf(Buffer.from([0xff, 0xc0]));
  const seg = twoFrames.subarray(sof, sof + 2 + twoFrames.readUInt16BE(sof + 2));
  const forged = Buffer.concat([twoFrames.subarray(0, sof), seg, Buffer.from(seg).fill(0xff, 5, 9), twoFrames.subarray(sof + seg.length)]);
  assert.throws(() => checkImage(forged), code('ERR_IMAGE_CORRUPT', /more than one frame header/));
});

test('pngInflatedBytes: rows plus filter bytes, per Adam7 pass when interlaced; checked on libpng\'s own interlaced image', () => {
  assert.equal(pngInflatedBytes({ width: 8, height: 8, bitsPerPixel: 24, interlace: 0 }), 8 * (1 + 24));
  // 8x8 interlaced: 15 rows over the 7 passes (1+1+1+2+2+4+4), 64 pixels of 3 bytes
  assert.equal(pngInflatedBytes({ width: 8, height: 8, bitsPerPixel: 24, interlace: 1 }), 15 + 64 * 3);
  // 3x3: passes 2 and 3 are empty; rows 1+1+1+2+1, 9 pixels
  assert.equal(pngInflatedBytes({ width: 3, height: 3, bitsPerPixel: 24, interlace: 1 }), 6 + 9 * 3);
  assert.equal(pngInflatedBytes({ width: 1, height: 1, bitsPerPixel: 1, interlace: 1 }), 2);
  const file = readFileSync(path.join(ROOT, 'test/profiles/fixtures/pngtest-interlaced.png'));
  assert.deepEqual(checkImage(file), { type: 'image/png', width: 91, height: 69 });
});
