import test from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from '../../signaling-server/server.js';
import { MsgType, ErrorCode, encodeAudio, encodeMouth, encodeState, encodeMediaAttach, decodeMediaReady, decodeRelayed } from '../../protocol/wire.js';
import { clientFor } from '../helpers/wire-client.js';

async function withServer(fn, limits = {}) {
  const server = await createServer({ port: 0, host: '127.0.0.1', log: () => {}, limits });
  try { await fn(server); } finally { await server.close(); }
}

const audio = (n) => ({ type: MsgType.AUDIO, payload: encodeAudio({ captureSample: n * 320, opus: new Uint8Array([0xf8, n, 1, 2]) }) });
const mouth = (n) => ({ type: MsgType.MOUTH, payload: encodeMouth({ captureSample: n * 512, values: new Uint8Array(13).fill(128), vowel: 1, level: 100 }) });
const senders = (c, type) => c.ofType(type).map((m) => decodeRelayed(m.payload).senderId);

/** Joins `name` and attaches a media connection with its media token. */
async function joinWithMedia(server, room, name) {
  const main = await clientFor(server);
  const w = await main.join(room, name);
  const media = await clientFor(server);
  media.send({ type: MsgType.MEDIA_ATTACH, payload: encodeMediaAttach(w.mediaToken) });
  const ready = await media.waitFor(() => media.ofType(MsgType.MEDIA_READY)[0], 2000, 'MEDIA_READY');
  assert.equal(decodeMediaReady(ready.payload).sessionId, w.selfId);
  return { main, media, id: w.selfId };
}

test('a media connection carries its session\'s audio and mouth both ways; state stays on the main one', async () => {
  await withServer(async (server) => {
    const a = await joinWithMedia(server, 'm', 'A');
    const b = await joinWithMedia(server, 'm', 'B');
    const plain = await clientFor(server);
    const p = await plain.join('m', 'P');
    // A talks on its media connection: B gets it on B's media connection, P (no media) on its main one.
    for (let i = 0; i < 5; i++) a.media.send(audio(i), mouth(i));
    await b.media.waitFor(() => b.media.ofType(MsgType.AUDIO).length === 5 && b.media.ofType(MsgType.MOUTH).length === 5, 2000, 'media at B');
    await plain.waitFor(() => plain.ofType(MsgType.AUDIO).length === 5, 2000, 'audio at P');
    assert.deepEqual(senders(b.media, MsgType.AUDIO), [a.id, a.id, a.id, a.id, a.id], 'relayed as A');
    assert.equal(b.main.ofType(MsgType.AUDIO).length, 0, 'no audio on B\'s main connection');
    // Media sent by P on its main connection still reaches B's media connection.
    plain.send(audio(9));
    await b.media.waitFor(() => senders(b.media, MsgType.AUDIO).includes(p.selfId), 2000, 'P at B');
    // State goes on the main connection.
    a.main.send({ type: MsgType.STATE, payload: encodeState({ position: [1, 0, 1], heading: 0 }) });
    await b.main.waitFor(() => b.main.states().some((s) => s.senderId === a.id), 2000, 'state at B');
    assert.equal(b.media.ofType(MsgType.STATE).length, 0);
    // A media connection may not carry anything else.
    a.media.send({ type: MsgType.STATE, payload: encodeState({ position: [2, 0, 2], heading: 0 }) });
    const info = await a.media.closed;
    assert.equal(info.code, ErrorCode.ERR_DIRECTION.status);
    assert.equal(a.media.errors[0].code, 'ERR_DIRECTION');
    // A's session carries on: its media falls back to the main connection.
    b.media.send(audio(3));
    await a.main.waitFor(() => a.main.ofType(MsgType.AUDIO).length >= 1, 2000, 'audio back on A\'s main');
    // The session ending closes its media connection normally.
    b.main.close();
    assert.equal((await b.media.closed).code, 1000);
  });
});

test('MEDIA_ATTACH with an unknown token, or after JOIN, gets ERR_MEDIA_TOKEN and leaves the room intact', async () => {
  await withServer(async (server) => {
    const a = await clientFor(server);
    const wa = await a.join('m', 'A');
    const bad = await clientFor(server);
    bad.send({ type: MsgType.MEDIA_ATTACH, payload: encodeMediaAttach('not-a-token') });
    assert.equal((await bad.closed).code, ErrorCode.ERR_MEDIA_TOKEN.status);
    assert.equal(bad.errors[0].code, 'ERR_MEDIA_TOKEN');
    const twice = await clientFor(server);
    await twice.join('m', 'T');
    twice.send({ type: MsgType.MEDIA_ATTACH, payload: encodeMediaAttach(wa.mediaToken) });
    assert.equal((await twice.closed).code, ErrorCode.ERR_MEDIA_TOKEN.status);
    // A newer attach (with the token the last MEDIA_READY gave) replaces the older one.
    const m1 = await clientFor(server);
    m1.send({ type: MsgType.MEDIA_ATTACH, payload: encodeMediaAttach(wa.mediaToken) });
    const ready1 = await m1.waitFor(() => m1.ofType(MsgType.MEDIA_READY)[0], 2000, 'ready 1');
    const m2 = await clientFor(server);
    m2.send({ type: MsgType.MEDIA_ATTACH, payload: encodeMediaAttach(decodeMediaReady(ready1.payload).nextMediaToken) });
    await m2.waitFor(() => m2.ofType(MsgType.MEDIA_READY).length, 2000, 'ready 2');
    assert.equal((await m1.closed).code, 1000);
    assert.equal(server.rooms.rooms.get('m').size, 1, 'A is still in the room');
  });
});

test('the media token is its own, single use and bound to the session\'s address (issue 16 item 12)', async () => {
  await withServer(async (server) => {
    // Two addresses behind a trusted proxy on loopback.
    const home = { headers: { 'X-Forwarded-For': '198.51.100.7' } };
    const away = { headers: { 'X-Forwarded-For': '203.0.113.66' } };
    const a = await clientFor(server, home);
    const wa = await a.join('m', 'A');
    assert.notEqual(wa.mediaToken, wa.resumeToken);
    assert.ok(wa.mediaToken.length >= 20);
    const attach = async (token, o) => {
      const c = await clientFor(server, o);
      c.send({ type: MsgType.MEDIA_ATTACH, payload: encodeMediaAttach(token) });
      await c.waitFor(() => c.ofType(MsgType.MEDIA_READY).length || c.closeInfo, 2000, 'MEDIA_READY or close');
      return c;
    };
    const refused = (c, what) => {
      assert.equal(c.closeInfo?.code, ErrorCode.ERR_MEDIA_TOKEN.status, what);
      assert.equal(c.errors[0].code, 'ERR_MEDIA_TOKEN', what);
    };
    // Before the fix the resume token attached, from any address: someone who had it took over A's voice.
    refused(await attach(wa.resumeToken, home), 'the resume token');
    refused(await attach(wa.mediaToken, away), 'the media token from another address');
    // Still unspent: A's own worker attaches with it.
    const m1 = await attach(wa.mediaToken, home);
    const { sessionId, nextMediaToken } = decodeMediaReady(m1.ofType(MsgType.MEDIA_READY)[0].payload);
    assert.equal(sessionId, wa.selfId);
    assert.notEqual(nextMediaToken, wa.mediaToken);
    // Spent: a replay from the same address is refused too, and the attached one stays.
    refused(await attach(wa.mediaToken, home), 'a replayed media token');
    assert.equal(m1.closeInfo, null);
    // After a lost media connection the worker re-attaches with the token MEDIA_READY gave it.
    m1.ws.terminate();
    const m2 = await attach(nextMediaToken, home);
    assert.equal(decodeMediaReady(m2.ofType(MsgType.MEDIA_READY)[0].payload).sessionId, wa.selfId);
    // A's session ending spends its token.
    const spare = decodeMediaReady(m2.ofType(MsgType.MEDIA_READY)[0].payload).nextMediaToken;
    await a.close();
    refused(await attach(spare, home), 'the token of an ended session');
  }, { trustedProxies: ['127.0.0.1'] });
});
