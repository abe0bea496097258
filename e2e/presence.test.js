// Identity and presence (issue 18 §1, §3, §7): the look picked in the lobby is the one everyone
// sees, after a reload too; a muted user wears a mic-off badge for the others; chat and reactions
// reach the room and show above the sender; an over-long message is refused with a reason.
import test from 'node:test';
import assert from 'node:assert/strict';
import { framesDrawn, launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';

/** Chromium's fake microphone: Bob has a microphone to mute (without one Mute is hidden, and the
 * notice says why: e2e/audio-settings.test.js). */
const FAKE_MIC = ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream'];

test('a look picked in the lobby is drawn for everyone and kept after a reload; mute, chat and reactions reach the others', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const alice = await launchUser();
  const bob = await launchUser({ extraArgs: FAKE_MIC });
  t.after(async () => { await alice.close(); await bob.close(); await server.close(); });

  // Alice picks violet and the clown in the lobby; the preview shows it before she joins.
  await alice.page.goto(`${server.url}/?room=presence`);
  await alice.page.getByLabel('Your name').fill('Alice');
  await alice.page.click('#look .swatch[data-colour="#b57be0"]');
  await alice.page.click('#look .style[data-style="cartoon-clown"]');
  assert.equal(await alice.page.evaluate(() => window.cyberspace.lobby.previewReady()), true, 'the preview is drawn');
  const picked = await alice.page.evaluate(() => window.cyberspace.lobby.look());
  assert.deepEqual(picked, { balloonColor: '#b57be0', faceStyle: 'cartoon-clown' });
  assert.equal(await alice.page.getAttribute('#look .style[data-style="cartoon-clown"]', 'aria-checked'), 'true');
  await screenshot(alice.page, '43-lobby-look-picker');
  await alice.page.click('#join-form button[type="submit"]');
  await alice.page.waitForURL(/\/r\/presence\?name=Alice$/);
  const a0 = await waitForState(alice.page, () => window.cyberspace?.state().connected && window.cyberspace.state().faceModel && window.cyberspace.state());
  assert.deepEqual(a0.self.look, picked, 'state().self.look is the lobby choice');

  await bob.page.goto(`${server.url}/r/presence?name=Bob`);
  const aliceId = a0.self.id;
  const seen = await waitForState(bob.page, (id) => {
    const p = window.cyberspace?.state().peers.find((x) => x.id === id);
    return p?.shown?.faceStyle === 'cartoon-clown' && p;
  }, { arg: aliceId, what: 'Alice drawn with her look' });
  assert.deepEqual(seen.look, picked);
  assert.equal(seen.shown.balloonColor, '#b57be0', 'her balloon is drawn violet');

  // A reload keeps the look; Bob sees the same avatar again.
  await alice.page.reload();
  const a1 = await waitForState(alice.page, () => window.cyberspace?.state().connected && window.cyberspace.state());
  assert.deepEqual(a1.self.look, picked, 'the same look after a reload');
  const again = await waitForState(bob.page, (id) => window.cyberspace.state().peers.find((x) => x.id === id)?.look, { arg: a1.self.id, what: 'Alice back' });
  assert.deepEqual(again, picked);

  // Bob mutes: Alice sees the badge on his avatar and "muted" in the people panel.
  const bobId = (await bob.page.evaluate(() => window.cyberspace.state().self.id));
  await waitForState(bob.page, () => window.cyberspace.state().audio !== null);
  await bob.page.click('#toggle-mute');
  const muted = await waitForState(alice.page, (id) => {
    const p = window.cyberspace.state().peers.find((x) => x.id === id);
    return p?.muted && p.shown.mutedBadge && p;
  }, { arg: bobId, what: 'Bob muted, with a badge' });
  assert.equal(muted.shown.speakingGlow, false, 'a muted avatar does not glow');
  await alice.page.locator(`#people .person[data-id="${bobId}"] .person-muted`).waitFor({ state: 'visible' });
  assert.match(await alice.page.textContent(`#people .person[data-id="${bobId}"]`), /Bob.*neutral.*muted/);
  await bob.page.click('#toggle-mute');
  await waitForState(alice.page, (id) => window.cyberspace.state().peers.find((x) => x.id === id)?.muted === false, { arg: bobId, what: 'Bob unmuted' });

  // Chat in Japanese, shown in Bob's log and above Alice's balloon; a reaction too.
  const sent = await alice.page.evaluate(() => window.cyberspace.chat('こんにちは、Bob!'));
  assert.deepEqual(sent, { ok: true });
  const log = await waitForState(bob.page, () => window.cyberspace.state().chat.length > 0 && window.cyberspace.state().chat, { what: 'the chat message' });
  assert.deepEqual(log.at(-1), { from: a1.self.id, name: 'Alice', text: 'こんにちは、Bob!' });
  await waitForState(bob.page, (id) => window.cyberspace.state().peers.find((x) => x.id === id)?.shown.bubble === 'こんにちは、Bob!', { arg: a1.self.id, what: 'the bubble' });
  assert.match(await bob.page.textContent('#chat .chat-log'), /Alice: こんにちは、Bob!/);
  assert.equal(await alice.page.evaluate(() => window.cyberspace.react('🎉')), true);
  await waitForState(bob.page, (id) => window.cyberspace.state().peers.find((x) => x.id === id)?.reaction === '🎉', { arg: a1.self.id, what: 'the reaction' });

  // Typed in the panel, over the limit: refused with the reason shown, nothing sent.
  await alice.page.fill('#chat-input', 'x'.repeat(501));
  await alice.page.press('#chat-input', 'Enter');
  assert.match(await alice.page.textContent('#chat-error'), /501 characters long; the limit is 500/);
  assert.equal(await alice.page.isVisible('#chat-error'), true);
  assert.equal(await alice.page.inputValue('#chat-input'), 'x'.repeat(501), 'the text is kept for editing');
  await alice.page.fill('#chat-input', 'See you by the fountain');
  await alice.page.press('#chat-input', 'Enter');
  await waitForState(bob.page, () => window.cyberspace.state().chat.at(-1)?.text === 'See you by the fountain', { what: 'the typed message' });
  const bobLog = await bob.page.evaluate(() => window.cyberspace.state().chat.map((m) => m.text));
  assert.ok(!bobLog.some((m) => m.startsWith('xxx')), 'the refused message never reached Bob');
  assert.equal(await alice.page.isVisible('#chat-error'), false, 'the error goes with a good message');
  // Bob goes up first: a reaction shows for 4 s, and on a loaded machine the click alone can take
  // that long.
  await bob.page.click('#mode-fly');
  await waitForState(bob.page, () => window.cyberspace.state().mode === 'fly', { what: 'Bob in Fly Mode' });
  await alice.page.evaluate(() => window.cyberspace.react('👋'));
  await waitForState(bob.page, (id) => window.cyberspace.state().peers.find((x) => x.id === id)?.shown.reaction === '👋', { arg: a1.self.id, what: 'the wave, seen from above' });
  await framesDrawn(bob.page, 10);
  await screenshot(bob.page, '44-chat-bubble-and-reaction');
});
