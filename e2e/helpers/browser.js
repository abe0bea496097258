import { chromium } from 'playwright-core';
import { mkdtemp, rm, mkdir } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

/** Where e2e screenshots go (git-ignored). */
export const ARTIFACTS = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../artifacts');

export const CHROMIUM = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';

/** Launch flags that work headless on this kind of machine (see docs/testing.md). */
export const CHROMIUM_ARGS = [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--autoplay-policy=no-user-gesture-required',
];

/**
 * One simulated user = one browser process (two pages in one process throttle each other).
 * @param {object} [opts]
 * @param {string[]} [opts.extraArgs] e.g. fake-microphone flags
 * @param {{width:number,height:number}} [opts.viewport={width:1280,height:720}]
 * @param {boolean} [opts.mobile=false] a phone: a touch screen (hasTouch: pointer coarse, touch
 *   points), a mobile viewport (isMobile: the page's meta viewport is honoured) and
 *   deviceScaleFactor 2
 * @returns {Promise<{browser, context, page, consoleErrors:string[], userDataDir:string, close:() => Promise<void>}>}
 *   userDataDir: the browser's own profile folder (it names the browser process, e.g. to read
 *   its CPU time in a benchmark)
 */
export async function launchUser({ extraArgs = [], viewport = { width: 1280, height: 720 }, mobile = false } = {}) {
  if (!existsSync(CHROMIUM)) throw new Error(`${CHROMIUM} is missing: run npm test (it installs Debian's chromium)`);
  const userDataDir = await mkdtemp(path.join(os.tmpdir(), 'cyberspace-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: [...CHROMIUM_ARGS, ...extraArgs],
    ignoreDefaultArgs: ['--mute-audio'],
    viewport,
    ...(mobile ? { hasTouch: true, isMobile: true, deviceScaleFactor: 2 } : {}),
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`pageerror: ${e.message}`));
  return {
    browser: context,
    context,
    page,
    consoleErrors,
    userDataDir,
    async close() {
      await context.close().catch(() => {});
      await rm(userDataDir, { recursive: true, force: true });
    },
  };
}

/** Saves a screenshot under e2e/artifacts/<name>.png and returns its path. */
export async function screenshot(page, name) {
  await mkdir(ARTIFACTS, { recursive: true });
  const file = path.join(ARTIFACTS, `${name}.png`);
  await page.screenshot({ path: file });
  return file;
}

/**
 * Polls `predicateSource` in the page until it returns a truthy value (a wait on a condition, never
 * a sleep); after `timeoutMs` it fails naming `what`.
 * @param {import('playwright-core').Page} page
 * @param {Function|string} predicateSource run in the page, with `arg`
 * @param {{timeoutMs?: number, arg?: any, what?: string}} [o] what: the condition in words
 *   (default: the predicate's source)
 * @returns {Promise<any>} the truthy value
 */
export async function waitForState(page, predicateSource, { timeoutMs = 15000, arg, what } = {}) {
  try {
    const handle = await page.waitForFunction(predicateSource, arg, { timeout: timeoutMs, polling: 50 });
    return await handle.jsonValue();
  } catch (err) {
    if (err?.name !== 'TimeoutError') throw err;
    const condition = what ?? String(predicateSource).replace(/\s+/g, ' ').slice(0, 200);
    throw new Error(`timed out after ${timeoutMs} ms waiting for ${condition}`, { cause: err });
  }
}

/**
 * Resolves once the page has run `n` more animation frames: what the page drew in its own frame
 * callback after a change is then on screen (for a screenshot of a state just reached).
 * @param {import('playwright-core').Page} page
 * @param {number} [n=2]
 */
export async function framesDrawn(page, n = 2) {
  await page.evaluate((count) => new Promise((resolve) => {
    let left = count;
    const step = () => (--left <= 0 ? resolve() : requestAnimationFrame(step));
    requestAnimationFrame(step);
  }), n);
}
