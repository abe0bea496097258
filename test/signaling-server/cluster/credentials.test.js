// Issue 16 item 3: relays authenticate to NATS (user/password or token from the environment), so
// that only they can publish relay-to-relay messages.
import test from 'node:test';
import assert from 'node:assert/strict';
import { connect } from 'nats';
import { createServer } from '../../../signaling-server/server.js';
import { MsgType, encodeState } from '../../../protocol/wire.js';
import { clientFor } from '../../helpers/wire-client.js';
import { startNats, freePort } from '../../helpers/nats.js';
import { startRelayProcess } from '../../helpers/relay-process.js';

const relay = (nats, natsAuth) => createServer({ port: 0, host: '127.0.0.1', nats: nats.url, natsAuth, log: () => {}, profileDbPath: ':memory:' });

test('NATS with --user/--pass: relays need the credentials, strangers cannot connect, relays with them meet', { timeout: 30000 }, async (t) => {
  const auth = { user: 'relay', pass: 'correct horse battery staple' };
  const nats = await startNats(auth);
  const servers = [];
  t.after(async () => {
    for (const s of servers) await s.close();
    await nats.stop();
  });
  await assert.rejects(relay(nats, {}), (e) => e.code === 'AUTHORIZATION_VIOLATION');
  await assert.rejects(relay(nats, { user: 'relay', pass: 'wrong' }), (e) => e.code === 'AUTHORIZATION_VIOLATION');
  await assert.rejects(connect({ servers: nats.url }), (e) => e.code === 'AUTHORIZATION_VIOLATION', 'an anonymous client cannot publish on the relays\' subjects');

  servers.push(await relay(nats, auth), await relay(nats, auth));
  const a = await clientFor(servers[0]);
  const wa = await a.join('shared', 'A');
  const b = await clientFor(servers[1]);
  await b.join('shared', 'B', { position: [2, 0, 0], heading: 0 });
  // Sent again every 300 ms, as a browser sends its idle state every second: a state that reaches
  // relay 2 before A's cluster JOIN is dropped there ("its JOIN is still on the way"), which
  // failed this test once under load when it was sent only once.
  const resend = setInterval(() => a.send({ type: MsgType.STATE, payload: encodeState({ position: [1, 0, 1], heading: 0 }) }), 300);
  try {
    await b.waitFor(() => b.states().some((s) => s.senderId === wa.selfId && s.position[0] === 1), 6000, 'state across authenticated relays');
  } finally {
    clearInterval(resend);
  }
});

test('npm start with CYBERSPACE_NATS_TOKEN against nats-server --auth; a wrong token does not start', { timeout: 30000 }, async (t) => {
  const nats = await startNats({ token: 's3cret-t0ken' });
  const started = [];
  t.after(async () => {
    for (const r of started) await r.stop();
    await nats.stop();
  });
  started.push(await startRelayProcess({ port: await freePort(), env: { CYBERSPACE_NATS: nats.url, CYBERSPACE_NATS_TOKEN: 's3cret-t0ken' } }));
  assert.match(started[0].log(), /connected to NATS at nats:\/\/127\.0\.0\.1:\d+ with a token/);
  await assert.rejects(startRelayProcess({ port: await freePort(), env: { CYBERSPACE_NATS: nats.url, CYBERSPACE_NATS_TOKEN: 'guess' } }), /did not start \(exit 1\)[\s\S]*AUTHORIZATION_VIOLATION/);
  await assert.rejects(startRelayProcess({ port: await freePort(), env: { CYBERSPACE_NATS: nats.url, CYBERSPACE_NATS_USER: 'relay' } }), /did not start \(exit 2\)[\s\S]*CYBERSPACE_NATS_USER and CYBERSPACE_NATS_PASSWORD must be set together/);
});
