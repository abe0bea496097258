#!/usr/bin/env node
// Render benchmark: N animated face avatars at 1280x720 in headless Chromium (SwiftShader WebGL2),
// one browser process per N. Faces only (the balloon bodies belong to the room client).
import { launchUser } from '../../e2e/helpers/browser.js';
import { startTestServer } from '../../e2e/helpers/server.js';

// Usage: node bench/face/render.bench.js [N ...] [--deform=cpu|gpu|both]   (default 1 4 16, both)
const counts = process.argv.slice(2).map(Number).filter((x) => x > 0);
const deformArg = (process.argv.find((a) => a.startsWith('--deform=')) ?? '--deform=both').slice(9);
const deforms = deformArg === 'both' ? ['gpu', 'cpu'] : [deformArg];
const server = await startTestServer();
const rows = [];
try {
  for (const n of counts.length ? counts : [1, 4, 16]) for (const deform of deforms) {
    const user = await launchUser({ viewport: { width: 1280, height: 720 } });
    try {
      await user.page.goto(`${server.url}/editor/face-grid.html?n=${n}&seconds=5&deform=${deform}`);
      await user.page.evaluate(() => window.faceGrid.ready);
      const r = await user.page.waitForFunction(() => window.faceGrid.result, null, { timeout: 60000, polling: 200 }).then((h) => h.jsonValue());
      rows.push(r);
      console.log(`N=${String(n).padStart(2)} ${r.deform}  ${r.width}x${r.height}  ${r.fps.toFixed(1)} fps over ${r.frames} frames  CPU animation ${r.cpuUsPerAvatar.toFixed(2)} us/avatar/frame (batch of 5000), ${(r.cpuMsPerFrame * 1000).toFixed(0)} us/frame for all N (coarse clock)  set-up ${r.setupMs.toFixed(1)} ms for ${n} avatars (fields ${r.fieldsMs.toFixed(1)} ms once)`);
      if (user.consoleErrors.length) console.log('  console errors:', user.consoleErrors);
    } finally {
      await user.close();
    }
  }
} finally {
  await server.close();
}
