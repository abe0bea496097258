#!/usr/bin/env node
/**
 * `npm run train:speaker`: rebuilds static/models/voice/speaker.vxw (the default speaker model,
 * weights format v2) and speaker.json (how it was made). It writes (or finds up to date) the
 * Festival diphone voices' words and sustained-vowel enrolments (tools/lipsync/diphone-corpus.js),
 * reads each voice at the frequency warps of {@link TRAINING} (a shorter or longer vocal tract),
 * and trains tools/lipsync/speaker-model.js. Deterministic: the same corpus gives the same bytes.
 * Usage: node tools/lipsync/train-speaker.js [--out FILE.vxw] [--quiet]; any other argument, or
 * `--out` without a `.vxw` file, is refused with exit status 2 before anything is trained.
 * @module tools/lipsync/train-speaker
 */
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { DEFAULT_DIR, DIPHONE_VOICES, ENROL_DIR, ENROL_SETS, buildCorpus } from './diphone-corpus.js';
import { loadKeyShapes } from './analysis.js';
import { EXIT_USAGE, UsageError, parseFlags } from './cli-args.js';
import { loadSpeaker, noiseWords, toBytes, train } from './speaker-model.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');

/**
 * The shipped training configuration, chosen on the development voices only
 * (bench/voice/speaker-dev.js; docs/voice.md gives the figures behind each choice).
 */
export const TRAINING = Object.freeze({
  warps: Object.freeze([0.85, 0.92, 1, 1.08, 1.16, 1.25]),
  train: Object.freeze({ bias: Object.freeze([0, 0, 0, 0, 0, -5, 0, -1]), shrinkSi: 0.2 }),
  // Ambient noise as silence frames (speaker-model.js noiseWords): without them hum and brown
  // noise opened the mouth for seconds until the gate's floor caught up.
  noise: true,
});

/**
 * Trains the speaker model from the diphone corpus.
 * @param {{quiet?: boolean}} [o]
 * @returns {{model: import('./speaker-model.js').SpeakerModel, speakers: number, frames: number}}
 */
export function trainSpeakerModel({ quiet = false } = {}) {
  const log = (s) => { if (!quiet) process.stderr.write(`[train:speaker] ${s}\n`); };
  buildCorpus({ out: ENROL_DIR, voices: ENROL_SETS, quiet });
  buildCorpus({ out: DEFAULT_DIR, voices: DIPHONE_VOICES, quiet });
  const speakers = [];
  const t0 = Date.now();
  for (const w of TRAINING.warps) {
    for (const v of DIPHONE_VOICES) {
      speakers.push(loadSpeaker(path.join(DEFAULT_DIR, v.voice), path.join(ENROL_DIR, v.voice), w));
      log(`analysed ${speakers.length}/${TRAINING.warps.length * DIPHONE_VOICES.length}: ${v.voice} at warp ${w} (${((Date.now() - t0) / 1000).toFixed(0)} s)`);
    }
  }
  const frames = speakers.reduce((a, s) => a + s.words.reduce((b, w) => b + w.frames.length, 0), 0);
  log(`training on ${frames} frames of ${speakers.length} speaker-warps…`);
  const model = train(speakers, { ...TRAINING.train, noise: TRAINING.noise ? noiseWords() : null, label: 'speaker-v2' });
  return { model, speakers: speakers.length, frames };
}

/**
 * Reads the command line of `train-speaker.js`.
 * @param {string[]} argv arguments after the script name
 * @returns {{out: string, quiet: boolean}} `out` resolved
 * @throws {UsageError} for an unknown or repeated flag, a missing value, or an `--out` that is not
 *   a `.vxw` file (its manifest is written next to it with `.json` in place of `.vxw`)
 */
export function parseTrainSpeakerArgs(argv) {
  const flags = parseFlags(argv, { '--out': { value: 'string' }, '--quiet': {} });
  const out = flags['--out'] ?? path.join(ROOT, 'static/models/voice/speaker.vxw');
  if (!out.endsWith('.vxw')) throw new UsageError(`--out must name a .vxw file (the manifest goes next to it as .json), got "${out}"`);
  return { out: path.resolve(out), quiet: flags['--quiet'] === true };
}

/** Runs the command line (arguments after the script name); returns the exit status. */
function main(argv) {
  let opts;
  try {
    opts = parseTrainSpeakerArgs(argv);
  } catch (e) {
    if (!(e instanceof UsageError)) throw e;
    process.stderr.write(`train:speaker: ${e.message}\nusage: node tools/lipsync/train-speaker.js [--out FILE.vxw] [--quiet]\n`);
    return EXIT_USAGE;
  }
  const { out } = opts;
  try {
    const t0 = Date.now();
    const { model, speakers, frames } = trainSpeakerModel({ quiet: opts.quiet });
    const bytes = toBytes(model, loadKeyShapes());
    writeFileSync(out, bytes);
    writeFileSync(out.replace(/\.vxw$/, '.json'), JSON.stringify({
      format: 'VOXW v2 (speaker model), docs/weights-format.md',
      label: model.label,
      bytes: bytes.length,
      voices: DIPHONE_VOICES.map((v) => `${v.voice} (${v.speaker})`),
      warps: TRAINING.warps,
      speakers,
      frames,
      train: TRAINING.train,
      noise: TRAINING.noise,
      params: model.params,
    }, null, 1) + '\n');
    process.stderr.write(`[train:speaker] wrote ${path.relative(ROOT, out)} (${bytes.length} bytes) in ${((Date.now() - t0) / 1000).toFixed(0)} s\n`);
    return 0;
  } catch (e) {
    process.stderr.write(`train:speaker: ${e.message}\n`);
    return 1;
  }
}

if (process.argv[1] && fileURLToPath(import.meta.url) === path.resolve(process.argv[1])) {
  process.exitCode = main(process.argv.slice(2));
}
