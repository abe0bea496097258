// Render benchmark: frames per second of the real room page in headless Chromium at 1280x720,
// with 1, 4 and 16 avatars in view (the others are scripted clients placed in front of the viewer).
// Prints what it measured on this run.
import { launchUser, waitForState, screenshot } from '../../e2e/helpers/browser.js';
import { startTestServer } from '../../e2e/helpers/server.js';
import { clientFor } from '../../test/helpers/wire-client.js';

const COUNTS = (process.env.RENDER_COUNTS ?? '1,4,16').split(',').map(Number);
const MEASURE_MS = Number(process.env.RENDER_MEASURE_MS ?? 5000);

/** Places n avatars in rows in front of the viewer (at z = 12 facing -z), all facing the viewer. */
function placements(n) {
  const out = [];
  for (let i = 0; i < n; i++) {
    const row = Math.floor(i / 5);
    const col = (i % 5) - 2;
    out.push({ position: [col * 1.6 + (row % 2) * 0.8, 0, 8 - row * 2.2], heading: Math.PI });
  }
  return out;
}

export async function runRenderBench({ counts = COUNTS, measureMs = MEASURE_MS, query = '' } = {}) {
  const server = await startTestServer({ maxMessagesPerSecond: 1e6, messageBurst: 1e6 });
  const results = [];
  try {
    for (const n of counts) {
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
        await waitForState(u.page, (k) => window.cyberspace?.state().peers.length === k, { arg: n, timeoutMs: 30000 });
        await waitForState(u.page, () => window.cyberspace.state().faceModel, { timeoutMs: 30000 });
        await u.page.waitForTimeout(4000); // the resolution governor settles
        const inView = await u.page.evaluate(() => window.cyberspace.debug.avatarsInView());
        const frameStats = await u.page.evaluate(() => window.cyberspace.debug.frameStats());
        if (process.env.RENDER_SCREENSHOTS) await screenshot(u.page, `render-${n}`);
        await u.page.waitForTimeout(4000); // the resolution governor settles
        const measure = () => u.page.evaluate((ms) => new Promise((resolve) => {
          let count = 0;
          const t0 = performance.now();
          const tick = (t) => {
            count++;
            if (t - t0 < ms) requestAnimationFrame(tick);
            else resolve({ count, elapsed: t - t0 });
          };
          requestAnimationFrame(tick);
        }), measureMs);
        const frames = await measure();
        const fps = (frames.count * 1000) / frames.elapsed;
        const { renderSize } = await u.page.evaluate(() => window.cyberspace.state());
        // The same page with the self-view hidden (C), in the same run.
        await u.page.keyboard.press('KeyC');
        await u.page.waitForTimeout(3000);
        const without = await measure();
        const fpsWithoutSelfView = (without.count * 1000) / without.elapsed;
        const sizeWithout = (await u.page.evaluate(() => window.cyberspace.state())).renderSize;
        results.push({ avatars: n, fps, renderSize, inView, ...frameStats, fpsWithoutSelfView, renderSizeWithoutSelfView: sizeWithout });
        console.log(`render: ${String(n).padStart(2)} avatars in view, 1280x720 page: ${fps.toFixed(1)} fps (${frames.count} frames in ${(frames.elapsed / 1000).toFixed(1)} s), internal resolution ${renderSize.width}x${renderSize.height}, ${inView} avatars inside the camera frustum, ${frameStats.drawCalls} draw calls, ${frameStats.triangles} triangles a frame (+ self-view ${frameStats.selfView.drawCalls} / ${frameStats.selfView.triangles}); self-view hidden: ${fpsWithoutSelfView.toFixed(1)} fps at ${sizeWithout.width}x${sizeWithout.height}`);
      } finally {
        await u.close();
        for (const b of bots) await b.close();
      }
    }
  } finally {
    await server.close();
  }
  return results;
}

if (import.meta.url === `file://${process.argv[1]}`) {
  await runRenderBench();
}
