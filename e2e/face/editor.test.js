// The AU editor page: sliders drive the live face, a custom emotion is saved, bound to a key,
// survives a reload, and everything resets to standard. Also the face-grid demo loads cleanly.
import test from 'node:test';
import assert from 'node:assert/strict';
import { launchUser, screenshot, waitForState } from '../helpers/browser.js';
import { startTestServer } from '../helpers/server.js';

test('AU editor: compose, save, bind, reload, reset', { timeout: 200000 }, async (t) => {
  const server = await startTestServer();
  const user = await launchUser({ viewport: { width: 1200, height: 800 } });
  t.after(async () => { await user.close(); await server.close(); });
  const { page } = user;
  // /editor/ itself needs a route in the server (directories are not served); the file always works
  await page.goto(`${server.url}/editor/index.html`);
  await page.evaluate(() => window.auEditor.ready);
  // happiness is selected at start: its AU12 slider shows the standard weight
  assert.equal(await page.getByLabel('AU12 Lip Corner Puller').inputValue(), '1');
  await page.getByLabel('AU12 Lip Corner Puller').fill('0');
  await page.getByLabel('AU1 Inner Brow Raiser').fill('0.8');
  await waitForState(page, () => { const s = window.auEditor.state(); return s.aus.AU1 === 0.8 && !s.aus.AU12; });
  await page.getByLabel('/a/').fill('1');
  await waitForState(page, () => window.auEditor.state().mouth[12] < -106);
  await page.getByLabel('Key').selectOption('F9');
  await page.getByLabel('New emotion name').fill('worried smile');
  await page.getByRole('button', { name: 'Save as new' }).click();
  await waitForState(page, () => document.getElementById('status').textContent === 'saved new emotion worried smile');
  await screenshot(page, 'face-editor-custom');
  // "Save as new" with a key another emotion has (F3 is happiness's) asks first: saving without a
  // key leaves F3 with happiness; moving it gives it to the new emotion.
  await page.getByLabel('Key').selectOption('F3');
  await page.getByLabel('New emotion name').fill('grin');
  await page.getByRole('button', { name: 'Save as new' }).click();
  const question = page.getByRole('alertdialog', { name: 'Shortcut already taken' });
  await question.waitFor();
  assert.match(await question.textContent(), /F3 already shows happiness/);
  await screenshot(page, 'face-editor-key-question');
  await page.getByRole('button', { name: 'Save grin without a key' }).click();
  let kept = await page.evaluate(() => window.auEditor.state().saved.emotions);
  assert.equal(kept.grin.key, null, 'grin was saved without a key');
  assert.equal(kept.happiness.key, 'F3', 'happiness kept F3');
  await page.getByLabel('Key').selectOption('F3');
  await page.getByRole('button', { name: 'Save', exact: true }).click();
  await question.waitFor();
  await page.getByRole('button', { name: 'Move F3 to grin' }).click();
  kept = await page.evaluate(() => window.auEditor.state().saved.emotions);
  assert.equal(kept.grin.key, 'F3', 'after "Move", grin has F3');
  assert.equal(kept.happiness.key, null, 'and happiness has none');
  assert.equal(await question.isHidden(), true);
  await page.reload();
  await page.evaluate(() => window.auEditor.ready);
  const saved = await page.evaluate(() => window.auEditor.state().saved.emotions['worried smile']);
  assert.equal(saved.key, 'F9');
  assert.equal(saved.aus.AU1, 0.8);
  assert.equal(saved.aus.AU12, undefined);
  // the key triggers it
  await page.locator('#preview canvas').click();
  await page.keyboard.press('F9');
  await waitForState(page, () => window.auEditor.state().emotion === 'worried smile');
  await page.getByLabel('View', { exact: true }).selectOption('avatar');
  await page.getByRole('button', { name: 'Play' }).click();
  await screenshot(page, 'face-editor-avatar-view');
  await page.getByRole('button', { name: 'Reset all to standard' }).click();
  await waitForState(page, () => !window.auEditor.state().saved.emotions['worried smile']);
  assert.deepEqual(user.consoleErrors, []);
});

test('face grid demo renders 4 animated faces without console errors', { timeout: 60000 }, async (t) => {
  const server = await startTestServer();
  const user = await launchUser({ viewport: { width: 640, height: 360 } });
  t.after(async () => { await user.close(); await server.close(); });
  await user.page.goto(`${server.url}/editor/face-grid.html?n=4&seconds=1`);
  const r = await waitForState(user.page, () => window.faceGrid.result, { timeoutMs: 30000 });
  assert.equal(r.n, 4);
  assert.ok(r.frames > 0);
  assert.deepEqual(user.consoleErrors, []);
});
