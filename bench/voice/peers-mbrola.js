/**
 * The peers on the MBROLA voices (bench/voice/mbrola.js), scored with the rules of
 * bench/voice/eval-mbrola.js: wLipSync 1.3.1 calibrated on each voice's enrolment, HeadAudio,
 * wawa-lipsync and the loudness baseline, all in one headless Chromium page
 * (bench/voice/peers-page.js), in real time, sampled every 10 ms of AudioContext time.
 *
 * Scoring: each 10 ms sample is a frame centred at its AudioContext time (from the start of the
 * test audio): frameLabelsFromPhones labels it (a vowel more than 20 ms from both of its phone
 * boundaries; closed where its +-16 ms window lies in a pause 20 ms clear of it; consonants not
 * scored). A bilabial (m b p) counts as closed when some sample inside it shows 'closed' (the
 * peers give no lip gap, so "nearly closed" is 'closed' itself).
 *
 * wLipSync calibration (uLipSync's calibration, done on the enrolment recording instead of live):
 * - Profile settings of uLipSync's shipped sample profiles and wLipSync's example profile:
 *   16 kHz, 1024 samples, 30 mel channels, 12 MFCCs, cosine similarity, no standardisation,
 *   12 calibration frames per phoneme ({@link WLIPSYNC_PROFILE}).
 * - Segmentation by silence alone (no labels, {@link segmentEnrolment}): 10 ms frames, voiced
 *   where the level is within 30 dB of the loudest frame (and above -60 dBFS), gaps up to 50 ms
 *   bridged, runs of 200 ms or more; the five longest in time order are a i u e o. Pauses: all
 *   time at least 50 ms away from every voiced run.
 * - 12 MFCC windows per vowel, evenly spaced over the middle 60 % of its run; 12 for silence
 *   ('-', as in uLipSync's male sample profile), evenly spaced over the pauses
 *   ({@link calibrationTimes}). The MFCCs are wLipSync's own: its wasm's execute() in the page,
 *   on the enrolment as the browser decodes it to 48 kHz (what its worklet sees), 12 coefficients.
 * - wlipsync@1.3.1 copies only as many cepstral coefficients into its live MFCC as the profile
 *   has entries (main.c loops to profile.mfccCount, not MFCC_NUM), so a six-entry profile would
 *   compare six live coefficients with twelve template ones. Every template is therefore listed
 *   twice (12 entries, as in the shipped samples): the argmax is unchanged and all 12 are live.
 * - Output per sample: the phoneme with the heaviest (smoothed) weight, mapped A I U E O -> a i u
 *   e o; closed when it is '-' or its shown level (node.volume x its weight; volume is wLipSync's
 *   own 0..1 from its -2.5..-1.5 log10 RMS range) is under 0.2, HeadAudio's threshold in the page.
 *   Node defaults otherwise (smoothness 0.05, blockSize 512).
 *
 * Latency: the main table scores each sample at its own time, as the rules say, so a system's
 * output delay (analysis window, smoothing) counts against it; our systems in eval-mbrola.js are
 * scored at their frames' centres, with no such delay. A second table therefore shifts each
 * system's samples back by a fixed lag ({@link DEV_LAGS_MS}), chosen once on the dev half (the
 * lag, 0-250 ms in 10 ms steps, with the best pooled vowel-frame accuracy; `lagSweep`), never on
 * the evaluation half; on the dev half the sweep is printed again.
 *
 * CLI: `node bench/voice/peers.js --mbrola [--split dev|eval] [--seconds N] [--compare cosine|l2|l1]`
 * (or this file directly); writes bench/artifacts/voice-peers-mbrola.json (no audio: the MBROLA
 * voices' licence is non-commercial; the WAVs are served from memory).
 * @module bench/voice/peers-mbrola
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { encodeWav } from '../../tools/lipsync/wav.js';
import { SCORE_OUTPUTS as OUTS, VOWELS, emptyScore, mbrolaCorpus, scoreItem } from './mbrola.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
/** Where the run's figures go (bench/artifacts is git-ignored). */
export const ARTIFACT = path.join(ROOT, 'bench', 'artifacts', 'voice-peers-mbrola.json');
/** The raw 10 ms samples of the last run per split (git-ignored, no audio), for diagnostics. */
export const SAMPLES_DIR = path.join(ROOT, 'var', 'peers-mbrola');

/** wLipSync profile settings (uLipSync's shipped sample profiles). compareMethod 2 = cosine. */
export const WLIPSYNC_PROFILE = Object.freeze({
  mfccNum: 12, mfccDataCount: 12, melFilterBankChannels: 30, targetSampleRate: 16000, sampleCount: 1024, useStandardization: false, compareMethod: 2,
});
/** Profile phoneme names, our vowels' order, then uLipSync's silence. */
export const WL_NAMES = Object.freeze(['A', 'I', 'U', 'E', 'O', '-']);
const WL_TO_VOWEL = { A: 'a', I: 'i', U: 'u', E: 'e', O: 'o', '-': 'closed' };
/** Shown level (volume x weight) under which wLipSync's mouth counts as closed. */
export const WL_CLOSED_LEVEL = 0.2;
const COMPARE = { l1: 0, l2: 1, cosine: 2 };

/** Systems, in table order; `title` as in the table. */
export const PEER_SYSTEMS = Object.freeze([
  { key: 'wlipsync', title: 'wLipSync 1.3.1, calibrated on the enrolment' },
  { key: 'headaudio', title: 'HeadAudio 0.1.0 (model-en-mixed)' },
  { key: 'wawa', title: 'wawa-lipsync 0.0.2' },
  { key: 'loudness', title: 'loudness (a above -40 dBFS, else closed)' },
]);

/**
 * Output delay (ms) per system for the latency-aligned table: chosen on the dev half, first 12 s
 * per voice, cosine profiles (node bench/voice/peers.js --mbrola --split dev --seconds 12), by
 * {@link lagSweep}. Fixed: never changed after looking at the evaluation half.
 */
export const DEV_LAGS_MS = Object.freeze({ wlipsync: 80, headaudio: 110, wawa: 190, loudness: 20 });

/**
 * Finds the five sustained vowels (a i u e o, in order) and the pauses of an enrolment recording
 * by its level alone (see the module header).
 * @param {Float32Array} samples
 * @param {number} rateHz
 * @param {{frameS?: number, rangeDb?: number, floorDb?: number, gapS?: number, minS?: number, guardS?: number}} [opts]
 * @returns {{vowels: {start: number, end: number}[], pauses: {start: number, end: number}[]}} seconds
 * @throws {Error} when fewer than five voiced runs are found
 */
export function segmentEnrolment(samples, rateHz, { frameS = 0.01, rangeDb = 30, floorDb = -60, gapS = 0.05, minS = 0.2, guardS = 0.05 } = {}) {
  const n = Math.round(frameS * rateHz);
  const frames = Math.floor(samples.length / n);
  const db = new Float64Array(frames);
  for (let f = 0; f < frames; f++) {
    let e = 0;
    for (let i = f * n; i < (f + 1) * n; i++) e += samples[i] * samples[i];
    db[f] = 10 * Math.log10(e / n + 1e-12);
  }
  const thr = Math.max(floorDb, Math.max(...db) - rangeDb);
  const runs = [];
  for (let f = 0; f < frames; f++) {
    if (db[f] < thr) continue;
    const last = runs[runs.length - 1];
    if (last && f - last.b <= Math.round(gapS / frameS)) last.b = f + 1;
    else runs.push({ a: f, b: f + 1 });
  }
  const all = runs.map((r) => ({ start: r.a * frameS, end: r.b * frameS }));
  const long = all.filter((r) => r.end - r.start >= minS - 1e-9);
  if (long.length < 5) throw new Error(`enrolment: expected 5 voiced runs (a i u e o), found ${long.length}`);
  const vowels = [...long].sort((x, y) => (y.end - y.start) - (x.end - x.start) || x.start - y.start).slice(0, 5).sort((x, y) => x.start - y.start);
  const pauses = [];
  let at = 0;
  for (const r of all) {
    if (r.start - guardS > at) pauses.push({ start: at, end: r.start - guardS });
    at = Math.max(at, r.end + guardS);
  }
  const dur = frames * frameS;
  if (dur > at) pauses.push({ start: at, end: dur });
  return { vowels, pauses };
}

/** `count` points evenly spaced (centres of equal parts) over the union of intervals [a, b]. */
function spread(intervals, count) {
  const ok = intervals.filter(([a, b]) => b > a);
  const total = ok.reduce((s, [a, b]) => s + b - a, 0);
  if (!(total > 0)) return [];
  return Array.from({ length: count }, (_, k) => {
    let x = ((k + 0.5) / count) * total;
    for (const [a, b] of ok) {
      if (x <= b - a) return a + x;
      x -= b - a;
    }
    return ok[ok.length - 1][1];
  });
}

/**
 * End times (s) of the MFCC windows that calibrate each profile phoneme: per vowel, `count`
 * windows evenly spaced so that each window lies in the middle 60 % of the vowel's run (all of
 * the run when that is too short); for '-', `count` windows lying wholly in the pauses.
 * @param {ReturnType<typeof segmentEnrolment>} seg
 * @param {{count?: number, windowS?: number}} [opts] windowS: the MFCC window (1024 / 16 kHz)
 * @returns {Record<string, number[]>} keyed by {@link WL_NAMES}
 */
export function calibrationTimes(seg, { count = WLIPSYNC_PROFILE.mfccDataCount, windowS = WLIPSYNC_PROFILE.sampleCount / WLIPSYNC_PROFILE.targetSampleRate } = {}) {
  const out = {};
  seg.vowels.forEach((v, i) => {
    const len = v.end - v.start;
    let a = v.start + 0.2 * len + windowS;
    let b = v.end - 0.2 * len;
    if (b <= a) { a = Math.min(v.start + windowS, v.end); b = v.end; }
    out[WL_NAMES[i]] = b > a ? spread([[a, b]], count) : Array(count).fill(b);
  });
  out['-'] = spread(seg.pauses.map((p) => [p.start + windowS, p.end]), count);
  return out;
}

/**
 * A wLipSync profile (its JSON form) from calibration MFCCs; each template listed twice, so that
 * wlipsync@1.3.1 computes all 12 live coefficients (see the module header).
 * @param {Record<string, number[][]>} mfccs per name of {@link WL_NAMES}, `mfccDataCount` frames of 12
 * @param {object} [settings] profile settings, {@link WLIPSYNC_PROFILE} by default
 * @returns {object} a Profile for createWLipSyncNode
 */
export function wlipsyncProfile(mfccs, settings = WLIPSYNC_PROFILE) {
  const entries = WL_NAMES.filter((name) => mfccs[name]?.length).map((name) => {
    const list = mfccs[name].slice(0, settings.mfccDataCount);
    if (list.length !== settings.mfccDataCount) throw new Error(`wLipSync profile: ${name} has ${list.length} frames, needs ${settings.mfccDataCount}`);
    for (const m of list) if (m.length !== 12 || !m.every(Number.isFinite)) throw new Error(`wLipSync profile: ${name} has a bad MFCC`);
    return { name, mfccCalibrationDataList: list.map((m) => ({ array: Array.from(m) })) };
  });
  return { ...settings, mfccs: [...entries, ...entries.map((e) => ({ ...e }))] };
}

/**
 * The scored output of one wLipSync sample from the page ({wlName, wlLevel}).
 * @param {{wlName?: string|null, wlLevel?: number}} s
 * @returns {string} a i u e o, 'closed' or 'other'
 */
export function wlipsyncVowel(s) {
  if (!s.wlName || !(s.wlLevel >= WL_CLOSED_LEVEL)) return 'closed';
  return WL_TO_VOWEL[s.wlName] ?? 'other';
}

/** An empty score record. */
/**
 * Scores one system's outputs on one item: mbrola.js `scoreItem` (the rules of eval-mbrola.js);
 * the peers have no mouth to measure, so a bilabial is closed only by a closed output.
 * @param {{t: number, vowel: string}[]} frames sample times (s from the test audio's start) and outputs
 * @param {{phones: object[], rateHz: number}} it
 */
export const scorePeerFrames = (frames, it) => scoreItem(frames, it);

/**
 * Per-system frames of one item's page samples.
 * @param {object[]} samples from window.runPeers
 * @returns {Record<string, {t: number, vowel: string}[]>}
 */
export function peerFrames(samples) {
  const out = {};
  for (const { key } of PEER_SYSTEMS) {
    if (key === 'wlipsync' && !samples.some((s) => 'wlName' in s)) continue;
    out[key] = samples.map((s) => ({ t: s.t, vowel: key === 'wlipsync' ? wlipsyncVowel(s) : s[key] }));
  }
  return out;
}

/**
 * Scores a run's page samples per voice, each system's sample times moved back by its lag.
 * @param {object[][]} results per item, the samples of window.runPeers
 * @param {object[]} items the (truncated) corpus items, in the same order
 * @param {Record<string, number>} [lagsMs] per system key; 0 where absent
 * @returns {Record<string, ReturnType<typeof scorePeerFrames>>[]} per item, per system
 */
export function scoreRun(results, items, lagsMs = {}) {
  return results.map((samples, i) => {
    const out = {};
    for (const [key, frames] of Object.entries(peerFrames(samples))) {
      const lag = (lagsMs[key] ?? 0) / 1000;
      out[key] = scorePeerFrames(lag ? frames.map((f) => ({ t: f.t - lag, vowel: f.vowel })) : frames, items[i]);
    }
    return out;
  });
}

/**
 * For each system, the lag (ms) that maximises its pooled vowel-frame accuracy, and the curve.
 * @param {object[][]} results per item, page samples
 * @param {object[]} items
 * @param {number[]} [lagsMs] candidates (0-250 ms in 10 ms steps)
 * @returns {Record<string, {lagMs: number, vowelAcc: number, curve: [number, number][]}>}
 */
export function lagSweep(results, items, lagsMs = Array.from({ length: 26 }, (_, k) => 10 * k)) {
  const best = {};
  for (const lag of lagsMs) {
    const lags = Object.fromEntries(PEER_SYSTEMS.map((x) => [x.key, lag]));
    const per = scoreRun(results, items, lags).map((systems, i) => ({ name: items[i].name, systems }));
    for (const [k, t] of Object.entries(summarise(per))) {
      best[k] ??= { lagMs: lag, vowelAcc: t.vowelAcc, curve: [] };
      best[k].curve.push([lag, t.vowelAcc]);
      if (t.vowelAcc > best[k].vowelAcc) Object.assign(best[k], { lagMs: lag, vowelAcc: t.vowelAcc });
    }
  }
  return best;
}

/**
 * Totals over voices: pooled counts, the mean and lowest per-voice vowel accuracy.
 * @param {{name: string, systems: Record<string, ReturnType<typeof scorePeerFrames>>}[]} perVoice
 * @returns {Record<string, object>}
 */
export function summarise(perVoice) {
  const out = {};
  for (const { key } of PEER_SYSTEMS) {
    const rows = perVoice.filter((v) => v.systems[key]);
    if (!rows.length) continue;
    const t = emptyScore();
    for (const v of rows) {
      const s = v.systems[key];
      for (const f of ['ok', 'n', 'closedOk', 'closedN', 'labOk', 'labN']) t[f] += s[f];
      for (const a of VOWELS) for (const b of OUTS) t.conf[a][b] += s.conf[a][b];
    }
    const accs = rows.filter((v) => v.systems[key].n).map((v) => ({ name: v.name, acc: v.systems[key].ok / v.systems[key].n }));
    const lowest = accs.reduce((m, x) => (x.acc < m.acc ? x : m), { acc: Infinity, name: '-' });
    out[key] = {
      ...t,
      voices: rows.length,
      vowelAcc: t.n ? t.ok / t.n : NaN,
      meanVoiceAcc: accs.reduce((a, x) => a + x.acc, 0) / (accs.length || 1),
      lowestVoice: lowest,
      silenceClosed: t.closedN ? t.closedOk / t.closedN : NaN,
      bilabialClosed: t.labN ? t.labOk / t.labN : NaN,
    };
  }
  return out;
}

const pct = (x) => (Number.isFinite(x) ? `${(100 * x).toFixed(1)}%` : '-');

/**
 * Markdown of one run: the summary table, per voice, and each system's confusion.
 * @param {{split: string, seconds: number|null, total: ReturnType<typeof summarise>, totalAligned?: object, lagsMs?: Record<string, number>, sweep?: object|null, perVoice: object[], failed?: object[]}} r
 * @returns {string}
 */
export function peersMbrolaMarkdown(r) {
  const sys = PEER_SYSTEMS.filter((s) => r.total[s.key]);
  let md = `\n## Peers on the MBROLA ${r.split} half (${r.perVoice.length} voices, ${r.seconds ? `first ${r.seconds} s` : 'all'} of each test recording)\n\n`;
  const table = (total, lags) => {
    let t = `| system | vowel frames | mean over voices | lowest voice | silence closed | bilabials closed |\n|---|---|---|---|---|---|\n`;
    for (const s of sys) {
      const x = total[s.key];
      t += `| ${s.title}${lags ? `, ${lags[s.key] ?? 0} ms` : ''} | ${pct(x.vowelAcc)} (${x.n}) | ${pct(x.meanVoiceAcc)} | ${pct(x.lowestVoice.acc)} (${x.lowestVoice.name}) | ${pct(x.silenceClosed)} | ${pct(x.bilabialClosed)} |\n`;
    }
    return t;
  };
  md += `Each 10 ms sample scored at its own time (output delay counts):\n\n${table(r.total)}`;
  if (r.totalAligned) md += `\nLatency-aligned: samples moved back by each system's lag fixed on the dev half (DEV_LAGS_MS):\n\n${table(r.totalAligned, r.lagsMs)}`;
  if (r.sweep) md += `\nLag sweep on this (dev) run, best pooled vowel-frame accuracy: ${Object.entries(r.sweep).map(([k, x]) => `${k} ${x.lagMs} ms (${pct(x.vowelAcc)})`).join(', ')}.\n`;
  const cell = (s) => (s ? `${pct(s.ok / s.n)} / ${pct(s.closedOk / s.closedN)} / ${pct(s.labOk / s.labN)}` : '-');
  md += `\nPer voice (vowel frames / silence closed / bilabials closed):\n\n| voice | ${sys.map((s) => s.key).join(' | ')} |\n|---|${sys.map(() => '---').join('|')}|\n`;
  for (const v of r.perVoice) md += `| ${v.name} (${v.lang}, ${v.sex}) | ${sys.map((s) => cell(v.systems[s.key])).join(' | ')} |\n`;
  for (const s of sys) {
    const c = r.total[s.key].conf;
    md += `\nConfusion, ${s.title} (rows: true vowel; recall last):\n\n| true \\ out | ${OUTS.join(' | ')} | recall |\n|---|${OUTS.map(() => '---').join('|')}|---|\n`;
    for (const a of VOWELS) {
      const n = OUTS.reduce((x, p) => x + c[a][p], 0);
      md += `| ${a} | ${OUTS.map((p) => c[a][p]).join(' | ')} | ${pct(n ? c[a][a] / n : NaN)} |\n`;
    }
  }
  const notes = [...(r.failed ?? []).map((f) => `${f.voice}: not built (${f.error})`), ...r.perVoice.filter((v) => v.wlipsyncError).map((v) => `${v.name}: wLipSync not calibrated (${v.wlipsyncError})`)];
  if (notes.length) md += `\nNotes: ${notes.join('; ')}.\n`;
  return md;
}

/**
 * The first `seconds` of an item's test audio with the phones wholly inside it (all when null).
 * @param {object} it an item of mbrolaCorpus
 * @param {number|null} seconds
 */
export function truncateItem(it, seconds) {
  if (!seconds) return it;
  const n = Math.min(it.test.length, Math.round(seconds * it.rateHz));
  return { ...it, test: it.test.slice(0, n), phones: it.phones.filter((p) => p.end <= n), spans: it.spans.filter((s) => (s.tokenEnd ?? s.end) <= n) };
}

/**
 * Builds the split, calibrates wLipSync on each voice's enrolment and plays every test recording
 * through all peers in one page; scores, prints Markdown, writes {@link ARTIFACT}.
 * @param {{split?: 'dev'|'eval', seconds?: number|null, compare?: 'cosine'|'l2'|'l1', limit?: number, command?: string}} [opts]
 *   limit: only the first voices of the split (a smoke test)
 * @returns {Promise<object>} the artifact's content
 */
export async function runMbrolaPeers({ split = 'dev', seconds = null, compare = 'cosine', limit = Infinity, command = '' } = {}) {
  if (!['dev', 'eval'].includes(split)) throw new Error(`--split must be dev or eval, not ${split}`);
  if (!(compare in COMPARE)) throw new Error(`--compare must be cosine, l2 or l1, not ${compare}`);
  const { openPeersPage } = await import('./peers.js');
  const t0 = Date.now();
  const corpus = mbrolaCorpus({ split, quiet: true });
  const items = corpus.slice(0, limit).map((it) => truncateItem(it, seconds));
  const settings = { ...WLIPSYNC_PROFILE, compareMethod: COMPARE[compare] };
  const wavs = new Map();
  items.forEach((it, i) => {
    wavs.set(`/mbrola/${i}-test.wav`, encodeWav(it.test, it.rateHz, { encoding: 'float32' }));
    wavs.set(`/mbrola/${i}-enroll.wav`, encodeWav(it.enroll, it.rateHz, { encoding: 'float32' }));
  });
  const { page, close } = await openPeersPage(wavs);
  const perVoice = [];
  let sweep = null;
  try {
    const list = [];
    for (const [i, it] of items.entries()) {
      const row = { name: it.name, voice: it.voice, lang: it.lang, sex: it.sex, seconds: it.test.length / it.rateHz, systems: {} };
      let wlProfile;
      try {
        const seg = segmentEnrolment(it.enroll, it.rateHz);
        const times = calibrationTimes(seg);
        const mfccs = await page.evaluate(([u, t, p]) => window.wlipsyncMfccs(u, t, p), [`/mbrola/${i}-enroll.wav`, times, settings]);
        wlProfile = wlipsyncProfile(mfccs, settings);
        row.calibration = { vowels: seg.vowels, pauses: seg.pauses.length, silenceFrames: times['-'].length };
      } catch (e) {
        row.wlipsyncError = e.message;
      }
      perVoice.push(row);
      list.push({ url: `/mbrola/${i}-test.wav`, wlProfile });
    }
    const results = await page.evaluate(([l, model]) => window.runPeers(l, model, 512, true, { ours: false }), [list, '/peers/@met4citizen/headaudio/dist/model-en-mixed.bin']);
    mkdirSync(SAMPLES_DIR, { recursive: true });
    writeFileSync(path.join(SAMPLES_DIR, `${split}-samples.json`), JSON.stringify(results.map((samples, i) => ({ name: items[i].name, samples }))));
    const plain = scoreRun(results, items);
    const aligned = scoreRun(results, items, DEV_LAGS_MS);
    results.forEach((samples, i) => {
      perVoice[i].systems = plain[i];
      perVoice[i].aligned = aligned[i];
      perVoice[i].samples = samples.length;
    });
    if (split === 'dev') sweep = lagSweep(results, items);
  } finally {
    await close();
  }
  const total = summarise(perVoice);
  const totalAligned = summarise(perVoice.map((v) => ({ name: v.name, systems: v.aligned })));
  const r = {
    command, split, seconds, date: new Date().toISOString(), runtimeS: (Date.now() - t0) / 1000,
    wlipsync: { settings, names: WL_NAMES, closedLevel: WL_CLOSED_LEVEL, calibration: 'see bench/voice/peers-mbrola.js header' },
    systems: PEER_SYSTEMS, total, lagsMs: DEV_LAGS_MS, totalAligned, sweep, perVoice, failed: corpus.failed ?? [],
  };
  mkdirSync(path.dirname(ARTIFACT), { recursive: true });
  writeFileSync(ARTIFACT, JSON.stringify(r, null, 1));
  return r;
}

/**
 * CLI: `--split dev|eval` (dev), `--seconds N` (all; 12 is the quick mode), `--compare cosine|l2|l1`,
 * `--limit N` (the first N voices only).
 * @param {string[]} argv arguments after the script
 */
export async function mbrolaPeersCli(argv) {
  const arg = (k, d) => (argv.includes(k) ? argv[argv.indexOf(k) + 1] : d);
  const seconds = arg('--seconds', null) === null ? null : Number(arg('--seconds'));
  if (seconds !== null && !(seconds > 0)) throw new Error('--seconds needs a positive number');
  const r = await runMbrolaPeers({ split: arg('--split', 'dev'), seconds, compare: arg('--compare', 'cosine'), limit: Number(arg('--limit', Infinity)), command: `node bench/voice/peers.js ${argv.join(' ')}` });
  process.stdout.write(peersMbrolaMarkdown(r));
  process.stdout.write(`\nRuntime ${r.runtimeS.toFixed(0)} s; figures in ${path.relative(ROOT, ARTIFACT)}.\n`);
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  mbrolaPeersCli(process.argv.slice(2)).catch((e) => { console.error(e); process.exitCode = 1; });
}
