#!/usr/bin/env node
/**
 * Development set for training choices — NOT the evaluation: espeak-ng voices of languages with
 * five clear vowels (es, it, fi, el, id, sw, hr; never Japanese, which the evaluation uses).
 * With `--real`: the real development voices instead (KLettres cs, ru, uk; corpora.js
 * REAL_DEV_VOICES), held out of every reported result. `--finetune N`: enrolment fine-tune steps.
 * Usage: node bench/voice/dev.js [--real] [--finetune N] [WEIGHTS.vxw ...] — prints, per
 * weights file, vowel accuracy, closed share between vowels and mouth-onset latency (median /
 * 90th percentile) without adaptation, with enrolment and with enrolment + fine-tune.
 * @module bench/voice/dev
 */
import { readFileSync } from 'node:fs';
import { REAL_DEV_VOICES, espeak, klettresHeldOut } from './corpora.js';
import { evaluate } from './eval.js';
import { DEFAULTS } from '../../tools/lipsync/analysis.js';

const args = process.argv.slice(2);
const REAL = args.includes('--real');
// Weights files: every argument that is neither a flag nor a flag's value.
const files = args.filter((a, i) => !a.startsWith('--') && args[i - 1] !== '--finetune');
const items = REAL
  ? klettresHeldOut(REAL_DEV_VOICES)
  : espeak(['es', 'it', 'fi', 'el', 'id', 'sw', 'hr', 'es+f2', 'it+m3', 'fi+f4']);
const corpus = REAL ? `real dev voices (${REAL_DEV_VOICES.join(', ')})` : 'dev espeak';
for (const file of files.length ? files : [DEFAULTS.weights]) {
  const { res } = evaluate(items, { weights: new Uint8Array(readFileSync(file)) });
  const pct = (k) => (100 * res[k].vowelOk / res[k].vowelN).toFixed(1);
  const closed = (k) => (100 * res[k].closedOk / res[k].closedN).toFixed(1);
  const onset = (k) => {
    const l = [...res[k].latencies].sort((a, b) => a - b);
    return l.length ? `${(1000 * l[l.length >> 1]).toFixed(0)}/${(1000 * l[Math.floor(l.length * 0.9)]).toFixed(0)} ms` : '-';
  };
  console.log(`${file}: ${corpus} (${items.length} voices, ${res.generic.vowelN} frames) generic ${pct('generic')}% select ${pct('select')}% finetune ${pct('finetune')}%; closed ${closed('generic')}/${closed('select')}/${closed('finetune')}%; onset median/p90 ${onset('generic')}, ${onset('select')}, ${onset('finetune')}`);
}
