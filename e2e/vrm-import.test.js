// Bringing a VRM avatar into the room (issue 21, import) end to end: the astronaut photo fitted
// and saved in the fitting tool, exported as VRM, stored with the profile through "Use a VRM
// avatar" on the profile page (a damaged file refused first, nothing stored), shown as stored in
// the lobby; then Eileen wears it in a room and Bob sees her VRM avatar smile for F3. And a stored
// VRM that three-vrm refuses:
// peers see the face instead, with a notice.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { launchUser, screenshot, waitForState, ARTIFACTS } from './helpers/browser.js';
import { startServerWithProfileStore } from './helpers/server.js';
import { openFitTool, fitAndSave, downloadAs } from './helpers/fit-flow.js';
import { parseGlb } from '../protocol/glb.js';

let server;

before(async () => {
  server = await startServerWithProfileStore('vrm-import-e2e-');
  mkdirSync(ARTIFACTS, { recursive: true });
});
after(() => server?.close());

test('fit, export, Use a VRM avatar, and in the room: Bob sees the VRM avatar smile', { timeout: 230000 }, async () => {
  const user = await launchUser({ viewport: { width: 1280, height: 800 } });
  const { page } = user;
  try {
    await openFitTool(page, server.url);
    const saved = await fitAndSave(page, 'Eileen');
    const vrmFile = { file: await downloadAs(page, 'Download as VRM', 'vrm-import.vrm') };
    vrmFile.bytes = readFileSync(vrmFile.file);
    await page.goto(`${server.url}/fit/profiles.html`);
    await waitForState(page, () => document.body.dataset.ready === 'true' && window.cyberspace?.vrmUpload);

    // 5. "Use a VRM avatar" (import): a damaged file is refused and nothing stored; the exported
    // file is stored with the profile (the server's check takes it) and served back unchanged
    const truncated = path.join(ARTIFACTS, 'vrm-export-truncated.vrm');
    writeFileSync(truncated, vrmFile.bytes.subarray(0, 100000));
    await page.setInputFiles('#vrm-upload-file', truncated);
    const refusedUpload = await waitForState(page, () => { const s = window.cyberspace.vrmUpload.state(); return !s.busy && s.error && s; });
    assert.equal(refusedUpload.error.code, 'ERR_VRM_FORMAT');
    assert.equal(refusedUpload.stored, null);
    assert.match(await page.locator('#vrm-upload-error').textContent(), /^That is not a VRM file, or it is damaged/);
    await page.setInputFiles('#vrm-upload-file', vrmFile.file);
    const uploaded = await waitForState(page, () => { const s = window.cyberspace.vrmUpload.state(); return !s.busy && s.stored && s; }, { timeoutMs: 30000 });
    assert.equal(uploaded.error, null);
    assert.equal(uploaded.stored.specVersion, '1.0');
    assert.equal(uploaded.stored.name, 'Eileen');
    assert.deepEqual(uploaded.stored.images.map((i) => [i.type, i.height === 512 ? 512 : 'face']), [['image/jpeg', 'face'], ['image/jpeg', 512]]);
    // every vertex of the file (each mesh's positions once: the face mesh's three primitives share
    // theirs): the face model's parts but the eyeballs, both eyeballs, the balloon's body, knot and string
    const { json: fileJson } = parseGlb(vrmFile.bytes);
    const positions = new Set(fileJson.meshes.flatMap((m) => m.primitives.map((p) => p.attributes.POSITION)));
    const fileVertices = [...positions].reduce((n, a) => n + fileJson.accessors[a].count, 0);
    assert.equal(uploaded.stored.vertices, fileVertices);
    assert.equal(await page.locator('#vrm-upload-status').textContent(), `Stored: Eileen (VRM 1.0, ${fileVertices.toLocaleString('en')} vertices, ${Math.round(uploaded.stored.bytes / 1024)} KB).`);
    const served = await fetch(`${server.url}${uploaded.stored.url}`);
    assert.deepEqual(new Uint8Array(await served.arrayBuffer()), new Uint8Array(vrmFile.bytes), 'served back byte for byte');
    console.log(`# stored as the profile's VRM: ${uploaded.stored.vertices} vertices, ${uploaded.stored.bytes} bytes`);
    await screenshot(page, 'vrm-05-profile-page');
    // the browser itself logs the refused upload's answer; nothing else went wrong
    assert.deepEqual(user.consoleErrors, ['Failed to load resource: the server responded with a status of 422 (Unprocessable Entity)']);

    // the lobby offers "Use a VRM avatar" to those with a profile, and shows what is stored
    await page.goto(`${server.url}/`);
    await waitForState(page, () => /^Stored: Eileen \(VRM 1\.0/.test(document.getElementById('vrm-upload-status')?.textContent ?? ''), { timeoutMs: 30000, what: 'the lobby shows the stored VRM avatar' });
    await screenshot(page, 'vrm-07-lobby');

    // 6. the round trip: Eileen wears the imported VRM in a room; Bob, facing her, sees the VRM
    // avatar (not her balloon) and its happy expression when she presses F3
    await page.goto(`${server.url}/r/vrmroom?name=Eileen&x=0&z=0&heading=3.14159`);
    await waitForState(page, () => window.cyberspace?.state().connected, { timeoutMs: 60000 });
    const bob = await launchUser({ viewport: { width: 800, height: 500 } });
    try {
      await bob.page.goto(`${server.url}/r/vrmroom?name=Bob&x=0&z=2.6&heading=0`);
      await waitForState(bob.page, () => window.cyberspace?.state().peers.find((p) => p.name === 'Eileen' && p.face === 'vrm'), { timeoutMs: 90000, what: 'Bob sees Eileen\'s VRM avatar' });
      await bob.page.keyboard.press('Digit0');
      await page.keyboard.press('F3');
      const seen = await waitForState(bob.page, () => { const e = window.cyberspace.state().peers.find((p) => p.name === 'Eileen'); return e?.vrm?.happy > 0.9 && e; }, { timeoutMs: 20000, what: 'Eileen\'s VRM avatar smiles for Bob' });
      assert.ok(seen.vrm.angry < 0.05 && seen.vrm.sad < 0.05, JSON.stringify(seen.vrm));
      console.log(`# in the room: Bob sees Eileen's VRM avatar with ${JSON.stringify(seen.vrm)}`);
      await screenshot(bob.page, 'vrm-06-bob-sees-eileens-vrm');
      assert.deepEqual(bob.consoleErrors, []);
    } finally {
      await bob.close();
    }
  } finally {
    await user.close();
  }
});

test('a stored VRM the browser cannot show: peers see the face instead, with a notice', { timeout: 240000 }, async () => {
  // passes the server's check (a well-formed VRMC_vrm file) but has no humanoid hips or limbs,
  // which three-vrm requires
  const { makeVrm } = await import('../test/profiles/vrm-fixtures.js');
  const created = await (await fetch(`${server.url}/api/profiles`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ name: 'Vic' }) })).json();
  const put = await fetch(`${server.url}/api/profiles/${created.id}/vrm`, { method: 'PUT', headers: { 'Content-Type': 'model/gltf-binary', Authorization: `Bearer ${created.token}` }, body: makeVrm() });
  assert.equal(put.status, 200);
  const vic = await launchUser({ viewport: { width: 800, height: 500 } });
  const bob = await launchUser({ viewport: { width: 800, height: 500 } });
  try {
    await vic.page.goto(`${server.url}/fit/profiles.html`);
    await vic.page.evaluate(({ id, token }) => {
      localStorage.setItem('cyberspace.profileTokens', JSON.stringify({ [id]: token }));
      localStorage.setItem('cyberspace.profileId', id);
    }, created);
    await vic.page.goto(`${server.url}/r/vrmfail?name=Vic&x=0&z=0&heading=3.14159`);
    await waitForState(vic.page, () => window.cyberspace?.state().connected, { timeoutMs: 60000 });
    await bob.page.goto(`${server.url}/r/vrmfail?name=Bob&x=0&z=2.6&heading=0`);
    const notice = await waitForState(bob.page, () => document.querySelector('#toasts .toast[data-kind="vrm"]')?.textContent, { timeoutMs: 60000, what: 'the notice about Vic\'s VRM avatar' });
    assert.match(notice, /^Vic's VRM avatar could not be shown here \(.*humanoid bones are required.*\): you see their face instead\.$/);
    const seen = await waitForState(bob.page, () => window.cyberspace.state().peers.find((p) => p.name === 'Vic' && p.face === 'cartoon'), { timeoutMs: 30000 });
    assert.equal(seen.vrm, undefined);
    await screenshot(bob.page, 'vrm-08-fallback-notice');
    assert.deepEqual(bob.consoleErrors, []);
  } finally {
    await vic.close();
    await bob.close();
  }
});
