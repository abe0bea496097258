// Camera-driven expression benchmarks (issue 19). Prints what it measured on this run.
//   node bench/camera/camera.bench.js        (or BENCH=camera npm run bench)
// 1. The AU estimator alone (web/camera/au-from-landmarks.js) in Node: µs per frame of landmarks.
// 2. The camera pipeline in headless Chromium: the room with the camera panel switched on and
//    Chromium's fake camera playing a 30 fps clip of the standard face (e2e/helpers/face-clip.js):
//    ms per frame in the worker (face mesh + estimate), the rate achieved, the capture-to-estimate
//    latency, and the CPU time of the whole browser per second of wall time while it runs.
// CAMERA_BASELINE=/path/to/a/worktree measures that build's pipeline too, before this one's, on
// its own server and the same clip, and prints the ratios (CAMERA_BENCH_ROUNDS=n: n pairs).
import { mkdtempSync, rmSync, readFileSync, readdirSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '../..');
const q = (xs, p) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(p * s.length))]; };

function benchEstimator() {
  return import('../../web/camera/au-from-landmarks.js').then(({ AuEstimator, modelLandmarks }) => {
    const model = JSON.parse(readFileSync(path.join(ROOT, 'static/models/face-model.json'), 'utf8'));
    const au = JSON.parse(readFileSync(path.join(ROOT, 'static/models/au.json'), 'utf8'));
    const est = new AuEstimator({ model, au });
    const frames = [{}, { AU12: 1, AU6: 1 }, { AU1: 1, AU2: 1 }, { AU26: 1 }].map((w) => modelLandmarks(model, au, w).map((p) => [p[0] * 3 + 320, p[1] * 3 + 240]));
    est.calibrate(0);
    for (let i = 0; i <= 30; i++) est.update(frames[0], i / 30);
    const n = 20000;
    const t0 = process.hrtime.bigint();
    for (let i = 0; i < n; i++) est.update(frames[i % 4], 2 + i / 30);
    const us = Number(process.hrtime.bigint() - t0) / 1000 / n;
    console.log(`AU estimator (Node ${process.version}): ${us.toFixed(1)} µs per frame (n=${n})`);
    return us;
  });
}

/** CPU seconds (user + system) of every process whose command line names `marker`. */
function cpuSecondsOf(marker) {
  const tick = Number(execFileSync('getconf', ['CLK_TCK']).toString().trim()) || 100;
  let total = 0;
  for (const line of execFileSync('ps', ['-eo', 'pid=,args=']).toString().split('\n')) {
    if (!line.includes(marker)) continue;
    const pid = line.trim().split(/\s+/)[0];
    try {
      const f = readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
      total += (Number(f[11]) + Number(f[12])) / tick;
    } catch { /* gone meanwhile */ }
  }
  return total;
}

/**
 * CPU seconds of the dedicated-worker threads (Linux names them "DedicatedWorker thread", cut to
 * 15 characters) in the processes whose command line names `marker`: the camera worker's own CPU
 * time, which a loaded machine stretches less than its wall time.
 */
function workerCpuSecondsOf(marker) {
  const tick = Number(execFileSync('getconf', ['CLK_TCK']).toString().trim()) || 100;
  let total = 0;
  for (const line of execFileSync('ps', ['-eo', 'pid=,args=']).toString().split('\n')) {
    if (!line.includes(marker)) continue;
    const pid = line.trim().split(/\s+/)[0];
    let tids = [];
    try { tids = readdirSync(`/proc/${pid}/task`); } catch { continue; }
    for (const tid of tids) {
      try {
        if (!readFileSync(`/proc/${pid}/task/${tid}/comm`, 'utf8').startsWith('DedicatedWorker')) continue;
        const f = readFileSync(`/proc/${pid}/task/${tid}/stat`, 'utf8').split(') ')[1].split(' ');
        total += (Number(f[11]) + Number(f[12])) / tick;
      } catch { /* gone meanwhile */ }
    }
  }
  return total;
}

/** Renders the bench's clip (30 fps) once, with this build's face renderer. */
async function makeClip(server, dir) {
  const { launchUser } = await import('../../e2e/helpers/browser.js');
  const { CAMERA_CLIP_SEGMENTS, renderSegmentFrames, writeY4m } = await import('../../e2e/helpers/face-clip.js');
  const painter = await launchUser();
  try {
    await painter.page.goto(`${server.url}/editor/contact-sheet.html?cells=/closed/`);
    await painter.page.evaluate(() => window.contactSheet.ready);
    const frames = await renderSegmentFrames(painter.page, CAMERA_CLIP_SEGMENTS);
    const clipFile = path.join(dir, 'faces.y4m');
    await writeY4m(clipFile, frames, CAMERA_CLIP_SEGMENTS, { fps: 30 });
    return clipFile;
  } finally {
    await painter.close();
  }
}

/** One build's camera pipeline in the room, on `server`, for `seconds`. */
async function benchPipeline({ server, clipFile, seconds = 20, label = '' }) {
  const { launchUser, waitForState } = await import('../../e2e/helpers/browser.js');
  const user = await launchUser({ extraArgs: ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-video-capture=${clipFile}`] });
  try {
    const { page } = user;
    await page.goto(`${server.url}/r/camera-bench?name=Bench&x=0&z=0&heading=0`);
    await waitForState(page, () => window.cyberspace?.state().connected, { timeoutMs: 90000 });
    const idleCpu0 = cpuSecondsOf(user.userDataDir);
    const idleWorker0 = workerCpuSecondsOf(user.userDataDir);
    const idleT0 = Date.now();
    await new Promise((r) => setTimeout(r, 5000));
    const idleS = (Date.now() - idleT0) / 1000;
    const idleShare = (cpuSecondsOf(user.userDataDir) - idleCpu0) / idleS;
    const idleWorkerShare = (workerCpuSecondsOf(user.userDataDir) - idleWorker0) / idleS;
    await page.click('#toggle-camera');
    const tOn = Date.now();
    await page.click('#camera-switch');
    const first = await waitForState(page, () => { const c = window.cyberspace.state().camera; return c.state === 'running' && c; }, { timeoutMs: 120000 });
    const toRunningMs = Date.now() - tOn;
    const ready = await waitForState(page, () => { const c = window.cyberspace.state().camera; return c.state === 'running' && c.frames > 30 && c; }, { timeoutMs: 120000 });
    const cpu0 = cpuSecondsOf(user.userDataDir);
    const worker0 = workerCpuSecondsOf(user.userDataDir);
    const f0 = ready.frames;
    const t0 = Date.now();
    const workerMs = [];
    const latencyMs = [];
    while (Date.now() - t0 < seconds * 1000) {
      await new Promise((r) => setTimeout(r, 500));
      const c = await page.evaluate(() => window.cyberspace.state().camera);
      workerMs.push(c.workerMs);
      latencyMs.push(c.latencyMs);
    }
    const c = await page.evaluate(() => window.cyberspace.state().camera);
    const wallS = (Date.now() - t0) / 1000;
    const share = (cpuSecondsOf(user.userDataDir) - cpu0) / wallS;
    const rate = (c.frames - f0) / wallS;
    // the camera worker's CPU: the dedicated workers' CPU time less what they used with the camera off
    const workerShare = (workerCpuSecondsOf(user.userDataDir) - worker0) / wallS - idleWorkerShare;
    const workerCpuMs = (workerShare * wallS * 1000) / Math.max(1, c.frames - f0);
    const r = { rate, workerCpuMs, workerShare, frameSource: c.frameSource, workerMs: q(workerMs, 0.5), workerP90: q(workerMs, 0.9), latencyMs: q(latencyMs, 0.5), latencyP90: q(latencyMs, 0.9), share, idleShare, toRunningMs, calibrationFrames: first.frames, sent: c.sent };
    console.log(`camera pipeline${label} (headless Chromium, ${os.cpus().length} cores, load ${os.loadavg()[0].toFixed(1)}, tfjs ${c.backend} backend, model load ${c.loadMs} ms, switch on -> calibrated ${toRunningMs} ms after ${first.frames} frames): ` +
      `${rate.toFixed(1)} frames/s over ${wallS.toFixed(0)} s (clip at 30 fps, frames ${c.frameSource ?? 'bitmap'}); worker ms per frame (face mesh + estimate, wall time, 30-frame means) median ${r.workerMs} p90 ${r.workerP90}; ` +
      `worker CPU ${workerCpuMs.toFixed(1)} ms per frame (${(workerShare * 100).toFixed(0)} % of one core); ` +
      `capture -> estimate on the page median ${r.latencyMs} ms p90 ${r.latencyP90} ms; ` +
      `browser CPU ${(share * 100).toFixed(0)} % of one core with the camera on (${(idleShare * 100).toFixed(0)} % in the same room with it off); ${c.sent} EXPRESSION messages sent`);
    return r;
  } finally {
    await user.close();
  }
}

/**
 * The pipeline of this build and, with `baseline` (a worktree of another build, its own server;
 * node_modules and static/wasm must be there), of that one too, interleaved (baseline, this build,
 * `rounds` times), with the ratios this build / baseline.
 */
async function benchPipelines({ seconds, baseline = process.env.CAMERA_BASELINE, rounds = Number(process.env.CAMERA_BENCH_ROUNDS ?? 1) }) {
  const { startTestServer } = await import('../../e2e/helpers/server.js');
  const dir = mkdtempSync(path.join(os.tmpdir(), 'cyberspace-camera-bench-'));
  const server = await startTestServer();
  const baseServer = baseline ? await (await import(`${baseline}/e2e/helpers/server.js`)).startTestServer() : null;
  try {
    const clipFile = await makeClip(server, dir);
    const out = [];
    for (let i = 0; i < rounds; i++) {
      const before = baseServer ? await benchPipeline({ server: baseServer, clipFile, seconds, label: ' [baseline]' }) : null;
      const now = await benchPipeline({ server, clipFile, seconds });
      if (before) {
        const x = (a, b) => (a && b ? (a / b).toFixed(2) : 'n/a');
        console.log(`camera pipeline, this build / baseline: rate x${x(now.rate, before.rate)}, worker ms per frame x${x(now.workerMs, before.workerMs)} (p90 x${x(now.workerP90, before.workerP90)}), worker CPU per frame x${x(now.workerCpuMs, before.workerCpuMs)}, capture -> estimate x${x(now.latencyMs, before.latencyMs)}, browser CPU x${x(now.share, before.share)}, switch on -> calibrated x${x(now.toRunningMs, before.toRunningMs)}`);
      }
      out.push({ now, before });
    }
    return out;
  } finally {
    await server.close();
    await baseServer?.close();
    rmSync(dir, { recursive: true, force: true });
  }
}

/** Both parts, as `npm run bench` runs them. */
export async function runCameraBench() {
  await benchEstimator();
  await benchPipelines({ seconds: Number(process.env.CAMERA_BENCH_S ?? 20) });
}

if (process.argv[1] === fileURLToPath(import.meta.url)) await runCameraBench();
