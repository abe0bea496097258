// Three users in one room, each in their own browser process: they see each other, movement,
// emotions, Fly Mode and leaving. Screenshots of every step go to e2e/artifacts/.
import test from 'node:test';
import assert from 'node:assert/strict';
import { launchUser, screenshot, waitForState, framesDrawn } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { chooseMenuItem } from './helpers/room-menu.js';

const VIEWPORT = { width: 800, height: 500 };

test('three users meet, move, emote, fly and leave', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const users = {};
  t.after(async () => {
    for (const u of Object.values(users)) await u.close();
    await server.close();
  });
  // Fixed places (the default is a random spot on the circle round the fountain, facing it, where
  // Alice's walk could run into someone and slide along them): Alice faces away from the fountain
  // and walks between Bob and Carol, who face each other 6 m apart behind her.
  const at = { Alice: 'x=0&z=5&heading=3.14159', Bob: 'x=-3&z=9&heading=-1.5708', Carol: 'x=3&z=9&heading=1.5708' };
  for (const name of ['Alice', 'Bob', 'Carol']) {
    users[name] = await launchUser({ viewport: VIEWPORT });
    await users[name].page.goto(`${server.url}/r/e2e-room?name=${name}&${at[name]}`);
  }
  const { Alice: A, Bob: B, Carol: C } = users;

  // Everyone sees the other two.
  for (const u of [A, B, C]) await waitForState(u.page, () => window.cyberspace?.state().peers.length === 2);
  const names = await B.page.evaluate(() => window.cyberspace.state().peers.map((p) => p.name).sort());
  assert.deepEqual(names, ['Alice', 'Carol']);
  await screenshot(B.page, '01-bob-sees-room');

  // A walks forward, then turns left.
  const start = await A.page.evaluate(() => window.cyberspace.state().self);
  await A.page.keyboard.down('KeyW');
  await waitForState(A.page, (s0) => {
    const p = window.cyberspace.state().self.position;
    return Math.hypot(p[0] - s0[0], p[2] - s0[2]) > 2;
  }, { arg: start.position });
  await A.page.keyboard.up('KeyW');
  await A.page.keyboard.down('ArrowLeft');
  await waitForState(A.page, (h0) => Math.abs(window.cyberspace.state().self.heading - h0) > 0.8, { arg: start.heading });
  await A.page.keyboard.up('ArrowLeft');
  const moved = await A.page.evaluate(() => window.cyberspace.state().self);
  const walked = Math.hypot(moved.position[0] - start.position[0], moved.position[2] - start.position[2]);
  assert.ok(walked > 2, `A walked ${walked.toFixed(2)} m`);
  // Forward is along the heading A had: 0 faces -z.
  const dir = [(moved.position[0] - start.position[0]) / walked, (moved.position[2] - start.position[2]) / walked];
  assert.ok(Math.abs(dir[0] + Math.sin(start.heading)) < 0.05 && Math.abs(dir[1] + Math.cos(start.heading)) < 0.05, `walked along the heading: ${dir}`);

  for (const u of [B, C]) {
    const seen = await waitForState(u.page, (target) => {
      const a = window.cyberspace.state().peers.find((p) => p.name === 'Alice');
      const ok = a && Math.hypot(a.shownPosition[0] - target.position[0], a.shownPosition[2] - target.position[2]) < 0.01
        && Math.abs(Math.atan2(Math.sin(a.shownHeading - target.heading), Math.cos(a.shownHeading - target.heading))) < 0.01;
      return ok && a;
    }, { arg: moved });
    assert.equal(seen.name, 'Alice');
  }
  await B.page.keyboard.press('KeyD'); // Bob's own key press must not move Alice
  await screenshot(B.page, '02-bob-sees-alice-moved');

  // F1: anger, seen by both; the balloon swells and turns red.
  await A.page.keyboard.press('F1');
  for (const u of [B, C]) await waitForState(u.page, () => window.cyberspace.state().peers.find((p) => p.name === 'Alice')?.emotion === 'anger');
  assert.equal(await A.page.evaluate(() => window.cyberspace.state().self.emotion), 'anger');
  await chooseMenuItem(A.page, '#mode-fly');
  await waitForState(A.page, () => window.cyberspace.state().mode === 'fly');
  // Anger swells slowly (time constant 3 s, to 1.4x): each screenshot waits until it shows, over 1.2x.
  const swollen = (who) => {
    const r = window.cyberspace.debug.renderer();
    const id = who === 'self' ? r.selfId : window.cyberspace.state().peers.find((p) => p.name === who)?.id;
    return r.avatars.get(id)?.body.scale.x > 1.2;
  };
  await waitForState(A.page, swollen, { arg: 'self', what: "Alice's own balloon swollen with anger (scale over 1.2)" });
  await framesDrawn(A.page);
  await screenshot(A.page, '03-alice-fly-mode-anger');
  await waitForState(C.page, swollen, { arg: 'Alice', what: "Alice's balloon swollen with anger at Carol (scale over 1.2)" });
  await framesDrawn(C.page);
  await screenshot(C.page, '04-carol-sees-alice-angry');

  // F7: neutral.
  await A.page.keyboard.press('F7');
  for (const u of [B, C]) await waitForState(u.page, () => window.cyberspace.state().peers.find((p) => p.name === 'Alice')?.emotion === 'neutral');
  // The digit keys do the same as the function keys.
  await A.page.keyboard.press('Digit5');
  await waitForState(B.page, () => window.cyberspace.state().peers.find((p) => p.name === 'Alice')?.emotion === 'surprise');
  await screenshot(B.page, '05-bob-sees-alice-surprised');

  // A leaves: the others see A gone.
  await A.close();
  delete users.Alice;
  for (const u of [B, C]) await waitForState(u.page, () => window.cyberspace.state().peers.every((p) => p.name !== 'Alice') && window.cyberspace.state().peers.length === 1);
  await screenshot(B.page, '06-bob-after-alice-left');

  for (const u of [B, C]) assert.deepEqual(u.consoleErrors, [], 'no console errors');
});

test('lobby: name and room lead into the room; bad input gets a clear message', { timeout: 120000 }, async (t) => {
  const server = await startTestServer();
  const u = await launchUser({ viewport: VIEWPORT });
  t.after(async () => { await u.close(); await server.close(); });
  await u.page.goto(`${server.url}/`);
  await u.page.getByLabel('Your name').fill('');
  await u.page.getByRole('button', { name: 'Join' }).click();
  assert.match(await u.page.getByRole('alert').textContent(), /enter a name/);
  await u.page.getByLabel('Your name').fill('Dana');
  await u.page.getByLabel('Room', { exact: true }).fill('bad room!');
  await u.page.getByRole('button', { name: 'Join' }).click();
  assert.match(await u.page.getByRole('alert').textContent(), /Room names (can )?use letters/);
  await u.page.getByLabel('Room', { exact: true }).fill('lobby-test');
  await u.page.getByRole('button', { name: 'Join' }).click();
  await u.page.waitForURL(/\/r\/lobby-test\?name=Dana$/);
  const s = await waitForState(u.page, () => window.cyberspace?.state().connected && window.cyberspace.state());
  assert.equal(s.self.name, 'Dana');
  assert.equal(s.room, 'lobby-test');
  await screenshot(u.page, '07-dana-alone');
  assert.deepEqual(u.consoleErrors, []);
});

test('connection lost: banner shown, reconnects and restores state', { timeout: 120000 }, async (t) => {
  let server = await startTestServer();
  const port = server.port;
  const u = await launchUser({ viewport: VIEWPORT });
  let w = null;
  t.after(async () => { await u.close(); await w?.close(); await server.close(); });
  await u.page.goto(`${server.url}/r/resilient?name=Eve`);
  await waitForState(u.page, () => window.cyberspace?.state().connected);
  await u.page.keyboard.press('F3');
  await u.page.keyboard.down('KeyW');
  await u.page.waitForFunction(() => Math.hypot(...window.cyberspace.state().self.position) > 0, null, { polling: 50 });
  await u.page.keyboard.up('KeyW');
  const before = await u.page.evaluate(() => window.cyberspace.state().self);
  await server.close();
  await waitForState(u.page, () => !window.cyberspace.state().connected);
  const banner = u.page.getByRole('status').filter({ hasText: 'Connection lost' }); // the join and leave notices are a status region too
  await banner.waitFor({ state: 'visible' });
  assert.match(await banner.textContent(), /^Connection lost\. Trying again in [\d.]+ s…$/, 'plain words: what happened and what it does');
  await screenshot(u.page, '08-connection-lost');
  // The page reconnects to the same address: bring the server back on the same port.
  server = await startTestServer({}, port);
  await waitForState(u.page, () => window.cyberspace.state().connected, { timeoutMs: 20000 });
  await banner.waitFor({ state: 'hidden' });
  // A second user sees Eve where she was, happy.
  w = await launchUser({ viewport: VIEWPORT });
  await w.page.goto(`${server.url}/r/resilient?name=Finn`);
  const eve = await waitForState(w.page, () => window.cyberspace?.state().peers.find((p) => p.name === 'Eve'));
  assert.ok(Math.hypot(eve.position[0] - before.position[0], eve.position[2] - before.position[2]) < 1e-4, 'position restored');
  assert.equal(eve.emotion, 'happiness', 'emotion restored');
});
