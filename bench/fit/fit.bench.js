// Fitting tool and profile store benchmarks (issue 6). Prints what it measured on this run.
//   node bench/fit/fit.bench.js            (or BENCH=fit npm run bench once bench/run.js lists it)
// 1. auto-fit in headless Chromium: landmark model load, first (cold) detection, warm detections on
//    the astronaut photo, and the tool time a newcomer waits from choosing the photo to a fitted mesh;
//    then a scripted session: auto-fit + 5 vertex drags + save (tool time, no human think time).
// 2. profile save/load over HTTP against a temp SQLite file: create (face JSON + JPEG texture),
//    GET face, GET texture, conditional GET (304); and the store alone.
import { mkdtempSync, rmSync, readFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '../..');
const PHOTO = path.join(ROOT, 'e2e/fixtures/astronaut.png');
const q = (xs, p) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(p * s.length))]; };
const fmt = (xs) => `median ${q(xs, 0.5).toFixed(2)} ms, p90 ${q(xs, 0.9).toFixed(2)} ms (n=${xs.length})`;

async function benchAutoFit(server) {
  const { launchUser, waitForState } = await import('../../e2e/helpers/browser.js');
  const user = await launchUser({ viewport: { width: 1280, height: 800 } });
  const { page } = user;
  try {
    const t0 = Date.now();
    await page.goto(`${server.url}/fit/index.html?new`);
    await waitForState(page, () => document.body.dataset.ready === 'true', { timeoutMs: 60000 });
    console.log(`fit page ready (3D preview initialised): ${Date.now() - t0} ms`);
    const t1 = Date.now();
    await page.setInputFiles('#file', PHOTO);
    const s = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.faceFound && !s.busy && s; }, { timeoutMs: 60000 });
    const toolMs = Date.now() - t1;
    console.log(`newcomer: photo chosen -> fitted mesh on screen: ${toolMs} ms (page: auto-fit ${s.timings.autoFitMs.toFixed(0)} ms = model load ${s.timings.loadModelMs.toFixed(0)} ms + first detection ${s.timings.detectMs.toFixed(0)} ms)`);
    const pv = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.previewReady && s.timings.previewBuildMs > 0 && s.timings; }, { timeoutMs: 30000 });
    console.log(`3D preview rebuild for the fit (personal fields in wasm + avatar): ${pv.previewBuildMs.toFixed(1)} ms`);
    const warm = await page.evaluate(async (b64) => {
      const { detectFace } = await import('/fit/landmarks.js');
      const bytes = Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0));
      const bmp = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
      const c = document.createElement('canvas');
      c.width = bmp.width; c.height = bmp.height; c.getContext('2d').drawImage(bmp, 0, 0);
      const out = [];
      for (let i = 0; i < 10; i++) out.push((await detectFace(c)).detectMs);
      // a phone-sized photo: the same picture upscaled to 2048x2048
      const big = document.createElement('canvas');
      big.width = big.height = 2048;
      big.getContext('2d').drawImage(c, 0, 0, 2048, 2048);
      const outBig = [];
      let found = 0;
      for (let i = 0; i < 5; i++) { const r = await detectFace(big); outBig.push(r.detectMs); found += r.points ? 1 : 0; }
      return { out, outBig, found };
    }, readFileSync(PHOTO).toString('base64'));
    console.log(`warm detection (512x512 photo, wasm backend): ${fmt(warm.out)}`);
    console.log(`warm detection (2048x2048 upscaled, face found ${warm.found}/5): ${fmt(warm.outBig)}`);
    // scripted refinement: 5 vertex drags of 4 px, then save
    await page.getByLabel('Vertex').check();
    const t2 = Date.now();
    for (const v of [0, 17, 61, 291, 159]) {
      const [x, y] = await page.evaluate((i) => window.cyberspace.fit.clientPoint(i), v);
      await page.mouse.move(x, y);
      await page.mouse.down();
      await page.mouse.move(x, y + 4, { steps: 4 });
      await page.mouse.up();
    }
    const dragMs = Date.now() - t2;
    await page.getByLabel('Profile name').fill('Bench');
    const t3 = Date.now();
    await page.getByRole('button', { name: 'Save profile' }).click();
    const saved = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return (s.saved || s.error) && s; }, { timeoutMs: 30000 });
    console.log(`scripted session: 5 vertex drags ${dragMs} ms (driver-bound), save ${Date.now() - t3} ms (page: encode + upload ${saved.timings.saveMs.toFixed(0)} ms, texture ${saved.texture.width}x${saved.texture.height} JPEG ${saved.textureBytes} B)`);
    console.log(`tool time for a newcomer with auto-fit, excluding human refinement: ${((toolMs + Date.now() - t3) / 1000).toFixed(2)} s (target < 10 s)`);
    await page.goto(`${server.url}/fit/index.html?profile=${saved.profileId}`);
    const t4 = Date.now();
    await waitForState(page, () => { const s = window.cyberspace?.fit?.state(); return s && s.saved && s.vertices.length === 468 && s; }, { timeoutMs: 60000 });
    console.log(`reload a saved profile into the tool (page load + face + texture): ${Date.now() - t4} ms after navigation`);
  } finally {
    await user.close();
  }
}

async function benchApi(server, pngBase64, face) {
  const base = `${server.url}/api/profiles`;
  const create = [];
  const getFace = [];
  const getTex = [];
  const cond = [];
  const body = JSON.stringify({ name: 'Bench', face, texture: { type: 'image/png', base64: pngBase64 } });
  for (let i = 0; i < 30; i++) {
    let t = performance.now();
    const res = await fetch(base, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body });
    const { id } = await res.json();
    create.push(performance.now() - t);
    if (res.status !== 201) throw new Error(`create: HTTP ${res.status}`);
    t = performance.now();
    const f = await fetch(`${base}/${id}/face?v=1`);
    await f.arrayBuffer();
    getFace.push(performance.now() - t);
    t = performance.now();
    await (await fetch(`${base}/${id}/texture?v=1`)).arrayBuffer();
    getTex.push(performance.now() - t);
    t = performance.now();
    const c = await fetch(`${base}/${id}/face`, { headers: { 'If-None-Match': f.headers.get('etag') } });
    if (c.status !== 304) throw new Error('expected 304');
    cond.push(performance.now() - t);
  }
  console.log(`HTTP create profile (face JSON ${body.length - pngBase64.length} B + texture ${Math.round((pngBase64.length * 3) / 4)} B, validated, WAL + synchronous=FULL): ${fmt(create)}`);
  console.log(`HTTP GET face: ${fmt(getFace)}; GET texture: ${fmt(getTex)}; conditional GET (304): ${fmt(cond)}`);
}

async function benchStore(dbFile, bytes, faceText) {
  const { ProfileStore } = await import('../../signaling-server/profiles/store.js');
  const store = new ProfileStore(dbFile);
  const ins = [];
  const read = [];
  for (let i = 0; i < 200; i++) {
    let t = performance.now();
    const { id } = store.create({ name: 'b', avatar: { kind: 'photo' }, face: faceText, texture: { bytes, type: 'image/png', width: 512, height: 512 } });
    ins.push(performance.now() - t);
    t = performance.now();
    store.face(id);
    store.texture(id);
    read.push(performance.now() - t);
  }
  console.log(`store alone: insert ${fmt(ins)}; read face + texture ${fmt(read)}`);
  const { checkImage } = await import('../../signaling-server/profiles/image-check.js');
  const { validateFace } = await import('../../protocol/profile-format.js');
  const face = JSON.parse(faceText);
  const img = [];
  const val = [];
  for (let i = 0; i < 30; i++) {
    let t = performance.now();
    checkImage(bytes);
    img.push(performance.now() - t);
    t = performance.now();
    validateFace(JSON.parse(faceText) ?? face);
    val.push(performance.now() - t);
  }
  console.log(`validation alone: texture check (PNG CRCs + inflate, ${bytes.length} B) ${fmt(img)}; face JSON parse + schema/range check ${fmt(val)}`);
  store.close();
}

/** Runs the fit benchmarks and prints the figures. */
export async function runFitBench() {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'fit-bench-'));
  process.env.CYBERSPACE_DB = path.join(dir, 'api.sqlite');
  const { startTestServer } = await import('../../e2e/helpers/server.js');
  const server = await startTestServer();
  try {
    const { makeFace } = await import('../../test/profiles/fixtures.js');
    // the astronaut PNG (512x512, 792 KB) as the texture: near the 1 MiB limit, a worst case for the
    // tool's own uploads (its JPEG textures are 10-250 KB)
    const photo = readFileSync(PHOTO);
    const face = makeFace({ width: 512, height: 512, scale: 1.5 });
    await benchApi(server, photo.toString('base64'), face);
    await benchStore(path.join(dir, 'store.sqlite'), photo, JSON.stringify(face));
    if (process.env.FIT_BENCH_BROWSER !== '0') await benchAutoFit(server);
  } finally {
    await server.close();
    delete process.env.CYBERSPACE_DB;
    rmSync(dir, { recursive: true, force: true });
  }
}

if (import.meta.url === pathToFileURL(process.argv[1]).href) {
  console.log(`fit bench: ${new Date().toISOString()}, ${os.cpus().length} cores, load average ${os.loadavg().map((l) => l.toFixed(2)).join(' ')}`);
  await runFitBench();
}
