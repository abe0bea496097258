// Fly Mode and the self-view survive a reload (issue 18 §15): the choice is the user's, not the
// page's default.
import test from 'node:test';
import assert from 'node:assert/strict';
import { launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { chooseMenuItem } from './helpers/room-menu.js';

test('Fly Mode and a hidden self-view are still chosen after a reload, and Walk Mode after switching back', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const u = await launchUser({ viewport: { width: 800, height: 500 } });
  t.after(async () => { await u.close(); await server.close(); });
  const { page } = u;
  const url = `${server.url}/r/view-choices?name=Vera`;
  await page.goto(url);
  await waitForState(page, () => window.cyberspace?.state().connected && window.cyberspace.state().mode === 'walk' && window.cyberspace.state().self.selfView !== null);

  await chooseMenuItem(page, '#mode-fly');
  await page.keyboard.press('KeyC');
  await waitForState(page, () => window.cyberspace.state().mode === 'fly' && window.cyberspace.state().self.selfView === null);
  await page.reload();
  const after = await waitForState(page, () => window.cyberspace?.state().connected && window.cyberspace.state());
  assert.equal(after.mode, 'fly', 'Fly Mode after the reload');
  assert.equal(after.self.selfView, null, 'the self-view stays hidden');
  assert.equal(await page.getAttribute('#mode-fly', 'aria-checked'), 'true', 'the menu shows Fly Mode chosen');
  assert.equal(await page.getAttribute('#toggle-self-view', 'aria-checked'), 'false', 'the menu shows the self-view off');
  await screenshot(page, '42-fly-mode-after-reload');

  await chooseMenuItem(page, '#mode-walk');
  await page.keyboard.press('KeyC');
  await waitForState(page, () => window.cyberspace.state().mode === 'walk' && window.cyberspace.state().self.selfView !== null);
  await page.reload();
  const back = await waitForState(page, () => window.cyberspace?.state().connected && window.cyberspace.state().self.selfView !== null && window.cyberspace.state());
  assert.equal(back.mode, 'walk');
});
