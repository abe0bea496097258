// NOT A PASSING TEST YET (named .wip.js so that scripts/test.sh, which runs e2e/*.test.js, skips it).
// Run it by hand: node --test --test-concurrency=1 --test-timeout=240000 e2e/camera-expression.wip.js
// On 2026-12-17 (2 cores, load 8-11 with a CI run beside it) it failed: the worker ran at 0.6-0.9
// frames/s (600-1000 ms a frame, the room's SwiftShader rendering and two other browsers on the
// same cores), too slow for the 3 s segments to give enough settled samples, and the face mesh saw
// only part of each motion on these renders: smile AU12 0.29 (needs > 0.5), brows AU1/AU2 0.35,
// jaw read as AU25 0.5 + AU26 0.24; neutral < 0.2 for all. Everything up to the assertions works
// (clip, fake camera, calibration on the clip's neutral, the estimate, Ben seeing it, privacy).
// Camera-driven expression (issue 19) end to end: Chromium's fake camera plays a clip made from the
// project's own renders (the default face neutral, smiling AU12+AU6, brows raised AU1+AU2, jaw
// open AU26: e2e/helpers/face-clip.js); Aiko turns the camera on in the camera panel, looks
// neutral while the clip shows neutral, and the AUs estimated in her browser (a worker running
// @vladmandic/human's face mesh) follow the clip; Ben, in the same room, sees her face change.
// The camera is off until she turns it on, and no video frame leaves her browser: every frame
// her page sends on its WebSocket is a few hundred bytes at most.
// Per-AU agreement, the rate and the latencies go to the log and to
// e2e/artifacts/camera-expression.json.
import test from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { mkdir } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { launchUser, waitForState, screenshot, ARTIFACTS } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { CAMERA_CLIP_SEGMENTS, CLIP, renderSegmentFrames, writeY4m, readClipSegment } from './helpers/face-clip.js';
import { CAMERA_AUS } from '../web/camera/au-from-landmarks.js';

const LONG = { timeoutMs: 90000 };
/** A sample counts once the clip has shown its segment this long (the estimate's smoothing and the worker's lag). */
const SETTLED_S = 1.5;

/** One second of 16-bit silence at 48 kHz (the fake microphone: no voice opens the mouth). */
function silentWav(file) {
  const n = 48000;
  const b = Buffer.alloc(44 + 2 * n);
  b.write('RIFF', 0); b.writeUInt32LE(36 + 2 * n, 4); b.write('WAVE', 8); b.write('fmt ', 12);
  b.writeUInt32LE(16, 16); b.writeUInt16LE(1, 20); b.writeUInt16LE(1, 22); b.writeUInt32LE(48000, 24);
  b.writeUInt32LE(96000, 28); b.writeUInt16LE(2, 32); b.writeUInt16LE(16, 34); b.write('data', 36); b.writeUInt32LE(2 * n, 40);
  writeFileSync(file, b);
  return file;
}

test('camera expression: the estimate follows a clip of the face\'s own renders, and another user sees it', { timeout: 240000 }, async (t) => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'cyberspace-camera-'));
  const server = await startTestServer();
  const users = [];
  t.after(async () => { for (const u of users) await u.close(); await server.close(); rmSync(dir, { recursive: true, force: true }); });

  // 1. The clip, from the face renderer of the project itself.
  const painter = await launchUser();
  users.push(painter);
  await painter.page.goto(`${server.url}/editor/contact-sheet.html?cells=/closed/`);
  await painter.page.evaluate(() => window.contactSheet.ready);
  const frames = await renderSegmentFrames(painter.page, CAMERA_CLIP_SEGMENTS);
  const clipFile = path.join(dir, 'faces.y4m');
  const clip = await writeY4m(clipFile, frames, CAMERA_CLIP_SEGMENTS);
  assert.equal(clip.frames, CAMERA_CLIP_SEGMENTS.reduce((s, x) => s + x.seconds, 0) * CLIP.fps);
  await painter.close();
  users.pop();

  const wav = silentWav(path.join(dir, 'silence.wav'));
  const A = await launchUser({ extraArgs: ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-video-capture=${clipFile}`, `--use-file-for-fake-audio-capture=${wav}`] });
  users.push(A);
  const B = await launchUser();
  users.push(B);
  // Everything Aiko's page sends on its WebSockets, by size: no picture may be among it.
  let largestSentBytes = 0;
  A.page.on('websocket', (ws) => ws.on('framesent', (f) => { largestSentBytes = Math.max(largestSentBytes, typeof f.payload === 'string' ? Buffer.byteLength(f.payload) : f.payload.length); }));
  await A.page.goto(`${server.url}/r/camera?name=Aiko&x=0&z=0&heading=0`);
  const aId = await waitForState(A.page, () => window.cyberspace?.state().connected && window.cyberspace.state().self.id, { ...LONG, what: 'Aiko joined' });
  await B.page.goto(`${server.url}/r/camera?name=Ben&x=0&z=-2&heading=${Math.PI}`);
  await waitForState(B.page, (id) => { const s = window.cyberspace?.state(); return s?.connected && s.faceModel && s.peers.some((p) => p.id === id && p.face === 'standard'); }, { ...LONG, arg: aId, what: 'Ben sees Aiko\'s face' });

  // 2. Off by default: no camera track, the panel closed; the menu bar as before (the camera's
  // button is on the self-view, not in the bar, which has no room left at 1280 px).
  // (the bar folds until the web fonts have loaded, then unfolds where it fits: e2e/menu-fit.test.js)
  await waitForState(A.page, () => document.getElementById('menu-button').hidden, { ...LONG, what: 'the whole menu bar shown at 1280 px' });
  const off = await A.page.evaluate(() => ({ camera: window.cyberspace.state().camera, panelHidden: document.getElementById('camera-panel').hidden, compact: !document.getElementById('menu-button').hidden }));
  assert.equal(off.camera.on, false);
  assert.equal(off.camera.state, 'off');
  assert.equal(off.camera.videoTracks, 0);
  assert.equal(off.panelHidden, true);
  assert.equal(off.compact, false, 'the menu bar still fits a 1280 px window');

  // 3. On, from the panel.
  await A.page.click('#toggle-camera');
  await A.page.click('#camera-switch');
  await waitForState(A.page, () => { const c = window.cyberspace.state().camera; return c.videoTracks === 1 && c.frames > 0 && c; }, { ...LONG, what: 'the camera runs and the worker answers' });

  // 4. "Look neutral" while the clip shows its first neutral segment (4 s of neutral follow it).
  let prev = await A.page.evaluate(readClipSegment, CLIP);
  const calibrateBy = Date.now() + 60000;
  for (;;) {
    const seg = await A.page.evaluate(readClipSegment, CLIP);
    if (seg === 0 && prev !== 0 && prev !== -1) break;
    prev = seg;
    assert.ok(Date.now() < calibrateBy, 'the clip comes round to its start');
    await new Promise((r) => setTimeout(r, 40));
  }
  await A.page.click('#camera-calibrate');
  await waitForState(A.page, () => { const c = window.cyberspace.state().camera; return c.state === 'running' && c.calibrated; }, { ...LONG, what: 'calibrated' });
  await screenshot(A.page, 'camera-panel');

  // 5. Two loops of the clip: what the clip shows, what Aiko's camera reads, what Ben sees of her.
  await A.page.evaluate(`window.readClipSegment = ${readClipSegment.toString()}`);
  const samples = [];
  const loopS = CAMERA_CLIP_SEGMENTS.reduce((s, x) => s + x.seconds, 0);
  const t0 = Date.now();
  let lastSeg = -1;
  let segSince = Date.now();
  while (Date.now() - t0 < 2 * loopS * 1000) {
    const [a, b] = await Promise.all([
      A.page.evaluate((clipInfo) => ({ seg: window.readClipSegment(clipInfo), camera: window.cyberspace.state().camera }), CLIP),
      B.page.evaluate((id) => window.cyberspace.state().peers.find((p) => p.id === id)?.aus ?? null, aId),
    ]);
    const now = Date.now();
    if (a.seg !== lastSeg) { lastSeg = a.seg; segSince = now; }
    samples.push({ atMs: now - t0, seg: a.seg, sinceS: (now - segSince) / 1000, est: a.camera.aus, seen: b ?? {}, rateHz: a.camera.rateHz, workerMs: a.camera.workerMs, face: a.camera.face });
    await new Promise((r) => setTimeout(r, 60));
  }
  const last = await A.page.evaluate(() => window.cyberspace.state().camera);

  // per segment kind, the settled samples
  const kinds = ['neutral', 'smile', 'brows', 'jaw'];
  const kindOf = (seg) => CAMERA_CLIP_SEGMENTS[seg]?.name.replace('-calibrate', '');
  const settled = samples.filter((s) => s.seg >= 0 && s.sinceS >= SETTLED_S);
  const mean = (list, f) => (list.length ? list.reduce((x, s) => x + f(s), 0) / list.length : NaN);
  const table = {};
  for (const k of kinds) {
    const list = settled.filter((s) => kindOf(s.seg) === k);
    table[k] = { n: list.length, estimated: {}, seenByBen: {} };
    for (const au of CAMERA_AUS) {
      table[k].estimated[au] = +mean(list, (s) => s.est[au] ?? 0).toFixed(2);
      table[k].seenByBen[au] = +mean(list, (s) => s.seen[au] ?? 0).toFixed(2);
    }
  }
  // per-AU agreement: over the settled samples, the share where "estimated above 0.5" equals
  // "the clip shows it at 1" (the clip's weights are 0 or 1)
  const agreement = {};
  for (const au of CAMERA_AUS) {
    const ok = settled.filter((s) => ((s.est[au] ?? 0) > 0.5) === ((CAMERA_CLIP_SEGMENTS[s.seg].aus[au] ?? 0) >= 0.5)).length;
    agreement[au] = +(ok / settled.length).toFixed(3);
  }
  // latency: from the first sample showing a smile segment to the first with the estimate (Aiko)
  // and the face drawn (Ben) at AU12 > 0.5
  const latency = { estimateMs: [], benMs: [] };
  for (let i = 1; i < samples.length; i++) {
    if (kindOf(samples[i].seg) !== 'smile' || kindOf(samples[i - 1].seg) === 'smile') continue;
    const start = samples[i].atMs;
    const within = samples.slice(i).filter((s) => kindOf(s.seg) === 'smile');
    const e = within.find((s) => (s.est.AU12 ?? 0) > 0.5);
    const b = within.find((s) => (s.seen.AU12 ?? 0) > 0.5);
    if (e) latency.estimateMs.push(e.atMs - start);
    if (b) latency.benMs.push(b.atMs - start);
  }
  const report = { clip: { ...clip, fps: CLIP.fps, size: `${CLIP.width}x${CLIP.height}` }, samples: samples.length, settled: settled.length, table, agreement, latency, rateHz: last.rateHz, workerMs: last.workerMs, latencyMs: last.latencyMs, backend: last.backend, loadMs: last.loadMs, sent: last.sent, largestSentBytes };
  await mkdir(ARTIFACTS, { recursive: true });
  writeFileSync(path.join(ARTIFACTS, 'camera-expression.json'), JSON.stringify({ ...report, trace: samples }, null, 1));
  console.log(`camera expression: ${JSON.stringify(report)}`);

  assert.ok(table.neutral.n > 10 && table.smile.n > 3 && table.brows.n > 3 && table.jaw.n > 3, `settled samples ${JSON.stringify(Object.fromEntries(kinds.map((k) => [k, table[k].n])))}`);
  assert.ok(table.smile.estimated.AU12 > 0.5, `AU12 in smiling frames ${table.smile.estimated.AU12}`);
  assert.ok(table.neutral.estimated.AU12 < 0.2, `AU12 in neutral frames ${table.neutral.estimated.AU12}`);
  assert.ok(table.brows.estimated.AU1 > 0.5 && table.brows.estimated.AU2 > 0.5, `AU1/AU2 with raised brows ${JSON.stringify(table.brows.estimated)}`);
  assert.ok(table.neutral.estimated.AU1 < 0.2 && table.neutral.estimated.AU2 < 0.2, `AU1/AU2 in neutral frames ${JSON.stringify(table.neutral.estimated)}`);
  assert.ok(table.jaw.estimated.AU26 > 0.5, `AU26 with the jaw open ${JSON.stringify(table.jaw.estimated)}`);
  assert.ok(table.neutral.estimated.AU26 < 0.2, `AU26 in neutral frames ${table.neutral.estimated.AU26}`);
  // Ben sees Aiko's face follow (EXPRESSION at 4 a second, cross-faded over 0.35 s)
  assert.ok(table.smile.seenByBen.AU12 > 0.4, `Ben sees AU12 ${table.smile.seenByBen.AU12} in the smile`);
  assert.ok(table.neutral.seenByBen.AU12 < 0.2, `Ben sees AU12 ${table.neutral.seenByBen.AU12} in neutral`);
  assert.ok(table.brows.seenByBen.AU2 > 0.4, `Ben sees AU2 ${table.brows.seenByBen.AU2} with raised brows`);
  assert.ok(last.sent > 0 && last.rateHz > 0, `sent ${last.sent}, ${last.rateHz} Hz`);
  // only AU weights left the browser: the largest WebSocket frame Aiko sent is far below a picture
  assert.ok(largestSentBytes < 2048, `largest frame sent ${largestSentBytes} bytes`);

  // 6. Off again: the camera track ends, and Ben sees her face relax.
  await A.page.click('#camera-switch');
  const after = await waitForState(A.page, () => { const c = window.cyberspace.state().camera; return c.state === 'off' && c; }, LONG);
  assert.equal(after.videoTracks, 0);
  await waitForState(B.page, (id) => { const p = window.cyberspace.state().peers.find((q) => q.id === id); return p && (p.aus.AU12 ?? 0) < 0.05 && (p.aus.AU2 ?? 0) < 0.05; }, { ...LONG, arg: aId, what: 'Ben sees Aiko neutral again' });
  await screenshot(B.page, 'camera-ben-view');
  assert.deepEqual(A.consoleErrors, []);
});
