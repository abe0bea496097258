/**
 * Strict command lines for the tools in tools/lipsync: a flag must be known and given once, a
 * value must be present and parse and lie in its range. Nothing is replaced by a default: a bad
 * command line throws a {@link UsageError} whose message names the flag and the rule, and the
 * tool prints it and exits with {@link EXIT_USAGE} (issue 17 §3). The native trainer's flags
 * follow the same rules (wasm-dsp/voice-train/src/cli.rs).
 * @module tools/lipsync/cli-args
 */

/** Exit status of a refused command line (as `voice-train` and `lipsync`). */
export const EXIT_USAGE = 2;

/** A refused command line. */
export class UsageError extends Error {}

/**
 * Reads an integer of at least `min`, written in decimal digits (no sign, blanks, exponent or
 * hex, which `Number()` would accept or turn into 0).
 * @param {string} flag the flag it belongs to, for the message
 * @param {string} text
 * @param {number} [min=0]
 * @returns {number}
 * @throws {UsageError} e.g. `--words must be a positive integer, got "abc"`
 */
export function parseInteger(flag, text, min = 0) {
  const v = /^-?\d+$/.test(text) ? Number(text) : NaN;
  if (!Number.isSafeInteger(v) || v < min) {
    const rule = min === 0 ? 'a non-negative integer' : min === 1 ? 'a positive integer' : `an integer of at least ${min}`;
    throw new UsageError(`${flag} must be ${rule}, got "${text}"`);
  }
  return v;
}

/**
 * The value after flag `argv[i]`: present, not empty and not itself a flag (a value never
 * starts with `--`; such a word is the next flag, and this one's value is missing).
 * @param {string[]} argv
 * @param {number} i index of the flag
 * @returns {string}
 * @throws {UsageError} `--out needs a value`
 */
export function flagValue(argv, i) {
  const v = argv[i + 1];
  if (v === undefined || v === '' || v.startsWith('--')) throw new UsageError(`${argv[i]} needs a value`);
  return v;
}

/**
 * Parses flags against a spec. Every argument must be a flag of `spec`; flags with `value:
 * 'string'` or `value: 'integer'` (with `min`, default 0) take the next argument as their value,
 * the others are switches.
 * @param {string[]} argv
 * @param {Record<string, {value?: 'string'|'integer', min?: number}>} spec
 * @returns {Record<string, string|number|true>} the flags given, by name (`'--out'`)
 * @throws {UsageError} for an unknown flag, a stray argument, a flag given twice, a missing or
 *   bad value
 */
export function parseFlags(argv, spec) {
  const out = {};
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (!Object.hasOwn(spec, a)) throw new UsageError(a.startsWith('-') ? `unknown option ${a}` : `unexpected argument "${a}"`);
    if (Object.hasOwn(out, a)) throw new UsageError(`${a} given twice`);
    const { value, min = 0 } = spec[a];
    if (!value) {
      out[a] = true;
      continue;
    }
    const text = flagValue(argv, i++);
    out[a] = value === 'integer' ? parseInteger(a, text, min) : text;
  }
  return out;
}
