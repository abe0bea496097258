// Issue 16 item 1: every request-parsing path answers 400 on what it cannot parse and never throws
// (`GET //` with WebSocket upgrade headers used to end the server process).
import test from 'node:test';
import assert from 'node:assert/strict';
import { parseRequestTarget, MAX_REQUEST_TARGET_CHARS } from '../../signaling-server/request-target.js';
import { createServer } from '../../signaling-server/server.js';
import { rawRequest, upgradeRequest } from '../helpers/raw-http.js';
import { clientFor } from '../helpers/wire-client.js';

test('parseRequestTarget: origin-form paths are taken as they are, absolute-form parsed, the rest null', () => {
  assert.equal(parseRequestTarget('/ws').pathname, '/ws');
  assert.equal(parseRequestTarget('/api/profiles?offset=3').searchParams.get('offset'), '3');
  assert.equal(parseRequestTarget('//').pathname, '//', '"//" is a path, not an empty host');
  const sneaky = parseRequestTarget('//evil.example/ws');
  assert.equal(sneaky.pathname, '//evil.example/ws');
  assert.equal(sneaky.host, 'request.invalid');
  assert.equal(parseRequestTarget('http://relay.example:8080/ws').pathname, '/ws');
  for (const bad of ['', '*', 'ws', 'http://[::1/ws', 'http://x:99999/ws', 'mailto:a@b', `/${'a'.repeat(MAX_REQUEST_TARGET_CHARS)}`, undefined, null]) {
    assert.equal(parseRequestTarget(bad), null, JSON.stringify(bad));
  }
});

// [request target, status of a WebSocket upgrade, status of a plain GET]
const ODD_TARGETS = [
  ['//', 404, 404],
  ['//evil.example/ws', 404, 404],
  ['//api/profiles', 404, 404],
  ['http://[::1/ws', 400, 400],
  ['http://x:99999/ws', 400, 400],
  ['*', 400, 400],
  ['/%', 404, 400],
  ['/api/%zz', 404, 404],
];

test('odd request targets, with and without upgrade headers, get an HTTP answer; the server carries on', async () => {
  const logs = [];
  const server = await createServer({ port: 0, host: '127.0.0.1', profileDbPath: ':memory:', log: (m) => logs.push(m) });
  try {
    for (const [target, upgradeStatus, getStatus] of ODD_TARGETS) {
      const up = await rawRequest(server.port, upgradeRequest(target));
      assert.equal(up.status, upgradeStatus, `upgrade to ${target}: ${up.text.slice(0, 80)}`);
      assert.ok(up.closedByServer, `upgrade to ${target}: the server closes the socket`);
      const get = await rawRequest(server.port, `GET ${target} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n`);
      assert.equal(get.status, getStatus, `GET ${target}: ${get.text.slice(0, 80)}`);
    }
    assert.equal(server.stats.refusedUpgrades[400], 3);
    assert.equal(server.stats.refusedUpgrades[404], 5);
    // still alive: HTTP answers and the relay admits a client
    const health = await rawRequest(server.port, 'GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n');
    assert.equal(health.status, 200);
    const c = await clientFor(server);
    const w = await c.join('after-odd-targets', 'Ada');
    assert.equal(w.users.length, 1);
    await c.close();
    assert.deepEqual(logs.filter((m) => /error/.test(m)), [], 'nothing reached an error path');
  } finally {
    await server.close();
  }
});

test('the profile API answers an unparsable target with ERR_BAD_URL (400)', async () => {
  const server = await createServer({ port: 0, host: '127.0.0.1', profileDbPath: ':memory:', log: () => {} });
  try {
    const res = { status: null, headers: null, body: '', writeHead(s, h) { this.status = s; this.headers = h; }, end(b) { this.body = b ?? ''; } };
    await server.api.handle({ method: 'GET', url: 'http://[::1/api/profiles', headers: {} }, res);
    assert.equal(res.status, 400);
    assert.equal(JSON.parse(res.body).error, 'ERR_BAD_URL');
  } finally {
    await server.close();
  }
});
