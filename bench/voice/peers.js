#!/usr/bin/env node
/**
 * Peers side by side on the same WAVs in one headless Chromium page (bench/voice/peers-page.js):
 * ours (generic and enrolled), @met4citizen/headaudio@0.1.0 (Oculus visemes, its shipped
 * model-en-mixed.bin), wawa-lipsync@0.0.2, and a loudness baseline (open = 'a' above -40 dBFS).
 * wlipsync@1.3.1 needs a uLipSync profile made in Unity, which its package does not ship: it is
 * listed as not runnable. Visemes map aa->a, I->i, U->u, E->e, O->o, sil/PP->closed, others->other.
 * Every method is sampled every 10 ms of AudioContext time; a sample is scored like a frame in
 * eval.js (inside a vowel 30 ms clear of its edges, or in clear silence outside every token).
 * Onset latency: first non-closed sample from 100 ms before a token's onset, minus the onset.
 * Corpora: every 4th Peterson & Barney speaker, espeak-ng Japanese, the Asterisk letters, and
 * (not with --quick) the first 20 s of each held-out KLettres voice's syllables.
 * Usage: node bench/voice/peers.js [--quick] [--hop 256] [--no-onset]   (our hop and onset frames;
 * PEERS_DIR overrides node_modules)
 * MBROLA mode (bench/voice/peers-mbrola.js: the peers only, wLipSync calibrated on each voice's
 * enrolment, scored with eval-mbrola.js's rules):
 *   node bench/voice/peers.js --mbrola [--split dev|eval] [--seconds N]
 * @module bench/voice/peers
 */
import { createServer } from 'node:http';
import { existsSync, readFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { encodeWav } from '../../tools/lipsync/wav.js';
import { KLETTRES_VOICES, REAL_DEV_VOICES, REAL_VOICES, asterisk, espeak, klettresHeldOut, peterson } from './corpora.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const PEERS = process.env.PEERS_DIR ?? path.join(ROOT, 'node_modules');
const QUICK = process.argv.includes('--quick');
const HOP = process.argv.includes('--hop') ? Number(process.argv[process.argv.indexOf('--hop') + 1]) : 512;
const ONSET = !process.argv.includes('--no-onset');
const METHODS = ['generic', 'enrolled', 'headaudio', 'wawa', 'loudness'];
const TYPES = { '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm', '.html': 'text/html' };

function score(samples, spans, rateHz) {
  const m = 0.03;
  const r = Object.fromEntries(METHODS.map((k) => [k, { ok: 0, n: 0, cok: 0, cn: 0, lat: [] }]));
  // As in eval.js: a vowel span's token (a consonant before it, others after it in a word) is
  // neither vowel nor closed; onset latency counts from the token's start.
  const sp = spans.map((s) => ({ label: s.label, a: s.start / rateHz, b: s.end / rateHz, ta: (s.tokenStart ?? s.start) / rateHz, tb: (s.tokenEnd ?? s.end) / rateHz }));
  for (const s of samples) {
    const inside = sp.find((x) => s.t - 0.016 >= x.a + m && s.t + 0.016 <= x.b - m);
    const touches = sp.some((x) => s.t + 0.016 > x.ta - m && s.t - 0.016 < x.tb + m);
    const label = inside ? inside.label : touches ? null : 'closed';
    if (!label) continue;
    for (const k of METHODS) {
      if (label === 'closed') { r[k].cn++; r[k].cok += s[k] === 'closed'; } else { r[k].n++; r[k].ok += s[k] === label; }
    }
  }
  for (const x of sp) {
    for (const k of METHODS) {
      const f = samples.find((s) => s.t >= x.ta - 0.1 && s[k] !== 'closed');
      if (f && f.t < x.b) r[k].lat.push(f.t - x.ta);
    }
  }
  return r;
}

/**
 * Serves the repository, the peers' packages (under /peers/) and the given in-memory WAVs, and
 * opens bench/voice/peers-page.js in headless Chromium (/usr/bin/chromium, audio not muted).
 * @param {Map<string, Uint8Array>} wavs URL path -> WAV bytes (never written to disk)
 * @returns {Promise<{page: import('playwright-core').Page, close: () => Promise<void>}>}
 */
export async function openPeersPage(wavs) {
  const { chromium } = await import('playwright-core');
  const server = createServer((req, res) => {
    const u = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    if (u === '/') { res.writeHead(200, { 'content-type': 'text/html' }); res.end('<!doctype html><script type="module" src="/bench/voice/peers-page.js"></script>'); return; }
    if (wavs.has(u)) { res.writeHead(200, { 'content-type': 'audio/wav' }); res.end(wavs.get(u)); return; }
    const file = u.startsWith('/peers/') ? path.join(PEERS, u.slice(7)) : path.join(ROOT, path.normalize(u));
    if (!existsSync(file)) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'content-type': TYPES[path.extname(file)] ?? 'application/octet-stream' });
    res.end(readFileSync(file));
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const userDir = mkdtempSync(path.join(tmpdir(), 'peers-'));
  const ctx = await chromium.launchPersistentContext(userDir, { executablePath: '/usr/bin/chromium', headless: true, ignoreDefaultArgs: ['--mute-audio'], args: ['--no-sandbox', '--disable-gpu', '--autoplay-policy=no-user-gesture-required', '--disable-background-timer-throttling'] });
  const close = async () => {
    await ctx.close();
    server.close();
    rmSync(userDir, { recursive: true, force: true });
  };
  try {
    const page = ctx.pages()[0] ?? await ctx.newPage();
    page.on('pageerror', (e) => console.error('page error:', String(e)));
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.peersReady, null, { timeout: 20000 });
    return { page, close };
  } catch (e) {
    await close();
    throw e;
  }
}

async function main() {
  if (process.argv.includes('--mbrola')) {
    const { mbrolaPeersCli } = await import('./peers-mbrola.js');
    await mbrolaPeersCli(process.argv.slice(2));
    return;
  }
  // Our analysis only in this mode (the MBROLA mode runs the peers alone).
  const { enrollFromWav } = await import('../../tools/lipsync/analysis.js');
  const { FINETUNE_STEPS_DEFAULT } = await import('../../protocol/voice-constants.js');
  let pb = peterson(path.join(ROOT, 'static/models/voice/pb52.csv'));
  pb = pb.filter((_, i) => i % (QUICK ? 8 : 4) === 0);
  // KLettres held-out voices (not the development ones), the first 20 s of each voice's test
  // tokens (the page plays everything in real time).
  const klettres = klettresHeldOut(KLETTRES_VOICES.map((v) => v.voice).filter((v) => !REAL_DEV_VOICES.includes(v)))
    .filter((it) => it.enroll)
    .map((it) => {
      const n = Math.min(it.test.length, 20 * it.rateHz);
      return { ...it, test: it.test.slice(0, n), spans: it.spans.filter((s) => (s.tokenEnd ?? s.end) <= n) };
    });
  const corpora = {
    'Peterson & Barney (synthetic)': pb,
    'espeak-ng Japanese': espeak(['ja', 'ja+f1', 'ja+f3', 'ja+m2', 'ja+m4', 'ja+klatt', 'ja+klatt3']),
    'asterisk es, it (m + f) letters (real)': asterisk(REAL_VOICES.map((v) => v.voice)),
    'KLettres syllables, first 20 s per voice (real, held out)': QUICK ? [] : klettres,
  };
  const wavs = new Map();
  const items = {};
  for (const [ci, [name, list]] of Object.entries(corpora).entries()) {
    items[name] = list.map((it, i) => {
      const url = `/item/${ci}-${i}.wav`;
      wavs.set(url, encodeWav(it.test, it.rateHz, { encoding: 'float32' }));
      const { profile } = enrollFromWav({ sampleRateHz: it.rateHz, samples: it.enroll }, { finetuneSteps: FINETUNE_STEPS_DEFAULT });
      return { url, profile: Array.from(profile), spans: it.spans, rateHz: it.rateHz };
    });
  }
  const { page, close } = await openPeersPage(wavs);
  try {
    let md = `Our hop: ${HOP} samples at 16 kHz; onset frames ${ONSET ? 'on' : 'off'}.\n\n| corpus | items | ${METHODS.map((k) => `${k} vowel acc. / closed / median onset`).join(' | ')} |\n|---|---|${METHODS.map(() => '---').join('|')}|\n`;
    for (const [name, list] of Object.entries(items)) {
      if (!list.length) continue;
      const results = await page.evaluate(([l, model, hop, onset]) => window.runPeers(l, model, hop, onset), [list, '/peers/@met4citizen/headaudio/dist/model-en-mixed.bin', HOP, ONSET]);
      const tot = Object.fromEntries(METHODS.map((k) => [k, { ok: 0, n: 0, cok: 0, cn: 0, lat: [] }]));
      results.forEach((samples, i) => {
        const r = score(samples, list[i].spans, list[i].rateHz);
        for (const k of METHODS) { for (const f of ['ok', 'n', 'cok', 'cn']) tot[k][f] += r[k][f]; tot[k].lat.push(...r[k].lat); }
      });
      const med = (xs) => (xs.length ? [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)] : NaN);
      md += `| ${name} | ${list.length} | ${METHODS.map((k) => `${(100 * tot[k].ok / tot[k].n).toFixed(1)}% / ${(100 * tot[k].cok / tot[k].cn).toFixed(1)}% / ${(1000 * med(tot[k].lat)).toFixed(0)} ms`).join(' | ')} |\n`;
    }
    md += '\nwlipsync@1.3.1: needs a uLipSync profile, none ships in the package; see `--mbrola` (bench/voice/peers-mbrola.js) for it calibrated on each voice\'s enrolment.\n';
    process.stdout.write(md);
  } finally {
    await close();
  }
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main().catch((e) => { console.error(e); process.exitCode = 1; });
}
