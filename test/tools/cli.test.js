import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { encodeWav, parseWav } from '../../tools/lipsync/wav.js';
import { ROOT, ENROLL_WAV, noise } from '../voice/helpers.js';

const CLI = path.join(ROOT, 'tools/lipsync/cli.js');
const dir = mkdtempSync(path.join(tmpdir(), 'lipsync-'));
const run = (...args) => spawnSync(process.execPath, [CLI, ...args], { encoding: 'utf8' });
const file = (name, bytes) => { const p = path.join(dir, name); writeFileSync(p, bytes); return p; };

/** Majority vowel of each run of >= 5 non-closed frames. */
function segmentMajorities(v) {
  const out = [];
  let seg = [];
  for (const x of [...v, 'closed']) {
    if (x !== 'closed') { seg.push(x); continue; }
    if (seg.length >= 5) {
      const count = {};
      seg.forEach((s) => { count[s] = (count[s] ?? 0) + 1; });
      out.push(Object.entries(count).sort((a, b) => b[1] - a[1])[0][0]);
    }
    seg = [];
  }
  return out;
}

test('analyze (speaker model, the default) prints one JSON object per 16 ms frame, each decided two frames later', () => {
  const r = run('analyze', ENROLL_WAV);
  assert.equal(r.status, 0, r.stderr);
  const lines = r.stdout.trim().split('\n').map((l) => JSON.parse(l));
  // 84800 samples -> floor((84800 - 512) / 256) + 1 = 330 frames; the last two have no
  // look-ahead yet when the file ends.
  assert.equal(lines.length, 328);
  lines.forEach((o, i) => {
    assert.deepEqual(Object.keys(o), ['t', 'vowel', 'mouth', 'rms']);
    assert.equal(o.t, Number(((i * 256 + 256) / 16000).toFixed(4)));
    assert.ok(['a', 'i', 'u', 'e', 'o', 'closed'].includes(o.vowel));
    assert.equal(o.mouth.length, 13);
  });
  assert.equal(lines[0].vowel, 'closed', 'leading silence');
  // Without enrolment the five espeak vowels already come out in order.
  assert.deepEqual(segmentMajorities(lines.map((o) => o.vowel)), ['a', 'i', 'u', 'e', 'o']);
});

test('enroll (speaker model) prints each vowel\'s separation; a take of one vowel five times is refused naming the vowel to redo', () => {
  const r = run('enroll', ENROLL_WAV);
  assert.equal(r.status, 0, r.stderr);
  const o = JSON.parse(r.stdout);
  assert.equal(o.model, 'speaker');
  assert.deepEqual(o.perVowel.map((p) => p.vowel), ['a', 'i', 'u', 'e', 'o']);
  assert.ok(o.perVowel.every((p) => p.frames >= 8 && p.accuracy === 1 && p.separation > 2), JSON.stringify(o));
  // The first vowel (a) five times over: the core refuses it and names i (the second) as too like a.
  const wav = parseWav(new Uint8Array(readFileSync(ENROLL_WAV)));
  const x = wav.samples;
  const a = x.subarray(0, Math.round(x.length / 5));
  const five = new Float32Array(a.length * 5);
  for (let k = 0; k < 5; k++) five.set(a, k * a.length);
  const bad = run('enroll', file('five-a.wav', encodeWav(five, wav.sampleRateHz)));
  assert.equal(bad.status, 1);
  assert.match(bad.stderr, /ERR_ENROL_CONFUSED: two enrolment vowels sound alike.*\(redo "[iueo]": it sounds like "[aiueo]"\)/);
});

test('analyze --model paper --no-onset prints one JSON object per 32 ms frame', () => {
  const r = run('analyze', '--model', 'paper', '--no-onset', ENROLL_WAV);
  assert.equal(r.status, 0, r.stderr);
  const lines = r.stdout.trim().split('\n').map((l) => JSON.parse(l));
  // 5.3 s at 16 kHz = 84800 samples -> floor((84800 - 512) / 512) + 1 = 165 frames.
  assert.equal(lines.length, 165);
  lines.forEach((o, i) => {
    assert.deepEqual(Object.keys(o), ['t', 'vowel', 'mouth', 'rms']);
    assert.equal(o.t, Number(((i * 512 + 256) / 16000).toFixed(4)));
    assert.ok(['a', 'i', 'u', 'e', 'o', 'closed'].includes(o.vowel));
    assert.equal(o.mouth.length, 13);
    assert.ok(o.rms >= 0);
  });
  assert.equal(lines[0].vowel, 'closed', 'leading silence');
});

test('analyze --model paper adds an onset frame at each vowel onset; t is each frame\'s window centre', () => {
  const r = run('analyze', '--model', 'paper', ENROLL_WAV);
  assert.equal(r.status, 0, r.stderr);
  const lines = r.stdout.trim().split('\n').map((l) => JSON.parse(l));
  assert.deepEqual(Object.keys(lines[0]), ['t', 'vowel', 'mouth', 'rms']);
  // Gaps are one hop (32 ms) except around onset frames: multiples of 4 ms, shorter.
  const gaps = lines.slice(1).map((o, i) => Math.round((o.t - lines[i].t) * 16000));
  const short = gaps.filter((g) => g !== 512);
  assert.ok(short.every((g) => g > 0 && g < 512 && g % 64 === 0), short.join(' '));
  // Five vowels (a i u e o) separated by silence: at least one onset frame each, and at most
  // one hop's worth (8) each while the mouth still shows closed.
  const onsets = gaps.map((g, i) => (g !== 512 && (i === 0 || gaps[i - 1] === 512) ? 1 : 0)).reduce((a, b) => a + b, 0);
  assert.equal(onsets, 5, short.join(' '));
  assert.ok(short.length <= 5 * 8 * 2, short.join(' '));
  const plain = Math.round((lines.at(-1).t - lines[0].t) * 16000 / 512);
  assert.ok(lines.length > plain && lines.length <= plain + 5 * 8, `${lines.length} frames, ${plain} hops`);
});

test('analyze --enroll follows the enrolled vowels in order', () => {
  const r = run('analyze', '--enroll', ENROLL_WAV, ENROLL_WAV);
  assert.equal(r.status, 0, r.stderr);
  const v = r.stdout.trim().split('\n').map((l) => JSON.parse(l).vowel);
  assert.deepEqual(segmentMajorities(v), ['a', 'i', 'u', 'e', 'o'], v.map((x) => x[0]).join(''));
});

test('silence and quiet noise at 44.1 kHz stereo float are all closed', () => {
  const x = new Float32Array(44100 * 2);
  x.set(noise(44100, 0.001, 5), 44100);
  const p = file('quiet.wav', encodeWav(x, 44100, { encoding: 'float32', channels: 2 }));
  const r = run('analyze', p);
  assert.equal(r.status, 0, r.stderr);
  const v = r.stdout.trim().split('\n').map((l) => JSON.parse(l).vowel);
  assert.ok(v.length > 55);
  assert.deepEqual([...new Set(v)], ['closed']);
});

test('enroll --model paper prints the chosen speaker and per-vowel fit', () => {
  const r = run('enroll', '--model', 'paper', ENROLL_WAV);
  assert.equal(r.status, 0, r.stderr);
  const o = JSON.parse(r.stdout);
  assert.match(o.speaker, /^(generic|pols-[mf]-\d\d)$/);
  assert.deepEqual(o.perVowel.map((p) => p.vowel), ['a', 'i', 'u', 'e', 'o']);
  assert.ok(o.perVowel.every((p) => p.frames >= 4));
});

test('unsupported or broken input: clear error, exit 1', () => {
  const eight = encodeWav([0, 0], 16000);
  new DataView(eight.buffer).setUint16(34, 8, true);
  const cases = [
    [file('eight.wav', eight), /ERR_WAV_BITS: 8-bit PCM is not supported/],
    [file('text.wav', 'hello, not audio'), /ERR_WAV_NOT_RIFF/],
    [path.join(dir, 'missing.wav'), /cannot read \(ENOENT\)/],
    [file('rate.wav', encodeWav(new Float32Array(100), 44057)), /ERR_RATE_UNSUPPORTED/],
  ];
  for (const [p, re] of cases) {
    const r = run('analyze', p);
    assert.equal(r.status, 1, p);
    assert.match(r.stderr, re);
    assert.equal(r.stdout, '');
  }
  const noVowels = file('silence.wav', encodeWav(new Float32Array(16000), 16000));
  const r = run('enroll', noVowels);
  assert.equal(r.status, 1);
  assert.match(r.stderr, /ERR_ENROL_SEGMENTS: expected 5 voiced segments/);
});

test('usage errors exit 2', () => {
  for (const args of [[], ['frobnicate', 'x.wav'], ['analyze'], ['analyze', '--model', 'paper', '--hop', '100', 'x.wav'], ['analyze', '--bogus', 'x.wav'], ['analyze', '--model', 'cnn', 'x.wav'], ['analyze', '--hop', '256', 'x.wav']]) {
    const r = run(...args);
    assert.equal(r.status, 2, args.join(' '));
    assert.match(r.stderr, /usage: lipsync analyze/);
  }
});

test('a value Number() would have misread (as 0 or 512), or one that is the next flag, is refused naming the flag', () => {
  for (const [args, message] of [
    [['analyze', '--model', 'paper', '--finetune', '', 'x.wav'], '--finetune needs a value'],
    [['enroll', '--model', 'paper', '--finetune', ' 5', 'x.wav'], '--finetune must be a non-negative integer, got " 5"'],
    [['analyze', '--model', 'paper', '--hop', '0x200', 'x.wav'], '--hop must be a positive integer, got "0x200"'],
    [['analyze', '--enroll', '--model', 'paper', 'x.wav'], '--enroll needs a value'],
  ]) {
    const r = run(...args);
    assert.equal(r.status, 2, args.join(' '));
    assert.ok(r.stderr.startsWith(`lipsync: ${message}\nusage: lipsync analyze`), r.stderr);
  }
});
