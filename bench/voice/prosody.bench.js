// How well the prosody features (protocol/prosody.js, issue 19) measure what they claim, on
// voices whose pitch and syllables are known, analysed as in the browser (the wasm voice core's
// frames, 16 ms apart, each with the pitch tracker's estimate: tools/lipsync/prosody-frames.js).
//
//   node bench/voice/prosody.bench.js [--json FILE]      (also BENCH=prosody npm run bench)
//
// 1. Pitch: sustained vowels of the evaluation formant synthesiser (70-480 Hz, 16/44.1/48 kHz),
//    and MBROLA utterances (real speakers' diphones resynthesised at the pitch we give, 12 per
//    voice, the development and evaluation voices of bench/voice/mbrola.js; skipped when MBROLA is
//    not installed): gross errors (more than 20 % off, or no pitch in a vowel's middle) and the
//    median error in cents, over the middle 60 % of every vowel.
// 2. Syllables: nuclei found against the vowels there are, on the MBROLA utterances (a hiatus,
//    two vowels side by side, is one level peak: counted apart) and on real recordings (the
//    Asterisk prompts' number, weekday and month words without diphthongs, syllables = vowel
//    letters; installed by scripts/setup.sh --test).
// 3. Stress and liveliness: the syllable trains of bench/voice/prosody-speech.js (lively vs
//    monotone at the same level) and MBROLA utterances made lively (every third vowel 5
//    semitones up and 4 dB louder) or monotone (one pitch): stresses per second, pitch range,
//    liveliness.
// 4. Cost: microseconds per pitch estimate and per tracked frame (Node, this machine).
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { prosodyFrames } from '../../tools/lipsync/prosody-frames.js';
import { createCore } from '../../tools/lipsync/analysis.js';
import { PitchTracker, ProsodyTracker, semitones } from '../../protocol/prosody.js';
import { mulberry32, vowel } from './formant-synth.js';
import { syllableTrain, withSilence } from './prosody-speech.js';
import { ASTERISK_WORDS, REAL_VOICES, trimSilence, wordVowels } from './corpora.js';
import { parseWav } from '../../tools/lipsync/wav.js';

const median = (a) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[s.length >> 1] : NaN; };
const pct = (k, n) => (n ? (100 * k) / n : NaN);

function track(frames) {
  const tr = new ProsodyTracker();
  const nuclei = [];
  const live = [];
  for (const f of frames) {
    tr.push(f);
    nuclei.push(...tr.takeNuclei());
    live.push(tr.summary(f.t).liveliness);
  }
  return { tr, nuclei, summary: tr.summary(), meanLiveliness: live.reduce((a, b) => a + b, 0) / Math.max(1, live.length) };
}

/** 1a: sustained synthetic vowels. */
function synthPitch() {
  const rows = [];
  for (const rateHz of [16000, 44100, 48000]) {
    let n = 0;
    let gross = 0;
    const err = [];
    for (const f0 of [70, 85, 100, 120, 140, 170, 200, 240, 280, 330, 400, 480]) {
      for (const [k, fm] of [[730, 1090, 2440], [530, 1840, 2480], [270, 2290, 3010], [570, 840, 2410], [300, 870, 2240]].entries()) {
        const x = vowel({ rateHz, seconds: 0.6, f0, formants: fm, rand: mulberry32(f0 * 11 + k) });
        const p = new PitchTracker(rateHz);
        let pushed = 0;
        for (let t = 0.1; t <= 0.5; t += 0.016) {
          const until = Math.round((t + 0.048) * rateHz);
          p.push(x.subarray(pushed, until));
          pushed = until;
          const r = p.at(t);
          n++;
          const c = r.f0Hz > 0 ? 1200 * Math.log2(r.f0Hz / f0) : Infinity;
          if (!(Math.abs(c) < 1200 * Math.log2(1.2))) gross++;
          else err.push(Math.abs(c));
        }
      }
    }
    rows.push({ set: `formant synth, ${rateHz} Hz`, frames: n, grossPct: pct(gross, n), medianCents: median(err) });
  }
  return rows;
}

/** MBROLA's pitch at time t of a phone list: linear between the pitch points. */
function mbrolaPitch(phones) {
  const pts = [];
  let t = 0;
  for (const p of phones) {
    for (const [q, f] of p.pitch ?? []) pts.push([(t + (q / 100) * p.ms) / 1000, f]);
    t += p.ms;
  }
  return (ts) => {
    if (ts <= pts[0][0]) return pts[0][1];
    for (let i = 1; i < pts.length; i++) if (ts <= pts[i][0]) return pts[i - 1][1] + ((pts[i][1] - pts[i - 1][1]) * (ts - pts[i - 1][0])) / (pts[i][0] - pts[i - 1][0]);
    return pts[pts.length - 1][1];
  };
}

async function mbrolaSets() {
  let m;
  try {
    m = await import('./mbrola.js');
    if (!existsSync(m.MBROLA_BIN)) return null;
  } catch { return null; }
  return m;
}

/** 1b, 2a, 3b: MBROLA utterances. */
async function mbrolaRows(cores) {
  const m = await mbrolaSets();
  if (!m) return { skipped: 'MBROLA not installed (node bench/voice/mbrola.js installs it)' };
  const pitch = { n: 0, gross: 0, err: [] };
  const syl = { vowels: 0, hiatus: 0, nuclei: 0, utterances: 0, exact: 0 };
  const styles = { lively: { stresses: 0, speechS: 0, range: [], live: [] }, monotone: { stresses: 0, speechS: 0, range: [], live: [] } };
  const voices = m.MBROLA_VOICES.filter((v) => existsSync(path.join(m.MBROLA_DIR, 'root', 'usr', 'share', 'mbrola', v.voice, v.voice)));
  const core = (rate) => cores.get(rate) ?? cores.set(rate, createCore(rate)).get(rate);
  for (const v of voices) {
    const plans = m.utterancePlans(v, 12, 1);
    const isVowel = (p) => Object.values(v.vowels).includes(p);
    for (const plan of plans) {
      const { samples } = m.synthPlan(v, plan.phones);
      const frames = prosodyFrames(samples, v.rateHz, { core: core(v.rateHz) });
      const truth = mbrolaPitch(plan.phones);
      // pitch over the middle 60 % of each vowel
      let t = 0;
      const spans = [];
      plan.phones.forEach((p, i) => {
        if (isVowel(p.phone)) spans.push([(t + 0.2 * p.ms) / 1000, (t + 0.8 * p.ms) / 1000, i]);
        t += p.ms;
      });
      for (const f of frames) {
        if (!spans.some(([a, b]) => f.t >= a && f.t <= b)) continue;
        pitch.n++;
        const c = f.f0Hz > 0 ? 1200 * Math.log2(f.f0Hz / truth(f.t)) : Infinity;
        if (!(Math.abs(c) < 1200 * Math.log2(1.2))) pitch.gross++;
        else pitch.err.push(Math.abs(c));
      }
      // syllables: vowels, and vowels right after a vowel (hiatus)
      const vowels = plan.phones.filter((p) => isVowel(p.phone)).length;
      const hiatus = plan.phones.filter((p, i) => i > 0 && isVowel(p.phone) && isVowel(plan.phones[i - 1].phone)).length;
      const { nuclei } = track(frames);
      syl.vowels += vowels;
      syl.hiatus += hiatus;
      syl.nuclei += nuclei.length;
      syl.utterances++;
      if (nuclei.length === vowels - hiatus) syl.exact++;
    }
    // Lively and monotone versions of the same utterances, joined: pitch and level changed.
    for (const style of ['lively', 'monotone']) {
      const parts = [];
      for (const plan of plans) {
        let k = 0;
        const spans = [];
        let t = 0;
        const phones = plan.phones.map((p) => {
          const q = { ...p };
          if (p.pitch) {
            const stressed = isVowel(p.phone) && k++ % 3 === 1;
            q.pitch = style === 'monotone' ? [[50, v.f0]] : p.pitch.map(([a, f]) => [a, stressed ? f * 2 ** (5 / 12) : f]);
            if (style === 'lively' && stressed) spans.push([t, t + p.ms]);
          }
          t += p.ms;
          return q;
        });
        const { samples } = m.synthPlan(v, phones);
        // 4 dB louder on the stressed vowels (10 ms ramps)
        for (const [a, b] of spans) {
          const i0 = Math.round((a / 1000) * v.rateHz);
          const i1 = Math.round((b / 1000) * v.rateHz);
          const ramp = Math.round(0.01 * v.rateHz);
          for (let i = i0; i < i1 && i < samples.length; i++) {
            const w = Math.min(1, (i - i0) / ramp, (i1 - i) / ramp);
            samples[i] *= 1 + (10 ** (4 / 20) - 1) * w;
          }
        }
        parts.push(samples);
      }
      const x = withSilence(parts, 0);
      // the same RMS for both styles of one voice
      let e = 0;
      for (const s of x) e += s * s;
      const g = 10 ** (-22 / 20) / Math.sqrt(e / x.length);
      for (let i = 0; i < x.length; i++) x[i] *= g;
      const r = track(prosodyFrames(x, v.rateHz, { core: core(v.rateHz) }));
      const st = styles[style];
      st.stresses += r.summary.stresses;
      st.speechS += r.tr.speech.length ? x.length / v.rateHz : 0;
      st.range.push(r.summary.rangeSt);
      st.live.push(r.meanLiveliness);
    }
  }
  return {
    voices: voices.length,
    pitch: { frames: pitch.n, grossPct: pct(pitch.gross, pitch.n), medianCents: median(pitch.err) },
    syllables: { ...syl, foundPct: pct(syl.nuclei, syl.vowels), foundOfPeaksPct: pct(syl.nuclei, syl.vowels - syl.hiatus), exactPct: pct(syl.exact, syl.utterances) },
    styles: Object.fromEntries(Object.entries(styles).map(([k, s]) => [k, { stressesPerS: s.stresses / s.speechS, medianRangeSt: median(s.range), medianLiveliness: median(s.live) }])),
  };
}

/** 2b: real recordings, syllables = vowel letters of words without diphthongs. */
function asteriskRows(cores) {
  const rows = [];
  for (const rv of REAL_VOICES.filter((r) => r.words)) {
    const dir = path.join('/usr/share/asterisk/sounds', rv.voice, 'digits');
    if (!existsSync(dir)) continue;
    let words = 0;
    let exact = 0;
    let vowels = 0;
    let nuclei = 0;
    const f0 = [];
    for (const [name, word] of Object.entries(ASTERISK_WORDS[rv.words])) {
      const v = wordVowels(word);
      const file = path.join(dir, `${name}.wav`);
      if (!v || !existsSync(file)) continue;
      const w = parseWav(new Uint8Array(readFileSync(file)));
      const x = withSilence([trimSilence(w.samples, w.sampleRateHz)], Math.round(0.3 * w.sampleRateHz));
      const core = cores.get(w.sampleRateHz) ?? cores.set(w.sampleRateHz, createCore(w.sampleRateHz)).get(w.sampleRateHz);
      const frames = prosodyFrames(x, w.sampleRateHz, { core });
      const r = track(frames);
      words++;
      vowels += v.length;
      nuclei += r.nuclei.length;
      if (r.nuclei.length === v.length) exact++;
      for (const f of frames) if (f.f0Hz > 0) f0.push(f.f0Hz);
    }
    rows.push({ voice: rv.voice, words, syllables: vowels, nuclei, exactPct: pct(exact, words), foundPct: pct(nuclei, vowels), medianF0Hz: median(f0) });
  }
  return rows;
}

/** 3a: the syllable trains. */
function trainRows(cores) {
  const rows = [];
  const core = cores.get(16000) ?? cores.set(16000, createCore(16000)).get(16000);
  for (const f0Hz of [110, 220]) {
    for (const style of ['lively', 'monotone']) {
      const u = syllableTrain({ style, f0Hz, syllables: 48 });
      const r = track(prosodyFrames(withSilence([u.samples], 8000), 16000, { core }));
      const stressed = u.syllables.filter((s) => s.stressed).length;
      const hits = r.nuclei.filter((n, i) => n.stressed && u.syllables[i]?.stressed).length;
      const falseStress = r.nuclei.filter((n, i) => n.stressed && !u.syllables[i]?.stressed).length;
      rows.push({ set: `train ${style} ${f0Hz} Hz`, syllables: u.syllables.length, nuclei: r.nuclei.length, stressed, hits, falseStress, rangeSt: r.summary.rangeSt, rateHz: r.summary.rateHz, meanLiveliness: r.meanLiveliness });
    }
  }
  return rows;
}

/** 4: cost. */
export function prosodyCost() {
  const u = syllableTrain({ style: 'lively', syllables: 40 });
  const out = {};
  for (const rateHz of [16000, 48000]) {
    const x = rateHz === 16000 ? u.samples : Float32Array.from({ length: u.samples.length * 3 }, (_, i) => u.samples[Math.floor(i / 3)]);
    const times = [];
    for (let rep = 0; rep < 3; rep++) {
      const p = new PitchTracker(rateHz);
      const step = Math.round(0.016 * rateHz);
      const t0 = performance.now();
      let n = 0;
      for (let i = 0; i + step <= x.length; i += step) {
        p.push(x.subarray(i, i + step));
        p.at((i + step) / rateHz - 0.048);
        n++;
      }
      times.push(((performance.now() - t0) * 1000) / n);
    }
    out[`pitchUsPerFrame${rateHz}`] = Math.min(...times);
  }
  // the wasm voice core on the same signal, in the same run (the machine's load is shared)
  const core = createCore(16000);
  const coreTimes = [];
  for (let rep = 0; rep < 3; rep++) {
    core.reset();
    let n = 0;
    const t0 = performance.now();
    for (let i = 0; i < u.samples.length; i += 128) core.push(u.samples.subarray(i, i + 128), () => { n++; });
    coreTimes.push(((performance.now() - t0) * 1000) / n);
  }
  core.destroy();
  out.coreUsPerFrame16000 = Math.min(...coreTimes);
  const frames = [];
  for (let i = 0; i < 4000; i++) frames.push({ t: i * 0.016, levelDb: -20 - 10 * Math.abs(Math.sin(i / 4)), f0Hz: 120 * 2 ** (Math.sin(i / 20) / 3) });
  const times = [];
  for (let rep = 0; rep < 3; rep++) {
    const tr = new ProsodyTracker();
    const t0 = performance.now();
    for (const f of frames) { tr.push(f); tr.summary(f.t); }
    times.push(((performance.now() - t0) * 1000) / frames.length);
  }
  out.trackerUsPerFrame = Math.min(...times);
  return out;
}

export async function runProsodyBench() {
  const cores = new Map();
  try {
    return { date: new Date().toISOString().slice(0, 10), synthPitch: synthPitch(), trains: trainRows(cores), mbrola: await mbrolaRows(cores), asterisk: asteriskRows(cores), cost: prosodyCost() };
  } finally {
    for (const c of cores.values()) c.destroy();
  }
}

/** Prints one run as docs/prosody.md shows it. */
export function printProsodyBench(r) {
  const f = (x, d = 1) => (Number.isFinite(x) ? x.toFixed(d) : '-');
  console.log(`prosody bench ${r.date}`);
  console.log('pitch (gross error: > 20 % off or none; median |error| of the rest):');
  for (const p of r.synthPitch) console.log(`  ${p.set}: ${p.frames} frames, gross ${f(p.grossPct, 2)} %, median ${f(p.medianCents)} cents`);
  if (r.mbrola.skipped) console.log(`  MBROLA: ${r.mbrola.skipped}`);
  else {
    const m = r.mbrola;
    console.log(`  MBROLA, ${m.voices} voices x 12 utterances (vowel middles): ${m.pitch.frames} frames, gross ${f(m.pitch.grossPct, 2)} %, median ${f(m.pitch.medianCents)} cents`);
    console.log(`syllables: MBROLA ${m.syllables.nuclei} nuclei for ${m.syllables.vowels} vowels (${f(m.syllables.foundPct)} %; ${m.syllables.hiatus} of them in hiatus: ${f(m.syllables.foundOfPeaksPct)} % of the others); count exact in ${f(m.syllables.exactPct)} % of ${m.syllables.utterances} utterances`);
    for (const [k, s] of Object.entries(m.styles)) console.log(`  MBROLA ${k}: ${f(s.stressesPerS, 2)} stresses/s, pitch range ${f(s.medianRangeSt)} st, liveliness ${f(s.medianLiveliness, 2)} (medians over voices)`);
  }
  for (const a of r.asterisk) console.log(`  real words ${a.voice}: ${a.nuclei} nuclei for ${a.syllables} syllables in ${a.words} words (${f(a.foundPct)} %), count exact in ${f(a.exactPct)} % of words; median F0 ${f(a.medianF0Hz, 0)} Hz`);
  console.log('syllable trains (4 syllables/s, 48 syllables, every third stressed when lively):');
  for (const t of r.trains) console.log(`  ${t.set}: ${t.nuclei}/${t.syllables} nuclei, stresses ${t.hits}/${t.stressed} found, ${t.falseStress} false; range ${f(t.rangeSt)} st, rate ${f(t.rateHz, 2)}/s, liveliness ${f(t.meanLiveliness, 2)}`);
  console.log(`cost (Node, best of 3): pitch ${f(r.cost.pitchUsPerFrame16000)} µs a frame at 16 kHz, ${f(r.cost.pitchUsPerFrame48000)} µs at 48 kHz (the wasm core, same run: ${f(r.cost.coreUsPerFrame16000)} µs a frame at 16 kHz); tracker with a summary every frame ${f(r.cost.trackerUsPerFrame, 2)} µs a frame`);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const r = await runProsodyBench();
  printProsodyBench(r);
  const i = process.argv.indexOf('--json');
  if (i > 0) writeFileSync(process.argv[i + 1], `${JSON.stringify(r, null, 2)}\n`);
}
