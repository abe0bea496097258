import test from 'node:test';
import assert from 'node:assert/strict';
import {
  MsgType, PROTOCOL_VERSION, ProtocolError, STATE_BYTES, GAZE_BYTES, GAZE_AHEAD, GAZE_MAX_YAW_DEG, GAZE_MAX_PITCH_DEG, checkGaze, ErrorCode, ErrorCodeByStatus, DEFAULT_LIMITS, HEARING_RADIUS_M,
  encodeFrame, decodeFrame, encodeMessage, encodeJoin, decodeJoin, encodeWelcome, decodeWelcome,
  encodeState, decodeState, encodeExpression, decodeExpression, encodeRelayed, decodeRelayed,
  encodeError, decodeError, encodePeerLeft, decodePeerLeft, normaliseName, isValidRoomName,
  encodePresence, decodePresence, encodeChat, decodeChat, encodeReaction, decodeReaction, checkChatText,
  encodePeerJoined, decodePeerJoined, PresenceFlag, REACTIONS, MAX_CHAT_CHARS, ByteWriter,
  normaliseRoomName, MAX_ROOM_NAME_BYTES,
} from '../../protocol/wire.js';
import { clusterSubjects, roomSubjectToken } from '../../protocol/cluster.js';
import { DEFAULT_LOOK, FACE_STYLES, normaliseLook, starterLook } from '../../protocol/look.js';

const user = (id, name) => ({ id, name, position: [1.5, 0, -2.25], heading: 0.5, expression: { emotion: 3, intensity: 1, aus: {} } });

test('JOIN round-trips, byte layout as documented', () => {
  const p = encodeJoin({ room: 'r1', name: 'Aiko', position: [1, 2, 3], heading: -1, expression: { emotion: 1, intensity: 0.5 }, profileId: 'p7' });
  // str8 "r1" (3) + str8 "Aiko" (5) + 16 state + emotion, intensity, AU count, balloon count,
  // label "" (5) + profileId "p7" (3) + passcode "" (1) + resumeToken "" (1) + profileProof "" (1)
  // + look and presence flags (5)
  assert.equal(p.length, 3 + 5 + 16 + 5 + 3 + 1 + 1 + 1 + 5);
  assert.deepEqual([...p.subarray(0, 3)], [2, 0x72, 0x31]);
  const j = decodeJoin(p);
  assert.equal(j.room, 'r1');
  assert.equal(j.name, 'Aiko');
  assert.deepEqual(j.position, [1, 2, 3]);
  assert.equal(j.heading, -1);
  assert.equal(j.expression.emotion, 1);
  assert.equal(j.expression.intensity, 128 / 255);
  assert.equal(j.profileId, 'p7');
  assert.equal(j.passcode, '');
  assert.equal(j.resumeToken, '');
  assert.equal(j.profileProof, '');
  assert.deepEqual(j.look, DEFAULT_LOOK, 'a JOIN encoded without a look carries the default');
  assert.equal(j.muted, false);
  const look = { balloonColor: '#12ab9f', faceStyle: 'cartoon-blue' };
  const withLook = encodeJoin({ room: 'r1', name: 'Aiko', position: [1, 2, 3], heading: -1, look, muted: true });
  assert.deepEqual([...withLook.subarray(withLook.length - 5)], [0x12, 0xab, 0x9f, FACE_STYLES.indexOf('cartoon-blue'), PresenceFlag.MUTED]);
  assert.deepEqual({ look: decodeJoin(withLook).look, muted: decodeJoin(withLook).muted }, { look, muted: true });
  assert.equal(decodeJoin(encodeJoin({ room: 'r', name: 'A', position: [0, 0, 0], heading: 0, profileProof: 'x'.repeat(43) })).profileProof, 'x'.repeat(43));
});

test('WELCOME carries every user with name, position, heading and emotion', () => {
  const users = [user(7, 'Aiko'), user(9, 'Ben 🎈')];
  const w = decodeWelcome(encodeWelcome({ selfId: 9, serverTimeMs: 1234.5, bundleIntervalMs: 20, maxUsersPerRoom: 256, users }));
  assert.equal(w.selfId, 9);
  assert.equal(w.serverTimeMs, 1234.5);
  assert.equal(w.users.length, 2);
  assert.equal(w.users[1].name, 'Ben 🎈');
  assert.deepEqual(w.users[0].position, [1.5, 0, -2.25]);
  assert.equal(w.users[0].expression.emotion, 3);
  assert.equal(w.hearingRadiusM, HEARING_RADIUS_M, 'a WELCOME encoded without a radius carries the default');
});

test('WELCOME carries the hearing radius (f32 metres after maxUsersPerRoom), range-checked', () => {
  assert.equal(HEARING_RADIUS_M, 25);
  assert.equal(DEFAULT_LIMITS.hearingRadiusM, HEARING_RADIUS_M, 'the server default is the one constant');
  const m = { selfId: 1, serverTimeMs: 0, bundleIntervalMs: 20, maxUsersPerRoom: 256, hearingRadiusM: 12.5, users: [], resumeToken: 'r', mediaToken: 'm' };
  const p = encodeWelcome(m);
  // selfId 4 + serverTime 8 + bundle 2 + max users 2 + radius 4 + count 2 + two str8 of 1 byte (2 each)
  assert.equal(p.length, 4 + 8 + 2 + 2 + 4 + 2 + 2 + 2);
  const radiusAt = 4 + 8 + 2 + 2;
  assert.equal(new DataView(p.buffer, p.byteOffset).getFloat32(radiusAt, true), 12.5);
  const w = decodeWelcome(p);
  assert.deepEqual(w, { selfId: 1, serverTimeMs: 0, bundleIntervalMs: 20, maxUsersPerRoom: 256, hearingRadiusM: 12.5, users: [], resumeToken: 'r', mediaToken: 'm' });
  // f32 on the wire: a radius that is not a binary fraction comes back rounded to 24 bits.
  assert.equal(decodeWelcome(encodeWelcome({ ...m, hearingRadiusM: 30.1 })).hearingRadiusM, Math.fround(30.1));
  for (const bad of [0, -1, NaN, Infinity]) {
    assert.throws(() => encodeWelcome({ ...m, hearingRadiusM: bad }), (e) => e instanceof RangeError && e.message === `hearing radius ${bad} m is not a finite number > 0`, String(bad));
    const forged = Uint8Array.from(p);
    new DataView(forged.buffer).setFloat32(radiusAt, bad, true);
    assert.equal(code(() => decodeWelcome(forged)), 'ERR_BAD_VALUE', `a received radius of ${bad}`);
  }
  assert.equal(code(() => decodeWelcome(p.subarray(0, radiusAt + 2))), 'ERR_BAD_PAYLOAD', 'truncated inside the radius');
});

test('frames bundle several messages and split back exactly', () => {
  const a = encodeMessage(MsgType.STATE, encodeState({ position: [0, 0, 1], heading: 2 }));
  const b = encodeMessage(MsgType.PEER_LEFT, encodePeerLeft(42));
  const frame = encodeFrame([a, b]);
  assert.equal(frame[0], PROTOCOL_VERSION);
  assert.equal(frame.length, 1 + 3 + 22 + 3 + 4);
  const msgs = decodeFrame(frame);
  assert.deepEqual(msgs.map((m) => m.type), [MsgType.STATE, MsgType.PEER_LEFT]);
  assert.deepEqual(decodeState(msgs[0].payload), { position: [0, 0, 1], heading: 2, gaze: { target: null, yaw: 0, pitch: 0 } });
  assert.equal(decodePeerLeft(msgs[1].payload), 42);
});

test('relayed messages carry the sender id the server wrote', () => {
  const payload = encodeExpression({ emotion: 5, intensity: 1, aus: { AU1: 1, AU26: 0.4 } });
  const msg = encodeRelayed(MsgType.EXPRESSION, 0xdeadbeef, payload);
  const [{ type, payload: p }] = decodeFrame(encodeFrame([msg]));
  assert.equal(type, MsgType.EXPRESSION);
  const r = decodeRelayed(p);
  assert.equal(r.senderId, 0xdeadbeef);
  const e = decodeExpression(r.payload);
  assert.equal(e.emotion, 5);
  assert.equal(e.aus.AU1, 1);
  assert.equal(e.aus.AU26, 102 / 255);
});

test('STATE carries the gaze in 6 bytes: target id (0 = nobody), yaw and pitch in whole degrees', () => {
  assert.equal(STATE_BYTES, 16 + GAZE_BYTES);
  assert.equal(GAZE_BYTES, 6);
  const p = encodeState({ position: [1, 2, 3], heading: 0.5, gaze: { target: 0x00100007, yaw: -27.4, pitch: 4.6 } });
  assert.equal(p.length, 22);
  // bytes 16..19 the target (u32 LE), 20 yaw (i8), 21 pitch (i8)
  assert.deepEqual([...p.subarray(16)], [0x07, 0, 0x10, 0, 0x100 - 27, 5]);
  assert.deepEqual(decodeState(p).gaze, { target: 0x00100007, yaw: -27, pitch: 5 });
  // no gaze given: ahead, nobody
  assert.deepEqual(decodeState(encodeState({ position: [0, 0, 0], heading: 0 })).gaze, GAZE_AHEAD);
  // the encoder clamps to the limits; the decoder refuses what is past them
  assert.deepEqual(decodeState(encodeState({ position: [0, 0, 0], heading: 0, gaze: { target: null, yaw: 200, pitch: -100 } })).gaze,
    { target: null, yaw: GAZE_MAX_YAW_DEG, pitch: -GAZE_MAX_PITCH_DEG });
  const forged = (yaw, pitch) => { const f = Uint8Array.from(p); f[20] = yaw & 0xff; f[21] = pitch & 0xff; return f; };
  const message = (fn) => { try { fn(); } catch (e) { return `${e.code} ${e.detail}`; } return 'no error'; };
  assert.equal(message(() => decodeState(forged(91, 0))), 'ERR_BAD_VALUE gaze yaw 91 degrees, allowed -90..90');
  assert.equal(message(() => decodeState(forged(-128, 0))), 'ERR_BAD_VALUE gaze yaw -128 degrees, allowed -90..90');
  assert.equal(message(() => decodeState(forged(0, 61))), 'ERR_BAD_VALUE gaze pitch 61 degrees, allowed -60..60');
  assert.deepEqual(decodeState(forged(-90, -60)).gaze, { target: 0x00100007, yaw: -90, pitch: -60 });
  assert.equal(message(() => decodeState(p.subarray(0, 21))), 'ERR_BAD_PAYLOAD STATE payload of 21 bytes, expected 22');
  // nobody looks at themselves
  assert.equal(message(() => checkGaze({ target: 7, yaw: 0, pitch: 0 }, 7)), 'ERR_BAD_VALUE gaze target 7 is the sender itself');
  assert.equal(message(() => checkGaze({ target: 8, yaw: 0, pitch: 0 }, 7)), 'no error');
  assert.equal(message(() => checkGaze(GAZE_AHEAD, 7)), 'no error');
  assert.throws(() => encodeState({ position: [0, 0, 0], heading: 0, gaze: { target: -1, yaw: 0, pitch: 0 } }), /gaze target -1 is not a user id/);
  assert.throws(() => encodeState({ position: [0, 0, 0], heading: 0, gaze: { target: null, yaw: NaN, pitch: 0 } }), /not a direction/);
});

const code = (fn) => { try { fn(); } catch (e) { assert.ok(e instanceof ProtocolError, e.message); return e.code; } return 'no error'; };

test('malformed frames give stable codes', () => {
  assert.equal(code(() => decodeFrame(new Uint8Array([]))), 'ERR_MALFORMED_FRAME');
  assert.equal(code(() => decodeFrame(new Uint8Array([PROTOCOL_VERSION, 5]))), 'ERR_MALFORMED_FRAME');
  assert.equal(code(() => decodeFrame(new Uint8Array([PROTOCOL_VERSION + 1, 5, 0, 0]))), 'ERR_UNSUPPORTED_VERSION');
  assert.equal(code(() => decodeFrame(new Uint8Array([1, 5, 0, 0]))), 'ERR_UNSUPPORTED_VERSION', 'version 1 clients are refused');
  // declares 16 payload bytes, carries 2
  assert.equal(code(() => decodeFrame(new Uint8Array([PROTOCOL_VERSION, 5, 16, 0, 1, 2]))), 'ERR_MALFORMED_FRAME');
  // a valid message followed by 2 stray bytes
  assert.equal(code(() => decodeFrame(new Uint8Array([PROTOCOL_VERSION, 4, 4, 0, 1, 0, 0, 0, 9, 9]))), 'ERR_MALFORMED_FRAME');
  assert.equal(code(() => decodeState(new Uint8Array(15))), 'ERR_BAD_PAYLOAD');
  assert.equal(code(() => decodeState(new Uint8Array(16))), 'ERR_BAD_PAYLOAD', 'a version-4 STATE without the gaze');
  assert.equal(code(() => decodeState(new Uint8Array(23))), 'ERR_BAD_PAYLOAD');
  assert.equal(code(() => decodeJoin(new Uint8Array([200, 1, 2]))), 'ERR_BAD_PAYLOAD');
  assert.equal(code(() => decodeJoin(new Uint8Array([2, 0xff, 0xfe, 0]))), 'ERR_BAD_PAYLOAD'); // invalid UTF-8
});

test('error codes: table is consistent and messages survive the wire', () => {
  const ids = new Set();
  for (const [name, e] of Object.entries(ErrorCode)) {
    assert.ok(!ids.has(e.id), `duplicate id ${e.id}`);
    ids.add(e.id);
    assert.ok(e.status === 1009 || (e.status >= 4000 && e.status < 5000), name);
    assert.equal(ErrorCodeByStatus[e.status], name);
  }
  const d = decodeError(encodeError('ERR_ROOM_FULL', '256 of 256'));
  assert.equal(d.code, 'ERR_ROOM_FULL');
  assert.equal(d.message, 'ERR_ROOM_FULL: 256 of 256');
  const long = decodeError(encodeError('ERR_BAD_PAYLOAD', 'é'.repeat(400)));
  assert.ok(long.message.startsWith('ERR_BAD_PAYLOAD: éé'));
});

test('names and room names are validated', () => {
  assert.equal(normaliseName('  Aiko  '), 'Aiko');
  assert.equal(normaliseName(''), null);
  assert.equal(normaliseName('a'.repeat(33)), null);
  assert.equal(normaliseName('🎈'.repeat(32)), '🎈'.repeat(32));
  assert.equal(normaliseName('bad\u0007bell'), null);
  assert.equal(isValidRoomName('team-1_a'), true);
  assert.equal(isValidRoomName('x'.repeat(65)), false);
  assert.equal(isValidRoomName('<script>'), false);
});

test('room names in any script: NFC, trimmed, spaces inside, shortened with a notice, other characters named', () => {
  for (const ok of ['日本語の部屋', 'café', 'Δωμάτιο', 'комната 2', 'a b', 'team-1_a']) assert.equal(isValidRoomName(ok), true, ok);
  assert.deepEqual(normaliseRoomName('  e\u0301te\u0301   en  plein air '), { room: '\u00e9t\u00e9 en plein air', shortened: false });
  assert.equal(isValidRoomName('e\u0301te\u0301'), false, 'not in NFC: the canonical form is what travels');
  const long = normaliseRoomName('部'.repeat(80));
  assert.equal(long.shortened, true);
  assert.equal([...long.room].length, 64, 'at most 64 characters');
  assert.ok(new TextEncoder().encode(normaliseRoomName('𠀋'.repeat(64)).room).length <= MAX_ROOM_NAME_BYTES, 'and at most MAX_ROOM_NAME_BYTES bytes');
  assert.match(normaliseRoomName('a/b').error, /not "\/"/);
  assert.match(normaliseRoomName('tab\there').error, /U\+0009/);
  assert.match(normaliseRoomName('   ').error, /enter a room name/);
  for (const bad of ['a.b', 'a?b', 'x#1', '100%', 'a\\b']) assert.equal(isValidRoomName(bad), false, bad);
});

test('cluster subjects: one token per room, plain names as they are, others hex-coded, never two rooms on one subject', () => {
  assert.equal(clusterSubjects.room('team-1'), 'cs.team-1');
  assert.equal(roomSubjectToken('日本'), '~e697a5e69cac');
  const names = ['a b', 'a_b', 'ab', '~61', 'é', 'e\u0301'.normalize('NFC')];
  const tokens = names.map(roomSubjectToken);
  for (const t of tokens) assert.match(t, /^[A-Za-z0-9_~-]+$/, 'no dot, space or wildcard');
  assert.equal(new Set(tokens).size, new Set(names).size);
});

test('MOUTH and AUDIO layouts', async () => {
  const { encodeMouth, decodeMouth, encodeAudio, decodeAudio, MOUTH_BYTES } = await import('../../protocol/wire.js');
  const m = encodeMouth({ captureSample: 0xfffffff0, values: Array.from({ length: 13 }, (_, i) => i * 19), vowel: 4, level: 200, pitch: 137 });
  assert.equal(m.length, MOUTH_BYTES);
  assert.equal(MOUTH_BYTES, 20);
  const d = decodeMouth(m);
  assert.equal(d.captureSample, 0xfffffff0);
  assert.deepEqual([...d.values], Array.from({ length: 13 }, (_, i) => i * 19));
  assert.equal(d.vowel, 4);
  assert.equal(d.level, 200);
  assert.equal(d.pitch, 137);
  // without a pitch: OFF (the sender does not share its prosody)
  assert.equal(decodeMouth(encodeMouth({ captureSample: 1, values: new Uint8Array(13), vowel: 0, level: 0 })).pitch, 0);
  assert.throws(() => decodeMouth(m.subarray(0, MOUTH_BYTES - 1)), /ERR_BAD_PAYLOAD/);
  const a = decodeAudio(encodeAudio({ captureSample: 320, opus: new Uint8Array([1, 2, 3]) }));
  assert.equal(a.captureSample, 320);
  assert.deepEqual([...a.opus], [1, 2, 3]);
  assert.throws(() => decodeAudio(new Uint8Array(4)), /ERR_BAD_PAYLOAD/);
  assert.throws(() => encodeAudio({ captureSample: 0, opus: new Uint8Array(0) }), RangeError);
});

test('EXPRESSION carries a custom balloon reaction, range-checked', async () => {
  const { encodeExpression, decodeExpression, ProtocolError: PE } = await import('../../protocol/wire.js');
  const balloon = { scale: 1.5, scaleTimeS: 2, tint: '#e01e1e', tintAmount: 0.8, bounceAmplitudeM: 0.3, bounceHz: 2, swayPitchDeg: 10, swayRollDeg: 5, swayHz: 1, tiltForwardDeg: -4, yawAwayDeg: 20, shiverAmplitudeM: 0.01, shiverHz: 9, sinkM: 0.1 };
  const e = decodeExpression(encodeExpression({ emotion: 7, intensity: 1, aus: { AU12: 1 }, balloon }));
  assert.equal(e.balloon.tint, '#e01e1e');
  for (const [k, v] of Object.entries(balloon)) if (k !== 'tint') assert.ok(Math.abs(e.balloon[k] - v) < 1e-5, k);
  assert.equal(decodeExpression(encodeExpression({ emotion: 1, intensity: 1 })).balloon, null);
  assert.throws(() => decodeExpression(encodeExpression({ emotion: 1, intensity: 1, balloon: { ...balloon, scale: 50 } })), (err) => err instanceof PE && err.code === 'ERR_BAD_VALUE');
});

// Issue 16 item 10: 255 copies of AU12 in one EXPRESSION were accepted.
test('a custom emotion travels with its name (at most 32 characters, no control characters)', () => {
  const e = decodeExpression(encodeExpression({ emotion: 9, intensity: 1, aus: { AU12: 1 }, label: 'くすくす笑い' }));
  assert.equal(e.label, 'くすくす笑い');
  assert.equal(decodeExpression(encodeExpression({ emotion: 1, intensity: 1 })).label, '');
  assert.equal([...decodeExpression(encodeExpression({ emotion: 9, intensity: 1, label: 'x'.repeat(40) })).label].length, 32, 'the sender cuts it to 32');
  const forged = Uint8Array.from([9, 255, 0, 0, 2, 0x61, 0x07]);
  assert.throws(() => decodeExpression(forged), (err) => err.code === 'ERR_BAD_VALUE');
});

test('an EXPRESSION naming one AU twice is ERR_BAD_PAYLOAD', () => {
  const once = encodeExpression({ emotion: 7, intensity: 1, aus: { AU12: 1, AU6: 0.5 } });
  assert.deepEqual(Object.keys(decodeExpression(once).aus), ['AU12', 'AU6']);
  // emotion, intensity, count 3, then AU12 twice
  const twice = Uint8Array.from([7, 255, 3, 12, 255, 6, 128, 12, 10, 0]);
  assert.throws(() => decodeExpression(twice), (e) => e instanceof ProtocolError && e.code === 'ERR_BAD_PAYLOAD' && /AU12 appears more than once/.test(e.message));
});

test('docs/protocol.md lists every error code with its id and close status', async () => {
  const { readFile } = await import('node:fs/promises');
  const doc = await readFile(new URL('../../docs/protocol.md', import.meta.url), 'utf8');
  for (const [name, e] of Object.entries(ErrorCode)) {
    assert.match(doc, new RegExp(`^\\| ${name} \\| ${e.id} \\| ${e.status} \\|`, 'm'), `${name} row in the error table`);
  }
});

test('user records carry the look and the mute state; PRESENCE is 5 bytes, range-checked', () => {
  const look = { balloonColor: '#e8716d', faceStyle: 'cartoon-clown' };
  const u = decodePeerJoined(encodePeerJoined({ ...user(4, 'Aiko'), look, muted: true }));
  assert.deepEqual(u.look, look);
  assert.equal(u.muted, true);
  const w = decodeWelcome(encodeWelcome({ selfId: 9, serverTimeMs: 0, bundleIntervalMs: 20, maxUsersPerRoom: 256, users: [{ ...user(9, 'Ben'), look, muted: false }] }));
  assert.deepEqual([w.users[0].look, w.users[0].muted], [look, false]);
  const p = encodePresence({ look: { balloonColor: '#5AA9E6', faceStyle: 'neutral' }, muted: false });
  assert.deepEqual([...p], [0x5a, 0xa9, 0xe6, 0, 0]);
  assert.deepEqual(decodePresence(p), { look: { balloonColor: '#5aa9e6', faceStyle: 'neutral' }, muted: false });
  const code = (bytes) => { try { decodePresence(Uint8Array.from(bytes)); return 'ok'; } catch (e) { return e.code; } };
  assert.equal(code([1, 2, 3, FACE_STYLES.length, 0]), 'ERR_BAD_VALUE', 'an unknown face style');
  assert.equal(code([1, 2, 3, 0, 2]), 'ERR_BAD_VALUE', 'an unknown flag bit');
  assert.equal(code([1, 2, 3, 0]), 'ERR_BAD_PAYLOAD', 'truncated');
  assert.equal(code([1, 2, 3, 0, 0, 0]), 'ERR_BAD_PAYLOAD', 'trailing bytes');
});

test('looks: only #rrggbb and known styles; a starter look is never the clown', () => {
  assert.deepEqual(normaliseLook({ balloonColor: '#ABCDEF', faceStyle: 'cartoon' }), { balloonColor: '#abcdef', faceStyle: 'cartoon' });
  for (const bad of [null, 'x', {}, { balloonColor: 'red', faceStyle: 'cartoon' }, { balloonColor: '#abc', faceStyle: 'cartoon' }, { balloonColor: '#abcdef', faceStyle: 'robot' }]) {
    assert.equal(normaliseLook(bad), null, JSON.stringify(bad));
  }
  const styles = new Set();
  for (let i = 0; i < 100; i++) styles.add(starterLook(() => i / 100).faceStyle);
  assert.ok(!styles.has('cartoon-clown'));
  assert.ok(styles.size >= 2, 'a starter look varies');
});

test('CHAT: trimmed NFC text of 1..MAX_CHAT_CHARS characters, no control characters; REACTION: an index', () => {
  assert.equal(decodeChat(encodeChat('  こんにちは、みなさん  ')), 'こんにちは、みなさん');
  assert.equal(decodeChat(encodeChat('e\u0301')), '\u00e9', 'NFC');
  assert.equal(decodeChat(encodeChat('x'.repeat(MAX_CHAT_CHARS))).length, MAX_CHAT_CHARS);
  assert.match(checkChatText('x'.repeat(MAX_CHAT_CHARS + 1)).error, new RegExp(`${MAX_CHAT_CHARS + 1} characters long; the limit is ${MAX_CHAT_CHARS}`));
  assert.throws(() => encodeChat('   '), /empty/);
  const raw = (s) => new ByteWriter(8).str16(s).finish();
  const code = (p) => { try { decodeChat(p); return 'ok'; } catch (e) { return e.code; } };
  assert.equal(code(raw('a\u0007b')), 'ERR_BAD_PAYLOAD', 'a control character');
  assert.equal(code(raw(' padded')), 'ERR_BAD_PAYLOAD', 'not in its checked form');
  assert.equal(code(raw('y'.repeat(MAX_CHAT_CHARS + 1))), 'ERR_BAD_PAYLOAD', 'too long');
  assert.equal(code(raw('')), 'ERR_BAD_PAYLOAD', 'empty');
  assert.equal(code(Uint8Array.from([5, 0, 0x61])), 'ERR_BAD_PAYLOAD', 'truncated');
  assert.equal(code(Uint8Array.from([1, 0, 0xff])), 'ERR_BAD_PAYLOAD', 'not UTF-8');
  for (const e of REACTIONS) assert.equal(decodeReaction(encodeReaction(e)), e);
  assert.throws(() => decodeReaction(Uint8Array.from([REACTIONS.length])), (e) => e.code === 'ERR_BAD_VALUE');
  assert.throws(() => encodeReaction('🍕'), RangeError);
});
