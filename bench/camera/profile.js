// Where the camera worker's time goes (issue 19): @vladmandic/human's face pipeline on the clip's
// frames (e2e/helpers/face-clip.js) in a module worker of headless Chromium, with no room
// rendering beside it. Each variant runs on a fresh Human in its own worker; prints ms per frame
// (median, p90) and Human's own stage times; 'stages' times the detector (blazeface, 256x256) and
// the mesh (facemesh, 192x192) models alone, and the picture -> tensor step.
//   node bench/camera/profile.js [variant-prefix,...]
import { launchUser } from '../../e2e/helpers/browser.js';
import { startTestServer } from '../../e2e/helpers/server.js';
import { CAMERA_CLIP_SEGMENTS, CLIP, renderSegmentFrames } from '../../e2e/helpers/face-clip.js';

const server = await startTestServer();
const user = await launchUser();
try {
  const { page } = user;
  await page.goto(`${server.url}/editor/contact-sheet.html?cells=/closed/`);
  await page.evaluate(() => window.contactSheet.ready);
  const frames = (await renderSegmentFrames(page, CAMERA_CLIP_SEGMENTS)).map((b) => b.toString('base64'));
  // a page of the same origin without the app's CSP, for a blob worker
  await page.goto(`${server.url}/protocol/thread-messages.js`);
  const only = process.argv[2]?.split(',');
  const out = await page.evaluate(async ({ frames, clip, only }) => {
    const src = `
      const origin = self.location.origin;
      const { humanConfig } = await import(origin + '/fit/landmarks.js');
      self.onmessage = async ({ data: { frames, variant, n } }) => {
        const lib = await import(origin + '/vendor/human/human.esm.js');
        const cfg = humanConfig({ video: true });
        cfg.wasmPath = origin + '/vendor/tfjs-wasm/';
        cfg.modelBasePath = origin + '/vendor/human-models/';
        Object.assign(cfg, variant.config ?? {});
        if (variant.face) for (const [k, v] of Object.entries(variant.face)) Object.assign(cfg.face[k], v);
        const human = new lib.Human(cfg);
        const t0 = performance.now();
        await human.load();
        await human.tf.ready();
        const loadMs = performance.now() - t0;
        const bitmaps = await Promise.all(frames.map((b) => { const bin = atob(b); const u = new Uint8ClampedArray(bin.length); for (let i = 0; i < bin.length; i++) u[i] = bin.charCodeAt(i); return createImageBitmap(new ImageData(u, ${clip.width}, ${clip.height})); }));
        const stages = {};
        if (variant.stages) {
          const tf = human.tf;
          const time = (name, f, k = 10) => { f(); const xs = []; for (let i = 0; i < k; i++) { const a = performance.now(); f(); xs.push(performance.now() - a); } xs.sort((p, q) => p - q); stages[name] = +xs[k >> 1].toFixed(1); };
          const bf = human.models.models.blazeface; const fm = human.models.models.facemesh;
          const x256 = tf.zeros([1, 256, 256, 3]); const x192 = tf.zeros([1, 192, 192, 3]);
          time('blazeface execute 256', () => { const r = bf.execute(x256); (Array.isArray(r) ? r : [r]).forEach((t) => { t.dataSync(); t.dispose(); }); });
          time('facemesh execute 192', () => { const r = fm.execute(x192); (Array.isArray(r) ? r : [r]).forEach((t) => { t.dataSync(); t.dispose(); }); });
          time('fromPixels 320x240', () => { const t = tf.browser.fromPixels(bitmaps[0]); t.dataSync(); t.dispose(); });
        }
        const ms = []; const perf = []; let found = 0;
        const seq = [0, 2, 1, 4, 3, 6];
        for (let i = 0; i < n; i++) {
          const src = bitmaps[seq[Math.floor(i / 5) % seq.length]];
          const bm = variant.scale ? await createImageBitmap(src, { resizeWidth: Math.round(${clip.width} * variant.scale), resizeHeight: Math.round(${clip.height} * variant.scale) }) : await createImageBitmap(src);
          const a = performance.now();
          const r = await human.detect(bm);
          ms.push(performance.now() - a);
          bm.close();
          if (r.face?.[0]?.mesh?.length >= 468) found++;
          perf.push({ ...r.performance });
        }
        self.postMessage({ stages, loadMs, ms, perf: perf.slice(-10), found, backend: human.tf.getBackend(), coi: self.crossOriginIsolated,
          simd: await human.tf.env().getAsync('WASM_HAS_SIMD_SUPPORT').catch(() => null), mt: await human.tf.env().getAsync('WASM_HAS_MULTITHREAD_SUPPORT').catch(() => null) });
      };
      self.postMessage('up');`;
    const url = URL.createObjectURL(new Blob([src], { type: 'text/javascript' }));
    const variants = [
      { name: 'stages', stages: true, n: 5 },
      { name: 'detector on every frame (the old configuration, cacheSensitivity 0)', config: { cacheSensitivity: 0, async: false }, n: 30 },
      { name: 'tracked box (humanConfig({video: true}): the detector on the first frame only)', config: { async: false }, n: 60 },
      { name: 'tracked box, half-size input (160x120)', config: { async: false }, scale: 0.5, n: 40 },
      { name: 'cpu backend, tracked box', config: { backend: 'cpu', async: false }, n: 10 },
    ].filter((v) => !only || only.some((o) => v.name.startsWith(o)));
    const results = [];
    for (const variant of variants) {
      const w = new Worker(url, { type: 'module' });
      await new Promise((r) => { w.onmessage = r; });
      const res = await new Promise((r, j) => { w.onmessage = (e) => r(e.data); w.onerror = (e) => j(new Error(e.message)); w.postMessage({ frames, variant, n: variant.n }); });
      w.terminate();
      results.push({ name: variant.name, ...res });
    }
    return results;
  }, { frames, clip: CLIP, only });
  const q = (xs, p) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(p * s.length))]; };
  for (const r of out) {
    const warm = r.ms.slice(3);
    console.log(`${r.name}: backend ${r.backend} (simd ${r.simd}, threads ${r.mt}, isolated ${r.coi}), load ${r.loadMs.toFixed(0)} ms, first ${r.ms.slice(0, 3).map((x) => x.toFixed(0)).join('/')} ms, then median ${q(warm, 0.5).toFixed(1)} p90 ${q(warm, 0.9).toFixed(1)} ms; face ${r.found}/${r.ms.length}; stages ${JSON.stringify(r.stages)}; last perf ${JSON.stringify(r.perf.at(-1))}`);
  }
} finally {
  await user.close();
  await server.close();
}
