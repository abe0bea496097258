// VRM and glTF export end to end (issue 21): the astronaut photo fitted in the fitting tool,
// "Download as VRM" clicked, the download captured; the file checked by the Khronos validator
// (npm gltf-validator: no errors), read as glTF JSON (VRMC_vrm, every expression, the embedded
// textures and thumbnail), and loaded back with @pixiv/three-vrm in the VRM viewer page
// (/fit/vrm.html): every expression by name, morph targets with the face mesh's vertex count, the
// texture; driven as the room drives a face; the profile page's download. Then "Download as glTF"
// on a plain head, and a download refused with its error. (Import: e2e/vrm-import.test.js.)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import { launchUser, screenshot, waitForState, framesDrawn, ARTIFACTS } from './helpers/browser.js';
import { startServerWithProfileStore } from './helpers/server.js';
import { openFitTool } from './helpers/fit-flow.js';
import { parseGlb, imageBytes } from '../protocol/glb.js';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const PHOTO = path.resolve(HERE, 'fixtures/astronaut.png');
const model = JSON.parse(readFileSync(path.resolve(HERE, '../static/models/face-model.json'), 'utf8'));
// every part but the eyeballs is in the face mesh; each eyeball is a mesh of its own
const FACE_VERTICES = model.parts.filter((p) => p.material !== 'eye').reduce((n, p) => n + p.vertexCount, 0);
const EYE_VERTICES = model.parts.find((p) => p.name === 'eyeball_l').vertexCount;
const PRESETS = ['aa', 'ih', 'ou', 'ee', 'oh', 'blink', 'blinkLeft', 'blinkRight', 'happy', 'angry', 'sad', 'relaxed', 'surprised', 'neutral'];
const CUSTOM = ['disgust', 'fear', 'wink'];
let server;

before(async () => {
  server = await startServerWithProfileStore('vrm-e2e-');
  mkdirSync(ARTIFACTS, { recursive: true });
});
after(() => server?.close());

/** The Khronos validator's report on a file; its errors listed in the message when there are any. */
async function validate(bytes, name) {
  const report = await validator.validateBytes(new Uint8Array(bytes), { uri: name, maxIssues: 200 });
  const errors = report.issues.messages.filter((m) => m.severity === 0);
  assert.equal(report.issues.numErrors, 0, `${name}: ${JSON.stringify(errors, null, 1)}`);
  return report;
}

/** JPEG width and height from its SOF marker. */
function jpegSize(b) {
  assert.deepEqual([b[0], b[1]], [0xff, 0xd8], 'a JPEG');
  for (let i = 2; i < b.length;) {
    const marker = b[i + 1];
    const len = (b[i + 2] << 8) | b[i + 3];
    if (marker >= 0xc0 && marker <= 0xc3) return { height: (b[i + 5] << 8) | b[i + 6], width: (b[i + 7] << 8) | b[i + 8] };
    i += 2 + len;
  }
  throw new Error('no SOF marker');
}

/** Clicks a download button and returns the downloaded file's bytes and name. */
async function download(page, button, file) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 120000 }), page.getByRole('button', { name: button }).click()]);
  const to = path.join(ARTIFACTS, file);
  await dl.saveAs(to);
  return { bytes: readFileSync(to), name: dl.suggestedFilename(), file: to };
}

test('fit the astronaut, download as VRM: valid glTF, every expression, loads back in three-vrm', { timeout: 240000 }, async () => {
  const user = await launchUser({ viewport: { width: 1280, height: 800 } });
  const { page } = user;
  try {
    await openFitTool(page, server.url);
    // a custom emotion of the AU editor's set goes in as a custom expression
    await page.evaluate(() => localStorage.setItem('cyberspace.emotions.v1', JSON.stringify({ version: 1, emotions: { wink: { key: 'F8', aus: { AU12: 0.6, AU6: 0.4 }, balloon: {} } } })));
    await page.setInputFiles('#file', PHOTO);
    await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.faceFound && s.previewReady && !s.busy; }, { timeoutMs: 90000, what: 'the photo fitted and previewed' });
    await page.getByLabel('Profile name').fill('Eileen');
    assert.equal(await page.getByLabel('Licence').inputValue(), 'personal', 'personal use only by default');

    const t0 = Date.now();
    const vrmFile = await download(page, 'Download as VRM', 'vrm-export.vrm');
    const state = await page.evaluate(() => window.cyberspace.vrmExport.state());
    assert.equal(state.error, null, JSON.stringify(state.error));
    assert.equal(vrmFile.name, 'Eileen.vrm');
    console.log(`# VRM: ${vrmFile.bytes.length} bytes, made in ${state.last.ms} ms (click to download ${Date.now() - t0} ms)`);
    await screenshot(page, 'vrm-01-exported');
    assert.match(await page.locator('#vrm-status').textContent(), /Downloaded Eileen\.vrm \(\d+ KB, 17 expressions\)/);
    // saved too, for the profile page below
    await page.getByRole('button', { name: 'Save profile' }).click();
    const saved = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return (s.saved || s.error) && s; }, { timeoutMs: 30000 });
    assert.equal(saved.error, null, JSON.stringify(saved.error));

    // 1. the Khronos validator: no errors
    const report = await validate(vrmFile.bytes, 'Eileen.vrm');
    console.log(`# validator: ${report.issues.numErrors} errors, ${report.issues.numWarnings} warnings, ${report.issues.numInfos} infos, ${report.issues.numHints} hints`);

    // 2. the file's own JSON
    const { json, bin } = parseGlb(vrmFile.bytes);
    const ext = json.extensions.VRMC_vrm;
    assert.equal(ext.specVersion, '1.0');
    assert.ok(json.extensionsUsed.includes('VRMC_vrm'));
    assert.deepEqual(Object.keys(ext.expressions.preset).sort(), [...PRESETS].sort());
    assert.deepEqual(Object.keys(ext.expressions.custom).sort(), [...CUSTOM].sort());
    assert.equal(ext.meta.name, 'Eileen');
    assert.equal(ext.meta.licenseUrl, 'https://vrm.dev/licenses/1.0/');
    assert.equal(ext.meta.avatarPermission, 'onlyAuthor');
    assert.equal(ext.meta.commercialUsage, 'personalNonProfit');
    assert.equal(ext.meta.allowRedistribution, false);
    const thumb = imageBytes(json, bin, ext.meta.thumbnailImage);
    assert.equal(thumb.mimeType, 'image/jpeg');
    assert.deepEqual(jpegSize(thumb.bytes), { width: 512, height: 512 });
    const faceNode = json.nodes[ext.expressions.preset.aa.morphTargetBinds[0].node];
    assert.equal(faceNode.name, 'face');
    const faceMesh = json.meshes[faceNode.mesh];
    for (const prim of faceMesh.primitives) {
      assert.equal(json.accessors[prim.attributes.POSITION].count, FACE_VERTICES);
      assert.equal(prim.targets.length, PRESETS.length - 1 + CUSTOM.length, 'one morph target per expression but neutral');
      for (const t of prim.targets) assert.equal(json.accessors[t.POSITION].count, FACE_VERTICES);
    }
    // the photo texture is embedded (a buffer view, no uri), as JPEG
    const faceMaterial = json.materials[faceMesh.primitives[0].material];
    const tex = json.textures[faceMaterial.pbrMetallicRoughness.baseColorTexture.index];
    const photo = imageBytes(json, bin, tex.source);
    assert.equal(photo.mimeType, 'image/jpeg');
    const photoSize = jpegSize(photo.bytes);
    assert.ok(photoSize.width >= 128 && photoSize.width <= 1024, `face texture ${JSON.stringify(photoSize)}`);
    assert.ok(json.images.every((img) => img.bufferView !== undefined && img.uri === undefined), 'every image embedded');
    // ... and it is the saved profile's photo texture, upright (glTF's v runs down the image): the
    // upper 40 % (forehead, eyes; the mouth below is painted closed in both the room and the file)
    // matches the stored texture pixel for pixel up to JPEG re-encoding
    const textureDiff = await page.evaluate(async ({ exported, url }) => {
      const decode = async (blob) => {
        const bmp = await createImageBitmap(blob);
        const c = new OffscreenCanvas(bmp.width, bmp.height);
        const g = c.getContext('2d');
        g.drawImage(bmp, 0, 0);
        return { w: bmp.width, h: bmp.height, d: g.getImageData(0, 0, bmp.width, bmp.height).data };
      };
      const a = await decode(new Blob([Uint8Array.from(atob(exported), (ch) => ch.charCodeAt(0))], { type: 'image/jpeg' }));
      const b = await decode(await (await fetch(url)).blob());
      if (a.w !== b.w || a.h !== b.h) return { size: [a.w, a.h, b.w, b.h] };
      let sum = 0;
      let flippedSum = 0;
      let n = 0;
      const rows = Math.floor(a.h * 0.4);
      for (let y = 0; y < rows; y++) {
        for (let x = 0; x < a.w; x++) {
          for (let k = 0; k < 3; k++) {
            sum += Math.abs(a.d[(y * a.w + x) * 4 + k] - b.d[(y * a.w + x) * 4 + k]);
            flippedSum += Math.abs(a.d[((a.h - 1 - y) * a.w + x) * 4 + k] - b.d[(y * a.w + x) * 4 + k]);
            n++;
          }
        }
      }
      return { mean: sum / n, flipped: flippedSum / n };
    }, { exported: Buffer.from(photo.bytes).toString('base64'), url: `${server.url}/api/profiles/${saved.profileId}/texture` });
    console.log(`# face texture vs the stored one, upper 40 %: mean difference ${textureDiff.mean?.toFixed(2)} of 255 (upside down: ${textureDiff.flipped?.toFixed(2)})`);
    assert.ok(textureDiff.mean < 4, `exported face texture differs from the stored one by ${JSON.stringify(textureDiff)}`);
    assert.ok(textureDiff.flipped > 4 * textureDiff.mean, 'the check tells an upside-down texture apart');

    // 3. loaded back with @pixiv/three-vrm in the VRM viewer
    await page.goto(`${server.url}/fit/vrm.html`);
    await waitForState(page, () => document.body.dataset.ready === 'true');
    await page.setInputFiles('#vrm-file', vrmFile.file);
    const viewed = await waitForState(page, () => { const s = window.cyberspace.vrmView.state(); return (s.loaded || s.error) && s; }, { timeoutMs: 60000 });
    assert.equal(viewed.error, null, JSON.stringify(viewed.error));
    const s = viewed.summary;
    assert.equal(s.vrm, true);
    assert.equal(s.specVersion, '1.0');
    assert.deepEqual(s.expressions.map((e) => e.name).sort(), [...PRESETS, ...CUSTOM].sort(), 'every expression by name');
    for (const e of s.expressions) {
      if (e.name === 'neutral') { assert.equal(e.binds, 0); continue; }
      assert.equal(e.binds, 1, `${e.name} binds its morph target`);
      assert.ok(e.largestMoveM > 0.001, `${e.name} moves the face (${e.largestMoveM} m)`);
    }
    const move = Object.fromEntries(s.expressions.map((e) => [e.name, e.largestMoveM]));
    assert.ok(move.aa > move.ih, `/a/ opens wider than /i/ (${move.aa} vs ${move.ih})`);
    const faceMeshes = s.meshes.filter((m) => m.morphTargets > 0);
    assert.ok(faceMeshes.length >= 1);
    for (const m of faceMeshes) {
      assert.equal(m.vertices, FACE_VERTICES);
      assert.equal(m.morphTargets, PRESETS.length - 1 + CUSTOM.length);
      assert.deepEqual(m.morphTargetVertexCounts, [FACE_VERTICES], 'every morph target has the face mesh\'s vertex count');
    }
    assert.deepEqual(s.meshes.filter((m) => /eyeball/.test(m.name)).map((m) => m.vertices), [EYE_VERTICES, EYE_VERTICES]);
    const textured = s.meshes.flatMap((m) => m.textures);
    assert.deepEqual(textured[0], photoSize, 'the photo texture loads at its size');
    assert.equal(s.imagesEmbedded, true);
    for (const bone of ['hips', 'spine', 'head', 'leftEye', 'rightEye', 'leftHand', 'rightFoot']) assert.ok(s.humanBones.includes(bone), `humanoid bone ${bone}`);
    assert.equal(s.lookAt.type, 'bone');
    assert.equal(s.meta.name, 'Eileen');
    assert.deepEqual(s.meta.thumbnail, { width: 512, height: 512 });
    await screenshot(page, 'vrm-02-viewer');

    // the loaded avatar's expressions on screen: /a/ opens the mouth (dark cavity pixels appear),
    // happy and blink change the face; the same expression drawn twice is the same picture
    const shot = async (name) => {
      await page.evaluate((n) => window.cyberspace.vrmView.play(n, 1e6), name);
      await framesDrawn(page, 3);
      await screenshot(page, `vrm-03-${name ?? 'rest'}`);
      return page.evaluate((n) => {
        const c = document.querySelector('#vrm-stage canvas');
        const g = document.createElement('canvas');
        g.width = c.width; g.height = c.height;
        const x = g.getContext('2d', { willReadFrequently: true });
        x.drawImage(c, 0, 0);
        const d = x.getImageData(0, 0, c.width, c.height).data;
        window.vrmShots ??= {};
        window.vrmShots[n] = d;
        const rest = window.vrmShots.rest;
        let differing = 0;
        let sumY = 0;
        if (rest) {
          for (let i = 0; i < d.length; i += 4) {
            if (Math.abs(d[i] - rest[i]) > 40 || Math.abs(d[i + 1] - rest[i + 1]) > 40 || Math.abs(d[i + 2] - rest[i + 2]) > 40) {
              differing++;
              sumY += Math.floor(i / 4 / c.width);
            }
          }
        }
        return { differing, meanY: differing ? sumY / differing : null, pixels: d.length / 4 };
      }, name ?? 'rest');
    };
    await shot(null);
    const restAgain = await shot(null);
    const aa = await shot('aa');
    const happy = await shot('happy');
    const blink = await shot('blink');
    await page.evaluate(() => window.cyberspace.vrmView.play(null));
    const at = (r) => `${r.differing} px, mean row ${Math.round(r.meanY)}`;
    console.log(`# on screen (pixels off by > 40 against the rest face): rest again ${restAgain.differing}, aa ${at(aa)}, happy ${at(happy)}, blink ${at(blink)}`);
    assert.ok(restAgain.differing < 20, `the rest face drawn twice differs in ${restAgain.differing} pixels`);
    assert.ok(aa.differing > 1000 && happy.differing > 300 && blink.differing > 100, `aa ${aa.differing}, happy ${happy.differing}, blink ${blink.differing} pixels changed`);
    // the face is about 220 px high here: /a/ changes the mouth, well below the eyes that blink closes
    assert.ok(aa.meanY - blink.meanY > 40, `/a/ changes pixels at row ${aa.meanY}, blink at row ${blink.meanY}`);

    // driven as the room drives a face (web/render/vrm/vrm-face-driver.js): happiness's AU
    // envelope gives happy; fear (by its AUs) mostly surprised, with /a/ held aa
    await page.evaluate(() => window.cyberspace.vrmView.drive({ emotion: 'happiness' }));
    const happyDriven = await waitForState(page, () => { const d = window.cyberspace.vrmView.state().driven; return d && d.happy > 0.95 && d; }, { what: 'happiness drives happy' });
    assert.ok(happyDriven.angry < 0.02 && happyDriven.sad < 0.02, JSON.stringify(happyDriven));
    await page.evaluate(() => window.cyberspace.vrmView.drive({ emotion: 'fear', vowel: 'a' }));
    const fearDriven = await waitForState(page, () => { const d = window.cyberspace.vrmView.state().driven; return d && d.aa > 0.95 && d.surprised > 0.5 && d.happy < 0.1 && d; }, { what: 'fear and /a/ drive surprised and aa' });
    console.log(`# driven: happiness -> ${JSON.stringify(happyDriven)}; fear + /a/ -> ${JSON.stringify(fearDriven)}`);
    await screenshot(page, 'vrm-04-driven-fear-a');

    // 4. the profile page downloads the saved profile the same way
    await page.goto(`${server.url}/fit/profiles.html`);
    await waitForState(page, () => document.body.dataset.ready === 'true' && window.cyberspace?.vrmExport);
    assert.equal(await page.getByRole('radio', { name: /Eileen \(photo\)/ }).isChecked(), true);
    const fromProfile = await download(page, 'Download as VRM', 'vrm-export-profile.vrm');
    assert.equal(fromProfile.name, 'Eileen.vrm');
    await validate(fromProfile.bytes, 'Eileen.vrm (profile page)');
    const again = parseGlb(fromProfile.bytes).json;
    assert.deepEqual(Object.keys(again.extensions.VRMC_vrm.expressions.custom).sort(), [...CUSTOM].sort(), 'the profile\'s saved emotion set');
    const againFace = again.meshes[again.nodes.find((n) => n.name === 'face').mesh];
    assert.equal(again.accessors[againFace.primitives[0].attributes.POSITION].count, FACE_VERTICES);

    assert.deepEqual(user.consoleErrors, []);
  } finally {
    await user.close();
  }
});

test('a plain head as glTF; without a photo the VRM download says what to do', { timeout: 240000 }, async () => {
  const user = await launchUser({ viewport: { width: 1280, height: 800 } });
  const { page } = user;
  try {
    await openFitTool(page, server.url);
    // no photo yet, the photo face chosen: refused with its code, nothing downloaded
    let downloads = 0;
    page.on('download', () => { downloads++; });
    await page.getByRole('button', { name: 'Download as VRM' }).click();
    const refused = await waitForState(page, () => { const s = window.cyberspace.vrmExport.state(); return !s.busy && s.error && s; });
    assert.equal(refused.error.code, 'ERR_FACE_MISSING');
    assert.match(await page.locator('#vrm-error').textContent(), /^The VRM file could not be made: open a photo and fit it first/);
    assert.equal(downloads, 0);

    // a cartoon face on a plain head, as glTF: valid, no VRM data, the expressions as named morph targets
    await page.getByLabel('Avatar face').selectOption('cartoon');
    await page.getByLabel('Body').selectOption('head');
    await page.getByLabel('Profile name').fill('Kai');
    const glb = await download(page, 'Download as glTF', 'vrm-export-head.glb');
    assert.equal(glb.name, 'Kai.glb');
    const report = await validate(glb.bytes, 'Kai.glb');
    console.log(`# glTF: ${glb.bytes.length} bytes; validator: ${report.issues.numErrors} errors, ${report.issues.numWarnings} warnings`);
    const { json } = parseGlb(glb.bytes);
    assert.equal(json.extensions?.VRMC_vrm, undefined);
    const face = json.meshes[json.nodes.find((n) => n.name === 'face').mesh];
    assert.deepEqual(face.extras.targetNames, [...PRESETS.filter((p) => p !== 'neutral'), 'disgust', 'fear']);
    // life size: the face model's width (vertex 234 to 454, 153 mm) in metres
    const pos = json.accessors[face.primitives[0].attributes.POSITION];
    const widthM = pos.max[0] - pos.min[0];
    assert.ok(widthM > 0.14 && widthM < 0.17, `face ${widthM} m wide`);
    assert.equal(page.locator('#vrm-error').isHidden ? await page.locator('#vrm-error').isHidden() : true, true, 'the earlier error is cleared');
    assert.deepEqual(user.consoleErrors, []);
  } finally {
    await user.close();
  }
});
