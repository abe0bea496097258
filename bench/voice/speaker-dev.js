#!/usr/bin/env node
/**
 * Development loop for the speaker model (tools/lipsync/speaker-model.js): trains it on the
 * Festival diphone voices and scores the reference decoder on DEVELOPMENT voices only (the
 * MBROLA development half and the KLettres development voices). Every design choice of the
 * model was made with this script; the evaluation half is scored only by `npm run eval:lipsync`.
 * Usage: node bench/voice/speaker-dev.js ['{"train":{...},"decoder":{...}}' ...]  (one JSON
 * configuration per argument; none = the defaults). FRONTEND=<spec> replaces the core's LPC
 * cepstra with a research front end (bench/voice/frontend-alt.js; features then taken as they
 * are: run it with "train":{"params":{"melAlpha":0}} unless the spec is `lpc`).
 * @module bench/voice/speaker-dev
 */
import { existsSync, readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { serialize, deserialize } from 'node:v8';
import path from 'node:path';
import { DEFAULT_DIR, DIPHONE_VOICES, ENROL_DIR } from '../../tools/lipsync/diphone-corpus.js';
import { loadKeyShapes, loadMouthIndex } from '../../tools/lipsync/analysis.js';
import { analyse, decodeFrames, enrol, loadSpeaker, noiseWords, train } from '../../tools/lipsync/speaker-model.js';
import { segmentEnrolment } from '../../tools/lipsync/speaker-enrol.js';
import { REAL_DEV_VOICES, klettresHeldOut } from './corpora.js';
import { analyseWith, frontEnd } from './frontend-alt.js';
import { frameLabels } from './eval.js';

const configs = process.argv.slice(2).map((a) => JSON.parse(a));
if (!configs.length) configs.push({});
const VOWELS = ['a', 'i', 'u', 'e', 'o'];
const FRONTEND = process.env.FRONTEND ?? '';
const tag = FRONTEND ? `-${FRONTEND.replace(/[^a-z0-9.]+/gi, '_')}` : '';
const CACHE = path.join(DEFAULT_DIR, '..', `speaker-dev-cache${tag}.v8`);
const WARPS = (process.env.WARPS ?? '1').split(',').map(Number);
const SP_CACHE = path.join(DEFAULT_DIR, '..', `speaker-dev-train-${WARPS.join('_')}${tag}.v8`);
const analyseFn = FRONTEND ? ((fe) => (s, r) => analyseWith(fe, s, r))(frontEnd(FRONTEND)) : analyse;

const t0 = Date.now();
let cache = existsSync(CACHE) ? deserialize(readFileSync(CACHE)) : null;
if (!cache) {
  const speakers = [];
  let items = klettresHeldOut(REAL_DEV_VOICES).map((it) => ({ ...it, kind: 'spans' }));
  try {
    const { mbrolaCorpus } = await import('./mbrola.js');
    items = items.concat(mbrolaCorpus({ split: 'dev', quiet: true }).map((it) => ({ ...it, kind: 'phones' })));
  } catch (e) {
    process.stderr.write(`[dev] no MBROLA development half: ${e.message}\n`);
  }
  items = items.map((it) => ({
    name: it.name, rateHz: it.rateHz, kind: it.kind, spans: it.spans, phones: it.phones,
    enrolFrames: it.enroll ? analyseFn(it.enroll, it.rateHz) : null, testFrames: analyseFn(it.test, it.rateHz),
  }));
  cache = { speakers, items };
  mkdirSync(path.dirname(CACHE), { recursive: true });
  writeFileSync(CACHE, serialize(cache));
}
const { items } = cache;
let speakers = existsSync(SP_CACHE) ? deserialize(readFileSync(SP_CACHE)) : null;
if (!speakers) {
  speakers = WARPS.flatMap((w) => DIPHONE_VOICES.map((v) => loadSpeaker(path.join(DEFAULT_DIR, v.voice), path.join(ENROL_DIR, v.voice), w, analyseFn)));
  writeFileSync(SP_CACHE, serialize(speakers));
}
const { frameLabelsFromPhones } = await import('./mbrola.js');
const { scoreFrames } = await import('./eval-mbrola.js');
const mouthIx = loadMouthIndex();
process.stderr.write(`[dev] ${speakers.length} training speakers, ${items.length} development items, ${((Date.now() - t0) / 1000).toFixed(1)} s\n`);
const keys = loadKeyShapes();
const pct = ([a, b]) => (b ? (100 * a / b).toFixed(1) : '-');

for (const cfg of configs) {
  const model = train(speakers, { ...cfg.train, noise: cfg.train?.noise ? noiseWords(analyseFn) : null });
  const rows = [];
  const tot = { en: [0, 0], no: [0, 0], sil: [0, 0], silEn: [0, 0], labEn: [0, 0], labNo: [0, 0] };
  const conf = Object.fromEntries(VOWELS.map((v) => [v, Object.fromEntries([...VOWELS, 'closed'].map((p) => [p, 0]))]));
  for (const it of items) {
    let m = null;
    let note = '';
    if (it.enrolFrames) {
      try { m = enrol(model, segmentEnrolment(it.enrolFrames)); } catch (e) { note = e.message; }
    }
    const res = {};
    for (const [key, mm] of [['en', m], ['no', model]]) {
      if (!mm) continue;
      const frames = decodeFrames(mm, it.testFrames, { keys, ...(cfg.decoder ?? {}) });
      const labels = it.kind === 'phones' ? frameLabelsFromPhones(it.phones, frames.map((f) => f.t), it.rateHz) : frameLabels(it.spans, frames, it.rateHz);
      let ok = 0; let n = 0; let sOk = 0; let sN = 0;
      frames.forEach((f, i) => {
        const l = labels[i];
        if (!l) return;
        if (l === 'closed') { sN++; sOk += f.vowel === 'closed'; return; }
        n++; ok += f.vowel === l;
        if (key === 'en') conf[l][f.vowel]++;
      });
      if (it.kind === 'phones') {
        const sc = scoreFrames(frames, it, mouthIx);
        const lab = key === 'en' ? tot.labEn : tot.labNo;
        lab[0] += sc.labOk; lab[1] += sc.labN;
        if (key === 'en') { tot.silEn[0] += sOk; tot.silEn[1] += sN; }
      }
      res[key] = [ok, n];
      tot[key][0] += ok; tot[key][1] += n;
      if (key === 'no') { tot.sil[0] += sOk; tot.sil[1] += sN; res.sil = [sOk, sN]; }
    }
    rows.push({ name: it.name, ...res, note });
  }
  console.log(`\n== ${JSON.stringify(cfg)}`);
  if (cfg.verbose !== false) for (const r of rows) console.log(`${r.name.padEnd(22)} enrolled ${r.en ? pct(r.en) : '-'}  none ${pct(r.no)}  silence ${pct(r.sil)} ${r.note}`);
  const mb = rows.filter((r) => r.name.startsWith('mbrola') && r.en);
  const mbEn = mb.reduce((a, r) => [a[0] + r.en[0], a[1] + r.en[1]], [0, 0]);
  const mbNo = mb.reduce((a, r) => [a[0] + r.no[0], a[1] + r.no[1]], [0, 0]);
  console.log(`POOLED enrolled ${pct(tot.en)} none ${pct(tot.no)} silence ${pct(tot.sil)} | MBROLA dev enrolled ${pct(mbEn)} min ${Math.min(...mb.map((r) => 100 * r.en[0] / r.en[1])).toFixed(1)} none ${pct(mbNo)}`);
  console.log(`  silence enrolled ${pct(tot.silEn)} | bilabials closed enrolled ${pct(tot.labEn)} none ${pct(tot.labNo)}`);
  for (const v of VOWELS) console.log(`  ${v}: ${[...VOWELS, 'closed'].map((p) => `${p} ${conf[v][p]}`).join(', ')}`);
}
console.error(`[dev] ${((Date.now() - t0) / 1000).toFixed(1)} s`);
