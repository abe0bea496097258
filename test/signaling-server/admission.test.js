// Per-address and per-room admission (issue 16 items 5 and 6): slots tied to sockets, rate limits
// that expire by time, passcode back-off.
import test from 'node:test';
import assert from 'node:assert/strict';
import { EventEmitter } from 'node:events';
import net from 'node:net';
import { createServer } from '../../signaling-server/server.js';
import { Admission, addressKey, clientAddress } from '../../signaling-server/admission.js';
import { BucketMap } from '../../signaling-server/rate-limiter.js';
import { DEFAULT_LIMITS, ErrorCode, MsgType, encodeJoin } from '../../protocol/wire.js';
import { WireClient, clientFor } from '../helpers/wire-client.js';
import { rawRequest, upgradeRequest } from '../helpers/raw-http.js';
import { waitUntil } from '../helpers/wait.js';

async function withServer(limits, fn) {
  const server = await createServer({ port: 0, host: '127.0.0.1', profileDbPath: ':memory:', limits, log: () => {} });
  try { await fn(server); } finally { await server.close(); }
}

/** A fake socket: an address, `destroyed`, and a 'close' event the test emits. */
function fakeSocket(remoteAddress) {
  const s = new EventEmitter();
  s.remoteAddress = remoteAddress;
  s.destroyed = false;
  s.destroy = () => { s.destroyed = true; s.emit('close'); };
  return s;
}

test('addressKey: IPv4 as it is, IPv4-mapped IPv6 as IPv4, IPv6 by its /64', () => {
  assert.equal(addressKey('203.0.113.7'), '203.0.113.7');
  assert.equal(addressKey('::ffff:203.0.113.7'), '203.0.113.7');
  assert.equal(addressKey('2001:db8:1:2:aaaa:bbbb:cccc:dddd'), '2001:db8:1:2::/64');
  assert.equal(addressKey('2001:db8:1:2::1'), '2001:db8:1:2::/64');
  assert.equal(addressKey('2001:DB8:0001:0002:ffff::9'), '2001:db8:1:2::/64');
  assert.equal(addressKey('::1'), '0:0:0:0::/64');
  assert.equal(addressKey('fe80::1%eth0'), 'fe80:0:0:0::/64');
  assert.equal(addressKey(undefined), '?');
});

test('BucketMap: a key\'s bucket is remembered until it refills, then forgotten (injected clock)', () => {
  let t = 0;
  const m = new BucketMap(1 / 60, 2, { now: () => t, sweepIntervalMs: 1000 }); // 2 at once, then 1 a minute
  assert.equal(m.take('a'), true);
  assert.equal(m.take('a'), true);
  assert.equal(m.take('a'), false);
  assert.equal(m.waitMs('a'), 60000);
  t = 30000;
  m.sweep();
  assert.equal(m.size, 1, 'half refilled: still remembered');
  assert.equal(m.take('a'), false);
  t = 60000;
  assert.equal(m.take('a'), true, 'one token a minute');
  t = 60000 + 120000;
  m.sweep();
  assert.equal(m.size, 0, 'refilled: forgotten');
  assert.equal(m.waitMs('a'), 0);
});

test('Admission: passcode failures back off per address and per room (injected clock)', () => {
  let t = 0;
  const limits = { ...DEFAULT_LIMITS, passcodeTriesBurstPerAddress: 3, passcodeTriesPerMinutePerAddress: 2, passcodeTriesBurstPerRoom: 5, passcodeTriesPerMinutePerRoom: 6 };
  const a = new Admission(limits, { now: () => t });
  for (let i = 0; i < 3; i++) {
    assert.equal(a.passcodeWaitMs('10.0.0.1', 'vault'), 0, `try ${i + 1}`);
    a.passcodeFailed('10.0.0.1', 'vault');
  }
  assert.equal(a.passcodeWaitMs('10.0.0.1', 'vault'), 30000, 'then one try per 30 s from that address');
  assert.equal(a.passcodeWaitMs('10.0.0.1', 'other-room'), 30000, 'the address is held back in every room');
  assert.equal(a.passcodeWaitMs('10.0.0.2', 'vault'), 0, 'another address may still try');
  a.passcodeFailed('10.0.0.2', 'vault');
  a.passcodeFailed('10.0.0.3', 'vault');
  assert.equal(a.passcodeWaitMs('10.0.0.4', 'vault'), 10000, 'the room has taken its 5: one try per 10 s from anyone');
  assert.equal(a.passcodeWaitMs('10.0.0.4', 'other-room'), 0);
  t = 30000;
  assert.equal(a.passcodeWaitMs('10.0.0.1', 'vault'), 0);
  assert.equal(a.passcodeWaitMs('10.0.0.4', 'vault'), 0);
});

test('Admission: an upgrade holds its address slot until its socket closes, also when the handshake never completes', () => {
  const a = new Admission({ ...DEFAULT_LIMITS, maxConnectionsPerAddress: 2, maxConnectsPerMinute: 1000 });
  const s1 = fakeSocket('10.0.0.1');
  const s2 = fakeSocket('10.0.0.1');
  assert.equal(a.admitUpgrade(s1), null);
  assert.equal(a.admitUpgrade(s2), null);
  assert.deepEqual(a.admitUpgrade(fakeSocket('10.0.0.1')), { status: 429, text: 'Too Many Requests: too many connections from this address' });
  assert.equal(a.admitUpgrade(fakeSocket('10.0.0.2')), null, 'other addresses are not affected');
  s1.destroy();
  assert.equal(a.webSockets.get('10.0.0.1'), 1);
  const dead = fakeSocket('10.0.0.1');
  dead.destroyed = true;
  assert.equal(a.admitUpgrade(dead).status, 400, 'a socket that closed already takes no slot');
  assert.equal(a.webSockets.get('10.0.0.1'), 1);
});

// Issue 16 item 6: 64 aborted handshakes locked the address out for over a minute.
test('aborted WebSocket handshakes do not leak the address\'s slots', async () => {
  await withServer({ maxConnectionsPerAddress: 4, maxConnectsPerMinute: 10000 }, async (server) => {
    // ws answers 400 to an upgrade without Sec-WebSocket-Key, and never calls back
    for (let i = 0; i < 20; i++) {
      const r = await rawRequest(server.port, 'GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Version: 13\r\n\r\n');
      assert.equal(r.status, 400);
    }
    // clients that send the upgrade and vanish before the answer
    for (let i = 0; i < 20; i++) {
      await new Promise((resolve) => {
        const s = net.connect(server.port, '127.0.0.1', () => { s.write(upgradeRequest('/ws')); s.destroy(); resolve(); });
      });
    }
    await waitUntil(() => server.admission.webSockets.size === 0, { what: 'every slot released' });
    const clients = [];
    for (let i = 0; i < 4; i++) clients.push(await clientFor(server));
    const w = await clients[0].join('after-aborts', 'Ada');
    assert.equal(w.users.length, 1);
    for (const c of clients) await c.close();
  });
});

// Issue 16 item 5: the rate was forgotten as soon as the address had no open socket, so connecting
// one at a time (a 4-digit passcode in 15 s) was never limited.
test('the connection rate holds for connections made one at a time', async () => {
  await withServer({ maxConnectsPerMinute: 5 }, async (server) => {
    for (let i = 0; i < 5; i++) {
      const c = await clientFor(server);
      await c.close();
      await waitUntil(() => server.admission.webSockets.size === 0, { what: `connection ${i + 1} closed on the server` });
    }
    const r = await rawRequest(server.port, upgradeRequest('/ws'));
    assert.equal(r.status, 429);
    assert.match(r.text, /connecting too often/);
  });
});

const joinWith = (room, name, passcode) => ({ type: MsgType.JOIN, payload: encodeJoin({ room, name, position: [0, 0, 0], heading: 0, passcode }) });

test('wrong passcodes: a few tries, then ERR_PASSCODE_BACKOFF before the passcode is even compared', async () => {
  await withServer({ passcodeTriesBurstPerAddress: 3, passcodeTriesPerMinutePerAddress: 1, maxConnectsPerMinute: 1000 }, async (server) => {
    const owner = await clientFor(server);
    owner.send(joinWith('vault', 'Owner', '4711'));
    await owner.waitFor(() => owner.welcome, 2000, 'owner WELCOME');
    const attempt = async (passcode) => {
      const c = await clientFor(server);
      c.send(joinWith('vault', 'Guess', passcode));
      const info = await c.waitFor(() => c.closeInfo ?? (c.welcome && { welcome: true }), 2000, 'WELCOME or close');
      if (!info.welcome) assert.equal(info.code, ErrorCode[info.reason].status, `close status of ${info.reason}`);
      return info.welcome ? 'welcome' : c.errors[0].code;
    };
    assert.deepEqual([await attempt('0000'), await attempt('0001'), await attempt('0002')], ['ERR_PASSCODE', 'ERR_PASSCODE', 'ERR_PASSCODE']);
    assert.equal(await attempt('0003'), 'ERR_PASSCODE_BACKOFF');
    assert.equal(await attempt('4711'), 'ERR_PASSCODE_BACKOFF', 'even the right passcode waits: guesses are not compared during the back-off');
    assert.equal(server.stats.errors.ERR_PASSCODE, 3);
    assert.equal(server.stats.errors.ERR_PASSCODE_BACKOFF, 2);
    // public rooms and the members inside are not affected
    const other = await clientFor(server);
    assert.equal((await other.join('open-room', 'Other')).users.length, 1);
    assert.equal(owner.closeInfo, null);
  });
});

test('a resumed seat in a private room needs no passcode try', async () => {
  await withServer({ passcodeTriesBurstPerAddress: 1, passcodeTriesPerMinutePerAddress: 1, resumeGraceMs: 3000 }, async (server) => {
    const owner = await clientFor(server);
    owner.send(joinWith('vault', 'Owner', '4711'));
    const w = await owner.waitFor(() => owner.welcome, 2000, 'owner WELCOME');
    const keep = await clientFor(server); // keeps the room (and its passcode) alive
    keep.send(joinWith('vault', 'Keep', '4711'));
    await keep.waitFor(() => keep.welcome, 2000, 'WELCOME');
    const guess = await clientFor(server);
    guess.send(joinWith('vault', 'Guess', 'nope'));
    await guess.waitFor(() => guess.closeInfo, 2000, 'close');
    owner.ws._socket.destroy();
    await waitUntil(() => server.rooms.mediaTokens.size === 1, { what: 'the owner\'s seat held' });
    const back = await clientFor(server);
    back.send({ type: MsgType.JOIN, payload: encodeJoin({ room: 'vault', name: 'Owner', position: [0, 0, 0], heading: 0, passcode: '', resumeToken: w.resumeToken }) });
    assert.equal((await back.waitFor(() => back.welcome, 2000, 'resumed WELCOME')).selfId, w.selfId);
  });
});

test('clientAddress: X-Forwarded-For is believed only from a trusted proxy, and only its rightmost untrusted hop', () => {
  const req = (remoteAddress, xff) => ({ socket: { remoteAddress }, headers: xff === undefined ? {} : { 'x-forwarded-for': xff } });
  assert.equal(clientAddress(req('203.0.113.9', '198.51.100.1')), '203.0.113.9', 'no trusted proxies: the header is ignored');
  assert.equal(clientAddress(req('::ffff:127.0.0.1', '198.51.100.1'), ['127.0.0.1']), '198.51.100.1');
  assert.equal(clientAddress(req('127.0.0.1', '6.6.6.6, 198.51.100.1'), ['127.0.0.1']), '198.51.100.1', 'what the client wrote itself (left) is not believed');
  assert.equal(clientAddress(req('127.0.0.1', '198.51.100.1, 10.0.0.2'), ['127.0.0.1', '10.0.0.2']), '198.51.100.1', 'a chain of trusted proxies');
  assert.equal(clientAddress(req('127.0.0.1', 'not-an-address'), ['127.0.0.1']), '127.0.0.1');
  assert.equal(clientAddress(req('127.0.0.1'), ['127.0.0.1']), '127.0.0.1');
});

test('behind a trusted proxy the per-address limits count the forwarded clients, not the proxy', async () => {
  await withServer({ trustedProxies: ['127.0.0.1'], maxConnectsPerMinute: 2, maxSocketsPerAddress: 2 }, async (server) => {
    const via = (client) => rawRequest(server.port, upgradeRequest('/ws', `X-Forwarded-For: ${client}\r\n`), { timeoutMs: 300 });
    // three sockets at once from the proxy, over maxSocketsPerAddress 2: the proxy is not capped
    const together = await Promise.all(['198.51.100.1', '198.51.100.2', '198.51.100.3'].map(via));
    assert.deepEqual(together.map((r) => r.status), [101, 101, 101]);
    // the rate counts per forwarded client: .1 has one connection left this minute, .2 too
    const results = [await via('198.51.100.1'), await via('198.51.100.1'), await via('198.51.100.2')];
    assert.deepEqual(results.map((r) => r.status), [101, 429, 101]);
  });
  await withServer({ maxConnectsPerMinute: 2 }, async (server) => {
    const via = (client) => rawRequest(server.port, upgradeRequest('/ws', `X-Forwarded-For: ${client}\r\n`), { timeoutMs: 300 });
    const results = [await via('198.51.100.1'), await via('198.51.100.2'), await via('198.51.100.3')];
    assert.deepEqual(results.map((r) => r.status), [101, 101, 429], 'untrusted: the header changes nothing');
  });
});
