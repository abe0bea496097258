// Links that always lead somewhere (issue 18 §12): a private room's link asks for the passcode,
// room names in any script work, a name the room cannot use comes back to the lobby explained
// with the fields kept, and the lobby says when it shortens a name.
import test from 'node:test';
import assert from 'node:assert/strict';
import { launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';

test('a Japanese private room: the shared link asks for the passcode, again after a wrong one, then joins', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const alice = await launchUser();
  const bob = await launchUser();
  t.after(async () => { await alice.close(); await bob.close(); await server.close(); });
  const room = '秘密の部屋';

  await alice.page.goto(`${server.url}/`);
  await alice.page.getByLabel('Your name').fill('Alice');
  await alice.page.getByLabel('Room', { exact: true }).fill(`  ${room} `);
  await alice.page.fill('#passcode', 'sesame');
  await alice.page.click('#join-form button[type="submit"]');
  const a = await waitForState(alice.page, () => window.cyberspace?.state().connected && window.cyberspace.state(), { timeoutMs: 30000 });
  assert.equal(a.room, room, 'trimmed, the Japanese name is the room');
  assert.equal(await alice.page.title(), `${room} · Cyberspace`);

  await bob.page.goto(`${server.url}/r/${encodeURIComponent(room)}?name=Bob`);
  await bob.page.waitForSelector('#passcode-prompt', { timeout: 30000 });
  assert.match(await bob.page.textContent('#passcode-prompt'), /private room/);
  await bob.page.fill('#passcode-input', 'wrong');
  await bob.page.click('#passcode-join');
  await bob.page.waitForFunction(() => /does not open/.test(document.querySelector('#passcode-prompt')?.textContent ?? ''), null, { timeout: 30000 });
  await screenshot(bob.page, '45-passcode-prompt');
  await bob.page.fill('#passcode-input', 'sesame');
  await bob.page.click('#passcode-join');
  const b = await waitForState(bob.page, () => window.cyberspace.state().connected && window.cyberspace.state().peers.length === 1 && window.cyberspace.state(), { timeoutMs: 30000 });
  assert.equal(b.room, room);
  assert.equal(b.peers[0].name, 'Alice');
  assert.equal(await bob.page.isVisible('#passcode-prompt'), false);
});

test('a room name the room cannot use comes back to the lobby explained; a long one is shortened with a notice', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const u = await launchUser();
  t.after(async () => { await u.close(); await server.close(); });
  const { page } = u;

  await page.goto(`${server.url}/r/${encodeURIComponent('a/b')}?name=Carol`);
  await page.waitForURL(/\/\?room=/);
  assert.equal(await page.inputValue('#room'), 'a/b', 'the name is kept for editing');
  assert.match(await page.textContent('#join-error'), /cannot be used.*not "\/"/);

  const long = 'Sommerfest der Gartenfreunde im Stadtpark an der alten Mühle am Fluss';
  await page.getByLabel('Your name').fill('Carol');
  await page.getByLabel('Room', { exact: true }).fill(long);
  await page.click('#join-form button[type="submit"]');
  assert.match(await page.textContent('#join-notice'), /at most 64 characters: shortened to/);
  const shortened = await page.inputValue('#room');
  assert.equal([...shortened].length <= 64 && long.startsWith(shortened), true);
  await page.click('#join-form button[type="submit"]');
  const s = await waitForState(page, () => window.cyberspace?.state().connected && window.cyberspace.state(), { timeoutMs: 30000 });
  assert.equal(s.room, shortened);
});
