import { test } from 'node:test';
import assert from 'node:assert/strict';
import { EXIT_USAGE, UsageError, flagValue, parseFlags, parseInteger } from '../../tools/lipsync/cli-args.js';

const SPEC = { '--out': { value: 'string' }, '--words': { value: 'integer', min: 1 }, '--seed': { value: 'integer' }, '--quiet': {} };
const refused = (argv, message) => assert.throws(() => parseFlags(argv, SPEC), (e) => e instanceof UsageError && e.message === message, argv.join(' '));

test('valid flags are read by name; absent ones stay absent', () => {
  assert.deepEqual(parseFlags([], SPEC), {});
  assert.deepEqual(parseFlags(['--quiet', '--words', '12', '--out', 'dir', '--seed', '0'], SPEC), { '--quiet': true, '--words': 12, '--out': 'dir', '--seed': 0 });
  assert.equal(EXIT_USAGE, 2);
});

test('unknown, stray, repeated and value-less flags are refused with a message naming them', () => {
  refused(['--bogus'], 'unknown option --bogus');
  refused(['extra'], 'unexpected argument "extra"');
  refused(['--quiet', '--quiet'], '--quiet given twice');
  refused(['--out'], '--out needs a value');
  refused(['--out', ''], '--out needs a value');
  refused(['--out', '--quiet'], '--out needs a value');
});

test('integers must be plain decimal digits in range; Number() would have taken "", " 5", "0x10" and "1e2"', () => {
  refused(['--words', 'abc'], '--words must be a positive integer, got "abc"');
  refused(['--words', '0'], '--words must be a positive integer, got "0"');
  refused(['--seed', '-1'], '--seed must be a non-negative integer, got "-1"');
  for (const text of [' 5', '0x10', '1e2', '2.5', '9007199254740993']) {
    assert.throws(() => parseInteger('--seed', text), { message: `--seed must be a non-negative integer, got "${text}"` });
  }
  assert.throws(() => parseInteger('--n', '2', 3), { message: '--n must be an integer of at least 3, got "2"' });
  assert.equal(parseInteger('--n', '007', 3), 7);
});

test('flagValue takes the word after the flag unless it is missing or another flag', () => {
  assert.equal(flagValue(['--out', 'x'], 0), 'x');
  assert.throws(() => flagValue(['--out', '--x'], 0), { message: '--out needs a value' });
});
