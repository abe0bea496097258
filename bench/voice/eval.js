#!/usr/bin/env node
/**
 * `npm run eval:lipsync`: frame-level vowel accuracy of the voice core on held-out voices
 * (bench/voice/corpora.js), with and without speaker adaptation, plus silence/noise -> closed.
 * Prints Markdown tables and writes bench/artifacts/voice-eval.json.
 *
 * Frame labels: a frame (512 samples at 16 kHz, hop 512) whose span lies inside a test vowel,
 * 30 ms clear of its edges, is labelled with that vowel; one lying entirely in the silence
 * between vowels, 30 ms clear of them, is labelled closed; the rest (onsets, offsets) is not scored.
 * First the MBROLA voices (bench/voice/eval-mbrola.js: exact phone labels; evaluation half, then
 * the development half), then the older corpora below for every condition.
 * Options: --finetune N (default FINETUNE_STEPS_DEFAULT of protocol/voice-constants.js), --quick (fewer Peterson & Barney speakers), --hop 256|512 (paper network), --no-mbrola.
 * @module bench/voice/eval
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createCore, enrollFromWav } from '../../tools/lipsync/analysis.js';
import { ENROLLED_MEAN_WEIGHT, FINETUNE_STEPS_DEFAULT, VOWELS } from '../../protocol/voice-constants.js';
import { KLETTRES_VOICES, REAL_DEV_VOICES, REAL_VOICES, asterisk, asteriskHeldOut, asteriskSplit, asteriskWords, espeak, klettresHeldOut, klettresLetters, peterson } from './corpora.js';
import { mulberry32 } from './formant-synth.js';
import { evaluateMbrola, mbrolaMarkdown } from './eval-mbrola.js';
import { mbrolaCorpus } from './mbrola.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const args = process.argv.slice(2);
const FINETUNE = args.includes('--finetune') ? Number(args[args.indexOf('--finetune') + 1]) : FINETUNE_STEPS_DEFAULT;
if (!Number.isInteger(FINETUNE) || FINETUNE < 0) throw new Error('--finetune needs a non-negative integer');
const QUICK = args.includes('--quick');
const HOP = args.includes('--hop') ? Number(args[args.indexOf('--hop') + 1]) : 512;
const ONSET = !args.includes('--no-onset');
const MARGIN_S = 0.03;
/** Real voices scored (bench/voice/corpora.js REAL_VOICES; those whose package is not installed are skipped). */
const REAL = REAL_VOICES.map((v) => v.voice);
/** KLettres voices scored (bench/voice/corpora.js KLETTRES_VOICES; skipped without klettres-data). */
const KLETTRES = KLETTRES_VOICES.map((v) => v.voice);

/**
 * Label of each frame from the vowel spans (null = not scored).
 * @param {{label:string,start:number,end:number,tokenStart?:number,tokenEnd?:number}[]} spans input-sample
 *   spans of the vowels; the token around a vowel (tokenStart..tokenEnd, default the span) is not
 *   labelled closed
 * @param {number|{t:number}[]} frames the frames (each frame's window is its centre `t` +- 16 ms;
 *   onset frames make them uneven), or a count of frames evenly spaced by `hop`
 * @param {number} rateHz
 * @param {number} [hop=512] hop at 16 kHz (only with a count)
 * @returns {(string|null)[]}
 */
export function frameLabels(spans, frames, rateHz, hop = 512) {
  const m = MARGIN_S * rateHz;
  const centres = typeof frames === 'number'
    ? Array.from({ length: frames }, (_, i) => (i * hop + 256) / 16000)
    : frames.map((f) => f.t);
  return centres.map((t) => {
    const a = (t - 0.016) * rateHz;
    const b = (t + 0.016) * rateHz;
    const inside = spans.find((s) => a >= s.start + m && b <= s.end - m);
    const touches = spans.some((s) => b > (s.tokenStart ?? s.start) - m && a < (s.tokenEnd ?? s.end) + m);
    return inside ? inside.label : touches ? null : 'closed';
  });
}

function newConfusion() {
  return Object.fromEntries(VOWELS.map((t) => [t, Object.fromEntries(VOWELS.map((p) => [p, 0]))]));
}

/**
 * Mouth-onset latency per vowel span: from the span's first sample to the end of the first frame
 * (when its result exists) whose output is not closed, searching from 100 ms before the onset.
 * @returns {number[]} seconds, one per span whose mouth opened before the span ended
 */
export function onsetLatencies(frames, spans, rateHz) {
  const out = [];
  for (const s of spans) {
    const onset = (s.tokenStart ?? s.start) / rateHz;
    const end = s.end / rateHz;
    const f = frames.find((fr) => fr.t + 0.016 >= onset - 0.1 && fr.vowel !== 'closed');
    if (f && f.t - 0.016 < end) out.push(f.t + 0.016 - onset);
  }
  return out;
}

function median(xs) {
  if (!xs.length) return NaN;
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)];
}

function score(frames, labels, conf) {
  const s = { vowelOk: 0, vowelN: 0, closedOk: 0, closedN: 0, perVowel: {} };
  frames.forEach((f, i) => {
    const t = labels[i];
    if (!t) return;
    conf[t][f.vowel]++;
    if (t === 'closed') { s.closedN++; s.closedOk += f.vowel === 'closed'; } else {
      s.vowelN++;
      s.vowelOk += f.vowel === t;
      s.perVowel[t] = (s.perVowel[t] ?? 0) + 1;
    }
  });
  return s;
}

const CONDITIONS = [
  { key: 'speaker', model: 'speaker', enrolled: true, title: 'speaker model (default), enrolled' },
  { key: 'speakerNone', model: 'speaker', enrolled: false, title: 'speaker model, no enrolment (running mean)' },
  { key: 'generic', model: 'paper', enrolled: false, title: 'paper network, no adaptation (generic set, running cepstral mean)' },
  { key: 'select', model: 'paper', enrolled: true, title: 'paper network, enrolment: best stored set + enrolment cepstral mean' },
  { key: 'finetune', model: 'paper', enrolled: true, finetune: true, title: `paper network, enrolment + fine-tune (${FINETUNE} steps)` },
];

/**
 * Scores every condition on `items`.
 * @param {object[]} items corpus items
 * @param {{weights?: Uint8Array}} [o] weights bank (default the shipped one)
 */
export function evaluate(items, { weights } = {}) {
  const res = Object.fromEntries(CONDITIONS.map((c) => [c.key, { vowelOk: 0, vowelN: 0, closedOk: 0, closedN: 0, conf: newConfusion(), perItem: [], latencies: [] }]));
  const chosen = [];
  for (const it of items) {
    for (const c of CONDITIONS) {
      // A speaker without the five enrolment vowels is scored without adaptation only.
      if (c.enrolled && !it.enroll) continue;
      let profile;
      if (c.enrolled) {
        try {
          const e = enrollFromWav({ sampleRateHz: it.rateHz, samples: it.enroll }, { finetuneSteps: c.finetune ? FINETUNE : 0, weights: c.model === 'paper' ? weights : undefined, model: c.model });
          profile = e.profile;
          if (c.key === 'select') chosen.push(`${it.name}->${e.result.label}`);
        } catch (e) {
          // A refused enrolment (e.g. ERR_ENROL_CONFUSED) counts as none for that condition.
          chosen.push(`${it.name}: ${c.key} ${e.errorName ?? e.message}`);
        }
      }
      const core = createCore(it.rateHz, { model: c.model, weights: profile ?? (c.model === 'paper' ? weights : undefined), hop: HOP, onset: ONSET });
      if (profile && c.model === 'paper') core.setMeanWeight(ENROLLED_MEAN_WEIGHT);
      const frames = core.push(it.test);
      core.destroy();
      const s = score(frames, frameLabels(it.spans, frames, it.rateHz), res[c.key].conf);
      res[c.key].latencies.push(...onsetLatencies(frames, it.spans, it.rateHz));
      for (const k of ['vowelOk', 'vowelN', 'closedOk', 'closedN']) res[c.key][k] += s[k];
      res[c.key].perItem.push({ name: it.name, speaker: it.speaker ?? it.name, vowelOk: s.vowelOk, vowelAccuracy: s.vowelOk / s.vowelN, frames: s.vowelN, framesPerVowel: s.perVowel, closedAccuracy: s.closedOk / s.closedN });
    }
  }
  return { res, chosen };
}

function silenceTest() {
  const rand = mulberry32(99);
  const kinds = {
    'digital silence': () => 0,
    'white -60 dBFS': () => (rand() * 2 - 1) * 0.0017,
    'white -45 dBFS': () => (rand() * 2 - 1) * 0.0097,
    'hum 50 Hz -40 dBFS': (i) => 0.014 * Math.sin(2 * Math.PI * 50 * i / 48000) + 0.004 * Math.sin(2 * Math.PI * 150 * i / 48000),
    'brown noise ~-28 dBFS': (() => { let b = 0; return () => (b = 0.99 * b + (rand() * 2 - 1) * 0.01); })(),
    'clicks (bursts every 150 ms)': (i) => ((i % 7200) < 240 ? (rand() * 2 - 1) * 0.3 * Math.exp(-(i % 7200) / 60) : (rand() * 2 - 1) * 0.0005),
  };
  const out = {};
  for (const [name, gen] of Object.entries(kinds)) {
    const x = new Float32Array(48000 * 10);
    for (let i = 0; i < x.length; i++) x[i] = gen(i);
    out[name] = {};
    for (const model of ['speaker', 'paper']) {
      const core = createCore(48000, { model });
      const frames = core.push(x);
      core.destroy();
      out[name][model] = frames.filter((f) => f.vowel === 'closed').length / frames.length;
    }
  }
  return out;
}

const pct = (a, b) => (b ? (100 * a / b).toFixed(1) + '%' : '-');

function confusionTable(conf) {
  const head = `| true \\ out | ${VOWELS.join(' | ')} |\n|---|${VOWELS.map(() => '---').join('|')}|`;
  const rows = VOWELS.map((t) => `| ${t} | ${VOWELS.map((p) => conf[t][p]).join(' | ')} |`);
  return [head, ...rows].join('\n');
}

function main() {
  const t0 = Date.now();
  let pb = peterson(path.join(ROOT, 'static/models/voice/pb52.csv'));
  if (QUICK) pb = pb.filter((_, i) => i % 4 === 0);
  const heldOut = asteriskHeldOut(REAL);
  const words = asteriskWords(REAL);
  // The development voices (corpora.js REAL_DEV_VOICES) are scored on a line of their own and
  // kept out of every held-out figure: choices were made on them.
  const klettres = klettresHeldOut(KLETTRES.filter((v) => !REAL_DEV_VOICES.includes(v)));
  const corpora = {
    'Peterson & Barney (synthetic, parallel-formant synth)': pb,
    'espeak-ng Japanese voices': espeak(['ja', 'ja+f1', 'ja+f3', 'ja+m2', 'ja+m4', 'ja+klatt', 'ja+klatt3']),
    'real recordings: asterisk letters a e i o u (enrolment = test tokens)': asterisk(REAL),
    'real recordings: asterisk, enrol on 1st half of each token, test on 2nd half': asteriskSplit(REAL),
    'real recordings: asterisk, enrol on the letters a e i o u, test on other letters (bi, di, ka, cu, ...)': heldOut,
    'real recordings: asterisk, enrol on the letters a e i o u, test on number, weekday and month words (dos, sette, marzo, ...)': words,
    'real recordings: KLettres letters a e i o u (enrolment = test tokens)': klettresLetters(KLETTRES.filter((v) => !REAL_DEV_VOICES.includes(v))),
    'real recordings: KLettres, enrol on the letters a e i o u, test on consonant-vowel syllables (ba, ře, лю, ...)': klettres,
    'real recordings: all held-out tokens pooled (asterisk letters and words + KLettres), per speaker': [...heldOut, ...words, ...klettres],
    'development voices, NOT held out (KLettres cs, ru, uk: training and adaptation choices were made on them)': klettresHeldOut(REAL_DEV_VOICES),
  };
  const report = { finetuneSteps: FINETUNE, corpora: {}, silence: silenceTest(), mbrola: {} };
  let md = '# Voice evaluation\n';
  // Real speakers with exact labels (MBROLA diphone voices, installed now under var/mbrola):
  // the evaluation half is reported; the development half, on which every choice was made, is
  // shown apart. Skipped with --no-mbrola, or when the voices cannot be installed.
  if (!args.includes('--no-mbrola')) {
    for (const split of ['eval', 'dev']) {
      let items;
      try {
        items = mbrolaCorpus({ split, quiet: true });
      } catch (e) {
        md += `\n## MBROLA ${split} half: not available (${e.message})\n`;
        continue;
      }
      const r = evaluateMbrola(items);
      report.mbrola[split] = r;
      md += mbrolaMarkdown(split === 'eval'
        ? `MBROLA evaluation half (${items.length} voices, held out: looked at only to report)`
        : `MBROLA development half (${items.length} voices, NOT held out: every choice was made on them)`, r);
    }
  }
  md += `\n## Other voices, paper network at hop ${HOP}, onset frames ${ONSET ? 'on' : 'off'}\n\nFrame vowel accuracy (a i u e o frames) and silence-between-vowels -> closed.\n\n`;
  md += `| corpus | items | scored vowel frames | ${CONDITIONS.map((c) => c.key).join(' | ')} | closed (speaker none / enrolled) | median mouth-onset latency, ms (speaker none / enrolled) |\n|---|---|---|${CONDITIONS.map(() => '---').join('|')}|---|---|\n`;
  const details = [];
  let md2 = '\n## Real voices per speaker (vowel-frame accuracy, scored frames)\n';
  for (const [name, items] of Object.entries(corpora)) {
    if (!items.length) { md += `| ${name} | 0 (not available) | - | ${CONDITIONS.map(() => '-').join(' | ')} | - | - |\n`; continue; }
    const { res, chosen } = evaluate(items);
    report.corpora[name] = { items: items.length, chosen, ...Object.fromEntries(Object.entries(res).map(([k, r]) => [k, { vowelAccuracy: r.vowelOk / r.vowelN, closedAccuracy: r.closedOk / r.closedN, frames: r.vowelN, confusion: r.conf, perItem: r.perItem, onsetLatencyMedianS: median(r.latencies), onsetsDetected: r.latencies.length }])) };
    md += `| ${name} | ${items.length} | ${res.generic.vowelN} | ${CONDITIONS.map((c) => pct(res[c.key].vowelOk, res[c.key].vowelN)).join(' | ')} | ${pct(res.speakerNone.closedOk, res.speakerNone.closedN)} / ${pct(res.speaker.closedOk, res.speaker.closedN)} | ${(1000 * median(res.speakerNone.latencies)).toFixed(0)} / ${(1000 * median(res.speaker.latencies)).toFixed(0)} |\n`;
    if (name.startsWith('real') || name.startsWith('development')) {
      md2 += `\n### ${name}\n\n| speaker | ${CONDITIONS.map((c) => `${c.key} (frames)`).join(' | ')} | closed (speaker, none) | scored frames per vowel |\n|---|${CONDITIONS.map(() => '---').join('|')}|---|---|\n`;
      // One row per speaker (a speaker's letter and word items are summed).
      const bySpeaker = (k, sp) => {
        const r = res[k].perItem.filter((p) => p.speaker === sp);
        if (!r.length) return null;
        const perVowel = {};
        for (const p of r) for (const [v, n] of Object.entries(p.framesPerVowel)) perVowel[v] = (perVowel[v] ?? 0) + n;
        const frames = r.reduce((a, p) => a + p.frames, 0);
        return { ok: r.reduce((a, p) => a + p.vowelOk, 0), frames, perVowel, closed: r.reduce((a, p) => a + p.closedAccuracy, 0) / r.length };
      };
      const speakers = [...new Set(items.map((it) => it.speaker ?? it.name))];
      for (const sp of speakers) {
        const cell = (k) => { const r = bySpeaker(k, sp); return r ? `${pct(r.ok, r.frames)} (${r.frames})` : 'no enrolment'; };
        const g = bySpeaker('speakerNone', sp);
        md2 += `| ${sp} | ${CONDITIONS.map((c) => cell(c.key)).join(' | ')} | ${pct(g.closed, 1)} | ${VOWELS.filter((v) => g.perVowel[v]).map((v) => `${v} ${g.perVowel[v]}`).join(', ')} |\n`;
      }
      // Mean over speakers (each speaker counts once, whatever its frame count).
      const mean = (k) => {
        const r = speakers.map((sp) => bySpeaker(k, sp)).filter((x) => x && x.frames > 0);
        return r.length ? `${pct(r.reduce((a, x) => a + x.ok / x.frames, 0), r.length)} (${r.length} speakers)` : '-';
      };
      md2 += `| mean over speakers | ${CONDITIONS.map((c) => mean(c.key)).join(' | ')} | | |\n`;
    }
    details.push(`\n## ${name}\n\n${CONDITIONS.map((c) => `${c.title}: ${pct(res[c.key].vowelOk, res[c.key].vowelN)} of ${res[c.key].vowelN} frames\n\n${confusionTable(res[c.key].conf)}\n`).join('\n')}`);
  }
  md += `\nSilence / ambient noise alone (10 s each, 48 kHz, no enrolment; speaker model / paper network): ${Object.entries(report.silence).map(([k, v]) => `${k} ${(100 * v.speaker).toFixed(1)} / ${(100 * v.paper).toFixed(1)}% closed`).join('; ')}.\n`;
  md += md2;
  md += details.join('\n');
  md += `\n(${((Date.now() - t0) / 1000).toFixed(1)} s)\n`;
  process.stdout.write(md);
  const dir = path.join(ROOT, 'bench/artifacts');
  mkdirSync(dir, { recursive: true });
  writeFileSync(path.join(dir, 'voice-eval.json'), JSON.stringify(report, null, 1));
}

if (process.argv[1] && fileURLToPath(import.meta.url) === path.resolve(process.argv[1])) main();
