// Render cost of VRM avatars (issue 21): the real room page in headless Chromium at 1280x720 with
// 4 and 16 scripted people in view, wearing the built-in face on the balloon, a VRM avatar (the
// fitting tool's own export of the painted face, stored with each one's profile), and the same VRM
// with spring bones (57 joints: the string and eight strands, test/profiles/vrm-fixtures.js
// addSpringBones), in the same scene and the same run, interleaved. Prints fps with the resolution
// governor held at full resolution, the GPU process's CPU ms per frame where /proc has it, the
// page's own CPU time in its renderer's render() per frame (every avatar's update and three.js's
// draw calls; a median, as a loaded machine's frames have outliers), and, for VRM avatars, the
// time of one avatar's update (driving, expressions, lookAt and spring bones: VrmFaceDriver.update)
// and of its spring bones' update alone, each timed over 200 calls in a row after the frames.
// Run: node bench/vrm/vrm-render.bench.js   (VRM_RENDER_COUNTS=4,16, VRM_RENDER_MEASURE_MS=8000)
import { readFileSync } from 'node:fs';
import { launchUser, waitForState } from '../../e2e/helpers/browser.js';
import { createServer } from '../../signaling-server/server.js';
import { clientFor } from '../../test/helpers/wire-client.js';
import { profileJoinProof } from '../../protocol/profile-proof.js';
import { MsgType, encodeJoin } from '../../protocol/wire.js';
import { addSpringBones } from '../../test/profiles/vrm-fixtures.js';
// The render bench's scene (the same rows of people in front of the viewer) and its GPU-process clock.
import { gpuProcessCpuMs, placements } from '../render/render.bench.js';

const COUNTS = (process.env.VRM_RENDER_COUNTS ?? '4,16').split(',').map(Number);
const MEASURE_MS = Number(process.env.VRM_RENDER_MEASURE_MS ?? 8000);

/** The painted face exported as VRM by the fitting tool (no photo needed). */
async function exportPaintedVrm(server) {
  const u = await launchUser({ viewport: { width: 1280, height: 800 } });
  try {
    await u.page.goto(`${server.url}/fit/index.html?new`);
    await waitForState(u.page, () => document.body.dataset.ready === 'true' && window.cyberspace?.vrmExport, { timeoutMs: 60000 });
    await u.page.getByLabel('Avatar face').selectOption('cartoon');
    await u.page.getByLabel('Profile name').fill('Bot');
    const [dl] = await Promise.all([u.page.waitForEvent('download', { timeout: 120000 }), u.page.getByRole('button', { name: 'Download as VRM' }).click()]);
    return readFileSync(await dl.path());
  } finally {
    await u.close();
  }
}

/** A profile wearing `vrm` (null: the painted face only), and the proof its JOIN carries. */
async function profileFor(server, name, vrm) {
  const created = await (await fetch(`${server.url}/api/profiles`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ name, avatar: { kind: 'cartoon', style: 'cartoon' } }) })).json();
  if (vrm) {
    const res = await fetch(`${server.url}/api/profiles/${created.id}/vrm`, { method: 'PUT', headers: { 'Content-Type': 'model/gltf-binary', Authorization: `Bearer ${created.token}` }, body: vrm });
    if (!res.ok) throw new Error(`VRM upload: HTTP ${res.status} ${await res.text()}`);
  }
  return { profileId: created.id, profileProof: await profileJoinProof(created.id, created.token) };
}

async function measure(server, n, vrm, tag) {
  const room = `vrm-render-${tag}-${n}`;
  const bots = [];
  for (const [i, s] of placements(n).entries()) {
    const c = await clientFor(server);
    const profile = await profileFor(server, `Bot${i + 1}`, vrm);
    c.send({ type: MsgType.JOIN, payload: encodeJoin({ room, name: `Bot${i + 1}`, ...s, expression: { emotion: (i % 6) + 1, intensity: 1 }, ...profile }) });
    await c.waitFor(() => c.welcome, 5000, 'WELCOME');
    bots.push(c);
  }
  const u = await launchUser({ viewport: { width: 1280, height: 720 } });
  try {
    await u.page.goto(`${server.url}/r/${room}?name=Viewer&x=0&z=12&heading=0`);
    const face = vrm ? 'vrm' : 'cartoon';
    await waitForState(u.page, ([k, f]) => window.cyberspace?.state().peers.filter((p) => p.face === f).length === k, { arg: [n, face], timeoutMs: 120000, what: `${n} peers with face ${face}` });
    // full resolution held, so both kinds draw the same pixels' worth
    await u.page.evaluate(() => {
      const r = window.cyberspace.debug.renderer();
      r.governor.frame = () => false;
      r.governor.scale = 1;
      r.resize();
    });
    await u.page.waitForTimeout(3000);
    const inView = await u.page.evaluate(() => window.cyberspace.debug.avatarsInView());
    // time in the renderer's render() per frame, from here on (a median: a loaded machine's frames
    // have outliers)
    await u.page.evaluate(() => {
      const r = window.cyberspace.debug.renderer();
      const t = { on: false, render: [] };
      window.benchTimes = t;
      const render = r.render.bind(r);
      r.render = (list) => {
        if (!t.on) return render(list);
        const t0 = performance.now();
        render(list);
        t.render.push(performance.now() - t0);
        return undefined;
      };
    });
    const cpu0 = gpuProcessCpuMs(u.userDataDir);
    const frames = await u.page.evaluate((d) => new Promise((resolve) => {
      let count = 0;
      const t0 = performance.now();
      const t = window.benchTimes;
      t.on = true;
      const median = (xs) => { if (!xs.length) return null; const v = [...xs].sort((a, b) => a - b); return v[Math.floor(v.length / 2)]; };
      // each VRM avatar's update (driving, expressions, lookAt, spring bones) and its spring bones'
      // alone, 200 times in a row each: the page's clock counts in 100 us steps, too coarse for one
      const loopUs = (fn, times = 200) => { const s0 = performance.now(); for (let i = 0; i < times; i++) fn(); return (1000 * (performance.now() - s0)) / times; };
      const perAvatar = () => {
        const r = window.cyberspace.debug.renderer();
        const out = { vrmUs: [], springUs: [], springJoints: 0 };
        for (const view of r.avatars.values()) {
          const vb = view.vrmBody;
          if (!vb) continue;
          out.springJoints += vb.springJoints;
          out.vrmUs.push(loopUs(() => vb.driver.update(view.shown ?? {}, { dtS: 1 / 60 })));
          const m = vb.vrm.springBoneManager;
          if (m && vb.springJoints) out.springUs.push(loopUs(() => m.update(1 / 60)));
        }
        const mean = (xs) => (xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : null);
        return { vrmUs: mean(out.vrmUs), springUs: mean(out.springUs), springJoints: out.springJoints };
      };
      const tick = (now) => {
        count++;
        if (now - t0 < d) requestAnimationFrame(tick);
        else {
          t.on = false;
          resolve({ count, elapsed: now - t0, renderMs: median(t.render), renders: t.render.length, ...perAvatar() });
        }
      };
      requestAnimationFrame(tick);
    }), MEASURE_MS);
    const cpu1 = gpuProcessCpuMs(u.userDataDir);
    return {
      n, kind: tag, inView, fps: (frames.count * 1000) / frames.elapsed, gpuCpuMsPerFrame: cpu0 === null || cpu1 === null ? null : (cpu1 - cpu0) / frames.count,
      renderMsPerFrame: frames.renderMs, renders: frames.renders,
      vrmUsPerAvatarFrame: frames.vrmUs, springUsPerAvatarFrame: frames.springUs,
      springJoints: frames.springJoints,
    };
  } finally {
    await u.close();
    for (const b of bots) b.close();
  }
}

// many profiles from one address: the creation limit is the profile tests' business
const server = await createServer({ port: 0, host: '127.0.0.1', log: () => {}, profileDbPath: ':memory:', profileLimits: { createsBurstPerAddress: 1000, createsPerHourPerAddress: 100000 } });
try {
  const vrm = await exportPaintedVrm(server);
  const springy = addSpringBones(vrm);
  console.log(`VRM of the painted face: ${vrm.length} bytes; with spring bones ${springy.glb.length} bytes`);
  for (const n of COUNTS) {
    for (const [tag, file] of [['builtin', null], ['vrm', vrm], ['springs', springy.glb]]) {
      const r = await measure(server, n, file, tag);
      const ms = (x, d = 1) => (x === null ? 'n/a' : `${x.toFixed(d)} ms`);
      const us = (x) => (x === null ? 'n/a' : `${x.toFixed(0)} us`);
      const vrmPart = r.vrmUsPerAvatarFrame === null ? '' : `; VrmBody.update ${us(r.vrmUsPerAvatarFrame)} per avatar-frame, of it spring bones ${us(r.springUsPerAvatarFrame)} (${r.springJoints} joints in all)`;
      console.log(`${String(n).padStart(2)} avatars, ${tag.padEnd(7)} (${r.inView} in view): ${r.fps.toFixed(1)} fps, GPU process ${ms(r.gpuCpuMsPerFrame)} CPU per frame, render() ${ms(r.renderMsPerFrame)} per frame (median of ${r.renders})${vrmPart}`);
    }
  }
} finally {
  await server.close();
}
