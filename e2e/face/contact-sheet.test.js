// Contact sheet of the default face (six emotions, six mouth key shapes) against committed
// references, with a pixel budget. Regenerate the references after a deliberate change with
//   UPDATE_FACE_REFERENCE=1 node --test e2e/face/contact-sheet.test.js
// and look at them (e2e/face/reference/*.png) before committing.
// Only the face renders are compared: the cell labels sit in strips below the faces and are drawn
// with the machine's own fonts, which differ between machines (issue 17 §1).
import test from 'node:test';
import assert from 'node:assert/strict';
import { mkdir, writeFile, readFile } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchUser, ARTIFACTS } from '../helpers/browser.js';
import { startTestServer } from '../helpers/server.js';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const REFERENCE = path.join(HERE, 'reference');
// A pixel counts as different when a channel differs by more than 40 of 255. The budget is per
// 256x256 cell, because a wrong expression is local to one cell: 0.3 % (196 pixels) leaves room for
// antialiasing and rasteriser differences between Chromium/SwiftShader builds (this machine renders
// the sheet bit-identically run to run), while dropping the smile from happiness changes ~650 (see
// the last test).
const THRESHOLD = 40;
const BUDGET = 0.003;
// [texture style, deformation path]: the CPU path must draw the same sheet as the GPU morph targets
const SHEETS = [['neutral', 'gpu'], ['cartoon', 'gpu'], ['neutral', 'cpu']];

test('face contact sheets match the references', { timeout: 120000 }, async (t) => {
  const server = await startTestServer();
  const user = await launchUser({ viewport: { width: 1100, height: 820 } });
  t.after(async () => { await user.close(); await server.close(); });
  await mkdir(ARTIFACTS, { recursive: true });
  await mkdir(REFERENCE, { recursive: true });
  const update = process.env.UPDATE_FACE_REFERENCE === '1';
  for (const [style, deform] of SHEETS) {
    await user.page.goto(`${server.url}/editor/contact-sheet.html?style=${style}&deform=${deform}`);
    const info = await user.page.evaluate(() => window.contactSheet.ready);
    assert.deepEqual(info.cells, ['anger', 'sadness', 'happiness', 'disgust', 'surprise', 'fear', '/a/', '/i/', '/u/', '/e/', '/o/', '/closed/']);
    const png = Buffer.from((await user.page.evaluate(() => window.contactSheet.png())).split(',')[1], 'base64');
    await writeFile(path.join(ARTIFACTS, `face-contact-sheet-${style}-${deform}.png`), png);
    const ref = path.join(REFERENCE, `contact-sheet-${style}.png`);
    if (update && deform === 'gpu') await writeFile(ref, png);
    assert.ok(existsSync(ref), `${ref} missing: run with UPDATE_FACE_REFERENCE=1 and inspect it`);
    const refUrl = `data:image/png;base64,${(await readFile(ref)).toString('base64')}`;
    const diff = await user.page.evaluate(([u, th]) => window.contactSheet.compare(u, { threshold: th }), [refUrl, THRESHOLD]);
    assert.ok(diff.sameSize, `${style}: reference is ${diff.width}x${diff.height}`);
    const worst = Math.max(...diff.cells);
    t.diagnostic(`${style} (${deform}): ${diff.differing} of ${diff.total} pixels differ; worst cell ${worst} of ${diff.cellPixels} (budget ${BUDGET * 100} %)`);
    diff.cells.forEach((n, i) => assert.ok(n / diff.cellPixels <= BUDGET,
      `${style}: cell ${info.cells[i]} has ${n} differing pixels (${((n / diff.cellPixels) * 100).toFixed(2)} %), budget ${BUDGET * 100} %; see e2e/artifacts/face-contact-sheet-${style}-${deform}.png`));
  }
  assert.deepEqual(user.consoleErrors, []);
});

test('the pixel budget catches a wrong expression (the check can fail)', { timeout: 60000 }, async (t) => {
  const server = await startTestServer();
  const user = await launchUser({ viewport: { width: 1100, height: 820 } });
  t.after(async () => { await user.close(); await server.close(); });
  // the cartoon sheet compared with the neutral reference must blow the budget
  await user.page.goto(`${server.url}/editor/contact-sheet.html?style=cartoon`);
  await user.page.evaluate(() => window.contactSheet.ready);
  const ref = path.join(REFERENCE, 'contact-sheet-neutral.png');
  const refUrl = `data:image/png;base64,${(await readFile(ref)).toString('base64')}`;
  const diff = await user.page.evaluate(([u, th]) => window.contactSheet.compare(u, { threshold: th }), [refUrl, THRESHOLD]);
  assert.ok(diff.cells.every((n) => n / diff.cellPixels > BUDGET * 4), `cells: ${diff.cells}`);
  // and a single changed cell: happiness without the smile
  await user.page.goto(`${server.url}/editor/contact-sheet.html?style=neutral&drop=AU12`);
  await user.page.evaluate(() => window.contactSheet.ready);
  const one = await user.page.evaluate(([u, th]) => window.contactSheet.compare(u, { threshold: th }), [refUrl, THRESHOLD]);
  t.diagnostic(`happiness without AU12: ${one.cells[2]} pixels differ in its cell, ${one.differing} in all`);
  assert.ok(one.cells[2] / one.cellPixels > BUDGET, `dropping AU12 changed only ${one.cells[2]} pixels of the happiness cell`);
  assert.equal(one.cells[0], 0, 'anger (no AU12) is unchanged');
});

test('the labels do not count: labels in another font leave the comparison unchanged', { timeout: 60000 }, async (t) => {
  const server = await startTestServer();
  const user = await launchUser({ viewport: { width: 1100, height: 820 } });
  t.after(async () => { await user.close(); await server.close(); });
  const ref = path.join(REFERENCE, 'contact-sheet-neutral.png');
  const refUrl = `data:image/png;base64,${(await readFile(ref)).toString('base64')}`;
  // threshold 0: not a single face pixel may change when only the label font does
  const diffs = [];
  for (const font of ['sans-serif', 'monospace']) {
    await user.page.goto(`${server.url}/editor/contact-sheet.html?style=neutral&labelFont=${font}`);
    await user.page.evaluate(() => window.contactSheet.ready);
    diffs.push(await user.page.evaluate((u) => window.contactSheet.compare(u, { threshold: 0 }), refUrl));
  }
  const [sans, mono] = diffs;
  t.diagnostic(`face pixels differing from the reference at threshold 0: ${sans.differing} (sans-serif labels), ${mono.differing} (monospace labels)`);
  assert.equal(mono.differing, sans.differing);
  assert.deepEqual(mono.cells, sans.cells);
});
