#!/usr/bin/env node
/**
 * Speed of the analysis per 32 ms frame (resample + LPC + cepstrum + network + gate + smoothing):
 * the wasm build (static/wasm/voice.wasm) in Node against the same Rust code built natively
 * (wasm-dsp/voice-train `voice-bench`), in one run, on the same deterministic input, at 16, 44.1
 * and 48 kHz; the same wasm loop in headless Chromium too, whose engine runs the AudioWorklet in
 * the product (skipped when Chromium is missing); plus the worklet module size. Prints a Markdown
 * table and one JSON line. `npm run bench` runs it (BENCH=voice-speed).
 * @module bench/voice/speed.bench
 */
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync, statSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createCore, DEFAULTS } from '../../tools/lipsync/analysis.js';
import { CHROMIUM, launchUser } from '../../e2e/helpers/browser.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const SECONDS = 20;
/** Runs per measurement and alternating wasm/native rounds: the best of all is kept, so that a
 * load spike on the (shared, 2-core) machine hits both sides alike and drops out. */
const REPS = 15;
const ROUNDS = 6;

/** The bench input; bit-identical to `bench_signal` in wasm-dsp/voice-train/src/bench.rs. */
export function benchSignal(rate, seconds) {
  const n = Math.floor(rate * seconds);
  const out = new Float32Array(n);
  let s = 22222;
  for (let i = 0; i < n; i++) {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    const t = i / rate;
    const saw = (((t * 130) % 1) - 0.5) * 0.2;
    const env = 0.5 + 0.5 * Math.sin(t * 2 * Math.PI * 0.7);
    out[i] = saw * env + ((s >>> 8) / 16777216 - 0.5) * 0.01;
  }
  return out;
}

/** The bench input cut into pushes of four render quanta (before any clock starts, as the native
 * bench's slices cost nothing). Also run inside the Chromium page, from its source. */
export function benchBlocks(rate, seconds) {
  const x = benchSignal(rate, seconds);
  const block = Math.floor((rate * 128) / 16000) * 4;
  const blocks = [];
  for (let i = 0; i < x.length; i += block) blocks.push(x.subarray(i, i + block));
  return blocks;
}

/**
 * Best-of-5 microseconds per frame in wasm: `raw` calls the exports directly (what the native
 * bench measures), otherwise through VoiceCore.push, which also builds the per-frame JS objects.
 */
function wasmUsPerFrame(rate, raw, hop = 512, reps = REPS, model = 'paper') {
  const blocks = benchBlocks(rate, SECONDS);
  let best = Infinity;
  let frames = 0;
  for (let rep = 0; rep < reps; rep++) {
    // Onset frames off: every frame is a scheduled one, 625 per 20 s as in the native bench.
    const core = createCore(rate, { model, hop, onset: false });
    const ex = core.x;
    let n = 0;
    // The input view is re-created only when memory grows (which detaches it).
    let buffer = null;
    let view = null;
    const t = process.hrtime.bigint();
    for (const b of blocks) {
      if (raw) {
        if (ex.memory.buffer !== buffer) {
          buffer = ex.memory.buffer;
          view = new Float32Array(buffer, ex.voice_input_ptr(core.handle), 8192);
        }
        view.set(b);
        n += ex.voice_push(core.handle, b.length);
      } else {
        core.push(b, () => { n++; });
      }
    }
    const us = Number(process.hrtime.bigint() - t) / 1000 / n;
    core.destroy();
    best = Math.min(best, us);
    frames = n;
  }
  return { usPerFrame: best, frames };
}

/** Inputs per timed run in Chromium: its clock is coarse (0.1 ms without cross-origin isolation),
 * so one timing covers this many 20 s inputs (about 10-25 ms), each through a core of its own made
 * before the clock starts. */
const CHROMIUM_LOOPS = 5;
const CHROMIUM_REPS = 30;

/**
 * Best microseconds per frame of the loop of {@link wasmUsPerFrame} (raw exports, same input and
 * blocks) on a blank page of headless Chromium, per rate; null when Chromium is missing.
 * @param {number[]} rates
 * @returns {Promise<{browser: string, rows: Record<number, {usPerFrame: number, frames: number}>}|null>}
 */
async function chromiumUsPerFrame(rates, weightsPath = DEFAULTS.weights) {
  if (!existsSync(CHROMIUM)) return null;
  const user = await launchUser();
  try {
    await user.page.goto('about:blank');
    return await user.page.evaluate(async ({ wasm, weights, inputSrc, rates, seconds, loops, reps }) => {
      const bytes = (b64) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const module = await WebAssembly.compile(bytes(wasm));
      const w = bytes(weights);
      const cut = new Function(`${inputSrc}\nreturn benchBlocks;`)();
      const rows = {};
      for (const rate of rates) {
        const blocks = cut(rate, seconds);
        let best = Infinity;
        let frames = 0;
        for (let rep = 0; rep < reps; rep++) {
          const cores = Array.from({ length: loops }, () => {
            const ex = new WebAssembly.Instance(module, {}).exports;
            const h = ex.voice_create(rate, 512);
            const p = ex.voice_alloc(w.length);
            new Uint8Array(ex.memory.buffer, p, w.length).set(w);
            if (ex.voice_load_weights(h, p, w.length) < 0) throw new Error('weights refused');
            ex.voice_free(p, w.length);
            ex.voice_set_onset(h, 0);
            return { ex, h };
          });
          let n = 0;
          const t = performance.now();
          for (const { ex, h } of cores) {
            let buffer = null;
            let view = null;
            for (const b of blocks) {
              if (ex.memory.buffer !== buffer) {
                buffer = ex.memory.buffer;
                view = new Float32Array(buffer, ex.voice_input_ptr(h), 8192);
              }
              view.set(b);
              n += ex.voice_push(h, b.length);
            }
          }
          const us = ((performance.now() - t) * 1000) / n;
          for (const { ex, h } of cores) ex.voice_destroy(h);
          best = Math.min(best, us);
          frames = n / loops;
        }
        rows[rate] = { usPerFrame: best, frames };
      }
      return { browser: navigator.userAgent.match(/Chrome\/[0-9.]+/)?.[0] ?? navigator.userAgent, rows };
    }, {
      wasm: readFileSync(DEFAULTS.wasm).toString('base64'),
      weights: readFileSync(weightsPath).toString('base64'),
      inputSrc: `${benchSignal}\n${benchBlocks}`,
      rates,
      seconds: SECONDS,
      loops: CHROMIUM_LOOPS,
      reps: CHROMIUM_REPS,
    });
  } finally {
    await user.close();
  }
}

/** Runs the benchmark and prints its table and JSON line. */
export async function runSpeedBench() {
  const build = spawnSync('cargo', ['build', '--quiet', '--release', '-p', 'voice-train', '--bin', 'voice-bench'], { cwd: path.join(ROOT, 'wasm-dsp'), stdio: 'inherit' });
  if (build.status !== 0) throw new Error('cargo build of voice-bench failed');
  const exe = path.join(ROOT, 'wasm-dsp/target/release/voice-bench');
  const rows = [];
  for (const rate of [16000, 44100, 48000]) {
    let w = { usPerFrame: Infinity };
    let js = { usPerFrame: Infinity };
    let nat = { usPerFrame: Infinity };
    for (let round = 0; round < ROUNDS; round++) {
      const wr = wasmUsPerFrame(rate, true);
      if (wr.usPerFrame < w.usPerFrame) w = wr;
      const r = spawnSync(exe, [DEFAULTS.weights, String(rate), String(SECONDS), String(REPS)], { encoding: 'utf8' });
      if (r.status !== 0) throw new Error(`voice-bench failed: ${r.stderr}`);
      const nr = JSON.parse(r.stdout.trim());
      if (nr.usPerFrame < nat.usPerFrame) nat = nr;
      const jr = wasmUsPerFrame(rate, false, 512, 5);
      if (jr.usPerFrame < js.usPerFrame) js = jr;
    }
    if (nat.frames !== w.frames) throw new Error(`frame counts differ: native ${nat.frames}, wasm ${w.frames}`);
    rows.push({ rate, frames: w.frames, wasmUs: w.usPerFrame, wasmViaJsUs: js.usPerFrame, nativeUs: nat.usPerFrame, ratio: w.usPerFrame / nat.usPerFrame, nativeStages: nat.stages });
  }
  const hop256 = wasmUsPerFrame(48000, true, 256);
  // The speaker model (the default): frames every 16 ms, so two per 32 ms of audio.
  const speaker = [];
  for (const rate of [16000, 44100, 48000]) {
    let w = { usPerFrame: Infinity };
    let nat = { usPerFrame: Infinity };
    for (let round = 0; round < ROUNDS; round++) {
      const wr = wasmUsPerFrame(rate, true, 256, REPS, 'speaker');
      if (wr.usPerFrame < w.usPerFrame) w = wr;
      const r = spawnSync(exe, [DEFAULTS.speaker, String(rate), String(SECONDS), String(REPS)], { encoding: 'utf8' });
      if (r.status !== 0) throw new Error(`voice-bench failed: ${r.stderr}`);
      const nr = JSON.parse(r.stdout.trim());
      if (nr.usPerFrame < nat.usPerFrame) nat = nr;
    }
    if (nat.frames !== w.frames) throw new Error(`speaker model frame counts differ: native ${nat.frames}, wasm ${w.frames}`);
    speaker.push({ rate, frames: w.frames, wasmUsPer32ms: 2 * w.usPerFrame, nativeUsPer32ms: 2 * nat.usPerFrame, ratio: w.usPerFrame / nat.usPerFrame });
  }
  const chromeSpeaker = await chromiumUsPerFrame(speaker.map((r) => r.rate), DEFAULTS.speaker);
  for (const r of speaker) r.chromiumUsPer32ms = chromeSpeaker ? 2 * chromeSpeaker.rows[r.rate].usPerFrame : null;
  const size = statSync(DEFAULTS.wasm).size;
  const chrome = await chromiumUsPerFrame(rows.map((r) => r.rate));
  for (const r of rows) {
    const c = chrome?.rows[r.rate];
    if (c && c.frames !== r.frames) throw new Error(`frame counts differ: Chromium ${c.frames}, Node ${r.frames}`);
    r.chromiumUs = c ? c.usPerFrame : null;
    r.chromiumRatio = c ? c.usPerFrame / r.nativeUs : null;
  }
  const browser = chrome ? chrome.browser : 'Chromium missing';
  let md = `| input rate | frames | wasm raw exports (Node ${process.version}) us/frame | wasm via VoiceCore.push us/frame | native us/frame | wasm raw / native | wasm raw exports (${browser}) us/frame | ${browser} / native |\n|---|---|---|---|---|---|---|---|\n`;
  const f = (v) => (v === null ? '-' : v.toFixed(2));
  for (const r of rows) md += `| ${r.rate} Hz | ${r.frames} | ${r.wasmUs.toFixed(2)} | ${r.wasmViaJsUs.toFixed(2)} | ${r.nativeUs.toFixed(2)} | ${r.ratio.toFixed(2)} | ${f(r.chromiumUs)} | ${f(r.chromiumRatio)} |\n`;
  md += `| 48000 Hz, hop 256 (16 ms) | ${hop256.frames} | ${hop256.usPerFrame.toFixed(2)} | - | - | - | - | - |\n`;
  md += `\nstatic/wasm/voice.wasm: ${size} bytes (after wasm-opt). Best of ${ROUNDS} alternating rounds of ${REPS} runs (wasm, native) of ${SECONDS} s of input, pushed in blocks of 4 render quanta; both builds at the voice crate's opt-level "s". Chromium: best of ${CHROMIUM_REPS} timings of ${CHROMIUM_LOOPS} inputs each, after the Node and native rounds.\n`;
  md += `\nThe speaker model (the default; frames every 16 ms, figures per 32 ms of audio = two frames; the issue's budget: <= 10 us of wasm at 48 kHz, <= 1.3 x native):\n\n| input rate | frames | wasm (Node) us / 32 ms | native us / 32 ms | wasm / native | wasm (${browser}) us / 32 ms |\n|---|---|---|---|---|---|\n`;
  for (const r of speaker) md += `| ${r.rate} Hz | ${r.frames} | ${r.wasmUsPer32ms.toFixed(2)} | ${r.nativeUsPer32ms.toFixed(2)} | ${r.ratio.toFixed(2)} | ${f(r.chromiumUsPer32ms)} |\n`;
  for (const r of rows) md += `native stages at ${r.rate} Hz: resampler ${r.nativeStages.resampleUs.toFixed(2)} us, front end ${r.nativeStages.frontendUs.toFixed(2)} us, network ${r.nativeStages.networkUs.toFixed(2)} us\n`;
  process.stdout.write(md);
  process.stdout.write(JSON.stringify({ bench: 'voice-speed', wasmBytes: size, browser, rows, hop256At48k: hop256, speaker }) + '\n');
}

if (process.argv[1] && fileURLToPath(import.meta.url) === path.resolve(process.argv[1])) await runSpeedBench();
