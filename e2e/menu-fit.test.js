// The menu bar on tablets and small laptop windows (issue 18 §6), and the microphone button's level
// (issue 18 §3), for one user with a fake microphone playing a steady tone (a WAV made by sox at
// test time): at 1280x720 the whole bar stands in the window; at 1024x768 and 820x1180, where it
// does not fit, every item is either wholly on the screen or behind the Menu button, whose list
// fits the screen, and the bar does not fold and unfold by itself once laid out. The microphone
// button shows the level the others hear: above 0 while the tone plays unmuted, 0 muted; with
// push-to-talk, 0 until V is held, then green with "Live" and the level, and back on release.
import test from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { framesDrawn, launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { chooseMenuItem } from './helpers/room-menu.js';

const LONG = { timeoutMs: 45000 };
/** The sizes where the whole bar does not fit (it needs about 1235 px with every item shown). */
const FOLDED_SIZES = [{ width: 1024, height: 768 }, { width: 820, height: 1180 }];
/** What the bar holds at least (web/ui/hud.js, People from web/ui/people-panel.js, Audio from web/app/room-voice.js). */
const ITEMS = ['mode-walk', 'mode-fly', 'toggle-mute', 'toggle-ptt', 'voice-setup', 'toggle-scope', 'toggle-self-view', 'toggle-people', 'toggle-audio-settings', 'toggle-help', 'copy-link'];

const state = (page) => page.evaluate(() => window.cyberspace.state());
const muteButton = async (page) => (await state(page)).audio.muteButton;

/** The bar's items that are not hidden (by the page, e.g. without a microphone), with their boxes and whether they show now. */
const barItems = (page) => page.$$eval('#menu-items button, .menubar > button', (bs) => bs.filter((b) => !b.hidden).map((b) => {
  const r = b.getBoundingClientRect();
  return { id: b.id, visible: b.getClientRects().length > 0 && r.width > 0, box: { x: r.left, y: r.top, right: r.right, bottom: r.bottom } };
}));
const insideWindow = (b, { width, height }) => b.x >= 0 && b.y >= 0 && b.right <= width + 0.5 && b.bottom <= height + 0.5;

test('the menu bar folds into its Menu button wherever it does not fit; the microphone button shows the level and when push-to-talk is live', { timeout: 240000 }, async (t) => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'cyberspace-menu-fit-'));
  const tone = path.join(dir, 'tone.wav');
  // A steady 220 Hz tone at half scale, about -9 dBFS: the level meter reads about 0.87.
  execFileSync('sox', ['-n', '-r', '16000', '-c', '1', '-b', '16', tone, 'synth', '20', 'sine', '220', 'vol', '0.5']);
  const server = await startTestServer();
  const u = await launchUser({ viewport: { width: 1280, height: 720 }, extraArgs: ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-audio-capture=${tone}`] });
  t.after(async () => { await u.close(); await server.close(); rmSync(dir, { recursive: true, force: true }); });
  const { page } = u;
  await page.goto(`${server.url}/r/menu-fit?name=Mia`);
  await waitForState(page, () => window.cyberspace?.state().connected && window.cyberspace.state().faceModel && window.cyberspace.state().audio?.mic?.state === 'capturing', { ...LONG, what: 'in the room with the microphone capturing' });
  await page.evaluate(() => document.fonts.ready);

  // 1280x720: the whole bar, every item in the window, no Menu button.
  await waitForState(page, () => document.getElementById('menu-button').hidden, { ...LONG, what: 'the whole bar shown at 1280 px' });
  const wide = await barItems(page);
  for (const id of ITEMS) assert.ok(wide.find((i) => i.id === id)?.visible, `${id} stands in the bar at 1280 px`);
  for (const i of wide.filter((x) => x.visible)) assert.ok(insideWindow(i.box, { width: 1280, height: 720 }), `${i.id} ${JSON.stringify(i.box)} is inside the 1280 px window`);

  for (const size of FOLDED_SIZES) {
    const where = `${size.width}x${size.height}`;
    await page.setViewportSize(size);
    await waitForState(page, () => !document.getElementById('menu-button').hidden, { ...LONG, what: `the Menu button at ${where}` });
    await framesDrawn(page, 3);
    // Laid out, the bar stays as it is: folded in every frame, never unfolding by itself.
    const foldedFrames = await page.evaluate(() => new Promise((resolve) => {
      const seen = [];
      const step = () => {
        seen.push(document.querySelector('.menubar').classList.contains('is-compact') && !document.getElementById('menu-button').hidden);
        if (seen.length < 10) requestAnimationFrame(step);
        else resolve(seen);
      };
      requestAnimationFrame(step);
    }));
    assert.deepEqual(foldedFrames, Array(10).fill(true), `the bar keeps still at ${where}`);
    await screenshot(page, `menu-fit-${where}-closed`);
    const closed = await barItems(page);
    for (const i of closed.filter((x) => x.visible)) assert.ok(insideWindow(i.box, size), `${i.id} ${JSON.stringify(i.box)} is wholly inside ${where}`);
    assert.deepEqual(closed.filter((x) => x.visible).map((x) => x.id).sort(), ['menu-button', 'toggle-mute'], `at ${where} the bar keeps the microphone and Menu`);
    await page.click('#menu-button');
    assert.equal(await page.getAttribute('#menu-button', 'aria-expanded'), 'true');
    await framesDrawn(page, 3);
    await screenshot(page, `menu-fit-${where}-open`);
    const open = await barItems(page);
    for (const id of ITEMS) {
      const i = open.find((x) => x.id === id);
      assert.ok(i?.visible, `${id} is on the bar or in the Menu's list at ${where}`);
      assert.ok(insideWindow(i.box, size), `${id} ${JSON.stringify(i.box)} is wholly inside ${where}`);
    }
    const list = await page.locator('#menu-items').boundingBox();
    assert.ok(insideWindow({ x: list.x, y: list.y, right: list.x + list.width, bottom: list.y + list.height }, size), `the Menu's list ${JSON.stringify(list)} fits ${where}`);
    await page.keyboard.press('Escape');
    assert.equal(await page.getAttribute('#menu-button', 'aria-expanded'), 'false');
  }
  // A choice through the folded menu works as from the bar (the helper opens the list first).
  await chooseMenuItem(page, '#mode-fly');
  await waitForState(page, () => window.cyberspace.state().mode === 'fly', { ...LONG, what: 'Fly Mode from the folded menu' });
  await chooseMenuItem(page, '#mode-walk');
  await waitForState(page, () => window.cyberspace.state().mode === 'walk', { ...LONG, what: 'back in Walk Mode' });
  // Wide again: the whole bar comes back.
  await page.setViewportSize({ width: 1280, height: 720 });
  await waitForState(page, () => document.getElementById('menu-button').hidden && document.getElementById('mode-fly').getClientRects().length > 0, { ...LONG, what: 'the whole bar back at 1280 px' });

  // The microphone button: the tone's level while unmuted ...
  const speaking = await waitForState(page, () => { const m = window.cyberspace.state().audio.muteButton; return m.level > 0.5 && m; }, { ...LONG, what: 'the microphone button showing the tone\'s level' });
  assert.equal(speaking.live, false, 'not "Live" without push-to-talk');
  assert.ok(Number(await page.$eval('#toggle-mute', (b) => getComputedStyle(b).getPropertyValue('--mic-level'))) > 0.5, 'the level bar is drawn');
  await framesDrawn(page, 3);
  await screenshot(page, 'menu-fit-mic-level');
  // ... none while muted, frame after frame ...
  await page.click('#toggle-mute');
  await waitForState(page, () => window.cyberspace.state().self.muted && window.cyberspace.state().audio.muteButton.level === 0, { ...LONG, what: 'the level at 0 once muted' });
  for (let i = 0; i < 5; i++) {
    await framesDrawn(page, 2);
    assert.deepEqual(await muteButton(page), { level: 0, live: false }, 'muted: no level');
  }
  assert.equal(await page.textContent('#toggle-mute .mute-text'), 'Unmute');
  await page.click('#toggle-mute');
  await waitForState(page, () => !window.cyberspace.state().self.muted && window.cyberspace.state().audio.muteButton.level > 0.5, { ...LONG, what: 'the level back once unmuted' });

  // ... and with push-to-talk, none until V is held; then "Live", green, with the level.
  await chooseMenuItem(page, '#toggle-ptt');
  await waitForState(page, () => window.cyberspace.state().audio.transmitting === false && window.cyberspace.state().audio.muteButton.level === 0, { ...LONG, what: 'push-to-talk on, V released: nothing sent, no level' });
  assert.equal((await muteButton(page)).live, false);
  assert.equal(await page.textContent('#toggle-mute .mute-text'), 'Mute');
  await page.locator('#view').focus().catch(() => {});
  await page.keyboard.down('v');
  const live = await waitForState(page, () => { const m = window.cyberspace.state().audio.muteButton; return m.live && m.level > 0.5 && m; }, { ...LONG, what: 'live while V is held' });
  assert.equal(live.live, true);
  assert.equal(await page.textContent('#toggle-mute .mute-text'), 'Live');
  assert.equal(await page.$eval('#toggle-mute', (b) => b.classList.contains('is-live')), true);
  assert.equal(await page.$eval('#toggle-mute', (b) => getComputedStyle(b).backgroundColor), 'rgb(31, 157, 72)', 'green while live');
  assert.equal((await state(page)).audio.transmitting, true);
  await framesDrawn(page, 3);
  await screenshot(page, 'menu-fit-push-to-talk-live');
  await page.keyboard.up('v');
  await waitForState(page, () => { const m = window.cyberspace.state().audio.muteButton; return !m.live && m.level === 0; }, { ...LONG, what: 'not live once V is released' });
  assert.equal(await page.textContent('#toggle-mute .mute-text'), 'Mute');
  assert.deepEqual(u.consoleErrors, []);
});
