// Eye contact (issue 19): when A looks at B, B sees A's eyes pointed at B's camera. Two users, two
// browser processes: A stands with B 22 degrees to its left (seen from A's camera, 2.8 m away),
// outside the 20-degree cone of "the person it is turned towards", so A looks ahead; then A's
// pointer rests on B and A looks at B (27 degrees from A's eyes, on the balloon's front: within
// the eyes' 30-degree reach, so only the eyes turn).
// Checked in B's view by the eye rotation in state() (how far A's eyes point from B's camera) and
// by screenshots of A's eyes: the pupils move by a measurable number of pixels. A blinks on an
// emotion change, and every 2-6 s.
import test from 'node:test';
import assert from 'node:assert/strict';
import { writeFile, mkdir } from 'node:fs/promises';
import path from 'node:path';
import { launchUser, waitForState, framesDrawn, ARTIFACTS } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';

const DEG = Math.PI / 180;
/** B stands this far from A (m), this far to A's left (degrees), facing A. */
const DISTANCE_M = 2.8;
const OFF_AXIS_DEG = 22;
const B_AT = [-DISTANCE_M * Math.sin(OFF_AXIS_DEG * DEG), 0, -DISTANCE_M * Math.cos(OFF_AXIS_DEG * DEG)];
const B_HEADING = Math.atan2(-(0 - B_AT[0]), -(0 - B_AT[2]));

/**
 * In the page: each eye's pupil in a screenshot crop, as the centroid of its dark pixels (the
 * pupil and iris are near black and brown; the eye white and skin are lighter), within an ellipse
 * round the eye's centre on the screen (the open eye between the lids). Returns offsets from those
 * centres, CSS px.
 */
async function pupilOffsets(page, png, clip, eyes, radiusPx) {
  return page.evaluate(async ({ b64, clip, eyes, radiusPx }) => {
    const img = await createImageBitmap(new Blob([Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0))], { type: 'image/png' }));
    const c = new OffscreenCanvas(img.width, img.height);
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const { data, width } = g.getImageData(0, 0, img.width, img.height);
    const scale = img.width / clip.width;
    const found = eyes.map(([ex, ey]) => {
      const cx = (ex - clip.x) * scale;
      const cy = (ey - clip.y) * scale;
      const r = radiusPx * scale;
      // the open eye is a slit: an ellipse as wide as the eyeball, less than half as tall
      const ry = r * 0.45;
      const inside = [];
      for (let y = Math.max(0, Math.floor(cy - ry)); y < Math.min(img.height, Math.ceil(cy + ry)); y++) {
        for (let x = Math.max(0, Math.floor(cx - r)); x < Math.min(img.width, Math.ceil(cx + r)); x++) {
          if (((x - cx) / r) ** 2 + ((y - cy) / ry) ** 2 > 1) continue;
          const i = (y * width + x) * 4;
          inside.push({ x, y, lum: 0.2126 * data[i] + 0.7152 * data[i + 1] + 0.0722 * data[i + 2] });
        }
      }
      // dark against this eye's own light: below a third of the way from its darkest to its median
      const sorted = inside.map((p) => p.lum).sort((u, v) => u - v);
      const darkest = sorted[Math.floor(sorted.length * 0.03)];
      const median = sorted[Math.floor(sorted.length / 2)];
      const threshold = darkest + (median - darkest) / 3;
      let n = 0; let sx = 0; let sy = 0;
      for (const p of inside) if (p.lum <= threshold) { n++; sx += p.x; sy += p.y; }
      return n ? { dx: (sx / n - cx) / scale, dy: (sy / n - cy) / scale, x: sx / n, y: sy / n, cx, cy, r, pixels: n } : null;
    });
    // the crop enlarged 8x, each eye's ellipse (blue) and pupil (red) marked, for a person to look at
    const k = 8;
    const big = new OffscreenCanvas(img.width * k, img.height * k);
    const bg = big.getContext('2d');
    bg.imageSmoothingEnabled = false;
    bg.drawImage(img, 0, 0, big.width, big.height);
    for (const p of found) {
      if (!p) continue;
      bg.strokeStyle = '#39f';
      bg.beginPath(); bg.ellipse(p.cx * k, p.cy * k, p.r * k, p.r * 0.45 * k, 0, 0, 2 * Math.PI); bg.stroke();
      bg.strokeStyle = '#f00';
      bg.beginPath(); bg.moveTo(p.x * k - 10, p.y * k); bg.lineTo(p.x * k + 10, p.y * k); bg.moveTo(p.x * k, p.y * k - 10); bg.lineTo(p.x * k, p.y * k + 10); bg.stroke();
    }
    const bytes = new Uint8Array(await (await big.convertToBlob({ type: 'image/png' })).arrayBuffer());
    let bin = '';
    for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    return { pupils: found.map((p) => p && { dx: p.dx, dy: p.dy, pixels: p.pixels }), enlarged: btoa(bin) };
  }, { b64: png.toString('base64'), clip, eyes, radiusPx });
}

/** A's eyes as B sees them, and a screenshot of them with no blink between (retried until so). */
async function eyesShot(B, aId, name) {
  for (let attempt = 0; attempt < 10; attempt++) {
    await framesDrawn(B.page);
    const before = await B.page.evaluate((id) => window.cyberspace.state().peers.find((p) => p.id === id), aId);
    const [l, r] = before.eyes.screen;
    const apart = Math.hypot(r[0] - l[0], r[1] - l[1]);
    const clip = {
      x: Math.round(Math.min(l[0], r[0]) - apart * 0.6), y: Math.round((l[1] + r[1]) / 2 - apart * 0.45),
      width: Math.round(apart * 2.2), height: Math.round(apart * 0.9),
    };
    const png = await B.page.screenshot({ clip });
    const after = await B.page.evaluate((id) => window.cyberspace.state().peers.find((p) => p.id === id), aId);
    // no blink began or was under way around the shot
    if (before.blink.weight > 0 || after.blink.weight > 0 || before.blink.count !== after.blink.count) continue;
    await mkdir(ARTIFACTS, { recursive: true });
    await writeFile(path.join(ARTIFACTS, `${name}.png`), png);
    // the eyeball (12 of the 63 mm between the eyes) less a little, so the lids stay outside
    const radiusPx = apart * (11 / 63);
    const { pupils, enlarged } = await pupilOffsets(B.page, png, clip, before.eyes.screen, radiusPx);
    await writeFile(path.join(ARTIFACTS, `${name}-x8.png`), Buffer.from(enlarged, 'base64'));
    return { peer: before, after, pupils, apart };
  }
  throw new Error('A blinked through ten screenshots in a row');
}

test('gaze: A looks at B -> B sees A\'s eyes on its camera; A looks away -> they are not; the pupils move', { timeout: 180000 }, async (t) => {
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
  t.diagnostic(`A looks away, in B's view: eyes ${JSON.stringify(away.peer.eyes)} pupils ${JSON.stringify(away.pupils)}`);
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
  t.diagnostic(`A looks at B, in B's view: eyes ${JSON.stringify(at.peer.eyes)} pupils ${JSON.stringify(at.pupils)}`);
  assert.ok(at.peer.eyes.offCameraDeg < 4, `A's eyes ${at.peer.eyes.offCameraDeg} degrees from B's camera`);
  assert.ok(at.peer.eyes.yaw > 20, `A's eyes turned ${at.peer.eyes.yaw} degrees to A's left (toward B)`);
  assert.ok(Math.abs(at.peer.eyes.head.yaw) < 1, `within the eyes' reach the head does not turn (${at.peer.eyes.head.yaw})`);

  // The pupils in the pictures: A's left is B's right, so they move right on B's screen.
  for (const [i, side] of [[0, 'right eye'], [1, 'left eye']]) {
    assert.ok(away.pupils[i] && at.pupils[i], `${side}: a pupil found in both crops`);
    const shift = at.pupils[i].dx - away.pupils[i].dx;
    t.diagnostic(`${side}: pupil ${away.pupils[i].dx.toFixed(2)} -> ${at.pupils[i].dx.toFixed(2)} px from the eye's centre (shift ${shift.toFixed(2)} px; eyes ${away.apart.toFixed(1)} px apart)`);
    assert.ok(shift > 2, `${side}: the pupil moved ${shift.toFixed(2)} px toward B (more than 2)`);
  }

  // 3. The pointer leaves B: A looks ahead again.
  await A.page.mouse.move(640, 80);
  await waitForState(B.page, (id) => {
    const a = window.cyberspace.state().peers.find((p) => p.id === id);
    return a.gaze.target === null && a.eyes.offCameraDeg > 15;
  }, { arg: aId, what: 'A looking away again in B\'s view', timeoutMs: 30000 });

  // 4. Blinks: on an emotion change at once, and on their own every 2-6 s.
  const before = await B.page.evaluate((id) => window.cyberspace.state().peers.find((p) => p.id === id).blink.count, aId);
  await A.page.keyboard.press('F3');
  const afterChange = await waitForState(B.page, ([id, n]) => {
    const a = window.cyberspace.state().peers.find((p) => p.id === id);
    return a.emotion === 'happiness' && a.blink.count > n && a.blink.count;
  }, { arg: [aId, before], timeoutMs: 8000, what: 'A blinking as its emotion changes, in B\'s view' });
  const t0 = Date.now();
  await waitForState(B.page, ([id, n]) => window.cyberspace.state().peers.find((p) => p.id === id).blink.count > n, { arg: [aId, afterChange], timeoutMs: 12000, what: 'A\'s next natural blink' });
  t.diagnostic(`blinks seen: ${before} before F3, ${afterChange} after it, the next ${((Date.now() - t0) / 1000).toFixed(1)} s later`);
  assert.deepEqual(A.consoleErrors, []);
  assert.deepEqual(B.consoleErrors, []);
});
