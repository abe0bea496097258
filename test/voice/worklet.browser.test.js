// Headless Chromium, fake microphone fed from the enrolment fixture: the AudioWorklet
// instantiates the wasm Module passed in processorOptions, frames reach the main thread with
// capture times, and enrolment in the worklet returns a profile. Skipped without Chromium.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { existsSync, statSync, readFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { ROOT, ENROLL_WAV } from './helpers.js';

const CHROMIUM = '/usr/bin/chromium';
const TYPES = { '.js': 'text/javascript', '.wasm': 'application/wasm', '.html': 'text/html', '.vxw': 'application/octet-stream' };
const PAGE = `<!doctype html><meta charset="utf-8"><body><div id="scope"></div><script type="module">
import { VoiceCapture } from '/web/audio/voice-capture.js';
import { ScopePanel } from '/web/audio/scope-panel.js';
window.frames_ = [];
const rate = Number(new URLSearchParams(location.search).get('rate'));
const capture = new VoiceCapture(rate ? { audioContext: new AudioContext({ sampleRate: rate }) } : {});
capture.addEventListener('frame', (e) => window.frames_.push({ vowel: e.detail.vowel, t: e.detail.captureTime, m: e.detail.mouth.length, c: e.detail.cepstrum.length }));
window.capture = capture;
capture.start().then(() => { new ScopePanel(capture).mount(document.getElementById('scope')); window.started = true; }, (e) => { window.startError = String(e); });
</script>`;

const ENROL_PAGE = `<!doctype html><meta charset="utf-8"><body><div id="enrol"></div><script type="module">
import { VoiceCapture } from '/web/audio/voice-capture.js';
import { EnrolmentPanel, loadSavedProfile } from '/web/audio/enrolment-panel.js';
window.run = async () => {
  const ctx = new AudioContext({ sampleRate: 44100 });
  const buf = await ctx.decodeAudioData(await (await fetch('/test/voice/fixtures/enroll-ja-espeak.wav')).arrayBuffer());
  const src = new AudioBufferSourceNode(ctx, { buffer: buf });
  const tap = new GainNode(ctx);
  src.connect(tap);
  const capture = new VoiceCapture({ audioContext: ctx });
  await capture.start({ sourceNode: tap });
  const progress = [];
  capture.addEventListener('enrolprogress', (e) => progress.push(e.detail.frames));
  capture.enrollBegin(-2);
  src.start();
  await new Promise((r) => { src.onended = r; });
  capture.enrollBegin(-1);
  const { result, profile } = await capture.enrollFinish(10);
  const panel = new EnrolmentPanel(capture);
  panel.mount(document.getElementById('enrol'));
  const rows = document.querySelectorAll('.voice-enrol-vowels li').length;
  const bars = document.querySelectorAll('.voice-enrol-vowels progress').length;
  panel.unmount();
  return { label: result.label, frames: result.perVowel.map((p) => p.frames), profileBytes: profile.byteLength, maxProgress: Math.max(...progress), rows, bars, saved: loadSavedProfile() };
};
window.ready = true;
</script>`;

let playwright = null;
try { playwright = await import('playwright-core'); } catch { playwright = null; }

for (const rate of [48000, 0]) test(`AudioWorklet runs the wasm core on a fake microphone (${rate ? `${rate} Hz context, core resamples` : 'default 16 kHz context'})`, { skip: !existsSync(CHROMIUM) || !playwright ? 'chromium or playwright-core missing' : false, timeout: 60000 }, async () => {
  const server = createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    if (url.pathname === '/') { res.writeHead(200, { 'content-type': 'text/html' }); res.end(PAGE); return; }
    if (url.pathname === '/enrol') { res.writeHead(200, { 'content-type': 'text/html' }); res.end(ENROL_PAGE); return; }
    const file = path.join(ROOT, path.normalize(url.pathname));
    if (!file.startsWith(ROOT) || !existsSync(file)) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'content-type': TYPES[path.extname(file)] ?? 'application/octet-stream' });
    res.end(readFileSync(file));
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const userDir = mkdtempSync(path.join(tmpdir(), 'voice-chromium-'));
  const browser = await playwright.chromium.launchPersistentContext(userDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream',
      `--use-file-for-fake-audio-capture=${ENROLL_WAV}%noloop`, '--autoplay-policy=no-user-gesture-required'],
  });
  try {
    const page = browser.pages()[0] ?? await browser.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(`http://127.0.0.1:${server.address().port}/?rate=${rate}`);
    await page.waitForFunction(() => window.started || window.startError, null, { timeout: 20000 });
    assert.equal(await page.evaluate(() => window.startError ?? null), null);
    // The fixture lasts 5.3 s: wait until frames covering it have arrived.
    await page.waitForFunction(() => window.frames_.length >= 150, null, { timeout: 30000 });
    const frames = await page.evaluate(() => window.frames_);
    assert.ok(frames.every((f) => f.m === 13 && f.c === 20));
    for (let i = 1; i < frames.length; i++) assert.ok(frames[i].t > frames[i - 1].t, 'capture times increase');
    const spoken = new Set(frames.map((f) => f.vowel));
    assert.ok(spoken.has('closed'));
    assert.ok(['a', 'i', 'u', 'e', 'o'].filter((v) => spoken.has(v)).length >= 3, `vowels heard: ${[...spoken]}`);
    assert.ok(await page.evaluate(() => document.querySelectorAll('.voice-scope-spectrum > div').length >= 20));
    assert.deepEqual(errors, []);
    if (rate) {
      // Enrolment inside the worklet, from a 44.1 kHz AudioBufferSource, and the panel's DOM.
      await page.goto(`http://127.0.0.1:${server.address().port}/enrol`);
      await page.waitForFunction(() => window.ready, null, { timeout: 10000 });
      const r = await page.evaluate(() => window.run());
      // The default speaker model (16 ms frames: at least 8 per vowel after trimming).
      assert.equal(r.label, 'speaker-v2');
      assert.equal(r.frames.length, 5);
      assert.ok(r.frames.every((n) => n >= 8), `frames per vowel ${r.frames}`);
      assert.equal(r.profileBytes, statSync(path.join(ROOT, 'static/models/voice/speaker.vxw')).size + 4 * (5 * 20 + 20 + 1), 'the model plus its enrolment section');
      assert.ok(r.maxProgress >= 50, `progress reached ${r.maxProgress}`);
      assert.equal(r.rows, 5);
      assert.equal(r.bars, 5);
      assert.equal(r.saved, null, 'nothing saved before Finish is pressed');
      assert.deepEqual(errors, []);
    }
  } finally {
    await browser.close();
    server.close();
    rmSync(userDir, { recursive: true, force: true });
  }
});
