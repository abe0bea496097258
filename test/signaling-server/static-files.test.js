import test from 'node:test';
import assert from 'node:assert/strict';
import { contentSecurityPolicy, webSocketOrigins } from '../../signaling-server/static-files.js';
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
