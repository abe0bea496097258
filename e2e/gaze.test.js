// Eye contact (issue 19): when A looks at B, B sees A's eyes pointed at B's camera. Two users, two
// browser processes: A stands with B 22 degrees to its left (seen from A's camera, 2.8 m away),
// outside the 20-degree cone of "the person it is turned towards", so A looks ahead; then A's
// pointer rests on B and A looks at B (27 degrees from A's eyes, on the balloon's front: within
// the eyes' 30-degree reach, so only the eyes turn).
// Checked in B's view by the eye rotation in state() (how far A's eyes point from B's camera) and
// by pictures of A's eyes cropped from B's canvas: the pupils move by a measurable number of pixels. A blinks on an
// emotion change, and every 2-6 s.
import test from 'node:test';
import assert from 'node:assert/strict';
import { writeFile, mkdir } from 'node:fs/promises';
import path from 'node:path';
import { launchUser, waitForState, screenshot, ARTIFACTS } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';

const DEG = Math.PI / 180;
/** B stands this far from A (m), this far to A's left (degrees), facing A. */
const DISTANCE_M = 2.8;
const OFF_AXIS_DEG = 22;
const B_AT = [-DISTANCE_M * Math.sin(OFF_AXIS_DEG * DEG), 0, -DISTANCE_M * Math.cos(OFF_AXIS_DEG * DEG)];
const B_HEADING = Math.atan2(-(0 - B_AT[0]), -(0 - B_AT[2]));

/**
 * In B's page, inside the animation frame after the one drawn (the WebGL drawing buffer still
 * holds it): the state of that frame and a crop of the canvas round A's eyes, so that no blink or
 * saccade can fall between what state() says and what the picture shows (a page.screenshot takes
 * seconds on a loaded machine, with several blinks and saccades in between). Each eye's pupil is
 * the centroid of its dark pixels (pupil and iris are near black and brown, the eye white and skin
 * lighter) within an ellipse round the eye's centre on the screen (the open eye between the lids).
 * Returns the peer's state, the pupils' offsets from the eyes' centres (CSS px), the crop as a PNG
 * and an 8x enlargement with the ellipses (blue) and pupils (red) marked; null while A blinks.
 */
function grabEyes(id) {
  return new Promise((resolve) => requestAnimationFrame(async () => {
    const peer = window.cyberspace.state().peers.find((p) => p.id === id);
    if (peer.blink.weight > 0) { resolve(null); return; }
    const view = document.getElementById('view');
    const scale = view.width / view.clientWidth; // drawing buffer px per CSS px (the resolution governor may lower it)
    const [l, r] = peer.eyes.screen;
    const apart = Math.hypot(r[0] - l[0], r[1] - l[1]);
    const clip = { x: Math.min(l[0], r[0]) - apart * 0.6, y: (l[1] + r[1]) / 2 - apart * 0.45, width: apart * 2.2, height: apart * 0.9 };
    const sx = Math.round(clip.x * scale);
    const sy = Math.round(clip.y * scale);
    const sw = Math.round(clip.width * scale);
    const sh = Math.round(clip.height * scale);
    const crop = new OffscreenCanvas(sw, sh);
    const g = crop.getContext('2d');
    g.drawImage(view, sx, sy, sw, sh, 0, 0, sw, sh); // now, before this frame's buffer is handed on
    const { data, width } = g.getImageData(0, 0, sw, sh);
    // the eyeball (12 of the 63 mm between the eyes) less a little, so the lids stay outside
    const radius = apart * (11 / 63) * scale;
    const found = peer.eyes.screen.map(([ex, ey]) => {
      const cx = ex * scale - sx;
      const cy = ey * scale - sy;
      // the open eye is a slit: an ellipse as wide as the eyeball and a third as tall, clear of the
      // dark line of the upper lid
      const ry = radius * 0.35;
      const inside = [];
      for (let y = Math.max(0, Math.floor(cy - ry)); y < Math.min(sh, Math.ceil(cy + ry)); y++) {
        for (let x = Math.max(0, Math.floor(cx - radius)); x < Math.min(sw, Math.ceil(cx + radius)); x++) {
          if (((x - cx) / radius) ** 2 + ((y - cy) / ry) ** 2 > 1) continue;
          const i = (y * width + x) * 4;
          inside.push({ x, y, lum: 0.2126 * data[i] + 0.7152 * data[i + 1] + 0.0722 * data[i + 2] });
        }
      }
      // dark against this eye's own light: below a quarter of the way from its darkest to its median
      const sorted = inside.map((p) => p.lum).sort((u, v) => u - v);
      const darkest = sorted[Math.floor(sorted.length * 0.03)];
      const median = sorted[Math.floor(sorted.length / 2)];
      const threshold = darkest + (median - darkest) / 4;
      let n = 0; let mx = 0; let my = 0;
      for (const p of inside) if (p.lum <= threshold) { n++; mx += p.x; my += p.y; }
      return n ? { dx: (mx / n - cx) / scale, dy: (my / n - cy) / scale, x: mx / n, y: my / n, cx, cy, pixels: n } : null;
    });
    const k = 8;
    const big = new OffscreenCanvas(sw * k, sh * k);
    const bg = big.getContext('2d');
    bg.imageSmoothingEnabled = false;
    bg.drawImage(crop, 0, 0, big.width, big.height);
    for (const p of found) {
      if (!p) continue;
      bg.strokeStyle = '#39f';
      bg.beginPath(); bg.ellipse(p.cx * k, p.cy * k, radius * k, radius * 0.35 * k, 0, 0, 2 * Math.PI); bg.stroke();
      bg.strokeStyle = '#f00';
      bg.beginPath(); bg.moveTo(p.x * k - 10, p.y * k); bg.lineTo(p.x * k + 10, p.y * k); bg.moveTo(p.x * k, p.y * k - 10); bg.lineTo(p.x * k, p.y * k + 10); bg.stroke();
    }
    const b64 = async (c) => {
      const bytes = new Uint8Array(await (await c.convertToBlob({ type: 'image/png' })).arrayBuffer());
      let bin = '';
      for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
      return btoa(bin);
    };
    resolve({ peer, apart, scale, pupils: found.map((p) => p && { dx: p.dx, dy: p.dy, pixels: p.pixels }), png: await b64(crop), enlarged: await b64(big) });
  }));
}

/** A's eyes as B sees them, from a frame without a blink (tried again while A blinks). */
async function eyesShot(B, aId, name) {
  for (let attempt = 0; attempt < 20; attempt++) {
    const shot = await B.page.evaluate(grabEyes, aId);
    if (!shot) continue;
    await mkdir(ARTIFACTS, { recursive: true });
    await writeFile(path.join(ARTIFACTS, `${name}.png`), Buffer.from(shot.png, 'base64'));
    await writeFile(path.join(ARTIFACTS, `${name}-x8.png`), Buffer.from(shot.enlarged, 'base64'));
    return { ...shot, attempts: attempt + 1 };
  }
  throw new Error(`A blinked in 20 frames of ${name} in a row`);
}

test('gaze: A looks at B -> B sees A\'s eyes on its camera; A looks away -> they are not; the pupils move', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const A = await launchUser();
  const B = await launchUser();
  t.after(async () => { await A.close(); await B.close(); await server.close(); });

  await A.page.goto(`${server.url}/r/gaze?name=Aiko&x=0&z=0&heading=0`);
  // (generous waits: a page's first load takes tens of seconds on a loaded 2-core machine)
  const aId = await waitForState(A.page, () => window.cyberspace?.state().connected && window.cyberspace.state().self.id, { timeoutMs: 60000, what: 'A joined' });
  await B.page.goto(`${server.url}/r/gaze?name=Ben&x=${B_AT[0]}&z=${B_AT[2]}&heading=${B_HEADING}`);
  const bId = await waitForState(B.page, () => window.cyberspace?.state().connected && window.cyberspace.state().self.id, { timeoutMs: 60000, what: 'B joined' });
  // Both faces drawn with the standard face model, each seeing the other.
  await waitForState(B.page, (id) => {
    const s = window.cyberspace.state();
    return s.faceModel && s.peers.find((p) => p.id === id)?.eyes?.screen;
  }, { arg: aId, timeoutMs: 60000, what: 'A\'s face model and eyes in B\'s view' });
  await waitForState(A.page, (id) => {
    const s = window.cyberspace.state();
    return s.faceModel && s.peers.find((p) => p.id === id)?.eyes?.screen;
  }, { arg: bId, timeoutMs: 60000, what: 'B\'s face in A\'s view' });

  // 1. A looks ahead: B is 27 degrees off A's view axis, outside the cone; nobody speaks.
  const ahead = await waitForState(A.page, () => {
    const g = window.cyberspace.state().self.gaze;
    return g.target === null && g.yaw === 0 && g.pitch === 0 && g;
  }, { what: 'A looking ahead, at nobody', timeoutMs: 30000 });
  t.diagnostic(`A's own gaze, looking ahead: ${JSON.stringify(ahead)}`);
  await waitForState(B.page, (id) => {
    const a = window.cyberspace.state().peers.find((p) => p.id === id);
    return a.gaze.target === null && a.eyes.offCameraDeg > 15;
  }, { arg: aId, what: 'B seeing A\'s eyes pointed away from B\'s camera', timeoutMs: 30000 });
  const away = await eyesShot(B, aId, 'gaze-away');
  t.diagnostic(`A looks away, in B's view (shot ${away.attempts}): eyes ${JSON.stringify(away.peer.eyes)} pupils ${JSON.stringify(away.pupils)}`);
  assert.ok(away.peer.eyes.offCameraDeg > 15, `A's eyes point ${away.peer.eyes.offCameraDeg} degrees from B's camera`);
  assert.ok(Math.abs(away.peer.eyes.yaw) <= 6, `A's eyes ahead (${away.peer.eyes.yaw} degrees: a saccade at most)`);

  // 2. A's pointer rests on B: A looks at B.
  const bOnA = await A.page.evaluate((id) => window.cyberspace.state().peers.find((p) => p.id === id).eyes.screen, bId);
  const onB = [(bOnA[0][0] + bOnA[1][0]) / 2, (bOnA[0][1] + bOnA[1][1]) / 2 + 20];
  await A.page.mouse.move(onB[0], onB[1]);
  const looking = await waitForState(A.page, (id) => {
    const g = window.cyberspace.state().self.gaze;
    return g.target === id && g;
  }, { arg: bId, what: 'A\'s gaze on B once the pointer rests on B', timeoutMs: 30000 });
  t.diagnostic(`A's own gaze, pointer on B: ${JSON.stringify(looking)}`);
  assert.ok(Math.abs(looking.yaw - OFF_AXIS_DEG) <= 2, `gaze yaw ${looking.yaw} toward B, ${OFF_AXIS_DEG} degrees to the left`);
  await waitForState(B.page, ([id, me]) => {
    const a = window.cyberspace.state().peers.find((p) => p.id === id);
    return a.gaze.target === me && a.eyes.offCameraDeg < 4;
  }, { arg: [aId, bId], what: 'B seeing A\'s eyes on B\'s camera (within 4 degrees, saccades included)', timeoutMs: 30000 });
  const at = await eyesShot(B, aId, 'gaze-at-viewer');
  await screenshot(B.page, 'gaze-b-view'); // B's whole view, for a person to look at
  t.diagnostic(`A looks at B, in B's view (shot ${at.attempts}): eyes ${JSON.stringify(at.peer.eyes)} pupils ${JSON.stringify(at.pupils)}`);
  assert.ok(at.peer.eyes.offCameraDeg < 4, `A's eyes ${at.peer.eyes.offCameraDeg} degrees from B's camera`);
  assert.ok(at.peer.eyes.yaw > 20, `A's eyes turned ${at.peer.eyes.yaw} degrees to A's left (toward B)`);
  assert.ok(Math.abs(at.peer.eyes.head.yaw) < 1, `within the eyes' reach the head does not turn (${at.peer.eyes.head.yaw})`);

  // The pupils in the pictures: A's left is B's right, so they move right on B's screen. A saccade
  // (up to 5 degrees at nobody, 1.5 on a face) can take about 1 px off one shot's shift: each eye
  // must move more than 1 px, both together more than 2 px on average.
  const turnedDeg = at.peer.eyes.yaw - away.peer.eyes.yaw;
  const shifts = [];
  for (const [i, side] of [[0, 'right eye'], [1, 'left eye']]) {
    assert.ok(away.pupils[i] && at.pupils[i], `${side}: a pupil found in both crops`);
    const shift = at.pupils[i].dx - away.pupils[i].dx;
    shifts.push(shift);
    t.diagnostic(`${side}: pupil ${away.pupils[i].dx.toFixed(2)} -> ${at.pupils[i].dx.toFixed(2)} px from the eye's centre (shift ${shift.toFixed(2)} px for ${turnedDeg.toFixed(1)} degrees, ${(shift / turnedDeg).toFixed(3)} px per degree; eyes ${away.apart.toFixed(1)} px apart)`);
    assert.ok(shift > 1, `${side}: the pupil moved ${shift.toFixed(2)} px toward B (more than 1)`);
  }
  const meanShift = (shifts[0] + shifts[1]) / 2;
  assert.ok(meanShift > 2, `the pupils moved ${meanShift.toFixed(2)} px toward B on average (more than 2)`);

  // 3. The pointer leaves B: A looks ahead again.
  await A.page.mouse.move(640, 80);
  await waitForState(B.page, (id) => {
    const a = window.cyberspace.state().peers.find((p) => p.id === id);
    return a.gaze.target === null && a.eyes.offCameraDeg > 15;
  }, { arg: aId, what: 'A looking away again in B\'s view', timeoutMs: 30000 });

  // 4. Blinks: on an emotion change at once (the blink begins in the frame the new emotion is
  // first drawn in), and on their own every 2-6 s.
  await A.page.keyboard.press('F3');
  const changed = await waitForState(B.page, (id) => {
    const a = window.cyberspace.state().peers.find((p) => p.id === id);
    return a.emotion === 'happiness' && a.emotionAtS !== null && a;
  }, { arg: aId, timeoutMs: 30000, what: 'A happy in B\'s view' });
  t.diagnostic(`A's emotion changed in B's view at ${changed.emotionAtS.toFixed(3)} s; recent blinks began at ${changed.blink.recentAtS.map((s) => s.toFixed(3)).join(', ')} s`);
  // the change's own blink, or (one time in twenty) a natural one under way that it does not interrupt
  assert.ok(changed.blink.recentAtS.some((s) => s <= changed.emotionAtS + 1e-6 && s > changed.emotionAtS - 0.18), 'a blink began with the emotion change');
  // the natural blinks before it came 2-6 s apart
  const natural = changed.blink.recentAtS.filter((s) => s < changed.emotionAtS - 1e-6);
  const gaps = natural.slice(1).map((s, i) => s - natural[i]);
  assert.ok(gaps.length >= 3 && gaps.every((g) => g > 2 - 1e-6 && g < 6 + 1e-6), `natural blinks ${gaps.map((g) => g.toFixed(2)).join(', ')} s apart`);
  const t0 = Date.now();
  await waitForState(B.page, ([id, n]) => window.cyberspace.state().peers.find((p) => p.id === id).blink.count > n, { arg: [aId, changed.blink.count], timeoutMs: 12000, what: 'A\'s next natural blink' });
  t.diagnostic(`the next blink ${((Date.now() - t0) / 1000).toFixed(1)} s later (2-6 s after the one of the change, as B drew it)`);
  assert.deepEqual(A.consoleErrors, []);
  assert.deepEqual(B.consoleErrors, []);
});
