import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from '../../signaling-server/server.js';
import { makeFace, makePng, makeJpeg, makePngBomb } from './fixtures.js';

let server;
let base;
before(async () => {
  // Many creations from one address here; the creation limit has its own tests (quota.test.js).
  server = await createServer({ port: 0, host: '127.0.0.1', log: () => {}, profileDbPath: ':memory:', profileLimits: { createsBurstPerAddress: 1000 } });
  base = `${server.url}/api/profiles`;
});
after(() => server.close());

const json = (body, token, method = 'POST', extra = {}) => ({
  method,
  headers: { 'Content-Type': 'application/json', ...(token ? { Authorization: `Bearer ${token}` } : {}), ...extra },
  body: typeof body === 'string' ? body : JSON.stringify(body),
});
const b64 = (buf) => buf.toString('base64');
const photoBody = (w = 256, h = 256, extra = {}) => ({ name: 'Aiko', face: makeFace({ width: w, height: h }), texture: { base64: b64(makePng(w, h)) }, ...extra });

async function expectError(resPromise, status, code, re) {
  const res = await resPromise;
  const body = await res.json();
  assert.equal(res.status, status, JSON.stringify(body));
  assert.equal(body.error, code);
  if (re) assert.match(body.message, re);
  return body;
}

async function create(body = photoBody()) {
  const res = await fetch(base, json(body));
  assert.equal(res.status, 201);
  return res.json();
}

test('create a photo profile; face and texture are served versioned and cacheable', async () => {
  const created = await create();
  assert.equal(created.version, 1);
  assert.deepEqual(created.urls, { face: `/api/profiles/${created.id}/face?v=1`, texture: `/api/profiles/${created.id}/texture?v=1` });
  const meta = await (await fetch(`${base}/${created.id}`)).json();
  assert.equal(meta.name, 'Aiko');
  assert.deepEqual(meta.avatar, { kind: 'photo' });
  assert.deepEqual(meta.texture, { type: 'image/png', width: 256, height: 256 });
  assert.equal(meta.token, undefined, 'the token is never served');

  const face = await fetch(server.url + created.urls.face);
  assert.equal(face.status, 200);
  assert.equal(face.headers.get('cache-control'), 'public, max-age=31536000, immutable');
  const etag = face.headers.get('etag');
  assert.equal(etag, `"${created.id}-v1-face"`);
  const faceJson = await face.json();
  assert.deepEqual(faceJson, JSON.parse(JSON.stringify(makeFace())));

  const plain = await fetch(`${base}/${created.id}/face`);
  assert.equal(plain.headers.get('cache-control'), 'no-cache');
  const again = await fetch(`${base}/${created.id}/face`, { headers: { 'If-None-Match': etag } });
  assert.equal(again.status, 304);

  const tex = await fetch(server.url + created.urls.texture);
  assert.equal(tex.headers.get('content-type'), 'image/png');
  assert.deepEqual(Buffer.from(await tex.arrayBuffer()), makePng(256, 256));
  const head = await fetch(server.url + created.urls.texture, { method: 'HEAD' });
  assert.equal(head.status, 200);
  assert.equal(Number(head.headers.get('content-length')), makePng(256, 256).length);
});

test('update and delete need the token; version and ETag move on', async () => {
  const { id, token } = await create();
  await expectError(fetch(`${base}/${id}`, json({ name: 'X' }, null, 'PATCH')), 401, 'ERR_UNAUTHORIZED');
  await expectError(fetch(`${base}/${id}`, json({ name: 'X' }, 'A'.repeat(43), 'PATCH')), 403, 'ERR_FORBIDDEN');
  await expectError(fetch(`${base}/${id}`, { method: 'DELETE' }), 401, 'ERR_UNAUTHORIZED');
  const res = await fetch(`${base}/${id}`, json({ name: 'Aiko B', speaker: { weightSet: 41, error: 0.8 }, expressions: { anger: { key: 'F1', aus: { AU4: 1 } } } }, token, 'PATCH'));
  assert.equal(res.status, 200);
  assert.equal((await res.json()).version, 2);
  const meta = await (await fetch(`${base}/${id}`)).json();
  assert.equal(meta.name, 'Aiko B');
  assert.deepEqual(meta.speaker, { weightSet: 41, error: 0.8 });
  const face = await fetch(`${base}/${id}/face`, { headers: { 'If-None-Match': `"${id}-v1-face"` } });
  assert.equal(face.status, 200, 'the old ETag no longer matches');
  assert.equal(face.headers.get('etag'), `"${id}-v2-face"`);
  await expectError(fetch(`${base}/${id}`, json({ name: 'C' }, token, 'PATCH', { 'If-Match': '"v1"' })), 412, 'ERR_VERSION_CONFLICT');
  // The look chosen in the lobby is kept with the profile; a malformed one is refused, specifically.
  const looked = await fetch(`${base}/${id}`, json({ look: { balloonColor: '#E05A47', faceStyle: 'cartoon-blue' } }, token, 'PATCH'));
  assert.equal(looked.status, 200);
  assert.deepEqual((await (await fetch(`${base}/${id}`)).json()).look, { balloonColor: '#e05a47', faceStyle: 'cartoon-blue' });
  for (const bad of [{ balloonColor: 'red', faceStyle: 'cartoon' }, { balloonColor: '#e05a47', faceStyle: 'alien' }, { balloonColor: '#e05a47', faceStyle: 'cartoon', extra: 1 }, 'cartoon']) {
    await expectError(fetch(`${base}/${id}`, json({ look: bad }, token, 'PATCH')), 422, 'ERR_LOOK');
  }
  assert.deepEqual((await (await fetch(`${base}/${id}`)).json()).look, { balloonColor: '#e05a47', faceStyle: 'cartoon-blue' }, 'a refused look changes nothing');
  const del = await fetch(`${base}/${id}`, { method: 'DELETE', headers: { Authorization: `Bearer ${token}` } });
  assert.equal(del.status, 204);
  await expectError(fetch(`${base}/${id}/face`), 404, 'ERR_NOT_FOUND');
});

test('cartoon profile without a photo; listed when its owner asks', async () => {
  const { id } = await create({ name: 'Toon', avatar: { kind: 'cartoon', style: 'cartoon-clown' }, listed: true });
  await expectError(fetch(`${base}/${id}/face`), 404, 'ERR_NOT_FOUND', /has no fitted face/);
  const list = await (await fetch(`${base}?limit=500`)).json();
  assert.equal(list.limit, 200);
  const entry = list.profiles.find((p) => p.id === id);
  assert.deepEqual(entry.avatar, { kind: 'cartoon', style: 'cartoon-clown' });
  assert.equal(entry.urls, null);
  assert.ok(list.total >= 1);
});

test('bad uploads get their specific error and change nothing', async () => {
  const before = (await (await fetch(base)).json()).total;
  const cases = [
    [json('{"name": "A", "face": {'), 400, 'ERR_JSON'],
    [json('[1,2]'), 400, 'ERR_JSON'],
    [{ method: 'POST', headers: { 'Content-Type': 'text/plain' }, body: '{}' }, 415, 'ERR_CONTENT_TYPE'],
    [json({ name: 'A', passwd: 1 }), 400, 'ERR_FIELD', /unknown field "passwd"/],
    [json({ face: makeFace() }), 400, 'ERR_NAME'],
    [json(photoBody(256, 256, { texture: { base64: b64(Buffer.from('this is not an image at all')) } })), 415, 'ERR_IMAGE_TYPE'],
    [json(photoBody(256, 256, { texture: { type: 'image/jpeg', base64: b64(makePng(256, 256)) } })), 415, 'ERR_IMAGE_TYPE', /declared image\/jpeg, the bytes are image\/png/],
    [json(photoBody(256, 256, { texture: { base64: b64(Buffer.alloc(1100 * 1024, 1)) } })), 413, 'ERR_IMAGE_TOO_LARGE'],
    [json({ name: 'A', texture: { base64: 'x'.repeat(3 * 1024 * 1024) } }), 413, 'ERR_BODY_TOO_LARGE'],
    [json(photoBody(256, 256, { texture: { base64: b64(makeJpeg(256, 256, { eoi: false })) } })), 422, 'ERR_IMAGE_CORRUPT'],
    [json(photoBody(256, 256, { texture: { base64: b64(makePng(3000, 64).subarray(0, 40)) } })), 422, 'ERR_IMAGE_CORRUPT'],
    [json(photoBody(256, 256, { texture: { base64: b64(makePng(40, 40)) } })), 422, 'ERR_IMAGE_DIMENSIONS'],
    [json(photoBody(256, 256, { texture: { base64: b64(makePng(300, 256)) } })), 422, 'ERR_TEXTURE_MISMATCH'],
    [json({ name: 'A', face: { ...makeFace(), version: 9 }, texture: { base64: b64(makePng(256, 256)) } }), 422, 'ERR_FACE_SCHEMA'],
    [json({ name: 'A', face: makeFace(), texture: null }), 422, 'ERR_FACE_MISSING'],
    [json({ name: 'A', avatar: { kind: 'photo' } }), 422, 'ERR_FACE_MISSING'],
    [json({ name: 'A', avatar: { kind: 'cartoon', style: 'nope' } }), 400, 'ERR_AVATAR'],
    [json({ name: 'A', balloon: 'big' }), 422, 'ERR_CUSTOM'],
  ];
  for (const [init, status, code, re] of cases) await expectError(fetch(base, init), status, code, re);
  const tooFar = makeFace();
  tooFar.points[0] = [5000, 5000];
  await expectError(fetch(base, json({ name: 'A', face: tooFar, texture: { base64: b64(makePng(256, 256)) } })), 422, 'ERR_FACE_RANGE', /points\[0\]/);
  assert.equal((await (await fetch(base)).json()).total, before, 'no profile was created by a bad upload');

  // a bad PATCH leaves the stored profile byte for byte as it was
  const { id, token } = await create();
  const faceBefore = await (await fetch(`${base}/${id}/face`)).text();
  await expectError(fetch(`${base}/${id}`, json({ name: 'New', face: { ...makeFace(), points: [] } }, token, 'PATCH')), 422, 'ERR_FACE_SCHEMA');
  await expectError(fetch(`${base}/${id}`, json({ name: 'New', texture: { base64: b64(makePng(128, 128)) } }, token, 'PATCH')), 422, 'ERR_TEXTURE_MISMATCH');
  await expectError(fetch(`${base}/${id}`, json({ name: 'New', texture: null }, token, 'PATCH')), 422, 'ERR_FACE_MISSING');
  const meta = await (await fetch(`${base}/${id}`)).json();
  assert.equal(meta.name, 'Aiko');
  assert.equal(meta.version, 1);
  assert.equal(await (await fetch(`${base}/${id}/face`)).text(), faceBefore);
});

test('routes: unknown ids, methods and paths', async () => {
  await expectError(fetch(`${base}/not-an-id`), 404, 'ERR_NOT_FOUND', /malformed profile id/);
  await expectError(fetch(`${base}/AAAAAAAAAAAAAAAA`), 404, 'ERR_NOT_FOUND');
  const res = await fetch(`${base}/AAAAAAAAAAAAAAAA/face`, { method: 'POST' });
  assert.equal(res.status, 405);
  assert.equal(res.headers.get('allow'), 'GET, HEAD');
  await expectError(fetch(`${server.url}/api/nothing`), 404, 'ERR_NOT_FOUND');
});

// Issue 16 item 12: hostile list parameters and nesting answer 200/400, never 500.
test('list parameters out of range are clamped, not answered 500', async () => {
  const cases = [
    ['offset=100000000000000000000', 50, Number.MAX_SAFE_INTEGER],
    ['offset=1e20', 50, Number.MAX_SAFE_INTEGER],
    ['offset=-5', 50, 0],
    ['offset=banana', 50, 0],
    ['limit=1e20&offset=2.9', 200, 2],
    ['limit=0', 1, 0],
  ];
  for (const [query, limit, offset] of cases) {
    const res = await fetch(`${base}?${query}`);
    const body = await res.json();
    assert.equal(res.status, 200, `${query}: ${JSON.stringify(body)}`);
    assert.equal(body.limit, limit, query);
    assert.equal(body.offset, offset, query);
    assert.ok(Array.isArray(body.profiles));
  }
});

test('a body nested deeper than maxJsonDepth is refused with ERR_JSON_DEPTH (400)', async () => {
  const withFit = (fitJson) => JSON.stringify({ ...photoBody(), face: { ...makeFace(), fit: '@FIT@' } }).replace('"@FIT@"', fitJson);
  const t0 = performance.now();
  await expectError(fetch(base, json(withFit(`${'{"a":'.repeat(100000)}1${'}'.repeat(100000)}`))), 400, 'ERR_JSON_DEPTH', /nested deeper/);
  await expectError(fetch(base, json(withFit(`${'['.repeat(100000)}${']'.repeat(100000)}`))), 400, 'ERR_JSON_DEPTH');
  assert.ok(performance.now() - t0 < 5000, 'refused quickly');
  // body (level 1) > face (2) > fit, 30 nested objects (levels 3..32): still accepted; 31: refused
  const res = await fetch(base, json(withFit(`${'{"a":'.repeat(30)}1${'}'.repeat(30)}`)));
  assert.equal(res.status, 201);
  await expectError(fetch(base, json(withFit(`${'{"a":'.repeat(31)}1${'}'.repeat(31)}`))), 400, 'ERR_JSON_DEPTH');
});

test('a PNG bomb upload is answered 422 within a second, and the server answers others meanwhile', async (t) => {
  const bomb = makePngBomb(256, 256, 1000 << 20);
  const t0 = performance.now();
  const upload = fetch(base, json({ name: 'Bomb', face: makeFace(), texture: { base64: b64(bomb) } }));
  const other = fetch(`${server.url}/healthz`);
  await expectError(upload, 422, 'ERR_IMAGE_CORRUPT', /inflates to more than/);
  const uploadMs = performance.now() - t0;
  assert.equal((await other).status, 200);
  t.diagnostic(`bomb refused in ${uploadMs.toFixed(0)} ms (request included)`);
  assert.ok(uploadMs < 1000, `${uploadMs.toFixed(0)} ms`);
});
