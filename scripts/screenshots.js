#!/usr/bin/env node
/**
 * The contact sheet of the product as users see it (`npm run screenshots`): real Chromium on the
 * real server, scripted users placed and dressed (looks, emotions, a muted one, chat, a reaction),
 * the phone (touch screen) and its menu, Audio settings, the crowd from behind, the fitting tool
 * on a smiling photo and the AU editor's question about a taken key; each view saved under docs/images/ and all of them on one sheet, docs/images/contact-sheet.png
 * (shown in the README). Fails when a view shows an error banner or a page logs an error.
 * @module scripts/screenshots
 */
import { mkdir, readFile, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchUser, framesDrawn, waitForState } from '../e2e/helpers/browser.js';
import { startTestServer } from '../e2e/helpers/server.js';
import { clientFor } from '../test/helpers/wire-client.js';
import { MsgType, encodeChat, encodeReaction, encodeExpression } from '../protocol/wire.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const OUT = path.join(ROOT, 'docs/images');

/** A fake microphone (Chromium's own test tone): the views show a working voice, not its absence. */
const MIC = ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream'];

/** Scripted people of the room: where they stand, how they look and feel. */
const CROWD = [
  { name: 'Aiko', at: [-2.4, 6.2], heading: 3.4, look: { balloonColor: '#e88ac0', faceStyle: 'cartoon' }, emotion: 3 },
  { name: 'Ben', at: [1.6, 5.8], heading: 2.8, look: { balloonColor: '#5aa9e6', faceStyle: 'neutral' }, emotion: 5, muted: true },
  { name: 'Chiara', at: [3.9, 7.6], heading: 2.5, look: { balloonColor: '#f0d35b', faceStyle: 'cartoon-blue' }, emotion: 1 },
  { name: 'Dev', at: [-4.4, 8.0], heading: 3.8, look: { balloonColor: '#8fcf6e', faceStyle: 'cartoon-clown' }, emotion: 2 },
  { name: '陽菜', at: [-0.4, 4.4], heading: 3.1, look: { balloonColor: '#f2a65a', faceStyle: 'neutral' }, emotion: 0 },
];
/** Where the viewer stands: south of the crowd, facing north (the fountain and the tower behind them). */
const VIEWER = 'x=0.3&z=11.5&heading=0.05';

async function crowdIn(server, room) {
  const bots = [];
  for (const p of CROWD) {
    const c = await clientFor(server);
    await c.join(room, p.name, { position: [p.at[0], 0, p.at[1]], heading: p.heading, look: p.look, muted: Boolean(p.muted) }, { emotion: p.emotion, intensity: 1 });
    bots.push(c);
  }
  return bots;
}

/** Fails on an error banner or a logged error; then saves the page under docs/images/<name>.png. */
async function shoot(user, name, shots) {
  const banner = await user.page.evaluate(() => [...document.querySelectorAll('.banner-error, .fatal')].filter((e) => !e.hidden && e.offsetParent).map((e) => e.textContent));
  if (banner.length) throw new Error(`${name}: the page shows an error: ${banner.join(' / ')}`);
  const errors = user.consoleErrors.filter((e) => !/favicon/.test(e));
  if (errors.length) throw new Error(`${name}: the page logged errors: ${errors.join(' / ')}`);
  const file = path.join(OUT, `${name}.png`);
  await user.page.screenshot({ path: file });
  shots.push({ name, file });
  process.stdout.write(`screenshots: ${path.relative(ROOT, file)}\n`);
}

async function main() {
  await mkdir(OUT, { recursive: true });
  const server = await startTestServer({ maxMessagesPerSecond: 1e6, messageBurst: 1e6 });
  const shots = [];
  const users = [];
  try {
    const room = 'plaza';
    const bots = await crowdIn(server, room);

    // The lobby: the look picker with its live preview.
    const lobby = await launchUser({ extraArgs: MIC });
    users.push(lobby);
    await lobby.page.goto(`${server.url}/?room=${room}`);
    await lobby.page.getByLabel('Your name').fill('Emma');
    await lobby.page.click('#look .swatch[data-colour="#7d83e8"]');
    await lobby.page.click('#look .style[data-style="cartoon"]');
    await lobby.page.evaluate(() => window.cyberspace.lobby.previewReady());
    await lobby.page.waitForTimeout(500);
    await shoot(lobby, 'lobby', shots);

    // The room through Emma's eyes: the crowd, a chat bubble, a reaction, a muted badge.
    // (The look is kept: the deep link only places Emma in front of the crowd.)
    await lobby.page.goto(`${server.url}/r/${room}?name=Emma&${VIEWER}`);
    await waitForState(lobby.page, (n) => window.cyberspace?.state().peers.length === n && window.cyberspace.state().faceModel, { arg: CROWD.length, timeoutMs: 30000 });
    const me = lobby.page;
    await me.evaluate(() => window.cyberspace.setMode('walk'));
    bots[0].send({ type: MsgType.CHAT, payload: encodeChat('こんにちは! Welcome to the plaza') });
    bots[2].send({ type: MsgType.REACTION, payload: encodeReaction('🎉') });
    bots[3].send({ type: MsgType.EXPRESSION, payload: encodeExpression({ emotion: 2, intensity: 1 }) });
    await waitForState(me, () => window.cyberspace.state().peers.some((p) => p.shown?.bubble) && window.cyberspace.state().peers.some((p) => p.shown?.reaction));
    await framesDrawn(me, 15);
    await shoot(lobby, 'room', shots);

    // Fly Mode from above.
    await me.evaluate(() => window.cyberspace.setMode('fly'));
    await me.waitForTimeout(1200);
    await framesDrawn(me, 10);
    await shoot(lobby, 'room-fly', shots);

    // A phone.
    const phone = await launchUser({ viewport: { width: 390, height: 844 }, mobile: true, extraArgs: MIC });
    users.push(phone);
    await phone.page.goto(`${server.url}/r/${room}?name=Fumi&${VIEWER}`);
    await waitForState(phone.page, (n) => window.cyberspace?.state().peers.length === n && window.cyberspace.state().faceModel, { arg: CROWD.length + 1, timeoutMs: 30000 });
    await framesDrawn(phone.page, 10);
    await shoot(phone, 'room-phone', shots);
    // Its menu, folded into the Menu button.
    await phone.page.tap('#menu-button');
    await phone.page.locator('#menu-items').waitFor({ state: 'visible' });
    await shoot(phone, 'room-phone-menu', shots);
    await phone.page.keyboard.press('Escape');

    // Audio settings, over Emma's room.
    await me.evaluate(() => window.cyberspace.setMode('walk'));
    await me.click('#toggle-audio-settings');
    await me.locator('#audio-settings').waitFor({ state: 'visible' });
    await framesDrawn(me, 5);
    await shoot(lobby, 'room-audio-settings', shots);
    await me.click('#audio-close');

    // From behind the crowd: the name bands on the balloons' backs, the labels above them.
    const behind = await launchUser({ extraArgs: MIC });
    users.push(behind);
    await behind.page.goto(`${server.url}/r/${room}?name=Gil&x=6&z=2&heading=2.21`);
    await waitForState(behind.page, (n) => window.cyberspace?.state().peers.length === n && window.cyberspace.state().faceModel, { arg: CROWD.length + 2, timeoutMs: 30000 });
    await behind.page.evaluate(() => window.cyberspace.setMode('walk'));
    await framesDrawn(behind.page, 15);
    await shoot(behind, 'room-backs', shots);

    // The fitting tool on a smiling photo: it says so and offers the webcam.
    const fit = await launchUser({ viewport: { width: 1280, height: 800 } });
    users.push(fit);
    await fit.page.goto(`${server.url}/fit/index.html?new`);
    await waitForState(fit.page, () => document.body.dataset.ready === 'true', { timeoutMs: 90000 });
    await fit.page.setInputFiles('#file', path.join(ROOT, 'e2e/fixtures/astronaut.png'));
    await waitForState(fit.page, () => { const s = window.cyberspace.fit.state(); return s.faceFound && s.previewReady && !s.busy; }, { timeoutMs: 90000 });
    await fit.page.waitForTimeout(800);
    await shoot(fit, 'fit-smiling-photo', shots);

    // The AU editor asks before taking a key another emotion has.
    await fit.page.goto(`${server.url}/editor/index.html`);
    await fit.page.evaluate(() => window.auEditor.ready);
    await fit.page.getByLabel('Key').selectOption('F3');
    await fit.page.getByLabel('New emotion name').fill('grin');
    await fit.page.getByRole('button', { name: 'Save as new' }).click();
    await fit.page.getByRole('alertdialog').waitFor();
    await shoot(fit, 'editor-key-question', shots);

    for (const b of bots) b.close();
    await writeSheet(lobby, shots);
  } finally {
    for (const u of users) await u.close();
    await server.close();
  }
}

/** Draws every shot, captioned, on one sheet in a page of its own and saves it. */
async function writeSheet(user, shots) {
  const images = await Promise.all(shots.map(async (s) => ({ name: s.name, data: (await readFile(s.file)).toString('base64') })));
  const page = await user.context.newPage();
  const png = await page.evaluate(async (list) => {
    const loaded = await Promise.all(list.map((s) => new Promise((resolve, reject) => {
      const img = new Image();
      img.onload = () => resolve({ name: s.name, img });
      img.onerror = reject;
      img.src = `data:image/png;base64,${s.data}`;
    })));
    const cellH = 360;
    const pad = 16;
    const widths = loaded.map((l) => Math.round((l.img.width / l.img.height) * cellH));
    const perRow = 3;
    const rows = Math.ceil(loaded.length / perRow);
    const rowWidths = Array.from({ length: rows }, (_, r) => widths.slice(r * perRow, r * perRow + perRow).reduce((a, w) => a + w + pad, pad));
    const canvas = document.createElement('canvas');
    canvas.width = Math.max(...rowWidths);
    canvas.height = rows * (cellH + 40) + pad;
    const g = canvas.getContext('2d');
    g.fillStyle = '#1d2333';
    g.fillRect(0, 0, canvas.width, canvas.height);
    g.font = '600 18px system-ui, sans-serif';
    g.fillStyle = '#fff';
    loaded.forEach((l, i) => {
      const r = Math.floor(i / perRow);
      const x = pad + widths.slice(r * perRow, i).reduce((a, w) => a + w + pad, 0);
      const y = pad + r * (cellH + 40);
      g.drawImage(l.img, x, y + 24, widths[i], cellH);
      g.fillText(l.name, x, y + 16);
    });
    return canvas.toDataURL('image/png').split(',')[1];
  }, images);
  await page.close();
  const file = path.join(OUT, 'contact-sheet.png');
  await writeFile(file, Buffer.from(png, 'base64'));
  process.stdout.write(`screenshots: ${path.relative(ROOT, file)} (${shots.length} views)\n`);
}

main().catch((err) => {
  process.stderr.write(`screenshots: ${err.stack ?? err.message}\n`);
  process.exit(1);
});
