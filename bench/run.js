// `npm run bench`: every benchmark, one after another, printing what each measured on this run.
// Pick some with BENCH=relay,render (names below).
import os from 'node:os';

const BENCHES = {
  relay: async () => (await import('./relay/relay.bench.js')).runRelayBench(),
  render: async () => (await import('./render/render.bench.js')).runRenderBench(),
  voice: async () => (await import('./voice-chat/voice-latency.bench.js')).runVoiceBench(),
  'voice-speed': async () => (await import('./voice/speed.bench.js')).runSpeedBench(),
  crowd: async () => (await import('./relay/crowd.bench.js')).runCrowdBench(),
  fanout: async () => (await import('./relay/fanout.bench.js')).runFanoutBench(),
  gaze: async () => { const g = await import('./relay/gaze-bytes.bench.js'); g.printGazeBytes(await g.runGazeBytes()); },
  fit: async () => (await import('./fit/fit.bench.js')).runFitBench(),
  camera: async () => (await import('./camera/camera.bench.js')).runCameraBench(),
  prosody: async () => { const p = await import('./voice/prosody.bench.js'); p.printProsodyBench(await p.runProsodyBench()); },
};

const chosen = (process.env.BENCH ?? Object.keys(BENCHES).join(',')).split(',').filter(Boolean);
console.log(`bench: ${new Date().toISOString()} on ${os.cpus().length} x ${os.cpus()[0]?.model ?? 'cpu'}, ${(os.totalmem() / 2 ** 30).toFixed(0)} GiB, Node ${process.version}, load average ${os.loadavg().map((l) => l.toFixed(2)).join(' ')}`);
for (const name of chosen) {
  if (!BENCHES[name]) {
    console.error(`unknown benchmark ${name}; known: ${Object.keys(BENCHES).join(', ')}`);
    process.exit(2);
  }
  console.log(`\n== ${name}`);
  await BENCHES[name]();
}
