import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { ProfileStore, PROFILE_ID_RE } from '../../signaling-server/profiles/store.js';
import { ProfileError } from '../../protocol/profile-format.js';

const code = (c) => (e) => e instanceof ProfileError && e.code === c;
const tmp = () => mkdtempSync(path.join(os.tmpdir(), 'profiles-'));

test('WAL journal and FULL sync on a file database', () => {
  const dir = tmp();
  const store = new ProfileStore(path.join(dir, 'sub/p.sqlite'));
  assert.equal(store.db.pragma('journal_mode', { simple: true }), 'wal');
  assert.equal(store.db.pragma('synchronous', { simple: true }), 2);
  store.close();
  rmSync(dir, { recursive: true, force: true });
});

test('create, read, update with the token, delete', () => {
  let t = 1000;
  const store = new ProfileStore(':memory:', { now: () => t++ });
  const { id, token, version } = store.create({ name: 'Aiko', avatar: { kind: 'cartoon', style: 'cartoon' }, speaker: '{"weightSet":12}' });
  assert.match(id, PROFILE_ID_RE);
  assert.equal(version, 1);
  assert.equal(token.length, 43);
  const meta = store.meta(id);
  assert.deepEqual({ ...meta }, { id, name: 'Aiko', avatar: { kind: 'cartoon', style: 'cartoon' }, version: 1, createdAt: 1000, updatedAt: 1000, listed: false, hasFace: false, texture: null, expressions: null, balloon: null, speaker: { weightSet: 12 }, look: null, vrm: null });
  assert.deepEqual(store.update(id, token, { name: 'Aiko 2', balloon: '{"x":1}' }), { version: 2 });
  assert.equal(store.meta(id).name, 'Aiko 2');
  assert.deepEqual(store.meta(id).balloon, { x: 1 });
  assert.equal(store.meta(id).updatedAt, 1001);
  assert.throws(() => store.update(id, 'wrong-token-wrong-token', { name: 'x' }), code('ERR_FORBIDDEN'));
  assert.throws(() => store.update(id, null, { name: 'x' }), code('ERR_UNAUTHORIZED'));
  assert.throws(() => store.update(id, token, { name: 'x' }, { ifVersion: 1 }), code('ERR_VERSION_CONFLICT'));
  assert.equal(store.meta(id).name, 'Aiko 2', 'a refused update changes nothing');
  store.delete(id, token);
  assert.equal(store.meta(id), null);
  assert.throws(() => store.delete(id, token), code('ERR_NOT_FOUND'));
  store.close();
});

test('a failing cross-field check rolls the whole update back', () => {
  const store = new ProfileStore(':memory:');
  const { id, token } = store.create({ name: 'A', avatar: { kind: 'photo' } });
  assert.throws(() => store.update(id, token, { name: 'B', face: '{}' }, { check() { throw new ProfileError('ERR_FACE_MISSING'); } }), code('ERR_FACE_MISSING'));
  const m = store.meta(id);
  assert.equal(m.name, 'A');
  assert.equal(m.hasFace, false);
  assert.equal(m.version, 1);
  store.close();
});

test('list: listed profiles only, most recent first, paginated, with the total', () => {
  let t = 0;
  const store = new ProfileStore(':memory:', { now: () => t++ });
  const ids = ['a', 'b', 'c'].map((n) => store.create({ name: n, avatar: { kind: 'cartoon', style: 'cartoon' }, listed: true }).id);
  const hidden = store.create({ name: 'hidden', avatar: { kind: 'cartoon', style: 'cartoon' } });
  const { total, profiles } = store.list({ limit: 2 });
  assert.equal(total, 3);
  assert.deepEqual(profiles.map((p) => p.id), [ids[2], ids[1]]);
  assert.deepEqual(store.list({ limit: 2, offset: 2 }).profiles.map((p) => p.name), ['a']);
  assert.equal(store.meta(hidden.id).listed, false, 'unlisted by default, reachable by its id');
  store.update(hidden.id, hidden.token, { listed: true });
  assert.equal(store.list({ limit: 1 }).profiles[0].id, hidden.id);
  assert.equal(store.list().total, 4);
  store.close();
});

test('quota: count and bytes are checked in the transaction of the write (ERR_QUOTA), a refused write changes nothing', () => {
  const store = new ProfileStore(':memory:');
  const cartoon = { name: 'a', avatar: { kind: 'cartoon', style: 'cartoon' } };
  store.create(cartoon, { maxProfiles: 2 });
  store.create(cartoon, { maxProfiles: 2 });
  assert.throws(() => store.create(cartoon, { maxProfiles: 2 }), (e) => code('ERR_QUOTA')(e) && /3 profiles, the server holds at most 2/.test(e.message));
  assert.equal(store.usage().count, 2);
  const before = store.usage().bytes;
  assert.ok(before > 0);
  const big = { ...cartoon, speaker: JSON.stringify({ x: 'y'.repeat(5000) }) };
  assert.throws(() => store.create(big, { maxTotalBytes: before + 1000 }), code('ERR_QUOTA'));
  assert.equal(store.usage().bytes, before);
  const { id, token } = store.create(cartoon);
  const mid = store.usage().bytes;
  assert.throws(() => store.update(id, token, { speaker: big.speaker }, { quota: { maxTotalBytes: mid + 1000 } }), code('ERR_QUOTA'));
  assert.equal(store.meta(id).speaker, null, 'the update was rolled back');
  assert.equal(store.meta(id).version, 1);
  store.close();
});

test('schema 1 databases are migrated: their profiles become unlisted', () => {
  const dir = tmp();
  const file = path.join(dir, 'v1.sqlite');
  const store = new ProfileStore(file);
  store.create({ name: 'old', avatar: { kind: 'cartoon', style: 'cartoon' }, listed: true });
  // Turn it back into a version 1 database (no listed column).
  store.db.exec('DROP INDEX profiles_listed; ALTER TABLE profiles DROP COLUMN listed');
  store.db.pragma('user_version = 1');
  store.close();
  const reopened = new ProfileStore(file);
  assert.equal(reopened.db.pragma('user_version', { simple: true }), 4);
  assert.equal(reopened.usage().count, 1);
  assert.equal(reopened.list().total, 0);
  reopened.close();
  rmSync(dir, { recursive: true, force: true });
});

test('schema 2 databases get the look column; their profiles have no look', () => {
  const dir = tmp();
  const file = path.join(dir, 'v2.sqlite');
  const store = new ProfileStore(file);
  const { id, token } = store.create({ name: 'old', avatar: { kind: 'cartoon', style: 'cartoon' }, look: '{"balloonColor":"#3366cc","faceStyle":"neutral"}' });
  assert.deepEqual(store.meta(id).look, { balloonColor: '#3366cc', faceStyle: 'neutral' });
  store.db.exec('ALTER TABLE profiles DROP COLUMN look');
  store.db.pragma('user_version = 2');
  store.close();
  const reopened = new ProfileStore(file);
  assert.equal(reopened.db.pragma('user_version', { simple: true }), 4);
  assert.equal(reopened.meta(id).look, null);
  reopened.update(id, token, { look: '{"balloonColor":"#aa0000","faceStyle":"cartoon"}' });
  assert.deepEqual(reopened.meta(id).look, { balloonColor: '#aa0000', faceStyle: 'cartoon' });
  reopened.close();
  rmSync(dir, { recursive: true, force: true });
});

test('schema 3 databases get the vrm columns; a VRM is stored and removed with the token', () => {
  const dir = tmp();
  const file = path.join(dir, 'v3.sqlite');
  const store = new ProfileStore(file);
  const { id, token } = store.create({ name: 'old', avatar: { kind: 'cartoon', style: 'cartoon' } });
  store.db.exec('ALTER TABLE profiles DROP COLUMN vrm');
  store.db.exec('ALTER TABLE profiles DROP COLUMN vrm_info');
  store.db.pragma('user_version = 3');
  store.close();
  const reopened = new ProfileStore(file);
  assert.equal(reopened.db.pragma('user_version', { simple: true }), 4);
  assert.equal(reopened.meta(id).vrm, null);
  const bytes = Uint8Array.from([1, 2, 3]);
  assert.throws(() => reopened.setVrm(id, 'wrong-token-wrong-token', { bytes, info: {} }), code('ERR_FORBIDDEN'));
  assert.deepEqual(reopened.setVrm(id, token, { bytes, info: { vertices: 3 } }), { version: 2 });
  assert.deepEqual(reopened.meta(id).vrm, { vertices: 3 });
  assert.deepEqual([...reopened.vrm(id).bytes], [1, 2, 3]);
  assert.throws(() => reopened.setVrm(id, token, { bytes: new Uint8Array(100), info: {} }, { maxTotalBytes: 50 }), code('ERR_QUOTA'));
  assert.deepEqual([...reopened.vrm(id).bytes], [1, 2, 3], 'a refused write changes nothing');
  reopened.setVrm(id, token, null);
  assert.equal(reopened.vrm(id).bytes, null);
  assert.equal(reopened.meta(id).vrm, null);
  reopened.close();
  rmSync(dir, { recursive: true, force: true });
});

test('crash safety: SIGKILL during a stream of writes loses no committed profile', async () => {
  const dir = tmp();
  const db = path.join(dir, 'crash.sqlite');
  const writer = path.join(path.dirname(fileURLToPath(import.meta.url)), 'crash-writer.js');
  const child = spawn(process.execPath, [writer, db], { stdio: ['ignore', 'pipe', 'inherit'] });
  const committed = [];
  let buf = '';
  await new Promise((resolve, reject) => {
    child.on('error', reject);
    child.on('exit', resolve);
    child.stdout.on('data', (d) => {
      buf += d;
      const lines = buf.split('\n');
      buf = lines.pop();
      for (const l of lines) committed.push(l.split(' ')[0]);
      if (committed.length >= 40 && !child.killed) child.kill('SIGKILL');
    });
  });
  assert.ok(committed.length >= 40, `writer committed ${committed.length} profiles before the kill`);
  const store = new ProfileStore(db);
  assert.equal(store.integrity(), 'ok');
  for (const id of committed) {
    const m = store.meta(id);
    assert.ok(m, `committed profile ${id} survived`);
    assert.match(m.name, /renamed$/, 'its committed update survived too');
    assert.equal(store.texture(id).bytes.length > 200 * 1024, true);
  }
  const total = store.usage().count;
  // the one being written at the kill may or may not have committed; nothing else is there
  assert.ok(total >= committed.length && total <= committed.length + 1, `total ${total}, committed ${committed.length}`);
  store.close();
  rmSync(dir, { recursive: true, force: true });
});
