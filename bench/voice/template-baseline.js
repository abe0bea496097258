#!/usr/bin/env node
/**
 * Diagnostic, not part of the product: a speaker-dependent nearest-centroid classifier on the
 * core's own cepstra. Each speaker's templates are the five enrolment vowels (a i u e o; each
 * voiced run of the enrolment recording in order, its cepstral mean subtracted); each held-out
 * vowel frame gets the vowel of the nearest template. It shows how much of the enrolment's
 * information the network-based adaptation uses (docs/benchmarks-voice.md).
 * Usage: node bench/voice/template-baseline.js [COEFFICIENTS=20]
 * @module bench/voice/template-baseline
 */
import { createCore } from '../../tools/lipsync/analysis.js';
import { KLETTRES_VOICES, REAL_DEV_VOICES, REAL_VOICES, VOWEL_ORDER, asteriskHeldOut, asteriskWords, klettresHeldOut } from './corpora.js';
import { frameLabels } from './eval.js';

const B = Number(process.argv[2] ?? 20);
const real = REAL_VOICES.map((v) => v.voice);
const items = [...asteriskHeldOut(real), ...asteriskWords(real), ...klettresHeldOut(KLETTRES_VOICES.map((v) => v.voice))].filter((i) => i.enroll);
const analyse = (rate, x) => {
  const c = createCore(rate, { onset: false });
  try {
    return c.push(x);
  } finally {
    c.destroy();
  }
};
const pooled = { held: [0, 0], dev: [0, 0] };
const per = {};
for (const it of items) {
  const runs = [];
  let cur = null;
  for (const f of analyse(it.rateHz, it.enroll)) {
    if (f.gate >= 0.5) {
      if (!cur) runs.push((cur = []));
      cur.push(f);
    } else cur = null;
  }
  const sp = it.speaker ?? it.name;
  if (runs.length !== 5) {
    console.log(`${sp}: enrolment has ${runs.length} voiced runs, not 5 - skipped`);
    continue;
  }
  const all = runs.flat();
  const mean = Array.from({ length: 20 }, (_, k) => all.reduce((a, f) => a + f.cepstrum[k], 0) / all.length);
  const cent = runs.map((r) => Array.from({ length: 20 }, (_, k) => r.reduce((a, f) => a + f.cepstrum[k] - mean[k], 0) / r.length));
  const tf = analyse(it.rateHz, it.test);
  const labels = frameLabels(it.spans, tf, it.rateHz);
  const p = (per[sp] ??= [0, 0]);
  const pool = pooled[REAL_DEV_VOICES.includes(sp) ? 'dev' : 'held'];
  tf.forEach((f, i) => {
    if (!labels[i] || labels[i] === 'closed') return;
    let best = 0;
    let bd = Infinity;
    cent.forEach((c, v) => {
      let d = 0;
      for (let k = 0; k < B; k++) d += (f.cepstrum[k] - mean[k] - c[k]) ** 2;
      if (d < bd) [bd, best] = [d, v];
    });
    const ok = VOWEL_ORDER[best] === labels[i] ? 1 : 0;
    p[0] += ok; p[1]++; pool[0] += ok; pool[1]++;
  });
}
const pct = ([a, n]) => `${(100 * a / n).toFixed(1)}% of ${n} frames`;
console.log(`nearest enrolment template, ${B} cepstra: held-out ${pct(pooled.held)}; development voices ${pct(pooled.dev)}`);
for (const [sp, r] of Object.entries(per)) console.log(`  ${sp}: ${pct(r)}`);
