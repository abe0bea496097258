// Voice benchmark: two browsers on loopback, A talking through a fake microphone (espeak-ng),
// B listening. Measures, on this run:
//  - capture-to-mouth latency: from the moment A's microphone captured a sound to the frame at B
//    that shows the mouth for it (p50/p95);
//  - capture-to-sound latency: from capture to the moment B's output plays it (p50/p95);
//  - voice-mouth offset at B: |time the frame showing capture t is drawn - time the sound of t is
//    played| (p95);
//  - upstream bitrate of A talking and of B silent.
// Clocks: each page maps its AudioContext clock to the shared wall clock
// (performance.timeOrigin + performance.now()) with getOutputTimestamp.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launchUser, waitForState } from '../../e2e/helpers/browser.js';
import { fork } from 'node:child_process';
import { fileURLToPath } from 'node:url';

/** The relay in its own process, as deployed: not sharing an event loop with the browser driver. */
async function startRelay() {
  const child = fork(fileURLToPath(new URL('../relay/server-process.js', import.meta.url)), ['{}'], { stdio: 'inherit', env: { ...process.env, CYBERSPACE_DB: ':memory:' } });
  const { port } = await new Promise((resolve) => child.once('message', resolve));
  return {
    url: `http://localhost:${port}`,
    close: () => new Promise((resolve) => { child.once('exit', resolve); child.send('stop'); }),
  };
}

const MEASURE_MS = Number(process.env.VOICE_MEASURE_MS ?? 15000);
/** The first seconds after both pages are ready (loading faces, compiling, first decoders) are
 * reported apart from the steady conversation that follows. */
const WARMUP_MS = Number(process.env.VOICE_WARMUP_MS ?? 3000);

function speechWav(dir) {
  const parts = [];
  const sil = path.join(dir, 'sil.wav');
  execFileSync('sox', ['-n', '-r', '16000', '-c', '1', '-b', '16', sil, 'trim', '0', '0.4']);
  for (const v of ['a', 'i', 'u', 'e', 'o']) {
    const raw = path.join(dir, `${v}r.wav`);
    const wav = path.join(dir, `${v}.wav`);
    execFileSync('espeak-ng', ['-v', 'ja', '-s', '120', '-w', raw, `[[${v}:${v}:]]`]);
    execFileSync('sox', [raw, '-r', '16000', '-c', '1', '-b', '16', wav]);
    parts.push(wav, sil);
  }
  const out = path.join(dir, 'talk.wav');
  execFileSync('sox', [...parts, out]);
  const quiet = path.join(dir, 'quiet.wav');
  execFileSync('sox', ['-n', '-r', '16000', '-c', '1', '-b', '16', quiet, 'trim', '0', '60']);
  return { talk: out, quiet };
}

const q = (arr, f) => {
  const s = [...arr].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.floor(s.length * f))] : NaN;
};

export async function runVoiceBench({ measureMs = MEASURE_MS } = {}) {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'cyberspace-voicebench-'));
  const wavs = speechWav(dir);
  const server = await startRelay();
  const mic = (f) => ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-audio-capture=${f}`];
  const A = await launchUser({ viewport: { width: 480, height: 300 }, extraArgs: mic(wavs.talk) });
  const B = await launchUser({ viewport: { width: 480, height: 300 }, extraArgs: mic(wavs.quiet) });
  try {
    await B.page.goto(`${server.url}/r/bench?name=B`);
    await A.page.goto(`${server.url}/r/bench?name=A`);
    await waitForState(B.page, () => window.cyberspace?.state().peers.length === 1 && window.cyberspace.debug.voice()?.sender);
    await waitForState(A.page, () => window.cyberspace.debug.voice()?.sender);
    // A publishes the mapping of its capture clock to the wall clock.
    const aMap = await A.page.evaluate(() => {
      const ctx = window.cyberspace.debug.voice().capture.context;
      return performance.timeOrigin + performance.now() - ctx.currentTime * 1000;
    });
    // At B: every frame, note what is drawn (the capture time of A's mouth) and when its sound plays.
    const samples = await B.page.evaluate(async ({ ms, aMap }) => {
      const voice = window.cyberspace.debug.voice();
      const id = window.cyberspace.state().peers[0].id;
      const out = [];
      const t0 = performance.now();
      await new Promise((resolve) => {
        const tick = (frameTime) => {
          const s = voice.speakers.get(id);
          const ts = voice.playback.getOutputTimestamp();
          // What the app drew in this very frame: the mouth for the heard time it used.
          const drawn = window.cyberspace.debug.lastDrawn();
          if (s && Number.isFinite(s.offsetS) && ts.contextTime > 0 && drawn?.frameMs === frameTime) {
            const m = s.mouthAt(drawn.heardS);
            // Wall time at which playback-context time x reaches the ears.
            const ctxToWall = (x) => performance.timeOrigin + ts.performanceTime + (x - ts.contextTime) * 1000;
            const drawnWall = performance.timeOrigin + frameTime + 1000 / 60; // shown at the next vsync
            const soundWall = ctxToWall(m.captureS + s.offsetS);
            const captureWall = m.captureS * 1000 + aMap;
            if (m.level > -50) out.push({ atMs: performance.now() - t0, mouthLatency: drawnWall - captureWall, soundLatency: soundWall - captureWall, offset: drawnWall - soundWall, bufferMs: s.bufferDelayS * 1000, outputMs: (voice.playback.currentTime - ts.contextTime) * 1000 });
          }
          if (performance.now() - t0 < ms) requestAnimationFrame(tick); else resolve();
        };
        // Registered from inside a frame callback, after the app's: it runs after the app drew.
        requestAnimationFrame(() => requestAnimationFrame(tick));
      });
      return out;
    }, { ms: measureMs, aMap });
    const jitter = await B.page.evaluate(() => window.cyberspace.state().peers[0]);
    // Where packets wait: A's capture to A's media worker sending it, the network and relay, B's
    // decoder. Both browsers run on this machine, so their wall clocks agree.
    const sentAt = new Map((await A.page.evaluate(() => window.cyberspace.debug.voice().trace())).sent);
    const tb = await B.page.evaluate(() => window.cyberspace.debug.voice().trace());
    const decodedAt = new Map(tb.decoded);
    if (process.env.VOICE_TRACE_FILE) writeFileSync(process.env.VOICE_TRACE_FILE, JSON.stringify({ decoded: tb.decoded }));
    const legs = { send: [], relay: [], decode: [] };
    for (const [cs, recv] of tb.received) {
      const sent = sentAt.get(cs);
      if (sent === undefined) continue;
      legs.send.push(sent - (aMap + cs / 16 + 20)); // after the packet's last sample was captured
      legs.relay.push(recv - sent);
      if (decodedAt.has(cs)) legs.decode.push(decodedAt.get(cs) - recv);
    }
    const leg = (k) => `${k} p50 ${q(legs[k], 0.5).toFixed(1)} p95 ${q(legs[k], 0.95).toFixed(1)} max ${q(legs[k], 1).toFixed(0)} ms`;
    const a = await A.page.evaluate(() => window.cyberspace.state().audio);
    const b = await B.page.evaluate(() => window.cyberspace.state().audio);
    const all = samples;
    const steady = all.filter((x) => x.atMs >= WARMUP_MS);
    const r = {
      frames: steady.length,
      warmupMs: WARMUP_MS,
      wholeRunMouthP50: q(all.map((x) => x.mouthLatency), 0.5),
      wholeRunMouthP95: q(all.map((x) => x.mouthLatency), 0.95),
      mouthP50: q(steady.map((x) => x.mouthLatency), 0.5),
      mouthP95: q(steady.map((x) => x.mouthLatency), 0.95),
      soundP50: q(steady.map((x) => x.soundLatency), 0.5),
      soundP95: q(steady.map((x) => x.soundLatency), 0.95),
      offsetP95: q(steady.map((x) => Math.abs(x.offset)), 0.95),
      // Where capture-to-sound goes: the fastest transit (capture of a packet's first sample to
      // the packet ready at B's playout worklet), the jitter buffer beyond it, and B's output.
      bufferP50: q(steady.map((x) => x.bufferMs), 0.5),
      bufferP95: q(steady.map((x) => x.bufferMs), 0.95),
      outputP50: q(steady.map((x) => x.outputMs), 0.5),
      fastestP50: q(steady.map((x) => x.soundLatency - x.bufferMs - x.outputMs), 0.5),
      talkingKbps: a.upstreamKbps,
      silentKbps: b.upstreamKbps,
    };
    console.log(`voice: after the first ${(WARMUP_MS / 1000).toFixed(0)} s: capture-to-mouth at B p50 ${r.mouthP50.toFixed(0)} ms p95 ${r.mouthP95.toFixed(0)} ms; capture-to-sound p50 ${r.soundP50.toFixed(0)} ms p95 ${r.soundP95.toFixed(0)} ms; |voice-mouth offset| p95 ${r.offsetP95.toFixed(1)} ms (${r.frames} voiced frames)`);
    console.log(`voice: the whole run, first seconds included: capture-to-mouth p50 ${r.wholeRunMouthP50.toFixed(0)} ms p95 ${r.wholeRunMouthP95.toFixed(0)} ms (${all.length} voiced frames)`);
    console.log(`voice: capture-to-sound = fastest transit p50 ${r.fastestP50.toFixed(0)} ms + jitter buffer p50 ${r.bufferP50.toFixed(0)} ms (p95 ${r.bufferP95.toFixed(0)} ms) + B's output latency p50 ${r.outputP50.toFixed(0)} ms`);
    console.log(`voice: at the end the jitter buffer held ${jitter.playoutDelayMs?.toFixed(0)} ms; transit spread over its window p50 ${jitter.audioStats.transitP50Ms?.toFixed(0)} ms p95 ${jitter.audioStats.transitP95Ms?.toFixed(0)} ms; late ${jitter.audioStats.late}, concealed ${jitter.audioStats.concealed} of ${jitter.audioStats.received} packets; A's encoder ${a.sender.encodeLatencyMs?.toFixed(1)} ms`);
    console.log(`voice: per packet (${legs.relay.length}): A capture -> A sends ${leg('send')}; A sends -> B receives ${leg('relay')}; B receives -> decoded ${leg('decode')}`);
    console.log(`voice: media connections attached: A ${a.mediaAttached}, B ${b.mediaAttached}; A's frames via the main connection ${a.sent.viaMain}, on its media connection ${a.sent.frames}`);
    console.log(`voice: upstream talking ${r.talkingKbps.toFixed(1)} kbit/s, silent ${r.silentKbps.toFixed(2)} kbit/s (WebSocket payloads incl. message headers)`);
    console.log(JSON.stringify({ bench: 'voice-latency', ...r }));
    return r;
  } finally {
    await A.close();
    await B.close();
    await server.close();
    rmSync(dir, { recursive: true, force: true });
  }
}

if (import.meta.url === `file://${process.argv[1]}`) await runVoiceBench();
