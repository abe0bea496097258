/**
 * Looking at a peer's VRM avatar on the room page's screen (issue 21's round trip): a hook on the
 * page's renderer that logs, every frame drawn, the expression weights the VRM shows and the mouth
 * the built-in face would show, and on request holds a frame on the screen for a screenshot.
 *
 * When a frame drawn meets the condition asked for (`capture`: weights at least / at most), the hook
 * copies the canvas as drawn, draws the same frame again with some expressions at 0 (the same
 * pose, light and tint: the difference is the expression alone), copies that, draws the frame as
 * it was and stops drawing, so that a screenshot shows it; `capture` takes the screenshot and then
 * lets the page draw again (releaseVrm). The mouth region (the lips' outer edge projected, closed
 * and with the jaw at /a/'s opening) and the face's skin vertices that face the camera (projected,
 * with their texture coordinates) come with each capture, for pixel checks.
 * @module e2e/helpers/vrm-probe
 */
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { screenshot, ARTIFACTS } from './browser.js';

/**
 * Installs the hook for the peer named `name` (whose VRM avatar is shown).
 * @param {import('playwright-core').Page} page
 * @param {string} name
 */
export async function installVrmProbe(page, name) {
  await page.evaluate((peerName) => {
    const api = window.cyberspace;
    const r = api.debug.renderer();
    const THREE = r.THREE;
    const id = api.state().peers.find((p) => p.name === peerName).id;
    const VOWELS = { aa: 'a', ih: 'i', ou: 'u', ee: 'e', oh: 'o' };
    const at = r.canvas.getBoundingClientRect();
    if (at.left !== 0 || at.top !== 0) throw new Error(`the probe expects the room's canvas at the page's corner, not at ${at.left}, ${at.top}`);
    const probe = { want: null, frozen: null, log: [] };
    window.vrmProbe = probe;
    const vrmBody = () => r.avatars.get(id)?.vrmBody;
    const copy = () => {
      const c = document.createElement('canvas');
      c.width = r.canvas.width; c.height = r.canvas.height;
      c.getContext('2d').drawImage(r.canvas, 0, 0);
      return c;
    };
    const meetsWant = (w, want) => Object.entries(want.min ?? {}).every(([k, v]) => (w[k] ?? 0) >= v)
      && Object.entries(want.max ?? {}).every(([k, v]) => (w[k] ?? 0) <= v);
    // CSS px of a mesh's vertices (the current morph weights, or those given), and the world points
    const cssScale = () => r.canvas.clientWidth / r.canvas.width;
    const project = (mesh, { weights, indices } = {}) => {
      const g = mesh.geometry;
      const base = g.attributes.position;
      const morphs = g.morphAttributes.position ?? [];
      const dict = mesh.morphTargetDictionary ?? {};
      const nameOf = Object.fromEntries(Object.entries(dict).map(([k, t]) => [t, k]));
      const influence = weights ? morphs.map((_, t) => weights[nameOf[t]] ?? 0) : mesh.morphTargetInfluences ?? [];
      const rect = r.canvas.getBoundingClientRect();
      const out = [];
      const v = new THREE.Vector3();
      for (const i of indices ?? Array.from({ length: base.count }, (_, k) => k)) {
        v.fromBufferAttribute(base, i);
        for (let t = 0; t < morphs.length; t++) if (influence[t]) v.addScaledVector(new THREE.Vector3().fromBufferAttribute(morphs[t], i), influence[t]);
        mesh.localToWorld(v);
        const world = v.clone();
        v.project(r.camera);
        out.push({ i, x: rect.left + (v.x + 1) / 2 * rect.width, y: rect.top + (1 - v.y) / 2 * rect.height, world });
      }
      return out;
    };
    const facePrimitives = () => {
      const byMaterial = {};
      vrmBody().vrm.scene.traverse((o) => { if (o.isMesh && o.morphTargetDictionary && o.material?.name) byMaterial[o.material.name] = o; });
      return byMaterial;
    };
    const box = (points, padPx) => {
      const xs = points.map((p) => p.x);
      const ys = points.map((p) => p.y);
      return { x0: Math.min(...xs) - padPx, y0: Math.min(...ys) - padPx, x1: Math.max(...xs) + padPx, y1: Math.max(...ys) + padPx };
    };
    // the lips' outer edge (MediaPipe canonical face mesh vertices, the face model's first 468)
    const LIPS = [61, 185, 40, 39, 37, 0, 267, 269, 270, 409, 291, 375, 321, 405, 314, 17, 84, 181, 91, 146];
    /** Where the mouth is on the screen now: the lips' outer edge, closed and open as for /a/. */
    const mouthRegion = () => {
      const p = facePrimitives();
      return box([...project(p.face, { indices: LIPS }), ...project(p.face, { indices: LIPS, weights: { aa: 1 } })], 2);
    };
    /** The skin's vertices that face the camera, with their texture coordinates, and the eyes' boxes. */
    const skin = () => {
      const p = facePrimitives();
      const g = p.face.geometry;
      const used = [...new Set(g.index.array)];
      const pts = project(p.face, { indices: used });
      const normal = new THREE.Vector3();
      const nm = new THREE.Matrix3().getNormalMatrix(p.face.matrixWorld);
      const facing = pts.filter((q) => {
        normal.fromBufferAttribute(g.attributes.normal, q.i).applyMatrix3(nm).normalize();
        return normal.dot(r.camera.position.clone().sub(q.world).normalize()) > 0.6;
      });
      const eyes = [];
      vrmBody().vrm.scene.traverse((o) => { if (o.isMesh && /eyeball/.test(o.name)) eyes.push(box(project(o), 3)); });
      return { eyes, points: facing.map((q) => ({ x: q.x, y: q.y, u: g.attributes.uv.getX(q.i), v: g.attributes.uv.getY(q.i) })) };
    };
    const orig = r.render.bind(r);
    r.render = (list) => {
      if (probe.frozen) return; // hold the captured frame on the screen
      orig(list);
      const vb = vrmBody();
      if (!vb) return;
      const w = { ...vb.weights() };
      const shown = r.shownFace(id);
      probe.log.push({ t: performance.now(), w, jaw: shown?.mouth?.[12] ?? null, mouth: shown ? Array.from(shown.mouth) : null });
      if (probe.log.length > 2000) probe.log.shift();
      const want = probe.want;
      if (!want || !meetsWant(w, want)) return;
      // the frame as drawn, then the same frame with the expressions under test at 0, then as drawn
      const drawn = copy();
      const manager = vb.vrm.expressionManager;
      for (const n of want.zero ?? []) manager.setValue(n, 0);
      manager.update();
      r.renderer.render(r.scene, r.camera);
      const without = copy();
      for (const n of want.zero ?? []) manager.setValue(n, w[n] ?? 0);
      manager.update();
      r.renderer.render(r.scene, r.camera);
      r.renderSelfView(list.find((a) => a.id === r.selfId)?.state ?? null);
      probe.frozen = { weights: w, jaw: shown?.mouth?.[12] ?? null, drawn, without, mouth: mouthRegion(), skin: skin(), scale: cssScale() };
    };

    /** Pixels of a region (CSS px) of a canvas or image data. */
    probe.pixels = (src, region) => {
      const { x0, y0, x1, y1 } = region;
      const k = src.cssToPx ?? 1;
      const sx = Math.max(0, Math.floor(x0 * k));
      const sy = Math.max(0, Math.floor(y0 * k));
      const w = Math.max(1, Math.ceil((x1 - x0) * k));
      const h = Math.max(1, Math.ceil((y1 - y0) * k));
      const g = src.canvas.getContext('2d', { willReadFrequently: true });
      return { w, h, d: g.getImageData(sx, sy, w, h).data };
    };
    /**
     * Two crops of the same size compared: pixels of luminance under `darkBelow` in each, the mean
     * absolute difference (0..255), and the pixels over 40 apart.
     */
    probe.compare = (a, b, darkBelow = 70) => {
      const dark = [0, 0];
      let diff = 0;
      let changed = 0;
      const lum = (d, i) => 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      for (let i = 0; i < a.d.length; i += 4) {
        if (lum(a.d, i) < darkBelow) dark[0]++;
        if (lum(b.d, i) < darkBelow) dark[1]++;
        const d = Math.max(Math.abs(a.d[i] - b.d[i]), Math.abs(a.d[i + 1] - b.d[i + 1]), Math.abs(a.d[i + 2] - b.d[i + 2]));
        diff += (Math.abs(a.d[i] - b.d[i]) + Math.abs(a.d[i + 1] - b.d[i + 1]) + Math.abs(a.d[i + 2] - b.d[i + 2])) / 3;
        if (d > 40) changed++;
      }
      return { dark, meanDiff: diff / (a.d.length / 4), changed, pixels: a.d.length / 4 };
    };
    /**
     * The line between the lips: in each column of a mouth crop, the row of the darkest pixel in
     * its upper three quarters (the region reaches down to where /a/ drops the chin); `bend` is how
     * far the middle half's line lies below the mean of the two outer stretches' (8-25 % and
     * 75-92 % of the width; medians of each), in px: + = the corners higher, a smile. A tilt of the
     * whole face (the balloon's sway) moves the two sides oppositely and leaves `bend` alone.
     */
    probe.lipLine = (a) => {
      const rows = [];
      const depth = Math.floor(a.h * 0.75);
      for (let x = 0; x < a.w; x++) {
        let best = 0;
        let bestLum = Infinity;
        for (let y = 0; y < depth; y++) {
          const i = (y * a.w + x) * 4;
          const l = 0.299 * a.d[i] + 0.587 * a.d[i + 1] + 0.114 * a.d[i + 2];
          if (l < bestLum) { bestLum = l; best = y; }
        }
        rows.push(best);
      }
      const median = (xs) => { const v = [...xs].sort((p, q) => p - q); return v[Math.floor(v.length / 2)]; };
      const at = (f) => Math.round(f * a.w);
      const left = median(rows.slice(at(0.08), at(0.25)));
      const right = median(rows.slice(at(0.75), at(0.92)));
      const middle = median(rows.slice(at(0.25), at(0.75)));
      return { bend: middle - (left + right) / 2, left, middle, right };
    };
    /** Crops side by side, 4x, as a PNG data URL (for the artifacts). */
    probe.strip = (crops) => {
      const c = document.createElement('canvas');
      const k = 4;
      c.width = crops.reduce((s, x) => s + x.w * k + 4, 0);
      c.height = Math.max(...crops.map((x) => x.h)) * k;
      const g = c.getContext('2d');
      g.imageSmoothingEnabled = false;
      let at = 0;
      for (const x of crops) {
        const t = document.createElement('canvas');
        t.width = x.w; t.height = x.h;
        t.getContext('2d').putImageData(new ImageData(new Uint8ClampedArray(x.d), x.w, x.h), 0, 0);
        g.drawImage(t, at, 0, x.w * k, x.h * k);
        at += x.w * k + 4;
      }
      return c.toDataURL('image/png');
    };
  }, name);
}

/**
 * Waits for a frame whose VRM weights meet `want`, holds it, takes a screenshot
 * (e2e/artifacts/<shot>.png; the mouth region 4x in <shot>-mouth.png: drawn with `want.zero` at 0,
 * drawn, the screenshot) and compares, in the mouth region and in `region` if given: the
 * screenshot, the frame as drawn, and the same frame drawn with `want.zero` at 0.
 * @param {import('playwright-core').Page} page
 * @param {{min?: Record<string, number>, max?: Record<string, number>, zero?: string[]}} want
 * @param {{shot: string, timeoutMs?: number, texture?: Buffer}} o texture: the face texture (JPEG)
 *   to compare the screenshot's skin with
 * @returns {Promise<object>} weights, jaw, mouth region, `mouth`: {drawn vs without, screenshot vs
 *   drawn}, `texture` (when given): see skinAgainstTexture
 */
export async function captureVrm(page, want, { shot, timeoutMs = 45000, texture } = {}) {
  await page.evaluate((w) => { window.vrmProbe.want = w; }, want);
  try {
    await page.waitForFunction(() => window.vrmProbe.frozen, null, { timeout: timeoutMs, polling: 50 });
  } catch (e) {
    const last = await page.evaluate(() => window.vrmProbe.log.slice(-5).map((l) => l.w));
    throw new Error(`no frame met ${JSON.stringify(want)} within ${timeoutMs} ms; the last weights: ${JSON.stringify(last)}`, { cause: e });
  }
  const file = await screenshot(page, shot);
  const png = readFileSync(file).toString('base64');
  return page.evaluate(async ({ png, jpeg }) => {
    const probe = window.vrmProbe;
    const f = probe.frozen;
    const decodeImage = async (b64, type) => {
      const bmp = await createImageBitmap(new Blob([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], { type }));
      const c = document.createElement('canvas');
      c.width = bmp.width; c.height = bmp.height;
      c.getContext('2d').drawImage(bmp, 0, 0);
      return c;
    };
    const shotCanvas = await decodeImage(png, 'image/png');
    const px = 1 / f.scale; // canvas px per CSS px
    const drawn = { canvas: f.drawn, cssToPx: px };
    const without = { canvas: f.without, cssToPx: px };
    const screen = { canvas: shotCanvas, cssToPx: 1 };
    const m = f.mouth;
    const crops = { without: probe.pixels(without, m), drawn: probe.pixels(drawn, m), screen: probe.pixels(screen, m) };
    const out = {
      weights: f.weights, jaw: f.jaw, mouthRegion: m,
      mouth: {
        lipBend: { without: probe.lipLine(crops.without).bend, drawn: probe.lipLine(crops.drawn).bend, screen: probe.lipLine(crops.screen).bend },
        drawnVsWithout: probe.compare(crops.drawn, crops.without),
        screenVsDrawn: probe.compare(crops.screen, crops.drawn),
      },
      strip: probe.strip([crops.without, crops.drawn, crops.screen]),
    };
    if (jpeg) {
      // the skin on the screenshot against the texture at each vertex's texture coordinates
      const tex = await decodeImage(jpeg, 'image/jpeg');
      const tg = tex.getContext('2d', { willReadFrequently: true });
      const td = tg.getImageData(0, 0, tex.width, tex.height).data;
      const sg = shotCanvas.getContext('2d', { willReadFrequently: true });
      const inBox = (p, b) => p.x >= b.x0 && p.x <= b.x1 && p.y >= b.y0 && p.y <= b.y1;
      const texAt = (u, v) => {
        // glTF texture coordinates: v runs down the image (the file stores it upright, flipY false)
        const x = Math.min(tex.width - 1, Math.max(0, Math.round(u * tex.width - 0.5)));
        const y = Math.min(tex.height - 1, Math.max(0, Math.round(v * tex.height - 0.5)));
        const sum = [0, 0, 0];
        let n = 0;
        for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) {
          const xx = Math.min(tex.width - 1, Math.max(0, x + dx));
          const yy = Math.min(tex.height - 1, Math.max(0, y + dy));
          for (let k = 0; k < 3; k++) sum[k] += td[(yy * tex.width + xx) * 4 + k];
          n++;
        }
        return sum.map((s) => s / n);
      };
      const pts = f.skin.points.filter((p) => !f.skin.eyes.some((b) => inBox(p, b)) && !inBox(p, m));
      const screenRgb = pts.map((p) => {
        const d = sg.getImageData(Math.round(p.x) - 1, Math.round(p.y) - 1, 3, 3).data;
        const s = [0, 0, 0];
        for (let i = 0; i < d.length; i += 4) for (let k = 0; k < 3; k++) s[k] += d[i + k] / 9;
        return s;
      });
      const corr = (a, b) => {
        const n = a.length;
        const ma = a.reduce((s, x) => s + x, 0) / n;
        const mb = b.reduce((s, x) => s + x, 0) / n;
        let sab = 0; let saa = 0; let sbb = 0;
        for (let i = 0; i < n; i++) { sab += (a[i] - ma) * (b[i] - mb); saa += (a[i] - ma) ** 2; sbb += (b[i] - mb) ** 2; }
        return sab / Math.sqrt(saa * sbb);
      };
      const against = (texRgb) => {
        const perChannel = [0, 1, 2].map((k) => corr(screenRgb.map((s) => s[k]), texRgb.map((t) => t[k])));
        const mean = (arr, k) => arr.reduce((s, x) => s + x[k], 0) / arr.length;
        return { correlation: perChannel.reduce((s, x) => s + x, 0) / 3, perChannel, screenMean: [0, 1, 2].map((k) => mean(screenRgb, k)), textureMean: [0, 1, 2].map((k) => mean(texRgb, k)) };
      };
      out.texture = {
        points: pts.length,
        upright: against(pts.map((p) => texAt(p.u, p.v))),
        upsideDown: against(pts.map((p) => texAt(p.u, 1 - p.v))),
        mirrored: against(pts.map((p) => texAt(1 - p.u, p.v))),
        textureSize: [tex.width, tex.height],
      };
    }
    return out;
  }, { png, jpeg: texture ? Buffer.from(texture).toString('base64') : null }).then((out) => {
    // the mouth region 4x: drawn with the expressions at 0 | drawn | the screenshot
    writeFileSync(path.join(ARTIFACTS, `${shot}-mouth.png`), Buffer.from(out.strip.split(',')[1], 'base64'));
    delete out.strip;
    return out;
  });
}

/** Lets the page draw again after a capture. */
export async function releaseVrm(page) {
  await page.evaluate(() => { window.vrmProbe.want = null; window.vrmProbe.frozen = null; });
}

/**
 * The frames logged since the probe was installed: the VRM's weights and the mouth the built-in
 * face would show.
 * @param {import('playwright-core').Page} page
 */
export function vrmFrameLog(page) {
  return page.evaluate(() => window.vrmProbe.log);
}
