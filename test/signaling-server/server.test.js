import test from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from '../../signaling-server/server.js';
import { MsgType, PROTOCOL_VERSION, ErrorCode, MOUTH_BYTES, encodeState, encodeExpression, encodeJoin, encodeFrame, encodeMessage, encodeMouth, decodeRelayed, decodeExpression } from '../../protocol/wire.js';
import { clientFor } from '../helpers/wire-client.js';
import { waitUntil } from '../helpers/wait.js';

/**
 * Runs fn against a fresh server.
 * @param {object} limits overrides of DEFAULT_LIMITS
 * @param {(server: object, logs: string[]) => Promise<void>} fn
 * @param {{now?: () => number}} [o] the server's clock of rate limits and interest management
 */
async function withServer(limits, fn, { now } = {}) {
  const logs = [];
  const server = await createServer({ port: 0, host: '127.0.0.1', limits, log: (m) => logs.push(m), now });
  try {
    await fn(server, logs);
  } finally {
    await server.close();
  }
}

/** Asserts the client got ERROR `code` and then a close with the code's status and reason. */
async function expectClosedWith(client, code) {
  const info = await client.waitFor(() => client.closeInfo, 5000, `close with ${code}`);
  assert.equal(info.code, ErrorCode[code].status, `close status for ${code}`);
  if (ErrorCode[code].status !== 1009) {
    assert.equal(info.reason, code);
    assert.equal(client.errors.at(-1)?.code, code);
  }
}

/** A healthy pair in room "calm"; returns [a, b] after both joined. */
async function calmPair(server) {
  const a = await clientFor(server);
  await a.join('calm', 'A');
  const b = await clientFor(server);
  await b.join('calm', 'B');
  return [a, b];
}

/** The pair still relays state both ways. */
async function assertPairHealthy(a, b) {
  const before = b.states().length;
  a.send({ type: MsgType.STATE, payload: encodeState({ position: [3, 0, 4], heading: 1 }) });
  // Wait for A's own state: a flooder's last relayed states may still arrive around it (issue 17 §5).
  const fromA = () => b.states().slice(before).find((x) => x.senderId === a.welcome.selfId);
  await b.waitFor(() => fromA(), 2000, 'relayed state');
  assert.deepEqual(fromA().position, [3, 0, 4]);
}

test('join: welcome snapshot, peer joined/left, ids assigned by the server', async () => {
  await withServer({}, async (server) => {
    const a = await clientFor(server);
    const wa = await a.join('room1', 'Aiko', { position: [1, 0, 2], heading: 0.25 }, { emotion: 3, intensity: 1 });
    assert.equal(wa.users.length, 1);
    assert.equal(wa.users[0].id, wa.selfId);
    const b = await clientFor(server);
    const wb = await b.join('room1', 'Ben');
    assert.notEqual(wb.selfId, wa.selfId);
    const aikoSeenByBen = wb.users.find((u) => u.id === wa.selfId);
    assert.equal(aikoSeenByBen.name, 'Aiko');
    assert.deepEqual(aikoSeenByBen.position, [1, 0, 2]);
    assert.equal(aikoSeenByBen.heading, 0.25);
    assert.equal(aikoSeenByBen.expression.emotion, 3);
    await a.waitFor(() => a.joined().find((u) => u.id === wb.selfId), 2000, 'PEER_JOINED');
    await b.close();
    await a.waitFor(() => a.left().includes(wb.selfId), 2000, 'PEER_LEFT');
    await a.close();
    // The client's close resolves on its side; the server drops the room when it sees the close.
    await waitUntil(() => server.rooms.rooms.size === 0, { what: 'the empty room to be dropped' });
  });
});

test('a client cannot speak for another id: the server writes the sender id', async () => {
  await withServer({}, async (server) => {
    const [a, b] = await calmPair(server);
    // A tries to smuggle B's id in front of an expression: the payload no longer matches its layout.
    const expression = encodeExpression({ emotion: 1, intensity: 1 });
    const fake = new Uint8Array(4 + expression.length);
    new DataView(fake.buffer).setUint32(0, b.welcome.selfId, true);
    fake.set(expression, 4);
    a.send({ type: MsgType.EXPRESSION, payload: fake });
    await expectClosedWith(a, 'ERR_BAD_PAYLOAD');
    // A proper expression is relayed with the sender's own id.
    const c = await clientFor(server);
    await c.join('calm', 'C');
    c.send({ type: MsgType.EXPRESSION, payload: encodeExpression({ emotion: 1, intensity: 1 }) });
    const got = await b.waitFor(() => b.ofType(MsgType.EXPRESSION).at(-1), 2000, 'expression');
    const { senderId, payload } = decodeRelayed(got.payload);
    assert.equal(senderId, c.welcome.selfId);
    assert.equal(decodeExpression(payload).emotion, 1);
  });
});

const violations = [
  ['text frame', (c) => c.sendRaw('hello', { binary: false }), 'ERR_TEXT_FRAME'],
  ['empty frame', (c) => c.sendRaw(new Uint8Array(0)), 'ERR_MALFORMED_FRAME'],
  ['wrong version', (c) => c.sendRaw(new Uint8Array([9, 5, 0, 0])), 'ERR_UNSUPPORTED_VERSION'],
  ['length past the end', (c) => c.sendRaw(new Uint8Array([PROTOCOL_VERSION, 5, 200, 0, 1, 2, 3])), 'ERR_MALFORMED_FRAME'],
  ['unknown type', (c) => c.sendRaw(new Uint8Array([PROTOCOL_VERSION, 0x7f, 0, 0])), 'ERR_UNKNOWN_TYPE'],
  ['server-only type', (c) => c.sendRaw(encodeFrame([encodeMessage(MsgType.WELCOME, new Uint8Array(4))])), 'ERR_DIRECTION'],
  ['short state', (c) => c.send({ type: MsgType.STATE, payload: new Uint8Array(12) }), 'ERR_BAD_PAYLOAD'],
  ['NaN position', (c) => c.send({ type: MsgType.STATE, payload: encodeState({ position: [NaN, 0, 0], heading: 0 }) }), 'ERR_BAD_VALUE'],
  ['outside the world', (c) => c.send({ type: MsgType.STATE, payload: encodeState({ position: [1e6, 0, 0], heading: 0 }) }), 'ERR_BAD_VALUE'],
  ['state without the gaze (version 4 layout)', (c) => c.send({ type: MsgType.STATE, payload: encodeState({ position: [0, 0, 0], heading: 0 }).subarray(0, 16) }), 'ERR_BAD_PAYLOAD'],
  ['gaze yaw past its limit', (c) => c.send({ type: MsgType.STATE, payload: encodeState({ position: [0, 0, 0], heading: 0 }).map((b, i) => (i === 20 ? 100 : b)) }), 'ERR_BAD_VALUE', /gaze yaw 100 degrees, allowed -90\.\.90/],
  ['gaze at oneself', (c) => c.send({ type: MsgType.STATE, payload: encodeState({ position: [0, 0, 0], heading: 0, gaze: { target: c.welcome.selfId, yaw: 0, pitch: 0 } }) }), 'ERR_BAD_VALUE', /gaze target \d+ is the sender itself/],
  ['second join', (c) => c.send({ type: MsgType.JOIN, payload: encodeJoin({ room: 'calm', name: 'X', position: [0, 0, 0], heading: 0 }) }), 'ERR_ALREADY_JOINED'],
  ['mouth of the wrong size', (c) => c.send({ type: MsgType.MOUTH, payload: new Uint8Array(MOUTH_BYTES + 1) }), 'ERR_BAD_PAYLOAD'],
  ['mouth with a bad vowel', (c) => c.send({ type: MsgType.MOUTH, payload: encodeMouth({ captureSample: 1, values: new Uint8Array(13), vowel: 0, level: 0 }).map((b, i) => (i === MOUTH_BYTES - 3 ? 9 : b)) }), 'ERR_BAD_PAYLOAD'], // the vowel byte (then level, pitch)
  ['empty audio', (c) => c.send({ type: MsgType.AUDIO, payload: new Uint8Array(4) }), 'ERR_BAD_PAYLOAD'],
  ['oversized audio', (c) => c.send({ type: MsgType.AUDIO, payload: new Uint8Array(4 + 1276) }), 'ERR_BAD_PAYLOAD'],
  ['oversized frame', (c) => c.sendRaw(new Uint8Array(4096)), 'ERR_FRAME_TOO_LARGE'],
  ['one AU twice in an expression', (c) => c.send({ type: MsgType.EXPRESSION, payload: Uint8Array.from([7, 255, 2, 12, 255, 12, 0, 0]) }), 'ERR_BAD_PAYLOAD'],
  ['presence with an unknown face style', (c) => c.send({ type: MsgType.PRESENCE, payload: Uint8Array.from([1, 2, 3, 99, 0]) }), 'ERR_BAD_VALUE'],
  ['presence with unknown flag bits', (c) => c.send({ type: MsgType.PRESENCE, payload: Uint8Array.from([1, 2, 3, 0, 0x80]) }), 'ERR_BAD_VALUE'],
  ['chat with a control character', (c) => c.send({ type: MsgType.CHAT, payload: Uint8Array.from([3, 0, 0x61, 0x1b, 0x62]) }), 'ERR_BAD_PAYLOAD'],
  ['chat over the length limit', (c) => c.send({ type: MsgType.CHAT, payload: Uint8Array.from([0xf5, 0x01, ...new Array(501).fill(0x61)]) }), 'ERR_BAD_PAYLOAD'],
  ['empty chat', (c) => c.send({ type: MsgType.CHAT, payload: Uint8Array.from([0, 0]) }), 'ERR_BAD_PAYLOAD'],
  ['reaction out of range', (c) => c.send({ type: MsgType.REACTION, payload: Uint8Array.from([200]) }), 'ERR_BAD_VALUE'],
];

for (const [what, send, code, message] of violations) {
  test(`violation (${what}) closes that client with ${code}; the room carries on`, async () => {
    await withServer({ maxFrameBytes: 2048 }, async (server) => {
      const [a, b] = await calmPair(server);
      const v = await clientFor(server);
      await v.join('calm', 'Mallory');
      send(v);
      await expectClosedWith(v, code);
      if (message) assert.match(v.errors.at(-1).message, message, 'the error names the rule');
      await a.waitFor(() => a.left().includes(v.welcome.selfId), 2000, 'PEER_LEFT of the violator');
      await assertPairHealthy(a, b);
      await assertPairHealthy(b, a);
    });
  });
}

test('messages before JOIN are refused with ERR_NOT_JOINED', async () => {
  await withServer({}, async (server) => {
    const v = await clientFor(server);
    v.send({ type: MsgType.STATE, payload: encodeState({ position: [0, 0, 0], heading: 0 }) });
    await expectClosedWith(v, 'ERR_NOT_JOINED');
  });
});

test('join validation: bad names, bad rooms, full rooms', async () => {
  await withServer({ maxUsersPerRoom: 2, maxNameLength: 8 }, async (server) => {
    const bad = async (room, name, code) => {
      const c = await clientFor(server);
      c.send({ type: MsgType.JOIN, payload: encodeJoin({ room, name, position: [0, 0, 0], heading: 0 }) });
      await expectClosedWith(c, code);
    };
    await bad('ok', '', 'ERR_NAME_INVALID');
    await bad('ok', 'ninechars', 'ERR_NAME_INVALID');
    await bad('no/slash', 'A', 'ERR_ROOM_INVALID');
    await bad(' untrimmed', 'A', 'ERR_ROOM_INVALID');
    const [a, b] = await calmPair(server);
    await bad('calm', 'Third', 'ERR_ROOM_FULL');
    await assertPairHealthy(a, b);
    assert.equal(server.rooms.rooms.get('calm').size, 2);
  });
});

test('rate limit: a flood is closed with ERR_RATE_LIMITED, others unaffected', async () => {
  await withServer({ maxMessagesPerSecond: 50, messageBurst: 20 }, async (server) => {
    const [a, b] = await calmPair(server);
    const v = await clientFor(server);
    await v.join('calm', 'Flood');
    const state = encodeState({ position: [0, 0, 0], heading: 0 });
    for (let i = 0; i < 200; i++) v.send({ type: MsgType.STATE, payload: state }); // 10x the burst, faster than any refill
    await expectClosedWith(v, 'ERR_RATE_LIMITED');
    await assertPairHealthy(a, b);
  });
});

test('join timeout closes idle connections with ERR_JOIN_TIMEOUT', async () => {
  await withServer({ joinTimeoutMs: 150 }, async (server) => {
    const v = await clientFor(server);
    await expectClosedWith(v, 'ERR_JOIN_TIMEOUT');
  });
});

test('bundling: many senders reach a recipient in few frames', async () => {
  await withServer({ bundleIntervalMs: 20 }, async (server) => {
    const r = await clientFor(server);
    await r.join('bundle', 'R');
    const senders = [];
    for (let i = 0; i < 8; i++) {
      const s = await clientFor(server);
      await s.join('bundle', `S${i}`);
      senders.push(s);
    }
    const framesBefore = server.stats.framesOut;
    const inBefore = server.stats.messagesIn;
    for (let k = 0; k < 5; k++) {
      for (const s of senders) s.send({ type: MsgType.STATE, payload: encodeState({ position: [k, 0, 0], heading: 0 }) });
      // Round by round: the next round goes once the server has taken this one.
      await waitUntil(() => server.stats.messagesIn >= inBefore + 8 * (k + 1), { everyMs: 1, what: `round ${k + 1} of 5 taken by the server` });
    }
    await r.waitFor(() => r.states().length >= 40, 3000, '40 relayed states');
    // 40 states to R (plus 40*7 among the senders) within a few ms: one frame per recipient per 20 ms.
    const frames = server.stats.framesOut - framesBefore;
    assert.ok(frames <= 9 * 4, `expected <= 36 frames for 9 recipients over ~2-3 intervals, got ${frames}`);
  });
});

test('a reader that stops reading is dropped with ERR_SLOW_CLIENT, memory bounded', async () => {
  await withServer({ hardBufferedBytes: 64 * 1024, softBufferedBytes: 16 * 1024, maxMessagesPerSecond: 100000, messageBurst: 100000 }, async (server) => {
    const [a, b] = await calmPair(server);
    const slow = await clientFor(server);
    await slow.join('calm', 'Slow');
    slow.ws._socket.pause(); // stop reading: the server's send buffer for it grows
    const big = new Uint8Array(1200);
    // 50 packets at a time, the next 50 once the server has taken them, until it drops the reader.
    // The kernel's socket buffers (autotuned, megabytes on loopback) fill before the server's own
    // send buffer grows at all: on a loaded machine that took more than 8 s at 20 a round.
    let taken = server.stats.messagesIn;
    await waitUntil(() => {
      if (server.stats.errors.ERR_SLOW_CLIENT) return true;
      if (server.stats.messagesIn >= taken) {
        for (let i = 0; i < 50; i++) a.send({ type: MsgType.AUDIO, payload: big });
        taken += 50;
      }
      return false;
    }, { timeoutMs: 30000, what: 'ERR_SLOW_CLIENT for the reader that stopped reading' });
    assert.equal(server.stats.errors.ERR_SLOW_CLIENT, 1);
    await a.waitFor(() => a.left().includes(slow.welcome.selfId), 3000, 'PEER_LEFT of the slow client');
    await assertPairHealthy(b, a);
  });
});

test('interest management: full rate near, reduced far, positions only for the far crowd, audio within hearing', async () => {
  // The server's clock is driven here: the reduced rates count in it, not in wall-clock time.
  const clock = { ms: 0 };
  await withServer({ nearRadiusM: 15, hearingRadiusM: 25, viewRangeM: 60, farStateIntervalMs: 200, crowdStateIntervalMs: 1000, farMouthDivisor: 3 }, async (server) => {
    const speaker = await clientFor(server);
    await speaker.join('crowd', 'Speaker', { position: [0, 0, 0], heading: 0 });
    const at = async (name, x) => { const c = await clientFor(server); await c.join('crowd', name, { position: [x, 0, 0], heading: 0 }); return c; };
    const near = await at('Near', 5);
    const hearing = await at('Hearing', 20);
    const far = await at('Far', 40);
    const crowd = await at('Crowd', 100);
    const sends = 30; // 30 states, 30 mouths and 30 audio packets, one of each every 20 ms: 0..580 ms
    const speakerId = speaker.welcome.selfId;
    for (let i = 0; i < sends; i++) {
      clock.ms = i * 20;
      const taken = server.stats.messagesIn + 3;
      speaker.send(
        { type: MsgType.STATE, payload: encodeState({ position: [0, 0, i * 0.01], heading: 0 }) },
        { type: MsgType.MOUTH, payload: new Uint8Array(MOUTH_BYTES) },
        { type: MsgType.AUDIO, payload: new Uint8Array(60) },
      );
      // The server reads the clock when it takes the frame: it must have taken it before the clock moves on.
      await waitUntil(() => server.stats.messagesIn >= taken, { everyMs: 1, what: `frame ${i + 1} of ${sends} taken by the server` });
    }
    // A last state at 1600 ms goes to everyone (a crowd-rate state), behind everything sent before
    // it in each recipient's ordered stream: once it has arrived, nothing else from above will.
    clock.ms = 1600;
    const last = (c) => c.states().some((s) => s.senderId === speakerId && s.heading === 1);
    speaker.send({ type: MsgType.STATE, payload: encodeState({ position: [0, 0, 0.3], heading: 1 }) });
    for (const [c, where] of [[near, 'near'], [hearing, 'hearing'], [far, 'far'], [crowd, 'crowd']]) {
      await c.waitFor(() => last(c), 3000, `the last state at ${where}`);
    }
    const count = (c, type) => c.ofType(type).filter((m) => decodeRelayed(m.payload).senderId === speakerId).length - (type === MsgType.STATE ? 1 : 0);
    assert.equal(count(near, MsgType.STATE), sends, 'near: every state');
    assert.equal(count(near, MsgType.MOUTH), sends);
    assert.equal(count(near, MsgType.AUDIO), sends);
    assert.equal(count(hearing, MsgType.AUDIO), sends, 'audio reaches 20 m (hearing radius 25 m)');
    assert.equal(count(far, MsgType.AUDIO), 0, 'no audio beyond the hearing radius');
    assert.equal(count(far, MsgType.STATE), 3, 'far: at most one state every 200 ms (at 0, 200 and 400 ms of 0..580)');
    assert.equal(count(far, MsgType.MOUTH), sends / 3, 'far: one mouth frame in three');
    assert.equal(count(crowd, MsgType.STATE), 1, 'crowd: at most one state every 1 s (at 0 ms of 0..580)');
    assert.equal(count(crowd, MsgType.MOUTH), 0);
    assert.equal(count(crowd, MsgType.AUDIO), 0);
  }, { now: () => clock.ms });
});

test('test switch testDropAudioFraction drops that share of audio packets, nothing else', async () => {
  const clock = { ms: 0 };
  await withServer({ testDropAudioFraction: 0.5 }, async (server) => {
    const [a, b] = await calmPair(server);
    for (let i = 0; i < 200; i++) {
      a.send({ type: MsgType.AUDIO, payload: new Uint8Array(40) });
      if (i % 50 === 49) clock.ms += 30; // 30 ms pass for the rate limit between bursts of 50
    }
    // A state after the audio, in the same ordered stream to B: once it is there, all the audio is.
    const before = b.states().length;
    a.send({ type: MsgType.STATE, payload: encodeState({ position: [1, 0, 1], heading: 0 }) });
    await b.waitFor(() => b.states().slice(before).some((s) => s.senderId === a.welcome.selfId), 3000, 'the state sent after the audio');
    const got = b.ofType(MsgType.AUDIO).length;
    assert.equal(got + server.stats.audioDroppedByTest, 200);
    assert.ok(got > 60 && got < 140, `about half of 200 delivered: ${got}`);
  }, { now: () => clock.ms });
});
