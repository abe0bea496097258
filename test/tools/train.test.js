import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseTrainArgs } from '../../tools/lipsync/train.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const TRAIN = path.join(ROOT, 'tools/lipsync/train.js');
// Nothing here may reach Festival or cargo: PATH is emptied, so a command line that got that far
// would fail with another message.
const run = (...args) => spawnSync(process.execPath, [TRAIN, ...args], { encoding: 'utf8', env: { ...process.env, PATH: '' } });

test('train.js passes the trainer its arguments, without its own flags, and picks the default corpus', () => {
  assert.deepEqual(parseTrainArgs([]), { useDefaultCorpus: true, childPitch: false, quiet: false, trainerArgs: [] });
  assert.deepEqual(parseTrainArgs(['--child-pitch', '--quiet', '--epochs', '3']), { useDefaultCorpus: true, childPitch: true, quiet: true, trainerArgs: ['--quiet', '--epochs', '3'] });
  for (const args of [['--no-diphone'], ['--tiny', '--out', '/tmp/t.vxw'], ['--diphone', 'dir']]) {
    assert.equal(parseTrainArgs(args).useDefaultCorpus, false, args.join(' '));
  }
  assert.deepEqual(parseTrainArgs(['--no-diphone', '--seed', '2']).trainerArgs, ['--seed', '2']);
});

test('train.js refuses contradicting, repeated or value-less flags with status 2 before building anything', () => {
  const cases = [
    [['--child-pitch', '--no-diphone'], '--child-pitch adds voices to the default diphone corpus, which --no-diphone leaves out'],
    [['--tiny', '--child-pitch'], '--child-pitch adds voices to the default diphone corpus, which --tiny leaves out'],
    [['--child-pitch', '--diphone', 'dir'], '--child-pitch adds voices to the default diphone corpus, which --diphone DIR leaves out'],
    [['--no-diphone', '--diphone', 'dir'], '--no-diphone and --diphone DIR contradict each other'],
    [['--no-diphone', '--no-diphone'], '--no-diphone given twice'],
    [['--diphone'], '--diphone needs a value'],
    [['--diphone', '--quiet'], '--diphone needs a value'],
  ];
  for (const [args, message] of cases) {
    const r = run(...args);
    assert.equal(r.status, 2, args.join(' '));
    assert.equal(r.stderr, `train: ${message}\n`, args.join(' '));
    assert.equal(r.stdout, '');
  }
});
