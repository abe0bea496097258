// Camera-driven expression (issue 19) end to end: Chromium's fake camera plays a clip made from the
// project's own renders (the default face neutral, smiling AU12+AU6, brows raised AU1+AU2, jaw
// open AU26: e2e/helpers/face-clip.js); Aiko turns the camera on in the camera panel, looks
// neutral while the clip shows neutral, and the AUs estimated in her browser (a worker running
// @vladmandic/human's face mesh) follow the clip; Ben, in the same room, sees her face change.
// Each estimate is compared with the clip's segment in the very frame it was made from: the
// camera worker reports the grey level of the frame's segment marker with its estimate (a test
// probe, window.cyberspace.debug.camera().probe), so a slow machine (a few frames a second here,
// with the room's software rendering and other browsers on the same two cores) still gives exact
// per-frame agreement. The clip plays until every expression has enough settled frames.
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
import { CAMERA_CLIP_SEGMENTS, CLIP, MARKER_PROBE, renderSegmentFrames, writeY4m, segmentOfGrey } from './helpers/face-clip.js';
import { CAMERA_AUS } from '../web/camera/au-from-landmarks.js';

const LONG = { timeoutMs: 90000 };
/**
 * A frame's estimate counts once this long has passed since the last frame of another segment
 * (three time constants of the estimate's 80 ms smoothing: what is left of the other is e^-3).
 */
const SETTLED_S = 0.25;
/**
 * ... and once the face mesh has settled: its box follows the last frame's mesh, and after a
 * change of expression it takes a frame or two to come back to where it sits on this one
 * (web/camera/face-tracker.js), so the first SETTLE_FRAMES frames of each segment do not count.
 */
const SETTLE_FRAMES = 2;
/** Settled frames wanted per expression (neutral: in all), and the most the clip may play for them. */
const WANTED = { neutral: 10, smile: 5, brows: 5, jaw: 5 };
const MAX_PLAY_S = 70;
const KINDS = ['neutral', 'smile', 'brows', 'jaw'];
const kindOf = (seg) => CAMERA_CLIP_SEGMENTS[seg]?.name.replace('-calibrate', '');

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

/**
 * Aiko's estimates after the "look neutral" step, each with the segment of its own frame and
 * whether it has settled; times as epoch ms (both browsers run on this machine's clock).
 */
function framesOf(trace, timeOrigin, calibratedAtS) {
  const frames = trace.filter((e) => e.calibrated && e.timeS > calibratedAtS).map((e) => ({ ...e, seg: segmentOfGrey(e.probe, CAMERA_CLIP_SEGMENTS.length), atMs: timeOrigin + e.timeS * 1000 }));
  let lastOther = -Infinity; // time of the last frame of another segment than the current run's
  let inRun = 0; // frames of the current segment so far
  for (let i = 0; i < frames.length; i++) {
    if (i > 0 && frames[i].seg !== frames[i - 1].seg) { lastOther = frames[i - 1].timeS; inRun = 0; }
    inRun++;
    frames[i].settled = frames[i].seg >= 0 && frames[i].timeS - lastOther >= SETTLED_S && (i === inRun - 1 || inRun > SETTLE_FRAMES);
  }
  return frames;
}

test('camera expression: the estimate follows a clip of the face\'s own renders, and another user sees it', { timeout: 240000 }, async (t) => {
  const tStart = Date.now();
  const phases = {};
  const phase = (name) => { phases[name] = Math.round((Date.now() - tStart) / 1000); };
  const dir = mkdtempSync(path.join(os.tmpdir(), 'cyberspace-camera-'));
  const server = await startTestServer();
  const users = [];
  t.after(async () => { for (const u of users) await u.close(); await server.close(); rmSync(dir, { recursive: true, force: true }); });

  // 1. The clip, from the face renderer of the project itself (in Ben's browser, before he joins).
  const B = await launchUser();
  users.push(B);
  await B.page.goto(`${server.url}/editor/contact-sheet.html?cells=/closed/`);
  await B.page.evaluate(() => window.contactSheet.ready);
  const frames = await renderSegmentFrames(B.page, CAMERA_CLIP_SEGMENTS);
  const clipFile = path.join(dir, 'faces.y4m');
  const clip = await writeY4m(clipFile, frames, CAMERA_CLIP_SEGMENTS);
  const loopS = CAMERA_CLIP_SEGMENTS.reduce((s, x) => s + x.seconds, 0);
  assert.equal(clip.frames, loopS * CLIP.fps);
  phase('clip');

  const wav = silentWav(path.join(dir, 'silence.wav'));
  const A = await launchUser({ extraArgs: ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-video-capture=${clipFile}`, `--use-file-for-fake-audio-capture=${wav}`] });
  users.push(A);
  // Everything Aiko's page sends on its WebSockets, by size: no picture may be among it.
  let largestSentBytes = 0;
  A.page.on('websocket', (ws) => ws.on('framesent', (f) => { largestSentBytes = Math.max(largestSentBytes, typeof f.payload === 'string' ? Buffer.byteLength(f.payload) : f.payload.length); }));
  await A.page.goto(`${server.url}/r/camera?name=Aiko&x=0&z=0&heading=0`);
  const aId = await waitForState(A.page, () => window.cyberspace?.state().connected && window.cyberspace.state().self.id, { ...LONG, what: 'Aiko joined' });
  await B.page.goto(`${server.url}/r/camera?name=Ben&x=0&z=-2&heading=${Math.PI}`);
  await waitForState(B.page, (id) => { const s = window.cyberspace?.state(); return s?.connected && s.faceModel && s.peers.some((p) => p.id === id && p.face === 'standard'); }, { ...LONG, arg: aId, what: 'Ben sees Aiko\'s face' });

  phase('joined');
  // 2. Off by default: no camera track, the panel closed; the menu bar as before (the camera's
  // button is on the self-view, not in the bar, which has no room left at 1280 px).
  // (the bar folds until the web fonts have loaded, then unfolds where it fits: e2e/menu-fit.test.js)
  await waitForState(A.page, () => document.getElementById('menu-button').hidden, { ...LONG, what: 'the whole menu bar shown at 1280 px' });
  const off = await A.page.evaluate(() => ({ camera: window.cyberspace.state().camera, panelHidden: document.getElementById('camera-panel').hidden, compact: !document.getElementById('menu-button').hidden }));
  assert.equal(off.camera.on, false);
  assert.equal(off.camera.state, 'off');
  assert.equal(off.camera.videoTracks, 0);
  assert.equal(off.camera.liveTracks, 0);
  assert.equal(off.panelHidden, true);
  assert.equal(off.compact, false, 'the menu bar still fits a 1280 px window');

  // What Ben's page shows of Aiko's face, every 100 ms as his page allows (epoch ms).
  await B.page.evaluate((id) => {
    window.seenOfAiko = [];
    setInterval(() => {
      const p = window.cyberspace.state().peers.find((q) => q.id === id);
      if (p) window.seenOfAiko.push({ atMs: performance.timeOrigin + performance.now(), aus: { AU1: p.aus.AU1 ?? 0, AU2: p.aus.AU2 ?? 0, AU12: p.aus.AU12 ?? 0, AU26: p.aus.AU26 ?? 0 } });
    }, 100);
  }, aId);

  // 3. On, from the panel, with the test's probe on the clip's segment marker.
  await A.page.evaluate((rect) => window.cyberspace.debug.camera().probe(rect), MARKER_PROBE);
  await A.page.click('#toggle-camera', { timeout: LONG.timeoutMs });
  await A.page.click('#camera-switch', { timeout: LONG.timeoutMs });
  const running = await waitForState(A.page, () => { const c = window.cyberspace.state().camera; return c.videoTracks === 1 && c.frames > 0 && c; }, { ...LONG, what: 'the camera runs and the worker answers' });
  assert.equal(running.frameSource, 'stream', 'Chromium hands the worker the camera\'s frames directly');
  phase('cameraOn');

  // 4. "Look neutral" while the clip shows its 6 s of neutral at the start: the button is clicked
  // once the camera has read two frames of it (when is told by the frames the worker reads: the
  // self-view <video> on a busy page lags them by seconds; two frames: the mesh has settled from
  // the open jaw before it). The frames the step took are checked to be neutral ones (on a loaded
  // machine the click can land late); if not, it is done again.
  const timeOriginA = await A.page.evaluate(() => performance.timeOrigin);
  let calibration = null;
  const attempts = [];
  for (let attempt = 0; attempt < 3 && !calibration; attempt++) {
    const calibrateBy = Date.now() + 60000;
    for (let inFirst = 0, lastS = 0; ;) {
      const f = await A.page.evaluate(() => window.cyberspace.debug.camera().trace().at(-1) ?? null);
      if (f && f.timeS !== lastS) {
        lastS = f.timeS;
        inFirst = segmentOfGrey(f.probe, CAMERA_CLIP_SEGMENTS.length) === 0 ? inFirst + 1 : 0;
        if (inFirst === 2) break;
      }
      assert.ok(Date.now() < calibrateBy, 'the clip comes round to its start');
      await new Promise((r) => setTimeout(r, 50));
    }
    const clickedS = await A.page.evaluate(() => performance.now() / 1000);
    // the button's click event, dispatched at once (Playwright's click waits for the button to hold
    // still over two animation frames first, which at 2-4 frames a second here took 2-5 s)
    await A.page.locator('#camera-calibrate').dispatchEvent('click');
    // the step's frames: from the first that calibrates to the one that ends it
    const steps = await waitForState(A.page, (since) => {
      const trace = window.cyberspace.debug.camera().trace().filter((e) => e.timeS >= since);
      const first = trace.findIndex((e) => !e.calibrated);
      const done = first >= 0 ? trace.findIndex((e, i) => i > first && e.calibrated) : -1;
      return done > 0 && trace.slice(first, done + 1);
    }, { timeoutMs: 30000, arg: clickedS, what: 'the "look neutral" step done' }).catch(async (err) => {
      const tail = await A.page.evaluate((since) => window.cyberspace.debug.camera().trace().filter((e) => e.timeS >= since - 2).map((e) => `${e.timeS.toFixed(2)}:${e.calibrated}`), clickedS);
      throw new Error(`${err.message}; clicked at ${clickedS.toFixed(2)}, frames since: ${tail.join(' ')}`);
    });
    const segs = steps.map((e) => segmentOfGrey(e.probe, CAMERA_CLIP_SEGMENTS.length));
    attempts.push({ clickedS: +clickedS.toFixed(2), frames: steps.map((e, i) => `${e.timeS.toFixed(2)}:${segs[i]}`) });
    if (segs.every((g) => kindOf(g) === 'neutral')) calibration = { frames: steps.length, segments: segs, doneS: steps.at(-1).timeS, attempts };
  }
  assert.ok(calibration, `a "look neutral" step on neutral frames only: ${JSON.stringify(attempts)}`);
  await screenshot(A.page, 'camera-panel');
  const calibratedAtS = calibration.doneS;
  phase('calibrated');

  // 5. The clip plays on until every expression has its settled frames (at least one loop).
  const t0 = Date.now();
  let seen;
  for (;;) {
    await new Promise((r) => setTimeout(r, 2000));
    const trace = await A.page.evaluate(() => window.cyberspace.debug.camera().trace());
    seen = framesOf(trace, timeOriginA, calibratedAtS);
    const counts = Object.fromEntries(KINDS.map((k) => [k, seen.filter((f) => f.settled && kindOf(f.seg) === k).length]));
    const enough = KINDS.every((k) => counts[k] >= WANTED[k]);
    if ((enough && Date.now() - t0 > loopS * 1000) || Date.now() - t0 > MAX_PLAY_S * 1000) break;
  }
  const playedS = (Date.now() - t0) / 1000;
  const last = await A.page.evaluate(() => window.cyberspace.state().camera);

  // per expression, the settled frames' mean estimate
  const settled = seen.filter((f) => f.settled);
  const mean = (list, f) => (list.length ? list.reduce((x, s) => x + f(s), 0) / list.length : NaN);
  const table = {};
  for (const k of KINDS) {
    const list = settled.filter((s) => kindOf(s.seg) === k);
    table[k] = { n: list.length, estimated: Object.fromEntries(CAMERA_AUS.map((au) => [au, +mean(list, (s) => s.aus[au] ?? 0).toFixed(2)])) };
  }
  // per-AU agreement: over the settled frames, the share where "estimated above 0.5" equals "the
  // clip shows it at 1" (the clip's weights are 0 or 1)
  const agreement = {};
  for (const au of CAMERA_AUS) {
    const ok = settled.filter((s) => ((s.aus[au] ?? 0) > 0.5) === ((CAMERA_CLIP_SEGMENTS[s.seg].aus[au] ?? 0) >= 0.5)).length;
    agreement[au] = +(ok / settled.length).toFixed(3);
  }
  const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s.length ? s[Math.floor(s.length / 2)] : null; };
  const frameToEstimateMs = seen.map((f) => Math.round((f.arrivedS - f.timeS) * 1000));

  const report = {
    clip: { ...clip, fps: CLIP.fps, size: `${CLIP.width}x${CLIP.height}` }, playedS: +playedS.toFixed(1), frames: seen.length, settled: settled.length, table, agreement,
    latency: { frameToEstimateMedianMs: median(frameToEstimateMs), frameToEstimateP90Ms: [...frameToEstimateMs].sort((a, b) => a - b)[Math.floor(0.9 * frameToEstimateMs.length)] },
    calibration,
    rateHz: +(seen.length / Math.max(1e-3, (seen.at(-1).timeS - seen[0].timeS))).toFixed(2), workerMs: last.workerMs, backend: last.backend, loadMs: last.loadMs, sent: last.sent, largestSentBytes,
    loadAverage: os.loadavg().map((x) => +x.toFixed(1)), phasesS: { ...phases, played: Math.round((Date.now() - tStart) / 1000) },
  };
  await mkdir(ARTIFACTS, { recursive: true });
  writeFileSync(path.join(ARTIFACTS, 'camera-expression.json'), JSON.stringify({ ...report, trace: seen }, null, 1));
  console.log(`camera expression: ${JSON.stringify(report)}`);

  assert.ok(KINDS.every((k) => table[k].n >= WANTED[k]), `settled frames ${JSON.stringify(Object.fromEntries(KINDS.map((k) => [k, table[k].n])))} in ${playedS.toFixed(0)} s`);
  assert.ok(table.smile.estimated.AU12 > 0.5, `AU12 in smiling frames ${table.smile.estimated.AU12}`);
  assert.ok(table.neutral.estimated.AU12 < 0.2, `AU12 in neutral frames ${table.neutral.estimated.AU12}`);
  assert.ok(table.brows.estimated.AU1 > 0.5 && table.brows.estimated.AU2 > 0.5, `AU1/AU2 with raised brows ${JSON.stringify(table.brows.estimated)}`);
  assert.ok(table.neutral.estimated.AU1 < 0.2 && table.neutral.estimated.AU2 < 0.2, `AU1/AU2 in neutral frames ${JSON.stringify(table.neutral.estimated)}`);
  assert.ok(table.jaw.estimated.AU26 > 0.5, `AU26 with the jaw open ${JSON.stringify(table.jaw.estimated)}`);
  assert.ok(table.neutral.estimated.AU26 < 0.2, `AU26 in neutral frames ${table.neutral.estimated.AU26}`);
  assert.ok(last.sent > 0 && last.rateHz > 0, `sent ${last.sent}, ${last.rateHz} Hz`);
  // only AU weights left the browser: the largest WebSocket frame Aiko sent is far below a picture
  assert.ok(largestSentBytes < 2048, `largest frame sent ${largestSentBytes} bytes`);

  // 6. Off again: every camera track ends (the worker's too), and Ben sees her face relax.
  await A.page.click('#camera-switch', { timeout: LONG.timeoutMs });
  const after = await waitForState(A.page, () => { const c = window.cyberspace.state().camera; return c.state === 'off' && c; }, LONG);
  assert.equal(after.videoTracks, 0);
  assert.equal(after.liveTracks, 0);
  await waitForState(B.page, (id) => { const p = window.cyberspace.state().peers.find((q) => q.id === id); return p && (p.aus.AU12 ?? 0) < 0.05 && (p.aus.AU2 ?? 0) < 0.05; }, { ...LONG, arg: aId, what: 'Ben sees Aiko neutral again' });
  await screenshot(B.page, 'camera-ben-view');

  // 7. Ben saw her face follow (EXPRESSION at 4 a second, cross-faded over 0.35 s): from the first
  // frame of each expression in Aiko's camera to Ben's page showing it (the AU above 0.4), and from
  // the first neutral frame after it to Ben's page showing it gone (below 0.2).
  const ben = await B.page.evaluate(() => window.seenOfAiko);
  const WITHIN_MS = 15000;
  const onsetsToBen = {};
  for (const [kind, au] of [['smile', 'AU12'], ['brows', 'AU2'], ['jaw', 'AU26']]) {
    onsetsToBen[kind] = { au, shownMs: [], goneMs: [] };
    seen.forEach((f, i) => {
      if (i === 0 || kindOf(f.seg) !== kind || kindOf(seen[i - 1].seg) === kind || (f.aus[au] ?? 0) <= 0.5) return;
      const shown = ben.find((s) => s.atMs >= f.atMs && s.atMs < f.atMs + WITHIN_MS && s.aus[au] > 0.4);
      if (shown) onsetsToBen[kind].shownMs.push(Math.round(shown.atMs - f.atMs));
      const end = seen.slice(i).find((g) => kindOf(g.seg) === 'neutral' && (g.aus[au] ?? 0) < 0.2);
      const gone = end && ben.find((s) => s.atMs >= end.atMs && s.atMs < end.atMs + WITHIN_MS && s.aus[au] < 0.2);
      if (gone) onsetsToBen[kind].goneMs.push(Math.round(gone.atMs - end.atMs));
    });
  }
  const benReport = { testS: Math.round((Date.now() - tStart) / 1000), samples: ben.length, onsetsToBen, frameToBenMedianMs: median(Object.values(onsetsToBen).flatMap((o) => o.shownMs)) };
  console.log(`camera expression, Ben's view: ${JSON.stringify(benReport)}`);
  writeFileSync(path.join(ARTIFACTS, 'camera-expression.json'), JSON.stringify({ ...report, ben: benReport, trace: seen, benSamples: ben }, null, 1));
  for (const [kind, o] of Object.entries(onsetsToBen)) {
    assert.ok(o.shownMs.length > 0, `Ben sees ${kind} (${o.au} > 0.4) within ${WITHIN_MS / 1000} s of the frame: ${JSON.stringify(o)}`);
    assert.ok(o.goneMs.length > 0, `Ben sees ${kind} go (${o.au} < 0.2) within ${WITHIN_MS / 1000} s of the neutral frame: ${JSON.stringify(o)}`);
  }
  assert.deepEqual(A.consoleErrors, []);
});
