/**
 * The fitting tool's steps that several e2e tests take before their own part (the VRM export,
 * import, room and reactions tests): open it on a new profile, fit the test photo and save the
 * profile, download a file from one of its buttons.
 * @module e2e/helpers/fit-flow
 */
import assert from 'node:assert/strict';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { waitForState, ARTIFACTS } from './browser.js';

/** The test photo (e2e/fixtures/astronaut.png, docs/sources.md). */
export const ASTRONAUT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../fixtures/astronaut.png');

/**
 * Opens the fitting tool on a new profile and waits until it and its VRM export are ready.
 * @param {import('playwright-core').Page} page
 * @param {string} serverUrl
 */
export async function openFitTool(page, serverUrl) {
  await page.goto(`${serverUrl}/fit/index.html?new`);
  await waitForState(page, () => document.body.dataset.ready === 'true' && window.cyberspace?.vrmExport, { timeoutMs: 60000 });
}

/**
 * Fits `photo` in the open fitting tool, names the profile and saves it.
 * @param {import('playwright-core').Page} page
 * @param {string} name the profile's name
 * @param {string} [photo=ASTRONAUT]
 * @returns {Promise<object>} the fitting tool's state once saved (`profileId`, ...)
 */
export async function fitAndSave(page, name, photo = ASTRONAUT) {
  await page.setInputFiles('#file', photo);
  await waitForState(page, () => { const s = window.cyberspace.fit.state(); return s.faceFound && !s.busy; }, { timeoutMs: 90000, what: 'the photo fitted' });
  await page.getByLabel('Profile name').fill(name);
  await page.getByRole('button', { name: 'Save profile' }).click();
  const saved = await waitForState(page, () => { const s = window.cyberspace.fit.state(); return (s.saved || s.error) && s; }, { timeoutMs: 30000 });
  assert.equal(saved.error, null, JSON.stringify(saved.error));
  return saved;
}

/**
 * Clicks the button named `button` and saves what it downloads as e2e/artifacts/`file`.
 * @param {import('playwright-core').Page} page
 * @param {string} button e.g. 'Download as VRM'
 * @param {string} file
 * @returns {Promise<string>} the saved file's path
 */
export async function downloadAs(page, button, file) {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 120000 }), page.getByRole('button', { name: button }).click()]);
  const to = path.join(ARTIFACTS, file);
  await dl.saveAs(to);
  return to;
}
