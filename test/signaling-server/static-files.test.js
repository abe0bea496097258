import test from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import { readFileSync } from 'node:fs';
import { gunzipSync } from 'node:zlib';
import { acceptsGzip, contentSecurityPolicy, webSocketOrigins } from '../../signaling-server/static-files.js';
import { createServer } from '../../signaling-server/server.js';

const connectSrc = (csp) => csp.split('; ').find((d) => d.startsWith('connect-src'));

// Issue 16 item 12: `connect-src ws: wss:` let a page open a WebSocket to any host.
test('CSP connect-src: the page\'s own origin plus the configured relays, no scheme-wide ws:/wss:', () => {
  assert.equal(connectSrc(contentSecurityPolicy('<p>')), "connect-src 'self'");
  assert.equal(connectSrc(contentSecurityPolicy('<p>', { connectOrigins: ['wss://relay2.example', 'ws://127.0.0.1:8081'] })),
    "connect-src 'self' wss://relay2.example ws://127.0.0.1:8081");
});

test('webSocketOrigins: origins of ws/wss URLs; anything else is a configuration error', () => {
  assert.deepEqual(webSocketOrigins(['wss://relay2.example/ws', 'ws://127.0.0.1:8081/ws', 'ws://a.example:80/ws']),
    ['wss://relay2.example', 'ws://127.0.0.1:8081', 'ws://a.example']);
  assert.throws(() => webSocketOrigins(['https://relay2.example/ws']), /not a ws: or wss: URL/);
  assert.throws(() => webSocketOrigins(['relay2:8080']), /not a ws: or wss: URL|not a URL/);
});

test('pages are served with the cluster\'s relays in connect-src', async () => {
  const server = await createServer({ port: 0, host: '127.0.0.1', profileDbPath: ':memory:', log: () => {}, clusterUrls: ['ws://127.0.0.1:1/ws', 'wss://relay2.example/ws'] });
  try {
    for (const page of ['/', '/r/lobby', '/fit/']) {
      const res = await fetch(server.url + page);
      assert.equal(res.status, 200, page);
      assert.equal(connectSrc(res.headers.get('content-security-policy')), "connect-src 'self' ws://127.0.0.1:1 wss://relay2.example", page);
    }
  } finally {
    await server.close();
  }
});

test('acceptsGzip: gzip or * in Accept-Encoding, unless refused with q=0', () => {
  assert.equal(acceptsGzip('gzip, deflate, br, zstd'), true);
  assert.equal(acceptsGzip('br;q=1.0, gzip;q=0.8'), true);
  assert.equal(acceptsGzip('*'), true);
  assert.equal(acceptsGzip('gzip;q=0'), false);
  assert.equal(acceptsGzip('br'), false);
  assert.equal(acceptsGzip(undefined), false);
});

// Issue 20, page weight: three.js is 2 MB of source.
test('text files go gzip-compressed to a browser that accepts it, with their own ETag; fonts and small files as they are', async () => {
  const server = await createServer({ port: 0, host: '127.0.0.1', profileDbPath: ':memory:', log: () => {} });
  const get = (p, headers = {}) => new Promise((resolve, reject) => {
    // node:http, not fetch: fetch would decompress and hide Content-Encoding's effect on the bytes.
    http.get(server.url + p, { headers }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks) }));
    }).on('error', reject);
  });
  try {
    const file = readFileSync(new URL('../../node_modules/three/build/three.core.js', import.meta.url));
    const gz = await get('/vendor/three/build/three.core.js', { 'accept-encoding': 'gzip, deflate, br' });
    assert.equal(gz.status, 200);
    assert.equal(gz.headers['content-encoding'], 'gzip');
    assert.equal(gz.headers.vary, 'Accept-Encoding');
    assert.equal(Number(gz.headers['content-length']), gz.body.length);
    assert.ok(gz.body.length < file.length / 3, `${gz.body.length} of ${file.length} bytes`);
    assert.ok(gunzipSync(gz.body).equals(file), 'decompresses to the file');
    assert.match(gz.headers.etag, /-gz"$/);
    const again = await get('/vendor/three/build/three.core.js', { 'accept-encoding': 'gzip', 'if-none-match': gz.headers.etag });
    assert.equal(again.status, 304);
    const plain = await get('/vendor/three/build/three.core.js');
    assert.equal(plain.headers['content-encoding'], undefined);
    assert.ok(plain.body.equals(file));
    assert.notEqual(plain.headers.etag, gz.headers.etag);
    const font = await get('/vendor/fonts/noto-emoji/files/noto-emoji-7-400-normal.woff2', { 'accept-encoding': 'gzip' });
    assert.equal(font.status, 200);
    assert.equal(font.headers['content-encoding'], undefined, 'woff2 is compressed already');
    const small = await get('/r/lobby', { 'accept-encoding': 'gzip' });
    assert.equal(small.headers['content-encoding'], undefined, 'the room page is under 1 KiB');
    const lobby = await get('/', { 'accept-encoding': 'gzip' });
    assert.equal(lobby.headers['content-encoding'], 'gzip');
    const html = gunzipSync(lobby.body).toString('utf8');
    assert.equal(lobby.headers['content-security-policy'], contentSecurityPolicy(html), 'the CSP hashes the page\'s own scripts, as sent');
  } finally {
    await server.close();
  }
});
