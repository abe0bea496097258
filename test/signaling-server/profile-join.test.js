// Issue 16 item 7: JOIN carried any profileId verbatim, so anyone could wear another's face. A join
// must now prove that it may use the profile (protocol/profile-proof.js).
import test from 'node:test';
import assert from 'node:assert/strict';
import { createHmac, createHash } from 'node:crypto';
import { createServer } from '../../signaling-server/server.js';
import { MsgType, ErrorCode, encodeJoin } from '../../protocol/wire.js';
import { profileJoinProof, PROFILE_PROOF_CONTEXT, PROFILE_PROOF_CHARS } from '../../protocol/profile-proof.js';
import { clientFor } from '../helpers/wire-client.js';

async function createProfile(server, name) {
  const res = await fetch(`${server.url}/api/profiles`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ name }) });
  assert.equal(res.status, 201);
  return res.json();
}

/** JOIN with a profile; resolves with the client once it got WELCOME or was closed. */
async function joinAs(server, name, profileId, profileProof) {
  const c = await clientFor(server);
  c.send({ type: MsgType.JOIN, payload: encodeJoin({ room: 'faces', name, position: [0, 0, 0], heading: 0, profileId, profileProof }) });
  await c.waitFor(() => c.welcome || c.closeInfo, 3000, `${name}: WELCOME or close`);
  return c;
}

function assertRefused(c, what) {
  assert.equal(c.welcome, null, `${what}: let in`);
  assert.equal(c.closeInfo.code, ErrorCode.ERR_PROFILE_PROOF.status, what);
  assert.equal(c.closeInfo.reason, 'ERR_PROFILE_PROOF', what);
  assert.equal(c.errors[0].code, 'ERR_PROFILE_PROOF', what);
}

test('the proof is HMAC-SHA256 keyed by SHA-256 of the owner token, over the context and the profile id', async () => {
  const token = 'k'.repeat(43);
  const proof = await profileJoinProof('AAAAAAAAAAAAAAAA', token);
  const key = createHash('sha256').update(token).digest();
  assert.equal(proof, createHmac('sha256', key).update(`${PROFILE_PROOF_CONTEXT}AAAAAAAAAAAAAAAA`).digest('base64url'));
  assert.equal(proof.length, PROFILE_PROOF_CHARS);
  await assert.rejects(profileJoinProof('AAAAAAAAAAAAAAAA', token, null), /WebCrypto is not available/);
});

test('JOIN with a profile: refused without its owner\'s proof (ERR_PROFILE_PROOF), admitted with it', async () => {
  const server = await createServer({ port: 0, host: '127.0.0.1', log: () => {}, profileDbPath: ':memory:' });
  try {
    const eileen = await createProfile(server, 'Eileen');
    const mallory = await createProfile(server, 'Mallory');
    const watcher = await clientFor(server);
    await watcher.join('faces', 'Watcher');

    // Before the fix each of these was let in wearing Eileen's face.
    assertRefused(await joinAs(server, 'Mallory', eileen.id, ''), 'no proof');
    assertRefused(await joinAs(server, 'Mallory', eileen.id, await profileJoinProof(eileen.id, mallory.token)), 'proof made with another profile\'s token');
    assertRefused(await joinAs(server, 'Mallory', eileen.id, await profileJoinProof(mallory.id, mallory.token)), 'proof for another profile');
    assertRefused(await joinAs(server, 'Mallory', eileen.id, 'A'.repeat(PROFILE_PROOF_CHARS)), 'made-up proof');
    assertRefused(await joinAs(server, 'Mallory', eileen.id, eileen.token), 'the token itself is not a proof');
    assertRefused(await joinAs(server, 'Mallory', 'BBBBBBBBBBBBBBBB', await profileJoinProof('BBBBBBBBBBBBBBBB', mallory.token)), 'unknown profile');
    assert.equal(watcher.joined().length, 0, 'the watcher saw none of them');
    assert.equal(server.stats.errors.ERR_PROFILE_PROOF, 6);

    const e = await joinAs(server, 'Eileen', eileen.id, await profileJoinProof(eileen.id, eileen.token));
    assert.ok(e.welcome, 'the owner wears her face');
    assert.equal(e.welcome.users.find((u) => u.id === e.welcome.selfId).profileId, eileen.id);
    await watcher.waitFor(() => watcher.joined().some((u) => u.name === 'Eileen' && u.profileId === eileen.id), 2000, 'Eileen with her profile');
    // Without a profile nobody needs a proof.
    assert.ok((await joinAs(server, 'Plain', '', '')).welcome);
    // A deleted profile can no longer be worn.
    const del = await fetch(`${server.url}/api/profiles/${mallory.id}`, { method: 'DELETE', headers: { Authorization: `Bearer ${mallory.token}` } });
    assert.equal(del.status, 204);
    assertRefused(await joinAs(server, 'Mallory', mallory.id, await profileJoinProof(mallory.id, mallory.token)), 'deleted profile');
  } finally {
    await server.close();
  }
});
