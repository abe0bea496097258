// Phones and tablets (issue 18 §6), in a touch-enabled mobile context (390x844, hasTouch,
// isMobile, deviceScaleFactor 2): the menu bar folds behind a Menu button whose list fits the
// screen, with the microphone button left on the bar; Help starts hidden; the on-screen joystick
// walks (up: forward, in the facing direction) and turns (sideways); one finger on the canvas looks
// round (Walk Mode: turns; Fly Mode: orbits); two fingers pinch the Fly Mode camera closer and back.
// Touches are CDP Input.dispatchTouchEvent, which the page sees as touch Pointer Events.
import test from 'node:test';
import assert from 'node:assert/strict';
import { framesDrawn, launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { chooseMenuItem } from './helpers/room-menu.js';
import { facing, wrapAngle } from '../web/world/movement.js';

const PHONE = { width: 390, height: 844 };
/** Chromium's fake microphone: the voice session starts, so Mute has something to mute. */
const FAKE_MIC = ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream'];
const LONG = { timeoutMs: 30000 };
/** What the menu's list holds at least (web/ui/hud.js; People from web/ui/people-panel.js; others may add theirs). */
const MENU_ITEMS = ['mode-walk', 'mode-fly', 'toggle-ptt', 'voice-setup', 'toggle-scope', 'toggle-self-view', 'toggle-people', 'toggle-help', 'copy-link'];
/** Radians a finger dragged one pixel turns or orbits (web/input/controls.js). */
const LOOK_RAD_PER_PX = 0.006;

const state = (page) => page.evaluate(() => window.cyberspace.state());
const box = (page, selector) => page.locator(selector).boundingBox();
const inside = (b) => b && b.x >= 0 && b.y >= 0 && b.x + b.width <= PHONE.width && b.y + b.height <= PHONE.height;
const overlap = (p, q) => p.x < q.x + q.width && q.x < p.x + p.width && p.y < q.y + q.height && q.y < p.y + p.height;

test('on a phone: a menu button, the microphone on the bar, no help in the way, a joystick, a finger to look round and a pinch to zoom', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const u = await launchUser({ viewport: PHONE, mobile: true, extraArgs: FAKE_MIC });
  t.after(async () => { await u.close(); await server.close(); });
  const { page } = u;
  const cdp = await u.context.newCDPSession(page);
  const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
  /** A finger (or two) put down, moved in `steps` even steps to `to`, and kept down. */
  const drag = async (from, to, steps = 5) => {
    await touch('touchStart', from);
    for (let i = 1; i <= steps; i++) await touch('touchMove', from.map(([x, y], k) => [x + ((to[k][0] - x) * i) / steps, y + ((to[k][1] - y) * i) / steps]));
  };
  const lift = () => touch('touchEnd', []);

  // 4 m east and 22 m south of the fountain, facing north: a few steps ahead are free.
  await page.goto(`${server.url}/r/phone?name=Pia&x=4&z=22&heading=0`);
  await waitForState(page, () => window.cyberspace?.state().connected && window.cyberspace.state().audio !== null && window.cyberspace.state().faceModel, { ...LONG, what: 'in the room with the voice started' });
  assert.equal(await page.evaluate(() => window.innerWidth), PHONE.width, 'the page is laid out at the phone\'s width');

  // The bar: brand, room, microphone and Menu, all on the screen; the rest folded away.
  const menuButton = page.locator('#menu-button');
  assert.equal(await menuButton.isVisible(), true, 'a Menu button');
  assert.equal(await menuButton.textContent(), '☰Menu');
  assert.equal(await menuButton.getAttribute('aria-expanded'), 'false');
  assert.equal(await menuButton.getAttribute('aria-controls'), 'menu-items');
  assert.equal(await page.isVisible('#mode-fly'), false, 'the items are folded away');
  for (const s of ['.menubar .brand', '.menubar .room-name', '#toggle-mute', '#menu-button']) assert.ok(inside(await box(page, s)), `${s} is on the screen`);
  assert.equal(await page.isVisible('#help'), false, 'Help does not cover the scene');
  assert.equal(await page.getAttribute('#toggle-help', 'aria-checked'), 'false');

  // Mute, straight from the bar: the state and the button follow.
  assert.equal((await state(page)).self.muted, false);
  await page.tap('#toggle-mute');
  await waitForState(page, () => window.cyberspace.state().self.muted === true, { ...LONG, what: 'muted by the bar\'s microphone button' });
  assert.equal(await page.getAttribute('#toggle-mute', 'aria-checked'), 'true');
  assert.equal(await page.textContent('#toggle-mute .mute-text'), 'Unmute');
  await framesDrawn(page, 3);
  await screenshot(page, 'phone-01-menu-closed-muted');
  await page.tap('#toggle-mute');
  await waitForState(page, () => window.cyberspace.state().self.muted === false, { ...LONG, what: 'unmuted again' });

  // Push-to-talk on a phone (no V key): the microphone button is held to talk.
  await chooseMenuItem(page, '#toggle-ptt', { tap: true });
  await waitForState(page, () => window.cyberspace.state().audio.transmitting === false, { ...LONG, what: 'push-to-talk on: not transmitting' });
  const mic = await box(page, '#toggle-mute');
  await touch('touchStart', [[mic.x + mic.width / 2, mic.y + mic.height / 2]]);
  await waitForState(page, () => window.cyberspace.state().audio.transmitting && window.cyberspace.state().audio.muteButton.live, { ...LONG, what: 'live while the microphone button is held' });
  await lift();
  await waitForState(page, () => !window.cyberspace.state().audio.transmitting && !window.cyberspace.state().audio.muteButton.live, { ...LONG, what: 'silent again once it is let go' });
  assert.equal((await state(page)).self.muted, false, 'holding to talk did not also toggle Mute');
  await chooseMenuItem(page, '#toggle-ptt', { tap: true });
  await waitForState(page, () => window.cyberspace.state().audio.transmitting === true, { ...LONG, what: 'push-to-talk off: transmitting again' });

  // The menu's list: every item on the screen.
  await page.tap('#menu-button');
  assert.equal(await menuButton.getAttribute('aria-expanded'), 'true');
  assert.equal(await page.getAttribute('#menu-items', 'role'), 'menu');
  const shownItems = await page.$$eval('#menu-items button', (bs) => bs.filter((b) => b.offsetParent !== null).map((b) => b.id));
  for (const id of MENU_ITEMS) assert.ok(shownItems.includes(id), `${id} is in the list (${shownItems})`);
  for (const id of shownItems) {
    const b = await box(page, `#${id}`);
    assert.ok(inside(b), `${id} ${JSON.stringify(b)} fits the ${PHONE.width}x${PHONE.height} screen`);
    assert.ok(b.height >= 34, `${id} is big enough for a finger (${b.height} px)`);
  }
  await framesDrawn(page, 3);
  await screenshot(page, 'phone-02-menu-open');
  // Escape closes it, back on the button.
  await page.keyboard.press('Escape');
  assert.equal(await menuButton.getAttribute('aria-expanded'), 'false');
  assert.equal(await page.isVisible('#mode-fly'), false);
  assert.equal(await page.evaluate(() => document.activeElement?.id), 'menu-button');
  // By keyboard: arrow down opens it on the first item, arrows and End move, Escape closes.
  await page.keyboard.press('ArrowDown');
  assert.equal(await page.evaluate(() => document.activeElement?.id), 'mode-walk');
  await page.keyboard.press('ArrowDown');
  assert.equal(await page.evaluate(() => document.activeElement?.id), 'mode-fly');
  await page.keyboard.press('End');
  assert.equal(await page.evaluate(() => document.activeElement?.id), 'copy-link');
  await page.keyboard.press('Escape');
  assert.equal(await menuButton.getAttribute('aria-expanded'), 'false');
  assert.equal(await page.evaluate(() => document.activeElement?.id), 'menu-button');
  // Choosing an item closes the list: Help, asked for, opens at the top clear of the chat.
  await chooseMenuItem(page, '#toggle-help', { tap: true });
  assert.equal(await menuButton.getAttribute('aria-expanded'), 'false', 'choosing an item closes the list');
  assert.equal(await page.isVisible('#help'), true);
  const helpBox = await box(page, '#help');
  assert.ok(inside(helpBox), `the help ${JSON.stringify(helpBox)} fits the screen`);
  for (const s of ['#chat', '#emotion-bar']) assert.ok(!overlap(helpBox, await box(page, s)), `the help does not cover ${s}`);
  await framesDrawn(page, 3);
  await screenshot(page, 'phone-03-help-open');
  await page.tap('#help .help-close');
  assert.equal(await page.isVisible('#help'), false, 'Close folds the help away');

  // The joystick: bottom left, above the emotion bar and the chat, covering neither.
  assert.equal((await state(page)).joystick.shown, true);
  const stickBox = await box(page, '#joystick');
  assert.ok(inside(stickBox), `the joystick ${JSON.stringify(stickBox)} is on the screen`);
  assert.ok(stickBox.x < PHONE.width / 3, 'at the left');
  for (const s of ['#chat', '#emotion-bar']) assert.ok(!overlap(stickBox, await box(page, s)), `the joystick does not cover ${s}`);
  const centre = [stickBox.x + stickBox.width / 2, stickBox.y + stickBox.height / 2];

  // Pushed up: she walks forward, the way she faces, without turning.
  const s0 = (await state(page)).self;
  await drag([centre], [[centre[0], centre[1] - 80]]);
  await waitForState(page, () => window.cyberspace.state().joystick.y === 1, { what: 'the stick read full forward' });
  const walked = await waitForState(page, (p0) => {
    const p = window.cyberspace.state().self.position;
    return Math.hypot(p[0] - p0[0], p[2] - p0[2]) > 1.5 && window.cyberspace.state().self;
  }, { ...LONG, arg: s0.position, what: 'walking 1.5 m on the joystick' });
  await lift();
  await waitForState(page, () => window.cyberspace.state().joystick.y === 0, { what: 'the stick back at rest' });
  const [fx, fz] = facing(s0.heading);
  const [dx, dz] = [walked.position[0] - s0.position[0], walked.position[2] - s0.position[2]];
  const along = dx * fx + dz * fz;
  t.diagnostic(`walked ${Math.hypot(dx, dz).toFixed(2)} m, ${along.toFixed(2)} m of it ahead`);
  assert.ok(along > 0.999 * Math.hypot(dx, dz), `forward along the heading (moved ${dx.toFixed(3)}, ${dz.toFixed(3)})`);
  assert.ok(Math.abs(wrapAngle(walked.heading - s0.heading)) < 1e-9, 'straight up does not turn');

  // Pushed right: she turns right (heading falls) on the spot.
  const s1 = (await state(page)).self;
  await drag([centre], [[centre[0] + 80, centre[1]]]);
  await waitForState(page, () => window.cyberspace.state().joystick.x === 1, { what: 'the stick read full right' });
  const turned = await waitForState(page, (h0) => {
    const s = window.cyberspace.state().self;
    const d = ((s.heading - h0 + 3 * Math.PI) % (2 * Math.PI)) - Math.PI;
    return d < -0.5 && s;
  }, { ...LONG, arg: s1.heading, what: 'turning right on the joystick' });
  await lift();
  await waitForState(page, () => window.cyberspace.state().joystick.x === 0, { what: 'the stick back at rest' });
  const s2 = (await state(page)).self;
  assert.ok(Math.hypot(s2.position[0] - s1.position[0], s2.position[2] - s1.position[2]) < 1e-9, 'sideways turns without walking');
  t.diagnostic(`turned ${wrapAngle(turned.heading - s1.heading).toFixed(2)} rad`);

  // One finger on the canvas, dragged 100 px to the left: she looks 0.6 rad to the left.
  const look = [[260, 400], [160, 400]];
  assert.equal(await page.evaluate(([x, y]) => document.elementFromPoint(x, y)?.id, look[0]), 'view', 'the finger lands on the scene');
  assert.equal(await page.evaluate(([x, y]) => document.elementFromPoint(x, y)?.id, look[1]), 'view');
  await drag([look[0]], [look[1]], 10);
  await lift();
  // Each move was handled when its dispatch returned; the next frame's step takes what they looked.
  await framesDrawn(page, 2);
  const looked = (await state(page)).self;
  const lookedRad = wrapAngle(looked.heading - s2.heading);
  assert.ok(Math.abs(lookedRad - 100 * LOOK_RAD_PER_PX) < 1e-6, `100 px looks ${100 * LOOK_RAD_PER_PX} rad (looked ${lookedRad})`);
  assert.deepEqual(looked.position, s2.position, 'looking round does not walk');

  // Fly Mode: one finger circles the camera round, two pinch it closer and back.
  await chooseMenuItem(page, '#mode-fly', { tap: true });
  await waitForState(page, () => window.cyberspace.state().mode === 'fly', { what: 'Fly Mode' });
  assert.equal(await menuButton.getAttribute('aria-expanded'), 'false');
  const o0 = (await state(page)).orbit;
  await drag([look[0]], [look[1]], 10);
  await lift();
  const o1 = (await state(page)).orbit;
  assert.ok(Math.abs(o1.yaw - o0.yaw - 100 * LOOK_RAD_PER_PX) < 1e-6, `a finger 100 px left orbits ${100 * LOOK_RAD_PER_PX} rad (${o1.yaw - o0.yaw})`);
  assert.equal(o1.distance, o0.distance, 'one finger does not zoom');
  // Fingers 100 px apart spread to 200 px: half the distance (the wheel's zoom path).
  await drag([[145, 420], [245, 420]], [[95, 420], [295, 420]], 6);
  await lift();
  const o2 = (await state(page)).orbit;
  t.diagnostic(`pinch: the camera from ${o1.distance.toFixed(2)} m to ${o2.distance.toFixed(2)} m`);
  assert.ok(Math.abs(o2.distance - o1.distance / 2) < 1e-6 * o1.distance, `spread x2: half as far (${o1.distance} -> ${o2.distance})`);
  await framesDrawn(page, 5);
  await screenshot(page, 'phone-04-fly-pinched');
  await drag([[95, 420], [295, 420]], [[145, 420], [245, 420]], 6);
  await lift();
  const o3 = (await state(page)).orbit;
  assert.ok(Math.abs(o3.distance - o1.distance) < 1e-6 * o1.distance, `pinched back: as far as before (${o3.distance})`);

  assert.deepEqual(u.consoleErrors.filter((e) => !/microphone|getUserMedia|NotFoundError/i.test(e)), [], 'no errors in the page');
});
