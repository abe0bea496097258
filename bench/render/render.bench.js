// Render benchmark: the real room page in headless Chromium at 1280x720 with 1, 4 and 16 avatars
// in view (scripted clients placed in front of the viewer), and how the page starts. Prints what it
// measured on this run:
// - frames per second with the self-view shown, the resolution governor free (and the internal
//   resolution it settled at); at 960x540 held (the target's resolution); with the self-view
//   hidden, governor free;
// - the browser's GPU process CPU time per frame (Linux /proc: SwiftShader's rasteriser threads
//   live there), a measure of the work a frame costs that a loaded machine changes less than fps;
// - from opening the room's URL: the first frame and "joined" (User Timing marks of
//   web/app/page-marks.js), the bytes transferred over HTTP (Resource Timing, a fresh profile: no
//   cache) and how many of them were the fitting tool's face-detector files (there should be none).
// RENDER_BASELINE=/path/to/a/worktree measures that build too, interleaved with this one count by
// count (its own server; node_modules and static/wasm must be there), and prints the ratios.
import { readdirSync, readFileSync } from 'node:fs';
import { launchUser, waitForState, screenshot } from '../../e2e/helpers/browser.js';
import { startTestServer } from '../../e2e/helpers/server.js';
import { clientFor } from '../../test/helpers/wire-client.js';
import { PAGE_MARKS } from '../../web/app/page-marks.js';
import { HUMAN_URLS } from '../../web/fit/landmarks.js';

const COUNTS = (process.env.RENDER_COUNTS ?? '1,4,16').split(',').map(Number);
const MEASURE_MS = Number(process.env.RENDER_MEASURE_MS ?? 5000);
/** The target's internal resolution as a fraction of the 1280x720 page. */
const HELD_SCALE = 0.75;

/** Places n avatars in rows in front of the viewer (at z = 12 facing -z), all facing the viewer. */
export function placements(n) {
  const out = [];
  for (let i = 0; i < n; i++) {
    const row = Math.floor(i / 5);
    const col = (i % 5) - 2;
    out.push({ position: [col * 1.6 + (row % 2) * 0.8, 0, 8 - row * 2.2], heading: Math.PI });
  }
  return out;
}

/** CPU time (ms) used so far by the GPU process under the browser started with `userDataDir`, or null off Linux. */
export function gpuProcessCpuMs(userDataDir) {
  try {
    const procs = readdirSync('/proc').filter((d) => /^\d+$/.test(d));
    for (const pid of procs) {
      let cmd;
      try { cmd = readFileSync(`/proc/${pid}/cmdline`, 'utf8'); } catch { continue; }
      if (!cmd.includes('--type=gpu-process')) continue;
      // The GPU process's parent is the browser, whose command line names its profile folder.
      const stat = readFileSync(`/proc/${pid}/stat`, 'utf8');
      const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      let parent;
      try { parent = readFileSync(`/proc/${fields[1]}/cmdline`, 'utf8'); } catch { continue; }
      if (!parent.includes(userDataDir)) continue;
      return (Number(fields[11]) + Number(fields[12])) * 10; // utime + stime, 100 ticks a second
    }
  } catch { /* no /proc */ }
  return null;
}

/** Frames drawn per second over `ms`, and GPU process CPU ms per frame. */
async function measure(u, ms) {
  const cpu0 = gpuProcessCpuMs(u.userDataDir);
  const frames = await u.page.evaluate((d) => new Promise((resolve) => {
    let count = 0;
    const t0 = performance.now();
    const tick = (t) => {
      count++;
      if (t - t0 < d) requestAnimationFrame(tick);
      else resolve({ count, elapsed: t - t0 });
    };
    requestAnimationFrame(tick);
  }), ms);
  const cpu1 = gpuProcessCpuMs(u.userDataDir);
  return {
    fps: (frames.count * 1000) / frames.elapsed,
    frames: frames.count,
    gpuCpuMsPerFrame: cpu0 === null || cpu1 === null ? null : (cpu1 - cpu0) / frames.count,
  };
}

/** How the page started: ms from navigation start to the marks, bytes over HTTP, detector files. */
function pageStart(page) {
  return page.evaluate(([marks, detectorPrefixes]) => {
    const at = (name) => performance.getEntriesByName(name, 'mark')[0]?.startTime ?? null;
    const entries = [...performance.getEntriesByType('navigation'), ...performance.getEntriesByType('resource')];
    const path = (e) => new URL(e.name, location.href).pathname;
    return {
      firstFrameMs: at(marks.firstFrame),
      joinedMs: at(marks.joined),
      bytes: entries.reduce((sum, e) => sum + (e.transferSize || 0), 0),
      requests: entries.length,
      detectorFiles: entries.filter((e) => detectorPrefixes.some((p) => path(e).startsWith(p))).length,
      largest: entries.map((e) => [path(e), e.transferSize || 0]).sort((a, b) => b[1] - a[1]).slice(0, 3),
    };
  }, [PAGE_MARKS, Object.values(HUMAN_URLS)]);
}

async function measureBuild({ server, clientFor }, n, query) {
  const room = `render-${n}`;
  const bots = [];
  for (const [i, s] of placements(n).entries()) {
    const c = await clientFor(server);
    await c.join(room, `Bot${i + 1}`, s, { emotion: (i % 6) + 1, intensity: 1 });
    bots.push(c);
  }
  const u = await launchUser({ viewport: { width: 1280, height: 720 } });
  try {
    // The viewer stands 12 m south of the fountain facing north (-z), the crowd in front of it.
    await u.page.goto(`${server.url}/r/${room}?name=Viewer&x=0&z=12&heading=0${query}`);
    await waitForState(u.page, (k) => window.cyberspace?.state().peers.length === k, { arg: n, timeoutMs: 60000 });
    await waitForState(u.page, () => window.cyberspace.state().faceModel, { timeoutMs: 60000 });
    await u.page.waitForTimeout(4000); // the resolution governor settles
    const inView = await u.page.evaluate(() => window.cyberspace.debug.avatarsInView());
    const frameStats = await u.page.evaluate(() => window.cyberspace.debug.frameStats());
    const start = await pageStart(u.page);
    if (process.env.RENDER_SCREENSHOTS) await screenshot(u.page, `render-${n}${query ? '-q' : ''}`);
    await u.page.waitForTimeout(4000);
    const shown = await measure(u, MEASURE_MS);
    const { renderSize } = await u.page.evaluate(() => window.cyberspace.state());
    // The same page at the target's internal resolution, held there.
    await u.page.evaluate((scale) => {
      const r = window.cyberspace.debug.renderer();
      r.heldGovernorFrame = r.governor.frame;
      r.governor.frame = () => false;
      r.governor.scale = scale;
      r.resize();
    }, HELD_SCALE);
    await u.page.waitForTimeout(1500);
    const held = await measure(u, MEASURE_MS);
    const heldSize = (await u.page.evaluate(() => window.cyberspace.state())).renderSize;
    await u.page.evaluate(() => {
      const r = window.cyberspace.debug.renderer();
      r.governor.frame = r.heldGovernorFrame;
    });
    // The self-view hidden (C), governor free again.
    await u.page.keyboard.press('KeyC');
    await u.page.waitForTimeout(3000);
    const hidden = await measure(u, MEASURE_MS);
    const sizeHidden = (await u.page.evaluate(() => window.cyberspace.state())).renderSize;
    return { avatars: n, inView, ...frameStats, start, shown, renderSize, held, heldSize, hidden, sizeHidden };
  } finally {
    await u.close();
    for (const b of bots) await b.close();
  }
}

const f1 = (x) => (x === null || x === undefined ? 'n/a' : x.toFixed(1));
const ms = (x) => (x === null || x === undefined ? 'n/a' : `${Math.round(x)} ms`);

function report(label, r) {
  const { start: s } = r;
  console.log(`render${label}: ${String(r.avatars).padStart(2)} avatars (${r.inView} in the frustum), 1280x720 page, ${r.drawCalls} draw calls / ${r.triangles} triangles (+ self-view ${r.selfView.drawCalls} / ${r.selfView.triangles}):`
    + ` self-view shown ${f1(r.shown.fps)} fps at ${r.renderSize.width}x${r.renderSize.height} (${f1(r.shown.gpuCpuMsPerFrame)} GPU-process CPU ms a frame);`
    + ` held at ${r.heldSize.width}x${r.heldSize.height} ${f1(r.held.fps)} fps (${f1(r.held.gpuCpuMsPerFrame)} ms a frame);`
    + ` self-view hidden ${f1(r.hidden.fps)} fps at ${r.sizeHidden.width}x${r.sizeHidden.height}`);
  console.log(`render${label}: page start: first frame ${ms(s.firstFrameMs)}, joined ${ms(s.joinedMs)} after opening the URL; ${(s.bytes / 1024).toFixed(0)} KiB over HTTP in ${s.requests} requests (largest ${s.largest.map(([p, b]) => `${p} ${(b / 1024).toFixed(0)} KiB`).join(', ')}); face-detector files: ${s.detectorFiles}`);
}

/**
 * Runs the bench; with `baseline` (a worktree of another build) measures it too, interleaved.
 * @param {{counts?: number[], measureMs?: number, query?: string, baseline?: string}} [o]
 */
export async function runRenderBench({ counts = COUNTS, query = '', baseline = process.env.RENDER_BASELINE } = {}) {
  const limits = { maxMessagesPerSecond: 1e6, messageBurst: 1e6 };
  const server = await startTestServer(limits);
  // The baseline's own server and scripted clients: the two builds may speak different protocol versions.
  const base = baseline ? {
    server: await (await import(`${baseline}/e2e/helpers/server.js`)).startTestServer(limits),
    clientFor: (await import(`${baseline}/test/helpers/wire-client.js`)).clientFor,
  } : null;
  const results = [];
  try {
    for (const n of counts) {
      const before = base ? await measureBuild(base, n, query) : null;
      if (before) report(' [baseline]', before);
      const now = await measureBuild({ server, clientFor }, n, query);
      report('', now);
      if (before) {
        const ratio = (a, b) => (a && b ? (a / b).toFixed(2) : 'n/a');
        console.log(`render: ${n} avatars, this build / baseline: fps self-view shown x${ratio(now.shown.fps, before.shown.fps)}, at 960x540 held x${ratio(now.held.fps, before.held.fps)}, hidden x${ratio(now.hidden.fps, before.hidden.fps)}; GPU-process CPU per frame at 960x540 x${ratio(now.held.gpuCpuMsPerFrame, before.held.gpuCpuMsPerFrame)}`);
      }
      results.push({ ...now, baseline: before });
    }
  } finally {
    await server.close();
    await base?.server.close();
  }
  return results;
}

if (import.meta.url === `file://${process.argv[1]}`) {
  await runRenderBench();
}
