import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const SCRIPT = path.join(ROOT, 'tools/lipsync/train-speaker.js');
// A refused command line must stop before Festival (PATH is emptied: reaching it would fail
// with another message) and before anything is written.
const run = (...args) => spawnSync(process.execPath, [SCRIPT, ...args], { encoding: 'utf8', env: { ...process.env, PATH: '' } });

test('train-speaker.js refuses unknown flags, stray arguments and a bad --out with status 2', () => {
  const cases = [
    [['--bogus'], 'unknown option --bogus'],
    [['model.vxw'], 'unexpected argument "model.vxw"'],
    [['--out'], '--out needs a value'],
    [['--out', '--quiet'], '--out needs a value'],
    [['--quiet', '--quiet'], '--quiet given twice'],
    [['--out', '/tmp/speaker.bin'], '--out must name a .vxw file (the manifest goes next to it as .json), got "/tmp/speaker.bin"'],
  ];
  for (const [args, message] of cases) {
    const r = run(...args);
    assert.equal(r.status, 2, args.join(' '));
    assert.equal(r.stderr, `train:speaker: ${message}\nusage: node tools/lipsync/train-speaker.js [--out FILE.vxw] [--quiet]\n`);
    assert.equal(r.stdout, '');
  }
});
