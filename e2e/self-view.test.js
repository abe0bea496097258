// The self-view: a mirror of your own face in the top-right corner shows your expression as it
// changes, and the Self-view button / C key hides and shows it.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { launchUser, waitForState, screenshot, framesDrawn } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { chooseMenuItem } from './helpers/room-menu.js';

/** The standard happiness: the AU weights the face holds once the smile has risen. */
const HAPPINESS_AUS = JSON.parse(readFileSync(new URL('../static/models/emotions.json', import.meta.url), 'utf8')).emotions.happiness.aus;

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

/**
 * A screenshot of `clip` once two in a row are alike (under 0.2 % of pixels differ): the face
 * drawn there has settled. Fails after `timeoutMs`.
 */
async function settledScreenshot(page, clip, { timeoutMs = 15000 } = {}) {
  const deadline = Date.now() + timeoutMs;
  let last = await page.screenshot({ clip });
  let share = 1;
  while (Date.now() < deadline) {
    await framesDrawn(page);
    const next = await page.screenshot({ clip });
    share = await differingShare(page, last, next);
    if (share < 0.002) return next;
    last = next;
  }
  throw new Error(`the self-view did not settle within ${timeoutMs} ms (${(share * 100).toFixed(2)} % of pixels still changing)`);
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
  // The neutral face drawn and settled (two screenshots alike: no blink, no resize between), then smile.
  await waitForState(page, () => {
    const self = window.cyberspace.state().self;
    return self.face === 'standard' && self.emotion === 'neutral' && Object.entries(self.aus).every(([au, w]) => au === 'AU43' || w === 0);
  }, { what: 'the neutral standard face in the self-view' });
  const neutral = await settledScreenshot(page, clip);
  await page.keyboard.press('F3');
  // The smile has risen to its apex (it holds until the next emotion).
  await waitForState(page, (target) => {
    const aus = window.cyberspace.state().self.aus;
    return Object.entries(target).every(([au, w]) => (aus[au] ?? 0) >= w - 0.01);
  }, { arg: HAPPINESS_AUS, what: `the self-view's face at full happiness ${JSON.stringify(HAPPINESS_AUS)}` });
  await framesDrawn(page);
  const happy = await page.screenshot({ clip });
  await screenshot(page, 'self-view-happy');
  const changed = await differingShare(page, neutral, happy);
  t.diagnostic(`neutral -> happiness: ${(changed * 100).toFixed(1)} % of the self-view's pixels changed`);
  assert.ok(changed > 0.01, `the self-view shows the smile (${(changed * 100).toFixed(2)} % changed)`);
  // C hides it (the world shows through), the button brings it back.
  await page.keyboard.press('KeyC');
  await waitForState(page, () => window.cyberspace.state().self.selfView === null);
  await framesDrawn(page);
  const hidden = await page.screenshot({ clip });
  assert.ok(await differingShare(page, happy, hidden) > 0.3, 'hidden: the corner shows the world');
  assert.equal(await page.getAttribute('#toggle-self-view', 'aria-checked'), 'false');
  await chooseMenuItem(page, '#toggle-self-view');
  await waitForState(page, () => window.cyberspace.state().self.selfView !== null);
  assert.deepEqual(user.consoleErrors.filter((e) => !/microphone/.test(e)), []);
});
