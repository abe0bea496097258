// The room page on software WebGL (issue 20): with a few people in view the resolution governor
// never draws below 75 % of the page's resolution and says so in a small note while it is lowered;
// the page loads none of the fitting tool's face-detector files.
import test from 'node:test';
import assert from 'node:assert/strict';
import { launchUser, waitForState, screenshot, framesDrawn } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { clientFor } from '../test/helpers/wire-client.js';
import { HUMAN_URLS } from '../web/fit/landmarks.js';

test('room on software WebGL: resolution floor 75 % with 3 people in view, the note says so; no face-detector files', { timeout: 200000 }, async (t) => {
  const server = await startTestServer();
  const bots = [];
  const user = await launchUser({ viewport: { width: 1280, height: 720 } });
  t.after(async () => {
    await user.close();
    for (const b of bots) await b.close();
    await server.close();
  });
  for (const [i, x] of [-1.6, 0, 1.6].entries()) {
    const c = await clientFor(server);
    await c.join('render', `Bot${i + 1}`, { position: [x, 0, 8], heading: Math.PI });
    bots.push(c);
  }
  const { page } = user;
  const requested = [];
  page.on('request', (r) => requested.push(new URL(r.url()).pathname));
  await page.goto(`${server.url}/r/render?name=Viewer&x=0&z=12&heading=0`);
  await waitForState(page, () => window.cyberspace?.state().peers.length === 3 && window.cyberspace.state().faceModel, { timeoutMs: 60000 });
  assert.equal(await page.evaluate(() => window.cyberspace.debug.avatarsInView()), 3);
  assert.equal(await page.evaluate(() => window.cyberspace.state().quality), 'low', 'this test expects software WebGL');

  // SwiftShader cannot draw 1280x720 at 55 fps: the governor lowers the resolution, to no less
  // than 75 % of the page's, and the note appears with the figure.
  const size = await waitForState(page, () => {
    const s = window.cyberspace.state().renderSize;
    return s.scale < 1 && s;
  }, { timeoutMs: 30000, what: 'the governor lowering the resolution' });
  const scales = [size.scale];
  for (let i = 0; i < 12; i++) {
    await page.waitForTimeout(250);
    scales.push(await page.evaluate(() => window.cyberspace.state().renderSize.scale));
  }
  assert.ok(Math.min(...scales) >= 0.75, `scales seen: ${scales.join(', ')}`);
  const shown = await page.evaluate(() => window.cyberspace.state().renderSize);
  assert.ok(shown.width >= 960 && shown.height >= 540, `internal resolution ${shown.width}x${shown.height}`);
  const note = page.locator('#render-note');
  await note.waitFor({ state: 'visible' });
  assert.match(await note.textContent(), new RegExp(`^Resolution lowered to ${Math.round(shown.scale * 100)} %`));
  // Just below the self-view, clear of it.
  const [box, selfView] = [await note.boundingBox(), await page.evaluate(() => window.cyberspace.state().self.selfView)];
  assert.ok(box.y >= selfView.y + selfView.height && box.x + box.width <= selfView.x + selfView.width + 1, `note ${JSON.stringify(box)}, self-view ${JSON.stringify(selfView)}`);
  await screenshot(page, 'room-render-note');

  // Back at full resolution (the governor told not to lower it) the note goes.
  await page.evaluate(() => {
    const r = window.cyberspace.debug.renderer();
    r.governor.targetFps = 0;
    r.governor.scale = 1;
    r.resize();
  });
  await framesDrawn(page, 3);
  await note.waitFor({ state: 'hidden' });
  assert.equal((await page.evaluate(() => window.cyberspace.state().renderSize)).width, 1280);

  // The face detector (library, models, tfjs wasm) belongs to the fitting tool only.
  const detector = requested.filter((p) => Object.values(HUMAN_URLS).some((prefix) => p.startsWith(prefix)));
  assert.deepEqual(detector, [], `face-detector files fetched by the room page: ${detector.join(', ')}`);
  assert.ok(requested.some((p) => p.startsWith('/static/models/face-model')), 'the face model itself was fetched (the request log works)');
});
