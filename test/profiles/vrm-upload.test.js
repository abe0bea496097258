// A VRM avatar stored with a profile (issue 21, import): signaling-server/profiles/vrm-check.js
// on well-formed and malformed files (truncated, wrong magic, 200 MB, 10 million vertices, a
// 20000 x 20000 texture, outside references, no VRM data), and PUT/GET/DELETE
// /api/profiles/<id>/vrm with the owner-token rules; a refused file stores nothing.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import { createServer } from '../../signaling-server/server.js';
import { checkVrm } from '../../signaling-server/profiles/vrm-check.js';
import { buildGlb } from '../../protocol/glb.js';
import { makeVrm } from './vrm-fixtures.js';
import { DEFAULT_PROFILE_LIMITS } from '../../protocol/profile-format.js';
import { makePng, makePngBomb } from './fixtures.js';

test('a well-formed VRM passes and is described', () => {
  const info = checkVrm(makeVrm({ vertices: 30, images: [makePng(64, 64), makePng(128, 32)] }));
  assert.deepEqual(info.images, [{ type: 'image/png', width: 64, height: 64 }, { type: 'image/png', width: 128, height: 32 }]);
  assert.equal(info.vertices, 30);
  assert.equal(info.specVersion, '1.0');
  assert.equal(info.name, 'Test avatar');
});

test('malformed files are refused with specific errors', () => {
  const good = makeVrm();
  const refuse = (bytes, code, re) => assert.throws(() => checkVrm(bytes), (e) => e.code === code && (!re || re.test(e.message)), code);
  refuse(good.subarray(0, good.byteLength - 40), 'ERR_VRM_FORMAT', /the header says \d+ bytes, the file has \d+/);
  const magic = good.slice(); magic[0] = 0x50; // "PNG"-like, not "glTF"
  refuse(magic, 'ERR_VRM_FORMAT', /starts with "glTF"/);
  refuse(new Uint8Array(DEFAULT_PROFILE_LIMITS.maxVrmBytes + 1), 'ERR_VRM_TOO_LARGE', /16777217 bytes, limit 16777216/);
  refuse(makeVrm({ claimVertices: 10_000_000 }), 'ERR_VRM_VERTICES', /10000000 vertices, limit 200000/);
  refuse(makeVrm({ images: [makePngBomb(20000, 20000, 1 << 20)] }), 'ERR_VRM_TEXTURE', /images\[0\]: ERR_IMAGE_DIMENSIONS/);
  refuse(makeVrm({ images: [], imageUri: 'https://example.com/skin.png' }), 'ERR_VRM_EXTERNAL', /images\[0\] has a uri/);
  refuse(makeVrm({ vertices: 0, images: [], bufferUri: 'data:application/octet-stream;base64,AAAA' }), 'ERR_VRM_EXTERNAL', /buffers\[0\] has a uri/);
  refuse(makeVrm({ vrm: false }), 'ERR_VRM_NOT_VRM');
  // an accessor that claims more data than its buffer view holds
  const lying = makeVrm({ vertices: 3 });
  const text = new TextDecoder().decode(lying.subarray(20, 20 + new DataView(lying.buffer).getUint32(12, true)));
  const json = JSON.parse(text);
  json.accessors[0].count = 4;
  refuse(buildGlb(json, lying.subarray(28 + new DataView(lying.buffer).getUint32(12, true))), 'ERR_VRM_FORMAT', /accessors\[0\] needs 48 bytes, its view has 36/);
});

let server;
let base;
before(async () => {
  server = await createServer({ port: 0, host: '127.0.0.1', log: () => {}, profileDbPath: ':memory:', profileLimits: { createsBurstPerAddress: 1000 } });
  base = `${server.url}/api/profiles`;
});
after(() => server.close());

async function createProfile() {
  const res = await fetch(base, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ name: 'Vee' }) });
  assert.equal(res.status, 201);
  return res.json();
}
const put = (id, bytes, token, type = 'model/gltf-binary') => fetch(`${base}/${id}/vrm`, {
  method: 'PUT', headers: { 'Content-Type': type, ...(token ? { Authorization: `Bearer ${token}` } : {}) }, body: bytes,
});

test('PUT stores the owner\'s VRM; it is served versioned; DELETE removes it', async () => {
  const { id, token } = await createProfile();
  const file = makeVrm({ vertices: 9 });
  assert.equal((await put(id, file)).status, 401);
  assert.equal((await put(id, file, 'x'.repeat(43))).status, 403);
  const wrongType = await put(id, file, token, 'application/json');
  assert.equal(wrongType.status, 415);
  assert.equal((await wrongType.json()).error, 'ERR_CONTENT_TYPE');
  const res = await put(id, file, token);
  const body = await res.json();
  assert.equal(res.status, 200, JSON.stringify(body));
  assert.equal(body.version, 2);
  assert.deepEqual(body.vrm, { specVersion: '1.0', vertices: 9, images: [{ type: 'image/png', width: 64, height: 64 }], bytes: file.byteLength, name: 'Test avatar', url: `/api/profiles/${id}/vrm?v=2` });
  const meta = await (await fetch(`${base}/${id}`)).json();
  assert.equal(meta.vrm.url, `/api/profiles/${id}/vrm?v=2`);
  const got = await fetch(`${server.url}${meta.vrm.url}`);
  assert.equal(got.status, 200);
  assert.equal(got.headers.get('content-type'), 'model/gltf-binary');
  assert.equal(got.headers.get('cache-control'), 'public, max-age=31536000, immutable');
  assert.deepEqual(new Uint8Array(await got.arrayBuffer()), file);
  const del = await fetch(`${base}/${id}/vrm`, { method: 'DELETE', headers: { Authorization: `Bearer ${token}` } });
  assert.equal(del.status, 200);
  assert.equal((await fetch(`${base}/${id}/vrm`)).status, 404);
  assert.equal((await (await fetch(`${base}/${id}`)).json()).vrm, null);
});

test('malformed uploads are refused and store nothing', async () => {
  const { id, token } = await createProfile();
  const cases = [
    [makeVrm().subarray(0, 100), 422, 'ERR_VRM_FORMAT'],
    [Uint8Array.from([0x89, 0x50, 0x4e, 0x47, ...makeVrm().subarray(4)]), 422, 'ERR_VRM_FORMAT'],
    [makeVrm({ claimVertices: 10_000_000 }), 422, 'ERR_VRM_VERTICES'],
    [makeVrm({ images: [makePngBomb(20000, 20000, 1 << 20)] }), 422, 'ERR_VRM_TEXTURE'],
    [makeVrm({ vrm: false }), 422, 'ERR_VRM_NOT_VRM'],
  ];
  for (const [bytes, status, code] of cases) {
    const res = await put(id, bytes, token);
    const body = await res.json();
    assert.equal(res.status, status, `${code}: ${JSON.stringify(body)}`);
    assert.equal(body.error, code);
  }
  const meta = await (await fetch(`${base}/${id}`)).json();
  assert.equal(meta.version, 1, 'no refused upload changed the profile');
  assert.equal(meta.vrm, null);
  assert.equal((await fetch(`${base}/${id}/vrm`)).status, 404);
});

test('a 200 MB upload is refused on its Content-Length, before the body is sent', async () => {
  const { id, token } = await createProfile();
  const t0 = Date.now();
  const { status, body } = await new Promise((resolve, reject) => {
    const req = http.request(`${base}/${id}/vrm`, {
      method: 'PUT', headers: { 'Content-Type': 'model/gltf-binary', 'Content-Length': 200 * 1024 * 1024, Authorization: `Bearer ${token}` },
    }, (res) => {
      let text = '';
      res.on('data', (c) => { text += c; });
      res.on('end', () => resolve({ status: res.statusCode, body: JSON.parse(text) }));
    });
    req.on('error', reject);
    req.write(Buffer.alloc(64 * 1024)); // the first 64 KB of it, then nothing more
  });
  assert.equal(status, 413);
  assert.equal(body.error, 'ERR_VRM_TOO_LARGE');
  assert.match(body.message, /Content-Length 209715200, limit 16777216/);
  assert.ok(Date.now() - t0 < 5000, 'answered at once');
  assert.equal((await (await fetch(`${base}/${id}`)).json()).vrm, null);
});
