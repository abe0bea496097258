#!/usr/bin/env node
/**
 * lipsync CLI (issue 3), using the same wasm core as the browser:
 *   lipsync analyze [--model speaker|paper] [--enroll ENROLL.wav] [--finetune N] [--hop 512|256] [--no-onset] INPUT.wav
 *       one JSON object per frame: {"t": s, "vowel": "a"|"i"|"u"|"e"|"o"|"closed", "mouth": [13], "rms": n}
 *       (the speaker model, the default: a frame every 16 ms; the paper's network: every hop)
 *   lipsync enroll [--model speaker|paper] [--finetune N] ENROLL.wav
 *       one JSON object: the per-vowel fit (paper: also the chosen speaker set)
 * Exit status: 0 success, 1 unreadable/unsupported input, 2 usage error.
 * @module tools/lipsync/cli
 */
import { readFileSync } from 'node:fs';
import { parseWav } from './wav.js';
import { analyzeWav, enrollFromWav, loadKeyShapes, DEFAULTS, MODELS } from './analysis.js';
import { ENROL_VOWELS, HOP_DEFAULT, SPEAKER_HOP } from '../../protocol/voice-constants.js';
import { EXIT_USAGE, UsageError, flagValue, parseInteger } from './cli-args.js';

const USAGE = `usage: lipsync analyze [--model speaker|paper] [--enroll ENROLL.wav] [--finetune N] [--hop 512|256] [--no-onset] INPUT.wav
       lipsync enroll [--model speaker|paper] [--finetune N] ENROLL.wav
  --model speaker (default): the speaker model, a frame every 16 ms, decided 32 ms later;
  --model paper: the paper's 20-20-13 network (--finetune, --hop and --no-onset apply to it only)`;

function parseArgs(argv) {
  const [command, ...rest] = argv;
  if (command !== 'analyze' && command !== 'enroll') throw new UsageError(command ? `unknown command "${command}"` : 'no command');
  const opts = { command, model: 'speaker', finetune: 0, hop: HOP_DEFAULT, onset: true, files: [], paperOnly: [] };
  for (let i = 0; i < rest.length; i++) {
    const a = rest[i];
    const value = () => flagValue(rest, i++);
    if (a === '--enroll' && command === 'analyze') opts.enroll = value();
    else if (a === '--model') opts.model = value();
    else if (a === '--finetune') { opts.finetune = parseInteger(a, value(), 0); opts.paperOnly.push(a); }
    else if (a === '--hop' && command === 'analyze') { opts.hop = parseInteger(a, value(), 1); opts.paperOnly.push(a); }
    else if (a === '--no-onset' && command === 'analyze') { opts.onset = false; opts.paperOnly.push(a); }
    else if (a.startsWith('--')) throw new UsageError(`unknown option ${a}`);
    else opts.files.push(a);
  }
  if (opts.files.length !== 1) throw new UsageError(`expected one WAV file, got ${opts.files.length}`);
  if (!Number.isInteger(opts.finetune) || opts.finetune < 0) throw new UsageError('--finetune must be a non-negative integer');
  if (opts.hop !== HOP_DEFAULT && opts.hop !== SPEAKER_HOP) throw new UsageError('--hop must be 512 or 256');
  if (!MODELS.includes(opts.model)) throw new UsageError(`--model must be ${MODELS.join(' or ')}, got "${opts.model}"`);
  if (opts.model !== 'paper' && opts.paperOnly.length) throw new UsageError(`${opts.paperOnly[0]} applies to --model paper only`);
  return opts;
}

function readWav(file) {
  let bytes;
  try {
    bytes = readFileSync(file);
  } catch (e) {
    throw new Error(`${file}: cannot read (${e.code})`);
  }
  try {
    return parseWav(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
  } catch (e) {
    e.message = `${file}: ${e.message}`;
    throw e;
  }
}

const round = (v, d) => Number(v.toFixed(d));

/**
 * Runs the CLI.
 * @param {string[]} argv arguments after the script name
 * @param {{stdout: {write(s:string):void}, stderr: {write(s:string):void}}} io
 * @returns {number} exit status
 */
export function main(argv, io = process) {
  let opts;
  try {
    opts = parseArgs(argv);
  } catch (e) {
    if (!(e instanceof UsageError)) throw e;
    io.stderr.write(`lipsync: ${e.message}\n${USAGE}\n`);
    return EXIT_USAGE;
  }
  try {
    if (opts.command === 'enroll') {
      const { result } = enrollFromWav(readWav(opts.files[0]), { finetuneSteps: opts.finetune, model: opts.model });
      if (opts.model === 'speaker') {
        io.stdout.write(JSON.stringify({
          model: 'speaker',
          separation: round(result.separation, 3),
          perVowel: result.perVowel.map((p) => ({ vowel: p.vowel, frames: p.frames, separation: round(p.separation, 3), accuracy: round(p.accuracy, 3) })),
        }) + '\n');
        return 0;
      }
      io.stdout.write(JSON.stringify({
        speaker: result.label,
        index: result.index,
        rmsMm: round(result.rmsMm, 3),
        rmsAfterFinetuneMm: round(result.rmsAfterFinetuneMm, 3),
        perVowel: result.perVowel.map((p) => ({ vowel: p.vowel, rmsMm: round(p.rmsMm, 3), frames: p.frames, accuracy: round(p.accuracy, 3) })),
      }) + '\n');
      return 0;
    }
    const profile = opts.enroll ? enrollFromWav(readWav(opts.enroll), { finetuneSteps: opts.finetune, model: opts.model }).profile : undefined;
    const keys = loadKeyShapes(DEFAULTS.mouth);
    const frames = analyzeWav(readWav(opts.files[0]), { profile, model: opts.model, hop: opts.hop, onset: opts.onset, onKeys: (trained) => {
      const drift = Math.max(...trained.flatMap((k, i) => k.map((v, j) => Math.abs(v - keys[i][j]))));
      if (drift > 1e-3) io.stderr.write(`lipsync: warning: the weights were trained on other key shapes than static/models/mouth.json (up to ${drift.toFixed(2)} mm apart); run npm run train\n`);
    } });
    let out = '';
    for (const f of frames) {
      out += JSON.stringify({
        t: round(f.t, 4),
        vowel: f.vowel,
        mouth: Array.from(f.mouth, (v) => round(v, 3)),
        rms: round(f.rms, 6),
      }) + '\n';
      if (out.length > 1 << 16) { io.stdout.write(out); out = ''; }
    }
    io.stdout.write(out);
    return 0;
  } catch (e) {
    // The core names the vowel to redo and the one it sounded like.
    const which = e.errorName === 'ERR_ENROL_CONFUSED' ? ` (redo "${ENROL_VOWELS[e.detail.expected]}": it sounds like "${ENROL_VOWELS[e.detail.got]}")` : '';
    io.stderr.write(`lipsync: ${e.message}${which}\n`);
    return 1;
  }
}

if (import.meta.url === `file://${process.argv[1]}` || process.argv[1]?.endsWith('tools/lipsync/cli.js')) {
  process.exitCode = main(process.argv.slice(2));
}
