// The GLB container (protocol/glb.js): round trip, padding, appended images, refusals with codes,
// and a packed file the Khronos validator (npm gltf-validator) accepts.
import test from 'node:test';
import assert from 'node:assert/strict';
import validator from 'gltf-validator';
import { parseGlb, buildGlb, appendImage, imageBytes, GLB_MAGIC } from '../../protocol/glb.js';

// a 1x1 PNG (red), written by hand: signature, IHDR, IDAT (zlib of 00 ff 00 00), IEND
const PNG = Uint8Array.from(Buffer.from('89504e470d0a1a0a0000000d49484452000000010000000108020000009077' +
  '53de0000000c4944415408d763f8cfc0000003010100c9fe92ef0000000049454e44ae426082', 'hex'));

test('build then parse: the same JSON and binary, chunks padded to 4 bytes', () => {
  const json = { asset: { version: '2.0' }, buffers: [{ byteLength: 0 }] };
  const bin = Uint8Array.from([1, 2, 3, 4, 5]);
  const glb = buildGlb(json, bin);
  assert.equal(glb.byteLength % 4, 0);
  const view = new DataView(glb.buffer);
  assert.equal(view.getUint32(0, true), GLB_MAGIC);
  assert.equal(view.getUint32(8, true), glb.byteLength);
  assert.equal(view.getUint32(12, true) % 4, 0, 'JSON chunk length is a multiple of 4');
  const back = parseGlb(glb);
  assert.deepEqual(back.json, { asset: { version: '2.0' }, buffers: [{ byteLength: 5 }] });
  assert.deepEqual([...back.bin.subarray(0, 5)], [1, 2, 3, 4, 5]);
  assert.equal(back.bin.byteLength, 8, 'BIN chunk padded with zeros');
});

test('an appended image lands 4-byte aligned in its own buffer view and reads back', () => {
  const json = { asset: { version: '2.0' }, buffers: [{ byteLength: 3 }], bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: 3 }] };
  const { image, bin } = appendImage(json, Uint8Array.from([9, 9, 9]), PNG, 'image/png', 'thumbnail');
  assert.equal(image, 0);
  assert.deepEqual(json.bufferViews[1], { buffer: 0, byteOffset: 4, byteLength: PNG.byteLength });
  assert.deepEqual(json.images[0], { name: 'thumbnail', mimeType: 'image/png', bufferView: 1 });
  const back = parseGlb(buildGlb(json, bin));
  assert.deepEqual([...imageBytes(back.json, back.bin, 0).bytes], [...PNG]);
});

test('refusals: short, wrong magic, wrong version, wrong length, bad JSON', () => {
  const good = buildGlb({ asset: { version: '2.0' } });
  assert.throws(() => parseGlb(new Uint8Array(10)), { code: 'ERR_GLB_LENGTH' });
  const magic = good.slice(); magic[0] = 0x47 + 1;
  assert.throws(() => parseGlb(magic), { code: 'ERR_GLB_MAGIC' });
  const version = good.slice(); new DataView(version.buffer).setUint32(4, 1, true);
  assert.throws(() => parseGlb(version), { code: 'ERR_GLB_VERSION', message: 'GLB version must be 2, got 1' });
  assert.throws(() => parseGlb(good.subarray(0, good.byteLength - 4)), { code: 'ERR_GLB_LENGTH' });
  const json = good.slice(); json[20] = 0x7d; // '}' where '{' was
  assert.throws(() => parseGlb(json), { code: 'ERR_GLB_JSON' });
});

test('the Khronos validator accepts a packed file with an image in the binary chunk', async () => {
  const json = { asset: { version: '2.0', generator: 'glb.test.js' }, buffers: [{ byteLength: 0 }] };
  const { bin } = appendImage(json, new Uint8Array(0), PNG, 'image/png');
  json.textures = [{ source: 0 }];
  json.materials = [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }];
  const report = await validator.validateBytes(buildGlb(json, bin));
  assert.equal(report.issues.numErrors, 0, JSON.stringify(report.issues.messages));
  assert.equal(report.info.resources.find((r) => r.pointer === '/images/0').image.width, 1);
});
