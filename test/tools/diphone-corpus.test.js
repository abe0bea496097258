import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { CHILD_PITCH_SETS, DEFAULT_DIR, DIPHONE_VOICES, buildCorpus, parseCorpusArgs, parseSegs, phoneClass, wordList } from '../../tools/lipsync/diphone-corpus.js';

test('phone classes: our vowels (Italian stressed and open ones too), pauses, lip closures, other consonants', () => {
  for (const [p, c] of [['a1', 'a'], ['a:', 'a'], ['E1', 'e'], ['O', 'o'], ['u', 'u'], ['i1', 'i'], ['#', 'sil'], ['pau', 'sil'], ['m', 'lab'], ['b', 'lab'], ['p', 'lab'], ['k', 'cons'], ['d~', 'cons'], ['y', 'cons']]) {
    assert.equal(phoneClass(p), c, p);
  }
});

test('Festival segment lists become spans from the previous end to this end', () => {
  const spans = parseSegs('#\n0.3000 100 #\n0.3617 100 b\n0.4953 100 a1\n');
  assert.deepEqual(spans.map((s) => [s.start, s.end, s.cls]), [[0, 0.3, 'sil'], [0.3, 0.3617, 'lab'], [0.3617, 0.4953, 'a']]);
});

test('the word list is fixed by its seed and holds every vowel alone and in syllables', () => {
  const a = wordList(300, 1);
  assert.deepEqual(a, wordList(300, 1));
  assert.notDeepEqual(a, wordList(300, 2));
  for (const v of 'aiueo') assert.ok(a.includes(v), `bare ${v}`);
  assert.ok(a.every((w) => /^[a-z]+$/.test(w)));
});

test('Festival speaks a few words with a real diphone voice; every vowel phone is labelled', () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'diphone-'));
  try {
    const voice = DIPHONE_VOICES.find((v) => v.voice === 'lp_diphone');
    const res = buildCorpus({ out: dir, words: 12, quiet: true, voices: [voice] });
    assert.equal(res.voices[0].words, 12);
    const files = readdirSync(path.join(dir, 'lp_diphone'));
    assert.equal(files.filter((f) => f.endsWith('.f32')).length, 12);
    const labs = files.filter((f) => f.endsWith('.lab')).map((f) => readFileSync(path.join(dir, 'lp_diphone', f), 'utf8'));
    const classes = new Set(labs.flatMap((l) => l.trim().split('\n').map((x) => x.split(' ')[2])));
    for (const c of ['a', 'sil']) assert.ok(classes.has(c), `class ${c} in ${[...classes]}`);
    // The audio is 16 kHz float32 and as long as the phones say.
    const raw = readFileSync(path.join(dir, 'lp_diphone', '001.f32'));
    const last = Number(labs[1].trim().split('\n').pop().split(' ')[1]);
    assert.ok(Math.abs(raw.length / 4 / 16000 - last) < 0.05, `${raw.length / 4 / 16000} s vs ${last} s`);
    // A second run finds the voice up to date and does not speak again, and removes a voice
    // directory that is not in its list (the trainer would read it).
    mkdirSync(path.join(dir, 'stale_diphone'));
    const mtime = () => statSync(path.join(dir, 'lp_diphone', '001.f32')).mtimeMs;
    const before = mtime();
    buildCorpus({ out: dir, words: 12, quiet: true, voices: [voice] });
    assert.equal(mtime(), before, 'the words were written again');
    assert.ok(!existsSync(path.join(dir, 'stale_diphone')));
    assert.throws(() => buildCorpus({ out: dir, words: 2, quiet: true, voices: [{ ...voice, voice: 'no_such_diphone' }] }), /festival could not speak "a" with no_such_diphone/);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

/** Median F0 (Hz) over the vowel phones of a written word: autocorrelation peak, 60-600 Hz. */
function vowelF0(dir, id) {
  const raw = readFileSync(path.join(dir, `${id}.f32`));
  const x = new Float32Array(raw.buffer, raw.byteOffset, raw.length / 4);
  const f0 = [];
  for (const line of readFileSync(path.join(dir, `${id}.lab`), 'utf8').trim().split('\n')) {
    const [s, e, c] = line.split(' ');
    if (!'aiueo'.includes(c)) continue;
    const mid = Math.round(((Number(s) + Number(e)) / 2) * 16000);
    const seg = x.subarray(mid - 320, mid + 320);
    let best = -Infinity;
    let lagAt = 0;
    for (let lag = 27; lag <= 267; lag++) {
      let c2 = 0;
      for (let i = 0; i + lag < seg.length; i++) c2 += seg[i] * seg[i + lag];
      c2 /= seg.length - lag;
      if (c2 > best) { best = c2; lagAt = lag; }
    }
    f0.push(16000 / lagAt);
  }
  return f0.sort((a, b) => a - b)[f0.length >> 1];
}

test('a set at a child\'s pitch: the same voice and words, each vowel near the pitch asked for', () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'diphone-pitch-'));
  try {
    const own = DIPHONE_VOICES.find((v) => v.voice === 'lp_diphone');
    const child = { ...CHILD_PITCH_SETS.find((v) => v.voice === 'lp_diphone'), words: 4, pitch: { lo: 380, hi: 400 } };
    assert.equal(child.dir, 'lp_diphone-child');
    const res = buildCorpus({ out: dir, words: 4, quiet: true, voices: [{ ...own, seed: 3 }, child] });
    assert.deepEqual(res.voices.map((v) => v.dir ?? v.voice), ['lp_diphone', 'lp_diphone-child']);
    // Word 1 is a consonant-vowel syllable in both sets (same list seed). Each syllable falls from
    // the drawn pitch to 0.9 times it, so the middle of the vowel lies within 340-400 Hz.
    const high = vowelF0(path.join(dir, 'lp_diphone-child'), '001');
    const low = vowelF0(path.join(dir, 'lp_diphone'), '001');
    assert.ok(high > 320 && high < 420, `child pitch ${high} Hz`);
    assert.ok(low < 300, `own pitch ${low} Hz`);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('the command line: defaults, and bad counts or unknown flags refused with status 2 before Festival runs', () => {
  assert.deepEqual(parseCorpusArgs([]), { out: DEFAULT_DIR, words: 300, seed: 1, quiet: false });
  assert.deepEqual(parseCorpusArgs(['--words', '12', '--seed', '0', '--out', 'rel', '--quiet']), { out: path.resolve('rel'), words: 12, seed: 0, quiet: true });
  const script = path.join(path.dirname(fileURLToPath(import.meta.url)), '../../tools/lipsync/diphone-corpus.js');
  const cases = [
    [['--words', 'abc'], '--words must be a positive integer, got "abc"'],
    [['--words', '0'], '--words must be a positive integer, got "0"'],
    [['--seed', '-1'], '--seed must be a non-negative integer, got "-1"'],
    [['--seed', '1.5'], '--seed must be a non-negative integer, got "1.5"'],
    [['--words'], '--words needs a value'],
    [['--out', '--quiet'], '--out needs a value'],
    [['--word', '5'], 'unknown option --word'],
  ];
  for (const [args, message] of cases) {
    // PATH emptied: a command line that reached buildCorpus would fail on Festival instead.
    const r = spawnSync(process.execPath, [script, ...args], { encoding: 'utf8', env: { ...process.env, PATH: '' } });
    assert.equal(r.status, 2, args.join(' '));
    assert.equal(r.stderr, `diphone-corpus: ${message}\nusage: node tools/lipsync/diphone-corpus.js [--out DIR] [--words N] [--seed S] [--quiet]\n`);
  }
});
