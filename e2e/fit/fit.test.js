// The fitting tool end to end: the astronaut photo (e2e/fixtures/README.md), auto-fit with
// facemesh served locally, a lip vertex dragged, saved as a profile, restored after a reload;
// bad uploads get their errors.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchUser, screenshot, waitForState, framesDrawn } from '../helpers/browser.js';
import { startServerWithProfileStore } from '../helpers/server.js';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const PHOTO = path.resolve(HERE, '../fixtures/astronaut.png');
const LIP = 0; // upper outer lip, centre (canonical index 0)
let server;

before(async () => {
  server = await startServerWithProfileStore('fit-e2e-');
});
after(() => server?.close());

const state = (page) => page.evaluate(() => window.cyberspace.fit.state());

test('auto-fit the astronaut, drag a lip vertex, save, reload: the fit is restored', { timeout: 180000 }, async () => {
  const user = await launchUser({ viewport: { width: 1280, height: 800 } });
  const { page } = user;
  try {
    await page.goto(`${server.url}/fit/index.html`);
    await waitForState(page, () => document.body.dataset.ready === 'true', { timeoutMs: 60000 });
    assert.equal((await state(page)).photo, null);
    await page.setInputFiles('#file', PHOTO);
    const fitted = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.faceFound && s.vertices.length === 468 && !s.busy && s; }, { timeoutMs: 60000 });
    assert.deepEqual(fitted.photo, { width: 512, height: 512 });
    // the astronaut's face is in the upper middle of the photo: eyes above the lips above the chin
    const v = fitted.vertices;
    assert.ok(v[159][1] < v[LIP][1] && v[LIP][1] < v[152][1], 'eye above lip above chin');
    assert.ok(v[61][0] < v[291][0], 'subject\'s right mouth corner on the viewer\'s left');
    const faceWidth = v[454][0] - v[234][0];
    assert.ok(faceWidth > 80 && faceWidth < 250, `face width ${faceWidth} px`);
    // The astronaut smiles with her teeth showing: the tool says so, and offers the webcam.
    assert.equal(fitted.photoMouth?.smiling, true, `smile read: ${JSON.stringify(fitted.photoMouth)}`);
    const notice = page.locator('#mouth-notice');
    assert.equal(await notice.isVisible(), true);
    assert.match(await notice.textContent(), /shows a smile.*neutral face and lips closed/s);
    assert.equal(await page.getByRole('button', { name: 'Take one with the webcam' }).isVisible(), true);
    await waitForState(page, () => window.cyberspace.fit.state().previewReady, { timeoutMs: 30000 });
    assert.equal((await state(page)).lipsPainted, true, 'the preview draws closed lips over the smile');
    await screenshot(page, 'fit-01-autofit');

    // zoom in on the mouth, then drag one lip vertex 6 image pixels down
    await page.getByLabel('Vertex').check();
    const [cx, cy] = await page.evaluate((i) => window.cyberspace.fit.clientPoint(i), LIP);
    await page.mouse.move(cx, cy);
    for (let k = 0; k < 3; k++) await page.mouse.wheel(0, -250);
    const zoomed = await state(page);
    assert.ok(zoomed.zoom > 1.5, `zoomed to ${zoomed.zoom}`);
    const [sx, sy] = await page.evaluate((i) => window.cyberspace.fit.clientPoint(i), LIP);
    const before = (await state(page)).vertices;
    await page.mouse.move(sx, sy);
    await page.mouse.down();
    const scale = (await page.evaluate(() => window.cyberspace.fit.state().zoom)) * (720 / 512) * (await page.evaluate(() => document.getElementById('fit-canvas').getBoundingClientRect().width / 720));
    await page.mouse.move(sx, sy + 3 * scale, { steps: 3 });
    await page.mouse.move(sx, sy + 6 * scale, { steps: 3 });
    await page.mouse.up();
    const dragged = await state(page);
    assert.equal(dragged.undo, 1, 'the drag is one undo step');
    const dy = dragged.vertices[LIP][1] - before[LIP][1];
    assert.ok(Math.abs(dy - 6) < 0.5, `lip vertex moved ${dy} image px down (6 asked)`);
    const others = dragged.vertices.filter((p, i) => i !== LIP && (p[0] !== before[i][0] || p[1] !== before[i][1]));
    assert.equal(others.length, 0, 'vertex mode moves only that vertex');
    // undo and redo from the keyboard
    await page.keyboard.press('Control+z');
    const undone = await state(page);
    assert.deepEqual(undone.vertices[LIP], before[LIP]);
    assert.deepEqual([undone.undo, undone.redo], [0, 1]);
    await page.keyboard.press('Control+Shift+z');
    assert.deepEqual((await state(page)).vertices[LIP], dragged.vertices[LIP]);
    await screenshot(page, 'fit-02-lip-dragged');

    // customisations made elsewhere in this browser (AU editor, voice enrolment) go with the profile
    await page.evaluate(() => {
      localStorage.setItem('cyberspace.emotions.v1', JSON.stringify({ version: 1, emotions: { anger: { key: 'F1', aus: { AU4: 1 }, balloon: { scale: 1.5 } } } }));
      localStorage.setItem('voice.profile.v1', JSON.stringify({ label: 'speaker 12', savedAt: 1, profile: btoa('abc') }));
    });
    await page.getByLabel('Profile name').fill('Eileen');
    await page.getByRole('button', { name: 'Save profile' }).click();
    const saved = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return (s.saved || s.error) && s; }, { timeoutMs: 30000 });
    assert.equal(saved.error, null, JSON.stringify(saved.error));
    assert.match(saved.profileId, /^[A-Za-z0-9_-]{16}$/);
    assert.equal(await page.evaluate(() => localStorage.getItem('cyberspace.profileId')), saved.profileId);
    const { crop, scale: texScale } = saved.texture;

    // the server has the fit: the points are the edited vertices in texture pixels
    const face = await (await fetch(`${server.url}/api/profiles/${saved.profileId}/face`)).json();
    for (let i = 0; i < 468; i++) {
      for (let k = 0; k < 2; k++) {
        const expect = (dragged.vertices[i][k] - crop[k]) * texScale;
        assert.ok(Math.abs(face.points[i][k] - expect) < 1e-3, `point ${i}.${k}: ${face.points[i][k]} vs ${expect}`);
      }
    }
    assert.equal(face.fit.method, 'auto');
    const meta = await (await fetch(`${server.url}/api/profiles/${saved.profileId}`)).json();
    assert.deepEqual(meta.expressions.emotions.anger, { key: 'F1', aus: { AU4: 1 }, balloon: { scale: 1.5 } });
    assert.deepEqual(meta.speaker, { format: 'voice.profile.v1', label: 'speaker 12', profileBase64: 'YWJj' });

    await page.reload();
    const restored = await waitForState(page, () => { const s = window.cyberspace?.fit?.state(); return s && s.saved && !s.busy && s.vertices.length === 468 && s; }, { timeoutMs: 60000 });
    assert.equal(restored.profileId, saved.profileId);
    assert.equal(restored.faceFound, true);
    assert.equal(restored.photoMouth?.smiling, true, 'the restored fit is checked too');
    assert.deepEqual(restored.photo, { width: saved.texture.width, height: saved.texture.height });
    for (let i = 0; i < 468; i++) {
      assert.ok(Math.abs(restored.vertices[i][0] - face.points[i][0]) < 1e-9 && Math.abs(restored.vertices[i][1] - face.points[i][1]) < 1e-9, `vertex ${i} restored`);
    }
    // and the edit is in it: the lip vertex sits 6 px (times the texture scale) below its auto-fit place
    const liftedBy = restored.vertices[LIP][1] - (before[LIP][1] - crop[1]) * texScale;
    assert.ok(Math.abs(liftedBy - 6 * texScale) < 0.5, `restored lip offset ${liftedBy}`);
    await waitForState(page, () => window.cyberspace.fit.state().previewReady, { timeoutMs: 30000 });
    await screenshot(page, 'fit-03-restored');
    assert.deepEqual(user.consoleErrors, []);

    // the picker (for the lobby) lists this browser's profile, chosen; choosing "no profile" clears it
    await page.goto(`${server.url}/fit/profiles.html`);
    await waitForState(page, () => document.body.dataset.ready === 'true');
    const mineRadio = page.getByRole('radio', { name: /Eileen \(photo\)/ });
    assert.equal(await mineRadio.isChecked(), true);
    await page.getByRole('radio', { name: /No profile/ }).check();
    assert.equal(await page.evaluate(() => localStorage.getItem('cyberspace.profileId')), null);
    await mineRadio.check();
    assert.equal(await page.evaluate(() => localStorage.getItem('cyberspace.profileId')), saved.profileId);
    await screenshot(page, 'fit-08-picker');

    // a second user (own browser process) draws the profile the way peers do: by id, over HTTP
    const peer = await launchUser({ viewport: { width: 1000, height: 700 } });
    try {
      await peer.page.goto(`${server.url}/fit/view.html?profile=${saved.profileId}`);
      const seen = await waitForState(peer.page, () => { const s = window.cyberspace?.fitView?.state(); return s && (s.loaded || s.error) && s; }, { timeoutMs: 60000 });
      assert.equal(seen.error, null, JSON.stringify(seen.error));
      assert.deepEqual(seen.avatar, { kind: 'photo' });
      assert.deepEqual(seen.texture, { width: saved.texture.width, height: saved.texture.height });
      await framesDrawn(peer.page, 3); // the loaded face drawn by the view's animation loop before the screenshot
      await screenshot(peer.page, 'fit-04-peer-sees-face');
      assert.deepEqual(peer.consoleErrors, []);
    } finally {
      await peer.close();
    }
  } finally {
    await user.close();
  }
});

test('no face found: two clicks on the eyes place the standard mesh', { timeout: 120000 }, async () => {
  const { makePng } = await import('../../test/profiles/fixtures.js');
  const user = await launchUser({ viewport: { width: 1280, height: 800 } });
  const { page } = user;
  try {
    await page.goto(`${server.url}/fit/index.html?new`);
    await waitForState(page, () => document.body.dataset.ready === 'true', { timeoutMs: 60000 });
    await page.setInputFiles('#file', { name: 'wall.png', mimeType: 'image/png', buffer: makePng(400, 400) });
    const s = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.awaitingEyeClicks === 2 && !s.busy && s; }, { timeoutMs: 60000 });
    assert.equal(s.faceFound, false);
    assert.deepEqual(s.vertices, []);
    await expectStatus(page, /No face found/);
    const right = await page.evaluate(() => { const c = document.getElementById('fit-canvas').getBoundingClientRect(); return [c.left + c.width * 0.4, c.top + c.height * 0.45]; });
    const left = await page.evaluate(() => { const c = document.getElementById('fit-canvas').getBoundingClientRect(); return [c.left + c.width * 0.6, c.top + c.height * 0.45]; });
    await page.mouse.click(...right);
    await page.mouse.click(...left);
    const placed = await state(page);
    assert.equal(placed.method, 'eyes');
    assert.equal(placed.vertices.length, 468);
    // eye centres (mean of the corners 33/133 and 362/263) land on the clicks: 0.4 and 0.6 of 400 px
    const eye = (a, b) => [(placed.vertices[a][0] + placed.vertices[b][0]) / 2, (placed.vertices[a][1] + placed.vertices[b][1]) / 2];
    const [rx, ry] = eye(33, 133);
    const [lx, ly] = eye(362, 263);
    assert.ok(Math.abs(rx - 160) < 1 && Math.abs(ry - 180) < 1, `right eye at ${rx}, ${ry}`);
    assert.ok(Math.abs(lx - 240) < 1 && Math.abs(ly - 180) < 1, `left eye at ${lx}, ${ly}`);
    await screenshot(page, 'fit-05-eye-clicks');

    // coarse to fine on the page: a region drag on the right brow with mirror symmetry on moves
    // both brows the same way up, and their neighbours part of the way
    await page.getByLabel('Region').check();
    await page.getByLabel('Mirror symmetry').check();
    const [bx, by] = await page.evaluate(() => window.cyberspace.fit.clientPoint(105));
    await page.mouse.move(bx, by);
    await page.mouse.down();
    await page.mouse.move(bx, by - 10, { steps: 4 });
    await page.mouse.up();
    const after = await state(page);
    const dy = (i) => after.vertices[i][1] - placed.vertices[i][1];
    assert.equal(after.mirror, true);
    assert.ok(dy(105) < -3, `right brow vertex moved up ${dy(105)}`);
    assert.ok(Math.abs(dy(334) - dy(105)) < 0.2, `mirrored left brow vertex moved ${dy(334)} vs ${dy(105)}`);
    assert.equal(dy(152), 0, 'the chin stays');
    const partly = after.vertices.filter((p, i) => dy(i) < -0.05 && dy(i) > dy(105) + 0.05).length;
    assert.ok(partly > 4, `${partly} neighbours moved part of the way (soft fall-off)`);
    await screenshot(page, 'fit-05b-brows-raised');
    assert.deepEqual(user.consoleErrors, []);
  } finally {
    await user.close();
  }
});

async function expectStatus(page, re) {
  const text = await page.locator('#status').textContent();
  assert.match(text, re);
}

test('bad uploads get their errors: in the tool and at the API, and nothing is stored', { timeout: 240000 }, async () => {
  const user = await launchUser({ viewport: { width: 1280, height: 800 } });
  const { page } = user;
  try {
    await page.goto(`${server.url}/fit/index.html?new`);
    await waitForState(page, () => document.body.dataset.ready === 'true', { timeoutMs: 60000 });
    const totalBefore = await page.evaluate(async () => (await (await fetch('/api/profiles')).json()).total);

    const tryFile = async (file, code) => {
      // A 26 MB file crosses the DevTools pipe as base64: on a loaded machine that took over 30 s.
      await page.setInputFiles('#file', file, { timeout: 120000 });
      const s = await waitForState(page, (c) => { const s = window.cyberspace.fit.state(); return s.error?.code === c && s; }, { arg: code });
      assert.equal(s.photo, null, `${code}: no photo was taken`);
      // The person reads plain words and what to do; the code stays in the test API and data-code.
      const alert = await page.getByRole('alert').textContent();
      assert.doesNotMatch(alert, /ERR_/, `${code}: no code in the message`);
      assert.match(alert, /choose/i, `${code}: the message says what to do: ${alert}`);
      assert.equal(await page.getByRole('alert').getAttribute('data-code'), code);
      return s;
    };
    await tryFile({ name: 'notes.txt', mimeType: 'text/plain', buffer: Buffer.from('hello, not a photo') }, 'ERR_IMAGE_TYPE');
    await screenshot(page, 'fit-06-not-an-image');
    await tryFile({ name: 'broken.png', mimeType: 'image/png', buffer: Buffer.from('\x89PNG\r\n\x1a\n garbage garbage', 'binary') }, 'ERR_IMAGE_CORRUPT');
    await tryFile({ name: 'huge.jpg', mimeType: 'image/jpeg', buffer: Buffer.alloc(26 * 1024 * 1024, 0xff) }, 'ERR_IMAGE_TOO_LARGE');
    await screenshot(page, 'fit-07-too-large');

    // saving a photo avatar with no fit is refused by the tool
    await page.getByRole('button', { name: 'Save profile' }).click();
    assert.equal((await state(page)).error.code, 'ERR_FACE_MISSING');

    // straight at the API from the browser: corrupt JSON, a texture that is not an image, too large
    const png = readFileSync(PHOTO).toString('base64');
    const big = Buffer.concat([readFileSync(PHOTO), Buffer.alloc(300 * 1024)]).toString('base64'); // 1.1 MB decoded
    const answers = await page.evaluate(async ({ png, big }) => {
      const post = async (body) => { const r = await fetch('/api/profiles', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body }); return [r.status, (await r.json()).error]; };
      return {
        corruptJson: await post('{"name": "Eve", "face": {"format": '),
        notAnImage: await post(JSON.stringify({ name: 'Eve', texture: { base64: btoa('plain text, no image') } })),
        tooLarge: await post(JSON.stringify({ name: 'Eve', texture: { base64: big } })),
        bodyTooLarge: await post(JSON.stringify({ name: 'Eve', texture: { base64: png + png + png } })),
      };
    }, { png, big });
    assert.deepEqual(answers, {
      corruptJson: [400, 'ERR_JSON'],
      notAnImage: [415, 'ERR_IMAGE_TYPE'],
      tooLarge: [413, 'ERR_IMAGE_TOO_LARGE'],
      bodyTooLarge: [413, 'ERR_BODY_TOO_LARGE'],
    });
    const totalAfter = await page.evaluate(async () => (await (await fetch('/api/profiles')).json()).total);
    assert.equal(totalAfter, totalBefore, 'no bad upload created a profile');

    // a cartoon face instead of a photo: saved without any photo
    await page.getByLabel('Avatar face').selectOption('cartoon-blue');
    await page.getByLabel('Profile name').fill('Toon');
    await page.getByRole('button', { name: 'Save profile' }).click();
    const toon = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.saved && s; });
    const meta = await page.evaluate(async (id) => (await fetch(`/api/profiles/${id}`)).json(), toon.profileId);
    assert.deepEqual([meta.name, meta.avatar, meta.hasFace], ['Toon', { kind: 'cartoon', style: 'cartoon-blue' }, false]);
    await page.goto(`${server.url}/fit/view.html?profile=${toon.profileId}`);
    const seen = await waitForState(page, () => { const s = window.cyberspace?.fitView?.state(); return s && (s.loaded || s.error) && s; }, { timeoutMs: 60000 });
    assert.equal(seen.error, null, JSON.stringify(seen.error));
    assert.deepEqual([seen.avatar, seen.texture], [{ kind: 'cartoon', style: 'cartoon-blue' }, null]);
    await screenshot(page, 'fit-09-peer-sees-cartoon');
    // the only console errors are Chromium's notes on the four refused requests made above
    assert.deepEqual(user.consoleErrors.map((m) => m.match(/status of (\d+)/)?.[1] ?? m), ['400', '415', '413', '413']);
  } finally {
    await user.close();
  }
});

test('webcam snapshot: Chromium\'s fake camera gives a photo and auto-fit runs on it', { timeout: 120000 }, async () => {
  const user = await launchUser({ extraArgs: ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream'] });
  const { page } = user;
  try {
    await page.goto(`${server.url}/fit/index.html?new`);
    await waitForState(page, () => document.body.dataset.ready === 'true', { timeoutMs: 60000 });
    await page.getByRole('button', { name: 'Webcam' }).click();
    await page.getByRole('button', { name: 'Take snapshot' }).click();
    const s = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.photo && !s.busy && s; }, { timeoutMs: 60000 });
    assert.ok(s.photo.width >= 320 && s.photo.height >= 240, `snapshot ${s.photo.width}x${s.photo.height}`);
    // the fake camera shows a test pattern, not a face: the tool asks for the eyes
    assert.equal(s.faceFound, false);
    assert.equal(s.awaitingEyeClicks, 2);
    await screenshot(page, 'fit-10-webcam-snapshot');
    assert.deepEqual(user.consoleErrors, []);
  } finally {
    await user.close();
  }
});
