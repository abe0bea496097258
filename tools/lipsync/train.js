#!/usr/bin/env node
/**
 * `npm run train`: rebuilds static/models/voice/voices.vxw (+ voices.json) with the native trainer
 * (wasm-dsp/voice-train). First it writes (or finds up to date) the words of the real speakers'
 * diphone voices (tools/lipsync/diphone-corpus.js, var/voice-train/diphone) and passes them to the
 * trainer with `--diphone`. Extra arguments go to the trainer (e.g. `-- --tiny --out /tmp/t.vxw`);
 * `--no-diphone` trains on the synthetic speakers alone (as `--tiny` does); `--child-pitch` adds
 * the voices at a child's pitch (not in the shipped weights; see docs/voice.md).
 * A bad command line is refused with exit status 2 before the corpus is built: this script's own
 * flags here, the trainer's by the trainer itself (`voice-train --check-args`).
 * @module tools/lipsync/train
 */
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';
import { CHILD_PITCH_SETS, DEFAULT_DIR, DIPHONE_VOICES, buildCorpus } from './diphone-corpus.js';
import { EXIT_USAGE, UsageError, flagValue } from './cli-args.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');

/**
 * Splits the command line into this script's choices and the trainer's arguments. Only the flags
 * this script reads are checked here; the rest are the trainer's to check.
 * @param {string[]} args arguments after the script name
 * @returns {{useDefaultCorpus: boolean, childPitch: boolean, quiet: boolean, trainerArgs: string[]}}
 *   `trainerArgs` without this script's own flags and without the default `--diphone DIR`
 * @throws {UsageError} when `--no-diphone` or `--child-pitch` is repeated, `--diphone` lacks its
 *   directory, or the flags contradict each other (`--child-pitch` adds to the default corpus,
 *   which `--no-diphone`, `--tiny` and `--diphone DIR` replace; `--no-diphone` with `--diphone DIR`)
 */
export function parseTrainArgs(args) {
  for (const own of ['--no-diphone', '--child-pitch']) {
    if (args.filter((a) => a === own).length > 1) throw new UsageError(`${own} given twice`);
  }
  const diphone = args.indexOf('--diphone');
  if (diphone >= 0) flagValue(args, diphone);
  const noDiphone = args.includes('--no-diphone');
  const childPitch = args.includes('--child-pitch');
  if (noDiphone && diphone >= 0) throw new UsageError('--no-diphone and --diphone DIR contradict each other');
  // The default corpus is made and passed unless asked not to, or for --tiny, or when the caller
  // names its own with --diphone DIR.
  const useDefaultCorpus = !noDiphone && !args.includes('--tiny') && diphone < 0;
  if (childPitch && !useDefaultCorpus) {
    const why = noDiphone ? '--no-diphone' : diphone >= 0 ? '--diphone DIR' : '--tiny';
    throw new UsageError(`--child-pitch adds voices to the default diphone corpus, which ${why} leaves out`);
  }
  return { useDefaultCorpus, childPitch, quiet: args.includes('--quiet'), trainerArgs: args.filter((a) => a !== '--no-diphone' && a !== '--child-pitch') };
}

/**
 * Runs `voice-train` (built by cargo if needed) with `args`.
 * @param {string[]} args
 * @returns {number} its exit status (1 if cargo could not be started)
 */
function trainer(args) {
  const r = spawnSync('cargo', ['run', '--quiet', '--release', '--manifest-path', 'wasm-dsp/Cargo.toml', '-p', 'voice-train', '--bin', 'voice-train', '--', ...args], { cwd: root, stdio: 'inherit' });
  if (r.error) console.error(`train: cannot run cargo: ${r.error.message}`);
  return r.status ?? 1;
}

/**
 * Runs the command line.
 * @param {string[]} args arguments after the script name
 * @returns {number} exit status
 */
function main(args) {
  let opts;
  try {
    opts = parseTrainArgs(args);
  } catch (e) {
    if (!(e instanceof UsageError)) throw e;
    console.error(`train: ${e.message}`);
    return EXIT_USAGE;
  }
  const trainerArgs = opts.useDefaultCorpus ? [...opts.trainerArgs, '--diphone', DEFAULT_DIR] : opts.trainerArgs;
  // The trainer refuses a bad flag of its own in a second, not after the corpus is built.
  if (trainerArgs.includes('--check-args')) return trainer(trainerArgs);
  const checked = trainer([...trainerArgs, '--check-args']);
  if (checked !== 0) return checked;
  if (opts.useDefaultCorpus) {
    try {
      buildCorpus({ out: DEFAULT_DIR, quiet: opts.quiet, voices: opts.childPitch ? [...DIPHONE_VOICES, ...CHILD_PITCH_SETS] : DIPHONE_VOICES });
    } catch (e) {
      console.error(`train: ${e.message}`);
      return 1;
    }
  }
  return trainer(trainerArgs);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === path.resolve(process.argv[1])) {
  process.exitCode = main(process.argv.slice(2));
}
