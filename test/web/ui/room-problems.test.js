import test from 'node:test';
import assert from 'node:assert/strict';
import { statusText, ROOM_PROBLEMS } from '../../../web/ui/room-problems.js';
import { ErrorCode } from '../../../protocol/wire.js';

test('the banner speaks plain words, never a code or a limit\'s name', () => {
  assert.equal(statusText({ connected: true, reconnectInMs: 0, error: null }), null);
  const lost = statusText({ connected: false, reconnectInMs: 1500, error: 'the server stopped answering' });
  assert.equal(lost, 'Connection lost. Trying again in 1.5 s…');
  const full = statusText({ connected: false, reconnectInMs: 4000, error: 'room has reached maxUsersPerRoom: 50 of 50', code: 'ERR_ROOM_FULL' });
  assert.equal(full, 'This room is full. Trying again in 4.0 s…');
  const refused = statusText({ connected: false, reconnectInMs: -1, error: 'name is empty, too long or has control characters', code: 'ERR_NAME_INVALID' });
  assert.match(refused, /^Cannot join\. That name cannot be used/);
  assert.match(statusText({ connected: false, reconnectInMs: -1, error: 'x', code: 'ERR_SOMETHING_NEW' }), /Reload the page/);
  for (const s of [lost, full, refused]) assert.doesNotMatch(s, /ERR_|max[A-Z]|\bframe\b|maxUsers/);
  // Every phrase is about a code the relay really sends.
  for (const code of Object.keys(ROOM_PROBLEMS)) assert.ok(ErrorCode[code], code);
});
