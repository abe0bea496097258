// Issue 16 item 8: profile creation was unlimited and anonymous (200 uploads of 1 MB in 12 s, 219 MB
// of database), and every photo was listed for anyone. Now: a per-address creation limit, a total
// quota (count and bytes), and listing only for profiles whose owner opts in.
import test from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from '../../signaling-server/server.js';
import { DEFAULT_PROFILE_LIMITS } from '../../protocol/profile-format.js';
import { makeFace, makePng } from './fixtures.js';

async function withServer(profileLimits, fn) {
  // A trusted proxy on loopback lets one test speak for several addresses (X-Forwarded-For).
  const server = await createServer({ port: 0, host: '127.0.0.1', log: () => {}, profileDbPath: ':memory:', profileLimits, limits: { trustedProxies: ['127.0.0.1'] } });
  try { await fn(server, `${server.url}/api/profiles`); } finally { await server.close(); }
}

const post = (url, body, from = '198.51.100.7', extra = {}) => fetch(url, {
  method: 'POST',
  headers: { 'Content-Type': 'application/json', 'X-Forwarded-For': from, ...extra },
  body: JSON.stringify(body),
});
const toon = (name = 'Toon', extra = {}) => ({ name, avatar: { kind: 'cartoon', style: 'cartoon' }, ...extra });

test('creation is limited per address: a burst, then 429 ERR_RATE_LIMITED with Retry-After; other addresses go on', async () => {
  await withServer({}, async (server, url) => {
    const burst = DEFAULT_PROFILE_LIMITS.createsBurstPerAddress;
    const photo = { name: 'Aiko', face: makeFace(), texture: { base64: makePng(256, 256).toString('base64') } };
    const t0 = performance.now();
    const statuses = [];
    // The attack of the issue, 200 uploads from one address: before, every one was stored.
    for (let i = 0; i < 200; i++) statuses.push((await post(url, photo)).status);
    const ms = performance.now() - t0;
    assert.equal(statuses.filter((s) => s === 201).length, burst);
    assert.deepEqual(statuses.slice(0, burst), Array(burst).fill(201));
    assert.ok(statuses.slice(burst).every((s) => s === 429));
    const refused = await post(url, photo);
    assert.equal(refused.status, 429);
    const body = await refused.json();
    assert.equal(body.error, 'ERR_RATE_LIMITED');
    assert.match(body.message, /too many profiles created from this address/);
    // 20 an hour: the next token is 3 minutes away.
    const retry = Number(refused.headers.get('retry-after'));
    assert.ok(retry > 60 && retry <= 180, `Retry-After ${retry}`);
    assert.equal(server.api.store.usage().count, burst);
    // Someone else (another address behind the proxy) still creates.
    assert.equal((await post(url, toon('Other'), '203.0.113.9')).status, 201);
    // Changing an own profile is not a creation.
    const mine = await (await post(url, toon('Mine'), '192.0.2.1')).json();
    const patch = await fetch(`${url}/${mine.id}`, { method: 'PATCH', headers: { 'Content-Type': 'application/json', Authorization: `Bearer ${mine.token}` }, body: JSON.stringify({ name: 'Mine 2' }) });
    assert.equal(patch.status, 200);
    console.log(`profile creation: 200 uploads from one address in ${Math.round(ms)} ms, ${burst} stored, ${server.api.store.usage().bytes} bytes of database`);
  });
});

test('total quota: more profiles, or more bytes, than the server may hold get 507 ERR_QUOTA', async () => {
  await withServer({ maxProfiles: 3, createsBurstPerAddress: 100 }, async (server, url) => {
    for (let i = 0; i < 3; i++) assert.equal((await post(url, toon(`T${i}`), `192.0.2.${i + 1}`)).status, 201);
    const res = await post(url, toon('T3'), '192.0.2.9');
    assert.equal(res.status, 507);
    const body = await res.json();
    assert.equal(body.error, 'ERR_QUOTA');
    assert.match(body.detail, /4 profiles, the server holds at most 3/);
    assert.equal(server.api.store.usage().count, 3);
  });
  await withServer({ maxTotalBytes: 20000 }, async (server, url) => {
    assert.equal((await post(url, toon())).status, 201);
    const photo = { name: 'Aiko', face: makeFace(), texture: { base64: makePng(256, 256).toString('base64') } };
    const res = await post(url, photo);
    assert.equal(res.status, 507);
    assert.equal((await res.json()).error, 'ERR_QUOTA');
    assert.equal(server.api.store.usage().count, 1, 'nothing stored');
  });
});

test('listing is opt-in: unlisted by default and reachable by id; the owner may list it', async () => {
  await withServer({}, async (server, url) => {
    const hidden = await (await post(url, toon('Hidden'))).json();
    assert.equal(hidden.listed, false);
    const shown = await (await post(url, toon('Shown', { listed: true }))).json();
    assert.equal(shown.listed, true);
    let list = await (await fetch(url)).json();
    assert.deepEqual(list.profiles.map((p) => p.name), ['Shown'], 'before the fix every profile was listed');
    assert.equal(list.total, 1);
    const meta = await (await fetch(`${url}/${hidden.id}`)).json();
    assert.equal(meta.name, 'Hidden');
    assert.equal(meta.listed, false);
    // Owner-token rules hold for the listing choice too.
    const patch = (id, body, token) => fetch(`${url}/${id}`, { method: 'PATCH', headers: { 'Content-Type': 'application/json', ...(token ? { Authorization: `Bearer ${token}` } : {}) }, body: JSON.stringify(body) });
    assert.equal((await patch(hidden.id, { listed: true })).status, 401);
    assert.equal((await patch(hidden.id, { listed: true }, shown.token)).status, 403);
    const bad = await patch(hidden.id, { listed: 'yes' }, hidden.token);
    assert.equal(bad.status, 400);
    assert.equal((await bad.json()).error, 'ERR_FIELD');
    assert.equal((await patch(hidden.id, { listed: true }, hidden.token)).status, 200);
    list = await (await fetch(url)).json();
    assert.deepEqual(list.profiles.map((p) => p.name).sort(), ['Hidden', 'Shown']);
    assert.equal((await patch(shown.id, { listed: false }, shown.token)).status, 200);
    list = await (await fetch(url)).json();
    assert.deepEqual(list.profiles.map((p) => p.name), ['Hidden']);
  });
});
