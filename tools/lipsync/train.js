#!/usr/bin/env node
/**
 * `npm run train`: rebuilds static/models/voice/voices.vxw (+ voices.json) with the native trainer
 * (wasm-dsp/voice-train). First it writes (or finds up to date) the words of the real speakers'
 * diphone voices (tools/lipsync/diphone-corpus.js, var/voice-train/diphone) and passes them to the
 * trainer with `--diphone`. Extra arguments go to the trainer (e.g. `-- --tiny --out /tmp/t.vxw`);
 * `--no-diphone` trains on the synthetic speakers alone (as `--tiny` does); `--child-pitch` adds
 * the voices at a child's pitch (not in the shipped weights; see docs/voice.md).
 * @module tools/lipsync/train
 */
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';
import { CHILD_PITCH_SETS, DEFAULT_DIR, DIPHONE_VOICES, buildCorpus } from './diphone-corpus.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const args = process.argv.slice(2);
// The default corpus is made and passed unless asked not to, or for --tiny, or when the caller
// names its own with --diphone DIR.
const useDefaultCorpus = !args.includes('--no-diphone') && !args.includes('--tiny') && !args.includes('--diphone');
const trainerArgs = args.filter((a) => a !== '--no-diphone' && a !== '--child-pitch');
if (useDefaultCorpus) {
  try {
    const voices = args.includes('--child-pitch') ? [...DIPHONE_VOICES, ...CHILD_PITCH_SETS] : DIPHONE_VOICES;
    buildCorpus({ out: DEFAULT_DIR, quiet: args.includes('--quiet'), voices });
  } catch (e) {
    console.error(`train: ${e.message}`);
    process.exit(1);
  }
  trainerArgs.push('--diphone', DEFAULT_DIR);
}
const r = spawnSync('cargo', ['run', '--quiet', '--release', '--manifest-path', 'wasm-dsp/Cargo.toml', '-p', 'voice-train', '--bin', 'voice-train', '--', ...trainerArgs], { cwd: root, stdio: 'inherit' });
process.exitCode = r.status ?? 1;
