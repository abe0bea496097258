// A new user fits their face to a photo, then meets someone in a room: the other user's browser
// draws the photo face on the first user's avatar (fetched over HTTP by profile id).
import test from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchUser, screenshot, waitForState } from '../helpers/browser.js';
import { startTestServer } from '../helpers/server.js';

const PHOTO = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../fixtures/astronaut.png');

test('the fitted photo face appears on the avatar that others see in the room', { timeout: 180000 }, async (t) => {
  const server = await startTestServer();
  const A = await launchUser({ viewport: { width: 1000, height: 640 } });
  let B = null;
  t.after(async () => { await A.close(); await B?.close(); await server.close(); });

  await A.page.goto(`${server.url}/fit/`);
  await waitForState(A.page, () => document.body.dataset.ready === 'true', { timeoutMs: 60000 });
  await A.page.setInputFiles('#file', PHOTO);
  await waitForState(A.page, () => { const s = window.cyberspace.fit.state(); return s.faceFound && !s.busy; }, { timeoutMs: 60000 });
  await A.page.getByLabel('Profile name').fill('Eileen');
  await A.page.getByRole('button', { name: 'Save profile' }).click();
  const saved = await waitForState(A.page, () => { const s = window.cyberspace.fit.state(); return (s.saved || s.error) && s; }, { timeoutMs: 30000 });
  assert.equal(saved.error, null);

  // The AU editor previews her own face now.
  await A.page.goto(`${server.url}/editor/`);
  const ownFace = await waitForState(A.page, () => window.cyberspace?.editor && 'ownFace' in window.cyberspace.editor && window.cyberspace.editor.ownFace, { timeoutMs: 60000 });
  assert.equal(ownFace, 'photo');
  await screenshot(A.page, 'fit-19-editor-with-own-face');

  // Eileen stands at z = 0 facing +z; Bob 2.2 m in front of her, facing her.
  await A.page.goto(`${server.url}/r/faces?name=Eileen&x=0&z=0&heading=3.14159`);
  await waitForState(A.page, () => window.cyberspace?.state().connected);
  B = await launchUser({ viewport: { width: 800, height: 500 } });
  await B.page.goto(`${server.url}/r/faces?name=Bob&x=0&z=2.2&heading=0`);
  const eileen = await waitForState(B.page, () => window.cyberspace?.state().peers.find((p) => p.name === 'Eileen' && p.face === 'photo'), { timeoutMs: 60000 });
  assert.equal(eileen.face, 'photo');
  const self = await A.page.evaluate(() => window.cyberspace.state().self.face);
  assert.equal(self, 'photo', 'Eileen sees her own photo face too (Fly Mode)');
  await B.page.keyboard.press('Digit0');
  await A.page.keyboard.press('F3'); // a smile on the photo face
  await waitForState(B.page, () => window.cyberspace.state().peers.find((p) => p.name === 'Eileen')?.aus?.AU12 > 0.9, { timeoutMs: 15000 });
  await screenshot(B.page, 'fit-20-bob-sees-eileens-photo-face');
  assert.deepEqual(B.consoleErrors, []);
});
