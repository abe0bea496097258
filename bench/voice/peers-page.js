/**
 * Browser side of bench/voice/peers.js: plays each test signal once through one AudioContext into
 * the peers (HeadAudio, wawa-lipsync, a loudness baseline, and wLipSync where the item carries a
 * calibrated profile) and, unless told not to, our VoiceCapture (generic and enrolled), all at the
 * same time, and samples every method's current output every 10 ms.
 * Also computes wLipSync's own MFCCs (its wasm, run here on the browser-decoded 48 kHz signal, as
 * its worklet would see it) for calibration: window.wlipsyncMfccs.
 * @module bench/voice/peers-page
 */
const OCULUS = { viseme_aa: 'a', viseme_I: 'i', viseme_U: 'u', viseme_E: 'e', viseme_O: 'o', viseme_sil: 'closed', viseme_PP: 'closed' };
const toVowel = (v) => OCULUS[v] ?? 'other';
const WL = '/peers/wlipsync/dist/';
const RATE = 48000;

async function runItem(ctx, item, peers) {
  const buf = await ctx.decodeAudioData(await (await fetch(item.url)).arrayBuffer());
  const src = new AudioBufferSourceNode(ctx, { buffer: buf });
  src.connect(peers.head);
  src.connect(peers.wawa.analyser);
  src.connect(peers.loud);
  if (peers.ours) {
    src.connect(peers.tap);
    if (item.profile) peers.enrolled.loadProfile(new Uint8Array(item.profile).buffer);
    else peers.enrolled.selectSet(0);
    peers.generic.reset();
    peers.enrolled.reset();
    peers.generic.latest = null;
    peers.enrolled.latest = null;
  }
  // A fresh wLipSync node per item: its profile travels in the processor's options.
  const wl = item.wlProfile ? await peers.createWLipSyncNode(ctx, item.wlProfile) : null;
  if (wl) src.connect(wl);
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
      const s = {
        t: ctx.currentTime - t0,
        headaudio: head && head[1] > 0.2 ? toVowel(head[0]) : 'closed',
        wawa: toVowel(peers.wawa.viseme),
        loudness: rmsDb > -40 ? 'a' : 'closed',
      };
      if (peers.ours) {
        s.generic = peers.generic.latest?.vowel ?? 'closed';
        s.enrolled = peers.enrolled.latest?.vowel ?? 'closed';
      }
      if (wl) {
        // Raw state: the heaviest (smoothed) phoneme weight and the shown level, volume x weight.
        let name = null;
        let w = -1;
        for (const [k, v] of Object.entries(wl.weights)) if (v > w) { w = v; name = k; }
        s.wlName = name;
        s.wlLevel = Math.max(0, w) * wl.volume;
      }
      samples.push(s);
      if (ctx.currentTime - t0 > buf.duration + 0.3) resolve();
      else setTimeout(tick, 10);
    };
    tick();
  });
  src.disconnect();
  if (wl) { wl.disconnect(); wl.port.close(); }
  return samples;
}

/**
 * wLipSync's MFCCs (12 coefficients, its wasm and its settings) of the 1024-sample (16 kHz)
 * windows ending at the given times of one WAV, decoded and resampled to 48 kHz by the browser.
 * The profile is loaded with 12 entries so that execute() fills all 12 coefficients (1.3.1 fills
 * only as many as the profile has entries).
 * @param {string} url
 * @param {Record<string, number[]>} times window end times (s) per phoneme name
 * @param {{targetSampleRate:number, sampleCount:number, melFilterBankChannels:number, compareMethod:number}} p
 * @returns {Promise<Record<string, number[][]>>}
 */
window.wlipsyncMfccs = async (url, times, p) => {
  const octx = new OfflineAudioContext({ numberOfChannels: 1, length: 1, sampleRate: RATE });
  const x = (await octx.decodeAudioData(await (await fetch(url)).arrayBuffer())).getChannelData(0);
  const memory = new WebAssembly.Memory({ initial: 4 });
  const { instance } = await WebAssembly.instantiate(await (await fetch(`${WL}wlipsync.wasm`)).arrayBuffer(), { env: { memory } });
  const w = instance.exports;
  w.load_profile(p.targetSampleRate, p.sampleCount, p.melFilterBankChannels, p.compareMethod, 12, 1, 0);
  w.precompute_profile();
  w.set_input(RATE);
  const size = w.get_input_buffer_size();
  const out = {};
  for (const [name, ts] of Object.entries(times)) {
    out[name] = ts.map((t) => {
      const ring = new Float32Array(memory.buffer, w.get_input_buffer(), size);
      const end = Math.round(t * RATE);
      // Write position 0: the newest sample sits at size - 1, as in the worklet's ring.
      for (let k = 0; k < size; k++) ring[size - 1 - k] = end - 1 - k >= 0 && end - 1 - k < x.length ? x[end - 1 - k] : 0;
      w.execute(0);
      return Array.from(new Float32Array(memory.buffer, w.mfccOut.value, 12));
    });
  }
  return out;
};

window.runPeers = async (items, headModelUrl, hop = 512, onset = true, { ours = true } = {}) => {
  const ctx = new AudioContext({ sampleRate: RATE });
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
  const peers = { head, headaudio: head, headValues, wawa, loud, ours };
  if (items.some((it) => it.wlProfile)) peers.createWLipSyncNode = (await import(`${WL}wlipsync-single.js`)).createWLipSyncNode;
  if (ours) {
    // Our two analysers take the signal straight from a gain node, as the peers do.
    const { VoiceCapture } = await import('/web/audio/voice-capture.js');
    peers.tap = new GainNode(ctx);
    peers.generic = new VoiceCapture({ audioContext: ctx, hop, onset });
    peers.enrolled = new VoiceCapture({ audioContext: ctx, hop, onset });
    await peers.generic.start({ sourceNode: peers.tap });
    await peers.enrolled.start({ sourceNode: peers.tap });
  }
  const out = [];
  for (const item of items) out.push(await runItem(ctx, item, peers));
  await ctx.close();
  return out;
};
window.peersReady = true;
