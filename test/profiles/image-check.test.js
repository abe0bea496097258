import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { checkImage, sniffImageType } from '../../signaling-server/profiles/image-check.js';
import { DEFAULT_PROFILE_LIMITS, ProfileError } from '../../web/fit/profile-format.js';
import { makePng, makeJpeg, ROOT } from './fixtures.js';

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
