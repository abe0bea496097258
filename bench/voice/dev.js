#!/usr/bin/env node
/**
 * Development set for training choices — NOT the evaluation: espeak-ng voices of languages with
 * five clear vowels (es, it, fi, el, id, sw, hr; never Japanese, which the evaluation uses).
 * Usage: node bench/voice/dev.js [WEIGHTS.vxw ...] — prints, per weights file, vowel accuracy, closed
 * share between vowels and mouth-onset latency (median / 90th percentile) without adaptation,
 * with enrolment and with enrolment + fine-tune.
 * @module bench/voice/dev
 */
import { readFileSync } from 'node:fs';
import { espeak } from './corpora.js';
import { evaluate } from './eval.js';
import { DEFAULTS } from '../../tools/lipsync/analysis.js';

const files = process.argv.slice(2);
const items = espeak(['es', 'it', 'fi', 'el', 'id', 'sw', 'hr', 'es+f2', 'it+m3', 'fi+f4']);
for (const file of files.length ? files : [DEFAULTS.weights]) {
  const { res } = evaluate(items, { weights: new Uint8Array(readFileSync(file)) });
  const pct = (k) => (100 * res[k].vowelOk / res[k].vowelN).toFixed(1);
  const closed = (k) => (100 * res[k].closedOk / res[k].closedN).toFixed(1);
  const onset = (k) => {
    const l = [...res[k].latencies].sort((a, b) => a - b);
    return l.length ? `${(1000 * l[l.length >> 1]).toFixed(0)}/${(1000 * l[Math.floor(l.length * 0.9)]).toFixed(0)} ms` : '-';
  };
  console.log(`${file}: dev espeak (${items.length} voices, ${res.generic.vowelN} frames) generic ${pct('generic')}% select ${pct('select')}% finetune ${pct('finetune')}%; closed ${closed('generic')}/${closed('select')}/${closed('finetune')}%; onset median/p90 ${onset('generic')}, ${onset('select')}, ${onset('finetune')}`);
}
