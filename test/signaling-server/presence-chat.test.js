import test from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from '../../signaling-server/server.js';
import {
  MsgType, ErrorCode, REACTIONS, decodeRelayed, decodePresence, decodeChat, decodeReaction,
  encodePresence, encodeChat, encodeReaction,
} from '../../protocol/wire.js';
import { DEFAULT_LOOK } from '../../protocol/look.js';
import { clientFor } from '../helpers/wire-client.js';

async function withServer(limits, fn) {
  const server = await createServer({ port: 0, host: '127.0.0.1', limits, log: () => {} });
  try {
    await fn(server);
  } finally {
    await server.close();
  }
}

const at = { position: [0, 0, 0], heading: 0 };
const relayed = (client, type) => client.ofType(type).map((m) => decodeRelayed(m.payload));

test('the look and the mute state travel in JOIN, reach everyone, and PRESENCE changes them for late joiners too', async () => {
  await withServer({}, async (server) => {
    const a = await clientFor(server);
    await a.join('looks', 'Aiko');
    const b = await clientFor(server);
    const look = { balloonColor: '#b57be0', faceStyle: 'cartoon-clown' };
    const wb = await b.join('looks', 'Ben', { ...at, look, muted: false });
    const seen = await a.waitFor(() => a.joined().find((u) => u.id === wb.selfId), 2000, 'PEER_JOINED of Ben');
    assert.deepEqual([seen.look, seen.muted], [look, false]);
    assert.deepEqual(wb.users.find((u) => u.id === a.welcome.selfId).look, DEFAULT_LOOK, 'a JOIN without a look gets the default');

    const look2 = { balloonColor: '#4fc1a6', faceStyle: 'neutral' };
    b.send({ type: MsgType.PRESENCE, payload: encodePresence({ look: look2, muted: true }) });
    const got = await a.waitFor(() => relayed(a, MsgType.PRESENCE).at(-1), 2000, 'relayed PRESENCE');
    assert.equal(got.senderId, wb.selfId);
    assert.deepEqual(decodePresence(got.payload), { look: look2, muted: true });
    assert.equal(relayed(b, MsgType.PRESENCE).length, 0, 'not echoed to the sender');

    const c = await clientFor(server);
    const wc = await c.join('looks', 'Carol');
    const benForCarol = wc.users.find((u) => u.id === wb.selfId);
    assert.deepEqual([benForCarol.look, benForCarol.muted], [look2, true]);
  });
});

test('CHAT and REACTION go to everyone in the room with the sender id, not to other rooms, not back', async () => {
  await withServer({}, async (server) => {
    const [a, b, c, other] = await Promise.all([0, 1, 2, 3].map(() => clientFor(server)));
    await a.join('chat', 'A');
    await b.join('chat', 'B');
    await c.join('chat', 'C');
    await other.join('elsewhere', 'O');
    a.send({ type: MsgType.CHAT, payload: encodeChat('日本語の部屋へようこそ') }, { type: MsgType.REACTION, payload: encodeReaction(REACTIONS[5]) });
    for (const x of [b, c]) {
      const m = await x.waitFor(() => relayed(x, MsgType.CHAT).at(-1), 2000, 'relayed CHAT');
      assert.equal(m.senderId, a.welcome.selfId);
      assert.equal(decodeChat(m.payload), '日本語の部屋へようこそ');
      const r = await x.waitFor(() => relayed(x, MsgType.REACTION).at(-1), 2000, 'relayed REACTION');
      assert.equal(decodeReaction(r.payload), REACTIONS[5]);
    }
    await new Promise((r) => setTimeout(r, 200));
    assert.equal(relayed(a, MsgType.CHAT).length, 0);
    assert.equal(other.ofType(MsgType.CHAT).length + other.ofType(MsgType.REACTION).length, 0);
  });
});

test('a chat flood is closed with ERR_RATE_LIMITED; the others keep chatting', async () => {
  await withServer({ maxChatsPerSecond: 2, chatBurst: 4 }, async (server) => {
    const [a, b, flooder] = await Promise.all([0, 1, 2].map(() => clientFor(server)));
    await a.join('busy', 'A');
    await b.join('busy', 'B');
    await flooder.join('busy', 'F');
    for (let i = 0; i < 10; i++) flooder.send({ type: MsgType.CHAT, payload: encodeChat(`spam ${i}`) });
    const info = await flooder.waitFor(() => flooder.closeInfo, 5000, 'close');
    assert.equal(info.code, ErrorCode.ERR_RATE_LIMITED.status);
    const fromFlooder = relayed(b, MsgType.CHAT).filter((m) => m.senderId === flooder.welcome.selfId).length;
    assert.ok(fromFlooder <= 4, `at most the burst was relayed (${fromFlooder})`);
    a.send({ type: MsgType.CHAT, payload: encodeChat('still here') });
    const m = await b.waitFor(() => relayed(b, MsgType.CHAT).find((x) => x.senderId === a.welcome.selfId), 2000, 'A\'s chat');
    assert.equal(decodeChat(m.payload), 'still here');
  });
});
