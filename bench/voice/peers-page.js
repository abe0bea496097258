/**
 * Browser side of bench/voice/peers.js: plays each test signal once through one AudioContext into
 * our VoiceCapture (generic and enrolled), HeadAudio, wawa-lipsync and a loudness baseline at the
 * same time, and samples every method's current output every 10 ms.
 * @module bench/voice/peers-page
 */
import { VoiceCapture } from '/web/audio/voice-capture.js';

const OCULUS = { viseme_aa: 'a', viseme_I: 'i', viseme_U: 'u', viseme_E: 'e', viseme_O: 'o', viseme_sil: 'closed', viseme_PP: 'closed' };
const toVowel = (v) => OCULUS[v] ?? 'other';

async function runItem(ctx, item, peers) {
  const buf = await ctx.decodeAudioData(await (await fetch(item.url)).arrayBuffer());
  const src = new AudioBufferSourceNode(ctx, { buffer: buf });
  src.connect(peers.tap);
  src.connect(peers.head);
  src.connect(peers.wawa.analyser);
  src.connect(peers.loud);
  if (item.profile) peers.enrolled.loadProfile(new Uint8Array(item.profile).buffer);
  else peers.enrolled.selectSet(0);
  peers.generic.reset();
  peers.enrolled.reset();
  peers.generic.latest = null;
  peers.enrolled.latest = null;
  await new Promise((r) => setTimeout(r, 50));
  const samples = [];
  const t0 = ctx.currentTime + 0.2;
  src.start(t0);
  const td = new Float32Array(peers.loud.fftSize);
  let last = performance.now();
  await new Promise((resolve) => {
    const tick = () => {
      const now = performance.now();
      peers.headaudio.update(now - last);
      last = now;
      peers.wawa.processAudio();
      peers.loud.getFloatTimeDomainData(td);
      let e = 0;
      for (const v of td) e += v * v;
      const rmsDb = 10 * Math.log10(e / td.length + 1e-12);
      const head = Object.entries(peers.headValues).sort((a, b) => b[1] - a[1])[0];
      samples.push({
        t: ctx.currentTime - t0,
        generic: peers.generic.latest?.vowel ?? 'closed',
        enrolled: peers.enrolled.latest?.vowel ?? 'closed',
        headaudio: head && head[1] > 0.2 ? toVowel(head[0]) : 'closed',
        wawa: toVowel(peers.wawa.viseme),
        loudness: rmsDb > -40 ? 'a' : 'closed',
      });
      if (ctx.currentTime - t0 > buf.duration + 0.3) resolve();
      else setTimeout(tick, 10);
    };
    tick();
  });
  src.disconnect();
  return samples;
}

window.runPeers = async (items, headModelUrl, hop = 512, onset = true) => {
  const ctx = new AudioContext({ sampleRate: 48000 });
  await ctx.resume();
  const { HeadAudio } = await import('/peers/@met4citizen/headaudio/dist/headaudio.min.mjs');
  const { Lipsync } = await import('/peers/wawa-lipsync/dist/wawa-lipsync.es.js');
  await ctx.audioWorklet.addModule('/peers/@met4citizen/headaudio/dist/headworklet.min.mjs');
  const head = new HeadAudio(ctx, { processorOptions: {}, parameterData: { vadGateActiveDb: -40, vadGateInactiveDb: -60 } });
  await head.loadModel(headModelUrl);
  const headValues = {};
  head.onvalue = (k, v) => { headValues[k] = v; };
  // wawa-lipsync makes its own context; point it at an analyser in ours instead.
  const wawa = new Lipsync({ fftSize: 2048, historySize: 10 });
  wawa.audioContext.close();
  wawa.audioContext = ctx;
  wawa.analyser = ctx.createAnalyser();
  wawa.analyser.fftSize = 2048;
  wawa.dataArray = new Uint8Array(wawa.analyser.frequencyBinCount);
  wawa.sampleRate = ctx.sampleRate;
  wawa.binWidth = ctx.sampleRate / 2048;
  const loud = ctx.createAnalyser();
  loud.fftSize = 1024;
  // Our two analysers take the signal straight from a gain node, as the peers do.
  const tap = new GainNode(ctx);
  const generic = new VoiceCapture({ audioContext: ctx, hop, onset });
  const enrolled = new VoiceCapture({ audioContext: ctx, hop, onset });
  await generic.start({ sourceNode: tap });
  await enrolled.start({ sourceNode: tap });
  const peers = { head, headaudio: head, headValues, wawa, loud, generic, enrolled, tap };
  const out = [];
  for (const item of items) out.push(await runItem(ctx, item, peers));
  return out;
};
window.peersReady = true;
