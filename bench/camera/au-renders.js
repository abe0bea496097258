// What the face mesh sees of each AU on the project's own renders (issue 19), through the same
// path as the camera: the face rendered (web/render/face, as e2e/helpers/face-clip.js does for the
// e2e clip) at several weights of each AU the camera estimates, written as a Y4M clip (each render
// held 1.2 s after 0.8 s of neutral, a binary segment code in the top-left corner), played by
// Chromium's fake camera, and read in a module worker as the camera worker reads it (the track's
// frames as VideoFrames, scaled to 320 px on a canvas, @vladmandic/human with
// humanConfig({video: true}) and web/camera/face-tracker.js, the face box tracked from frame to frame). The last 3 landmark sets
// of each segment go to bench/artifacts/camera-au-renders[-photo].json; then, in Node, the
// estimator (web/camera/au-from-landmarks.js) calibrated on the neutral frames before each render
// reads it, and the per-AU estimates are printed against the rendered weights (* = shown).
//   node bench/camera/au-renders.js              render, play, mesh, then read
//   node bench/camera/au-renders.js --read       read the saved landmarks again (estimator changes)
//   --gains                                      also print the mesh response per feature (MESH_RESPONSE)
//   --ideal                                      also read with the model's own geometry (no response)
// CAMERA_FACE=photo renders the fitted photo face instead of the standard face: the fitting tool's
// test photo (e2e/fixtures/astronaut.png, as e2e/fit/*.test.js) fitted and saved as a profile, its
// personal geometry, deformation fields and photo texture (web/fit/profile-avatar.js).
import { readFileSync, writeFileSync, mkdirSync, existsSync, mkdtempSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '../..');
const PHOTO_FACE = process.env.CAMERA_FACE === 'photo';
const OUT = path.join(ROOT, 'bench/artifacts', `camera-au-renders${PHOTO_FACE ? '-photo' : ''}.json`);
const PHOTO = path.join(ROOT, 'e2e/fixtures/astronaut.png');

/** The renders: neutral, each AU alone at 1, and the clip's mixtures at 0.25, 0.5 and 1. */
export function auRenders() {
  const list = [{ name: 'neutral', aus: {} }];
  for (const au of ['AU1', 'AU2', 'AU4', 'AU6', 'AU12', 'AU15', 'AU25', 'AU26', 'AU43']) list.push({ name: au, aus: { [au]: 1 } });
  for (const w of [0.25, 0.5, 1]) {
    list.push({ name: `smile ${w}`, aus: { AU12: w, AU6: w } });
    list.push({ name: `brows ${w}`, aus: { AU1: w, AU2: w } });
    list.push({ name: `jaw ${w}`, aus: { AU26: w } });
  }
  return list;
}

/** Seconds of neutral before each render, and of the render. */
const NEUTRAL_S = 0.8;
const HOLD_S = 1.2;
/** The segment code: CODE_BITS blocks of CODE_PX square along the top edge, white = 1. */
const CODE_BITS = 6;
const CODE_PX = 8;

/** Writes `code` over the frame's corner (RGBA, CLIP.width wide): background, then the bit blocks. */
function stampCode(rgba, width, code) {
  for (let y = 0; y < 3 * CODE_PX; y++) {
    for (let x = 0; x < CODE_BITS * CODE_PX; x++) {
      const k = 4 * (y * width + x);
      const bit = y < CODE_PX ? (code >> Math.floor(x / CODE_PX)) & 1 : 0;
      const [r, g, b] = bit ? [255, 255, 255] : y < CODE_PX ? [0, 0, 0] : [0x20, 0x24, 0x2c];
      rgba[k] = r; rgba[k + 1] = g; rgba[k + 2] = b; rgba[k + 3] = 255;
    }
  }
  return rgba;
}

/** In the page: RGBA frames of the fitted photo face (the profile this browser saved) at each render's weights. */
async function renderPhotoFrames(page, renders, clip) {
  const b64 = await page.evaluate(async ({ renders, clip }) => {
    const THREE = await import('three');
    const { loadStandardFace } = await import('/render/face/face-fields.js');
    const { createFaceAvatar } = await import('/render/face/face-avatar.js');
    const { createFaceStage } = await import('/render/face/face-preview.js');
    const { loadProfileFaceParts } = await import('/fit/profile-avatar.js');
    const { chosenProfile } = await import('/fit/profile-client.js');
    const standard = await loadStandardFace();
    const parts = await loadProfileFaceParts({ THREE, standard, profileId: chosenProfile() });
    if (parts.kind !== 'photo') throw new Error(`the profile's face is ${parts.kind}`);
    const size = clip.height;
    const canvas = document.createElement('canvas');
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderer.setSize(size, size, false);
    const { scene, camera } = createFaceStage({ aspect: 1 });
    const avatar = createFaceAvatar({ model: standard.model, fields: parts.fields, mouth: standard.mouth, texture: parts.texture, positions: parts.positions, uvs: parts.uvs, shading: 'standard', deform: 'cpu' });
    scene.add(avatar.object);
    const out = new OffscreenCanvas(clip.width, clip.height);
    const g = out.getContext('2d', { willReadFrequently: true });
    return renders.map((r) => {
      avatar.setExpression({ aus: r.aus, mouth: standard.mouth.keyShapes.closed });
      renderer.render(scene, camera);
      g.fillStyle = '#20242c';
      g.fillRect(0, 0, clip.width, clip.height);
      g.drawImage(canvas, (clip.width - size) / 2, 0);
      const { data } = g.getImageData(0, 0, clip.width, clip.height);
      let s = '';
      for (let k = 0; k < data.length; k += 0x8000) s += String.fromCharCode(...data.subarray(k, k + 0x8000));
      return btoa(s);
    });
  }, { renders, clip });
  return b64.map((s) => Buffer.from(s, 'base64'));
}

/** Fits the test photo in the fitting tool and saves it as this browser's profile. */
async function fitPhoto(page, serverUrl) {
  const { waitForState } = await import('../../e2e/helpers/browser.js');
  await page.goto(`${serverUrl}/fit/`);
  await waitForState(page, () => document.body.dataset.ready === 'true', { timeoutMs: 60000 });
  await page.setInputFiles('#file', PHOTO);
  await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.faceFound && !s.busy; }, { timeoutMs: 90000 });
  await page.getByLabel('Profile name').fill('Eileen');
  await page.getByRole('button', { name: 'Save profile' }).click();
  const saved = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return (s.saved || s.error) && s; }, { timeoutMs: 60000 });
  if (saved.error) throw new Error(`saving the fitted face: ${JSON.stringify(saved.error)}`);
}

/**
 * Renders, plays and meshes the renders; returns per render the last 3 landmark sets of the
 * neutral segment before it and of its own segment.
 */
async function meshRenders(renders) {
  const { launchUser } = await import('../../e2e/helpers/browser.js');
  const { startServerWithProfileStore } = await import('../../e2e/helpers/server.js');
  const { CLIP, renderSegmentFrames, writeY4m } = await import('../../e2e/helpers/face-clip.js');
  const server = await startServerWithProfileStore('camera-au-renders-');
  const dir = mkdtempSync(path.join(os.tmpdir(), 'camera-au-renders-'));
  try {
    const painter = await launchUser();
    let frames;
    try {
      if (PHOTO_FACE) {
        await fitPhoto(painter.page, server.url);
        await painter.page.goto(`${server.url}/editor/contact-sheet.html?cells=/closed/`);
        await painter.page.evaluate(() => window.contactSheet.ready);
        frames = await renderPhotoFrames(painter.page, renders, CLIP);
      } else {
        await painter.page.goto(`${server.url}/editor/contact-sheet.html?cells=/closed/`);
        await painter.page.evaluate(() => window.contactSheet.ready);
        frames = await renderSegmentFrames(painter.page, renders);
      }
    } finally {
      await painter.close();
    }
    // the clip: neutral, render 1, neutral, render 2, ... with codes 0, 1, 2, ...
    const sequence = [];
    for (let i = 0; i < renders.length; i++) {
      sequence.push({ frame: stampCode(Buffer.from(frames[0]), CLIP.width, 2 * i), seconds: NEUTRAL_S });
      sequence.push({ frame: stampCode(Buffer.from(frames[i]), CLIP.width, 2 * i + 1), seconds: HOLD_S });
    }
    if (sequence.length >= 2 ** CODE_BITS) throw new Error('too many segments for the code');
    const clipFile = path.join(dir, 'renders.y4m');
    await writeY4m(clipFile, sequence.map((s) => s.frame), sequence);
    const user = await launchUser({ extraArgs: ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-video-capture=${clipFile}`] });
    try {
      const { page } = user;
      await page.goto(`${server.url}/protocol/thread-messages.js`); // same origin, no CSP: a blob worker
      return await page.evaluate(async ({ segments, codeBits, codePx }) => {
        const src = `
          const origin = self.location.origin;
          const { humanConfig } = await import(origin + '/fit/landmarks.js');
          const { createFaceTracker } = await import(origin + '/camera/face-tracker.js');
          const lib = await import(origin + '/vendor/human/human.esm.js');
          const cfg = humanConfig({ video: true });
          cfg.wasmPath = origin + '/vendor/tfjs-wasm/';
          cfg.modelBasePath = origin + '/vendor/human-models/';
          const human = new lib.Human(cfg);
          await human.load();
          await human.tf.ready();
          const tracker = createFaceTracker(human);
          self.onmessage = async ({ data: { readable, segments } }) => {
            const reader = readable.getReader();
            const bySeg = Array.from({ length: segments }, () => []);
            let canvas = null; let ctx = null; let started = false; let prev = -1; let done = false; const seen = new Set();
            while (!done) {
              const { value: frame, done: end } = await reader.read();
              if (end) break;
              const w = 320; const h = Math.round(frame.displayHeight * w / frame.displayWidth);
              if (!canvas) { canvas = new OffscreenCanvas(w, h); ctx = canvas.getContext('2d', { willReadFrequently: true }); }
              ctx.drawImage(frame, 0, 0, w, h);
              frame.close();
              const px = ctx.getImageData(0, 0, w, h).data;
              const k = w / 320;
              let code = 0;
              for (let b = 0; b < ${codeBits}; b++) { const x = Math.round((b + 0.5) * ${codePx} * k); const y = Math.round(0.5 * ${codePx} * k); if (px[4 * (y * w + x) + 1] > 128) code |= 1 << b; }
              if (!started) { if (code === 0 && prev !== 0 && prev !== -1) started = true; prev = code; if (!started) continue; }
              if (code === 0 && prev !== 0 && seen.size >= segments) { done = true; break; }
              prev = code;
              if (code >= segments) continue;
              seen.add(code);
              const input = human.tf.tensor(px, [1, h, w, 4], 'int32');
              const { points: m } = await tracker.mesh(input);
              input.dispose();
              bySeg[code].push(m ? m.slice(0, 468).map((p) => [p[0], p[1], p[2]]) : null);
            }
            self.postMessage(bySeg.map((list) => list.slice(-3)));
          };
          self.postMessage('up');`;
        const w = new Worker(URL.createObjectURL(new Blob([src], { type: 'text/javascript' })), { type: 'module' });
        await new Promise((r, j) => { w.onmessage = r; w.onerror = (e) => j(new Error(e.message)); });
        const stream = await navigator.mediaDevices.getUserMedia({ video: { width: { ideal: 640 }, height: { ideal: 480 } } });
        const { readable } = new MediaStreamTrackProcessor({ track: stream.getVideoTracks()[0], maxBufferSize: 1 });
        const bySeg = await new Promise((r, j) => { w.onmessage = (e) => r(e.data); w.onerror = (e) => j(new Error(e.message)); w.postMessage({ readable, segments }, [readable]); });
        for (const t of stream.getTracks()) t.stop();
        return bySeg;
      }, { segments: sequence.length, codeBits: CODE_BITS, codePx: CODE_PX }).then((bySeg) => renders.map((_, i) => ({ neutral: bySeg[2 * i], held: bySeg[2 * i + 1] })));
    } finally {
      await user.close();
    }
  } finally {
    await server.close();
    rmSync(dir, { recursive: true, force: true });
  }
}

/**
 * Reads each render with the estimator calibrated on the neutral frames before it (no smoothing,
 * no dead zone).
 * @returns {Promise<{name: string, aus: object, est: Record<string, number>, found: number}[]>}
 */
export async function readRenders(data, estimatorOptions = {}) {
  const { AuEstimator, CAMERA_AUS } = await import('../../web/camera/au-from-landmarks.js');
  const model = JSON.parse(readFileSync(path.join(ROOT, 'static/models/face-model.json'), 'utf8'));
  const au = JSON.parse(readFileSync(path.join(ROOT, 'static/models/au.json'), 'utf8'));
  const rows = [];
  for (let i = 0; i < data.renders.length; i++) {
    const est = new AuEstimator({ model, au, smoothingS: 0, deadZone: 0, ...estimatorOptions });
    est.calibrate(0);
    const neutral = data.meshes[i].neutral.filter(Boolean);
    const held = data.meshes[i].held.filter(Boolean);
    const mean = Object.fromEntries(CAMERA_AUS.map((a) => [a, 0]));
    const frames = [];
    if (neutral.length) {
      neutral.forEach((p, k) => est.update(p, k * 0.1));
      est.update(neutral.at(-1), 1.01);
      held.forEach((p, k) => { const e = est.update(p, 2 + k * 0.1); frames.push(e.aus); for (const a of CAMERA_AUS) mean[a] += e.aus[a] / held.length; });
    }
    rows.push({ name: data.renders[i].name, aus: data.renders[i].aus, est: mean, frames, found: neutral.length ? held.length : 0 });
  }
  return rows;
}

/**
 * The face mesh's response per feature: for each feature, the least-squares gain g with
 * measured change ~ g x the change the model's geometry predicts (auBasis with no response, on
 * the rendered weights), over every render; a feature and its mirror image share one gain. These
 * are the estimator's MESH_RESPONSE (web/camera/au-from-landmarks.js).
 * @returns {Promise<{feature: string, features: string[], gain: number, r2: number}[]>}
 */
export async function meshResponse(data) {
  const { auBasis, faceFeatures, FEATURE_NAMES, CAMERA_AUS, responseKey } = await import('../../web/camera/au-from-landmarks.js');
  const model = JSON.parse(readFileSync(path.join(ROOT, 'static/models/face-model.json'), 'utf8'));
  const au = JSON.parse(readFileSync(path.join(ROOT, 'static/models/au.json'), 'utf8'));
  const { basis } = auBasis(model, au, CAMERA_AUS, null);
  const meanF = (list) => { const fs = list.filter(Boolean).map((p) => faceFeatures(p).features); return FEATURE_NAMES.map((_, i) => fs.reduce((s, f) => s + f[i], 0) / fs.length); };
  const rows = data.renders.map((r, i) => {
    if (!data.meshes[i].neutral.some(Boolean) || !data.meshes[i].held.some(Boolean)) return null;
    const m0 = meanF(data.meshes[i].neutral);
    const m1 = meanF(data.meshes[i].held);
    return { meas: m1.map((v, k) => v - m0[k]), pred: FEATURE_NAMES.map((_, k) => CAMERA_AUS.reduce((s, a, j) => s + (r.aus[a] ?? 0) * basis[j][k], 0)) };
  }).filter(Boolean);
  const groups = [...new Set(FEATURE_NAMES.map(responseKey))];
  const out = [];
  for (const g of groups) {
    const ks = FEATURE_NAMES.map((f, k) => (responseKey(f) === g ? k : -1)).filter((k) => k >= 0);
    let pm = 0; let pp = 0; let mm = 0;
    for (const r of rows) for (const k of ks) { pm += r.pred[k] * r.meas[k]; pp += r.pred[k] ** 2; mm += r.meas[k] ** 2; }
    const gain = Math.max(0, pm / pp);
    let res = 0;
    for (const r of rows) for (const k of ks) res += (r.meas[k] - gain * r.pred[k]) ** 2;
    out.push({ feature: g, features: ks.map((k) => FEATURE_NAMES[k]), gain, r2: 1 - res / mm });
  }
  return out;
}

/** Mean |estimate - rendered weight| over all renders and AUs, and the mean estimate where an AU is shown / not shown. */
export function summarise(rows) {
  let err = 0; let n = 0; let shown = 0; let nShown = 0; let notShown = 0; let nNot = 0;
  for (const r of rows) {
    if (!r.found) continue;
    for (const [a, v] of Object.entries(r.est)) {
      const t = r.aus[a] ?? 0;
      err += Math.abs(v - t); n++;
      if (t > 0) { shown += v; nShown++; } else { notShown += v; nNot++; }
    }
  }
  return { meanAbsError: err / n, meanShown: shown / nShown, meanNotShown: notShown / nNot };
}

/**
 * Per-AU agreement on the e2e clip's expressions (neutral, smile 1, brows 1, jaw 1), as
 * e2e/camera-expression.test.js counts it: the share of frames where "estimate above 0.5" equals
 * "the render shows it at 1".
 */
export function clipAgreement(rows) {
  const list = rows.filter((r) => ['neutral', 'smile 1', 'brows 1', 'jaw 1'].includes(r.name)).flatMap((r) => r.frames.map((aus) => ({ aus, shown: r.aus })));
  return Object.fromEntries(Object.keys(rows[0].est).map((a) => [a, +(list.filter((f) => (f.aus[a] > 0.5) === ((f.shown[a] ?? 0) >= 0.5)).length / list.length).toFixed(2)]));
}

export function printRows(rows) {
  const aus = Object.keys(rows[0].est);
  console.log(`${'render'.padEnd(12)} ${aus.map((a) => a.padStart(5)).join(' ')}`);
  for (const r of rows) console.log(`${r.name.padEnd(12)} ${aus.map((a) => (r.est[a].toFixed(2) + ((r.aus[a] ?? 0) > 0 ? '*' : ' ')).padStart(5)).join(' ')}${r.found < 3 ? ` (face in ${r.found}/3)` : ''}`);
  const s = summarise(rows);
  console.log(`mean |estimate - weight| ${s.meanAbsError.toFixed(3)}; mean estimate where shown ${s.meanShown.toFixed(2)}, where not ${s.meanNotShown.toFixed(3)}`);
  console.log(`per-AU agreement on the clip's four expressions (frames, estimate > 0.5 vs shown): ${JSON.stringify(clipAgreement(rows))}`);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  let data;
  if (process.argv.includes('--read') && existsSync(OUT)) {
    data = JSON.parse(readFileSync(OUT, 'utf8'));
  } else {
    const renders = auRenders();
    data = { face: PHOTO_FACE ? 'photo' : 'standard', renders, meshes: await meshRenders(renders) };
    mkdirSync(path.dirname(OUT), { recursive: true });
    writeFileSync(OUT, JSON.stringify(data));
  }
  console.log(`${data.face ?? 'standard'} face, ${data.renders.length} renders`);
  if (process.argv.includes('--gains')) {
    for (const g of await meshResponse(data)) console.log(`${g.feature.padEnd(12)} gain ${g.gain.toFixed(2)} (r2 ${g.r2.toFixed(2)}; ${g.features.join(', ')})`);
  }
  printRows(await readRenders(data));
  if (process.argv.includes('--ideal')) { console.log('with the model\'s own geometry (no mesh response, no ridge):'); printRows(await readRenders(data, { meshResponse: null, ridge: 0 })); }
}
