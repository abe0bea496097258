// The fitting tool is calm (issue 18 §14), at 1280x720 with the astronaut photo
// (e2e/fixtures/README.md): wheel, trackpad pinch and two-finger pinch zoom about the pointer;
// a 20 px scale or rotate drag changes the fit a little, in proportion to the drag, wherever it
// starts; and Save is on screen without scrolling, before and after a photo is loaded.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchUser, screenshot, waitForState } from '../helpers/browser.js';
import { startTestServer } from '../helpers/server.js';

const PHOTO = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../fixtures/astronaut.png');
const VIEWPORT = { width: 1280, height: 720 };
// Bounds asserted for one 20 px drag (the tool's gains give x1.030 and 2.0 degrees)
const MAX_SCALE_CHANGE = 0.04; // 4 %
const MAX_TURN_DEG = 3;
// Bound on how far the image point under the pointer (or between the fingers) may drift by zooming
const MAX_DRIFT_PX = 2;
const CHEEK = 454; // on the viewer's right, far out from the face centre
const NOSE_TIP = 4; // right by the face centre

let server;
before(async () => { server = await startTestServer(); });
after(async () => { await server?.close(); });

const state = (page) => page.evaluate(() => window.cyberspace.fit.state());
const clientPoint = (page, i) => page.evaluate((i) => window.cyberspace.fit.clientPoint(i), i);
const imageAt = (page, [x, y]) => page.evaluate(([x, y]) => window.cyberspace.fit.imageAt(x, y), [x, y]);

/** Face width (cheek to cheek, image px) and roll (eye centre to eye centre, degrees) of a fit. */
function measure(v) {
  const mid = (a, b) => [(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2];
  const [r, l] = [mid(33, 133), mid(362, 263)];
  return { width: Math.hypot(v[454][0] - v[234][0], v[454][1] - v[234][1]), rollDeg: (Math.atan2(l[1] - r[1], l[0] - r[0]) * 180) / Math.PI };
}

/** Client pixels per image pixel now. */
async function clientPerImagePx(page) {
  const { zoom, photo } = await state(page);
  const rect = await page.evaluate(() => { const r = document.getElementById('fit-canvas').getBoundingClientRect(); return { width: r.width, height: r.height }; });
  return zoom * Math.min(rect.width / photo.width, rect.height / photo.height);
}

/** How far (client px) the image point that was under `at` has moved away from `at`. */
async function driftPx(page, at, imageBefore) {
  const now = await imageAt(page, at);
  return Math.hypot(now[0] - imageBefore[0], now[1] - imageBefore[1]) * (await clientPerImagePx(page));
}

/** Save's box, and whether it is inside the viewport, unscrolled, on top, and nothing scrolls to reach it. */
const saveInView = (page) => page.evaluate(({ width, height }) => {
  const save = document.getElementById('save');
  const r = save.getBoundingClientRect();
  const hit = document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2);
  const scrolled = [document.scrollingElement, ...document.querySelectorAll('#panel, #panel *')]
    .filter((e) => e.scrollTop !== 0 || e.scrollLeft !== 0).map((e) => e.id || e.tagName);
  return {
    box: { left: r.left, top: r.top, right: r.right, bottom: r.bottom },
    inside: r.width > 0 && r.height > 0 && r.left >= 0 && r.top >= 0 && r.right <= width && r.bottom <= height,
    onTop: hit === save || save.contains(hit),
    pageScrolls: document.scrollingElement.scrollHeight > height || document.scrollingElement.scrollWidth > width,
    scrolled,
  };
}, VIEWPORT);

function assertSaveInView(s, when) {
  assert.ok(s.inside, `${when}: Save at ${JSON.stringify(s.box)} lies inside ${VIEWPORT.width}x${VIEWPORT.height}`);
  assert.ok(s.onTop, `${when}: nothing covers Save`);
  assert.equal(s.pageScrolls, false, `${when}: the page itself does not scroll`);
  assert.deepEqual(s.scrolled, [], `${when}: nothing was scrolled`);
}

/**
 * Drags from vertex `grab` by (dx, dy) client px in 5 equal steps, reading the fit after each,
 * then undoes the drag. Returns the width ratio and roll change after each step.
 */
async function dragSteps(page, mode, grab, [dx, dy]) {
  await page.getByLabel(mode).check();
  const start = measure((await state(page)).vertices);
  const [gx, gy] = await clientPoint(page, grab);
  await page.mouse.move(gx, gy);
  await page.mouse.down();
  const steps = [];
  for (let k = 1; k <= 5; k++) {
    await page.mouse.move(gx + (dx * k) / 5, gy + (dy * k) / 5);
    const m = measure((await state(page)).vertices);
    steps.push({ ratio: m.width / start.width, turnDeg: m.rollDeg - start.rollDeg });
  }
  await page.mouse.up();
  assert.equal((await state(page)).undo, 1, `the ${mode} drag is one undo step`);
  await page.getByRole('button', { name: 'Undo' }).click();
  return steps;
}

test('zoom follows the pointer, 20 px scale and rotate drags are gentle, Save is in view at 1280x720', { timeout: 180000 }, async () => {
  const user = await launchUser({ viewport: VIEWPORT });
  const { page } = user;
  try {
    await page.goto(`${server.url}/fit/index.html?new`);
    await waitForState(page, () => document.body.dataset.ready === 'true', { timeoutMs: 60000 });
    assertSaveInView(await saveInView(page), 'on load');
    await screenshot(page, 'fit-calm-01-loaded');

    await page.setInputFiles('#file', PHOTO);
    await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.faceFound && s.vertices.length === 468 && !s.busy; }, { timeoutMs: 60000 });
    await waitForState(page, () => window.cyberspace.fit.state().previewReady, { timeoutMs: 30000 });
    assertSaveInView(await saveInView(page), 'with a photo');
    await screenshot(page, 'fit-calm-02-photo');

    // 1. zoom about the pointer: the wheel, in and out, over the mouth corner (off the canvas centre)
    const [mx, my] = (await clientPoint(page, 61)).map(Math.round);
    const under = await imageAt(page, [mx, my]);
    await page.mouse.move(mx, my);
    for (let k = 0; k < 3; k++) await page.mouse.wheel(0, -250);
    await waitForState(page, () => window.cyberspace.fit.state().zoom > 2, { what: 'the wheel zoomed in' });
    const wheelIn = await driftPx(page, [mx, my], under);
    assert.ok(wheelIn <= MAX_DRIFT_PX, `wheel in: the point under the pointer moved ${wheelIn.toFixed(2)} px`);
    const zoomedIn = (await state(page)).zoom;
    await page.mouse.wheel(0, 300);
    await waitForState(page, (z) => window.cyberspace.fit.state().zoom < z, { arg: zoomedIn, what: 'the wheel zoomed out' });
    const wheelOut = await driftPx(page, [mx, my], under);
    assert.ok(wheelOut <= MAX_DRIFT_PX, `wheel out: the point under the pointer moved ${wheelOut.toFixed(2)} px`);
    await screenshot(page, 'fit-calm-03-wheel-zoom');
    await page.getByRole('button', { name: 'Fit view' }).click();

    // a trackpad pinch (Chromium sends it as Ctrl + wheel events), spreading 2x about the pointer
    const cdp = await page.context().newCDPSession(page);
    const P = [mx + 60, my - 40];
    const underPinch = await imageAt(page, P);
    await cdp.send('Input.synthesizePinchGesture', { x: P[0], y: P[1], scaleFactor: 2, gestureSourceType: 'mouse' });
    const pinched = (await state(page)).zoom;
    assert.ok(Math.abs(pinched - 2) < 0.2, `a 2x trackpad pinch zoomed to ${pinched}`);
    const trackpad = await driftPx(page, P, underPinch);
    assert.ok(trackpad <= MAX_DRIFT_PX, `trackpad pinch: the point under the pointer moved ${trackpad.toFixed(2)} px`);
    await page.getByRole('button', { name: 'Fit view' }).click();

    // two fingers on a touch screen, 44 px apart spreading to 124 px about P: zoom x124/44, and
    // the first finger's touch does not move the mesh
    const fit0 = await state(page);
    const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
    await touch('touchStart', [[P[0] - 22, P[1]]]);
    await touch('touchMove', [[P[0] - 24, P[1] + 2]]);
    await touch('touchStart', [[P[0] - 24, P[1] + 2], [P[0] + 20, P[1] + 2]]);
    const mid = [P[0] - 2, P[1] + 2];
    const underFingers = await imageAt(page, mid);
    for (let k = 1; k <= 10; k++) await touch('touchMove', [[P[0] - 24 - 4 * k, P[1] + 2], [P[0] + 20 + 4 * k, P[1] + 2]]);
    await touch('touchEnd', []);
    const fit1 = await state(page);
    assert.ok(Math.abs(fit1.zoom / fit0.zoom - 124 / 44) < 0.05, `a two-finger pinch 44 -> 124 px zoomed x${(fit1.zoom / fit0.zoom).toFixed(3)}`);
    const fingers = await driftPx(page, mid, underFingers);
    assert.ok(fingers <= MAX_DRIFT_PX, `two-finger pinch: the point between the fingers moved ${fingers.toFixed(2)} px`);
    assert.deepEqual(fit1.vertices, fit0.vertices, 'pinching does not move the mesh');
    assert.equal(fit1.undo, 0, 'pinching is no edit');
    await screenshot(page, 'fit-calm-04-pinched');
    await page.getByRole('button', { name: 'Fit view' }).click();

    // 2. a 20 px drag: a few percent of scale or a few degrees of turn, proportional, from a
    // grab far out on the cheek and one right by the centre (the nose tip)
    const report = [];
    for (const grab of [CHEEK, NOSE_TIP]) {
      const scale = await dragSteps(page, 'Scale', grab, [20, 0]);
      const last = scale.at(-1);
      report.push(`scale from ${grab}: x${last.ratio.toFixed(4)}`);
      assert.ok(last.ratio > 1 && last.ratio - 1 <= MAX_SCALE_CHANGE, `20 px scale drag from vertex ${grab}: x${last.ratio} (at most ${MAX_SCALE_CHANGE * 100} %)`);
      assert.ok(Math.abs(last.turnDeg) < 0.1, `a scale drag does not turn (${last.turnDeg} deg)`);
      // smooth: each 4 px step grows it about as much as the others
      const growth = scale.map((s, k) => Math.log(s.ratio) - (k ? Math.log(scale[k - 1].ratio) : 0));
      for (const g of growth) assert.ok(Math.abs(g - growth[0]) <= 0.2 * growth[0] + 1e-4, `even steps: ${growth.map((x) => x.toFixed(5))}`);

      const rotate = await dragSteps(page, 'Rotate', grab, [0, 20]);
      const turned = rotate.at(-1);
      report.push(`rotate from ${grab}: ${turned.turnDeg.toFixed(2)} deg`);
      assert.ok(turned.turnDeg > 0 && turned.turnDeg <= MAX_TURN_DEG, `20 px rotate drag from vertex ${grab}: ${turned.turnDeg} deg (clockwise, at most ${MAX_TURN_DEG})`);
      assert.ok(Math.abs(turned.ratio - 1) < 0.001, `a rotate drag does not scale (x${turned.ratio})`);
      const steps = rotate.map((s, k) => s.turnDeg - (k ? rotate[k - 1].turnDeg : 0));
      for (const d of steps) assert.ok(Math.abs(d - steps[0]) <= 0.2 * steps[0] + 0.01, `even steps: ${steps.map((x) => x.toFixed(3))}`);
    }
    console.log(`# 20 px drags: ${report.join('; ')}`);
    assert.equal((await state(page)).undo, 0, 'every drag was undone');
    assertSaveInView(await saveInView(page), 'after editing');
    await screenshot(page, 'fit-calm-05-after-drags');
    assert.deepEqual(user.consoleErrors, []);
  } finally {
    await user.close();
  }
});
