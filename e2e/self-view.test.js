// The self-view: a mirror of your own face in the top-right corner shows your expression as it
// changes, and the Self-view button / C key hides and shows it.
import test from 'node:test';
import assert from 'node:assert/strict';
import { launchUser, waitForState, screenshot } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';

/** Share of pixels (0..1) whose colour differs by more than 40 of 255 in a channel between two PNGs. */
async function differingShare(page, a, b) {
  return page.evaluate(async ([x, y]) => {
    const load = async (b64) => {
      const img = await createImageBitmap(new Blob([Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0))], { type: 'image/png' }));
      const c = new OffscreenCanvas(img.width, img.height);
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, img.width, img.height).data;
    };
    const [p, q] = [await load(x), await load(y)];
    let n = 0;
    for (let i = 0; i < p.length; i += 4) if (Math.abs(p[i] - q[i]) > 40 || Math.abs(p[i + 1] - q[i + 1]) > 40 || Math.abs(p[i + 2] - q[i + 2]) > 40) n++;
    return n / (p.length / 4);
  }, [a.toString('base64'), b.toString('base64')]);
}

test('self-view: your own face, mirrored, follows your expression; toggled by button and key', { timeout: 90000 }, async (t) => {
  const server = await startTestServer();
  const user = await launchUser({ viewport: { width: 1000, height: 640 } });
  t.after(async () => { await user.close(); await server.close(); });
  const { page } = user;
  await page.goto(`${server.url}/r/mirror?name=Mia`);
  const rect = await waitForState(page, () => window.cyberspace?.state().faceModel && window.cyberspace.state().self.selfView);
  assert.ok(rect.width >= 110 && rect.x + rect.width <= 1000, `self-view at ${JSON.stringify(rect)}`);
  const clip = { x: rect.x, y: rect.y, width: rect.width, height: rect.height };
  // Let the neutral face settle, then smile.
  await page.waitForTimeout(800);
  const neutral = await page.screenshot({ clip });
  await page.keyboard.press('F3');
  await waitForState(page, () => (window.cyberspace.state().self.aus.AU12 ?? 0) > 0.5);
  await page.waitForTimeout(800);
  const happy = await page.screenshot({ clip });
  await screenshot(page, 'self-view-happy');
  const changed = await differingShare(page, neutral, happy);
  t.diagnostic(`neutral -> happiness: ${(changed * 100).toFixed(1)} % of the self-view's pixels changed`);
  assert.ok(changed > 0.01, `the self-view shows the smile (${(changed * 100).toFixed(2)} % changed)`);
  // C hides it (the world shows through), the button brings it back.
  await page.keyboard.press('KeyC');
  await waitForState(page, () => window.cyberspace.state().self.selfView === null);
  await page.waitForTimeout(200);
  const hidden = await page.screenshot({ clip });
  assert.ok(await differingShare(page, happy, hidden) > 0.3, 'hidden: the corner shows the world');
  assert.equal(await page.getAttribute('#toggle-self-view', 'aria-checked'), 'false');
  await page.click('#toggle-self-view');
  await waitForState(page, () => window.cyberspace.state().self.selfView !== null);
  assert.deepEqual(user.consoleErrors.filter((e) => !/microphone/.test(e)), []);
});
