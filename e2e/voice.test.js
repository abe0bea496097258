// Voices through the room: two users with fake microphones (WAVs made by espeak-ng at test time),
// one browser process each. A says a, i, u, e, o: at B, A's mouth goes through those vowels in
// that order while B's output carries A's voice; B walks away: A's gain falls and beyond the
// hearing radius no audio arrives; with 10% of audio packets dropped the audio goes on.
import test from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { chooseMenuItem } from './helpers/room-menu.js';
import { startTakeOnCue, takeLoop } from './helpers/voice-take.js';
import { encodeWav, parseWav } from '../tools/lipsync/wav.js';
import { waitUntil } from '../test/helpers/wait.js';

const VIEWPORT = { width: 480, height: 300 };
const VOWELS = ['a', 'i', 'u', 'e', 'o'];

/**
 * a, i, u, e, o sustained, laid out on the guided voice setup's timeline (e2e/helpers/voice-take.js:
 * 4 s of silence, each vowel 1.7 s from its prompt, 2 s of silence; a loop of 14.9 s).
 */
function makeSpeech(dir) {
  const vowels = VOWELS.map((v) => {
    const raw = path.join(dir, `${v}-raw.wav`);
    const wav = path.join(dir, `${v}.wav`);
    // Phoneme input: one sustained vowel of about 2 s (plain letters are read as separate
    // syllables); the silence before it is cut, so that the vowel starts with its prompt.
    execFileSync('espeak-ng', ['-v', 'ja', '-s', '80', '-w', raw, `[[${v}:${v}:${v}:]]`]);
    execFileSync('sox', [raw, '-r', '16000', '-c', '1', '-b', '16', wav, 'silence', '1', '0.02', '1%']);
    return parseWav(new Uint8Array(readFileSync(wav))).samples;
  });
  const out = path.join(dir, 'speech.wav');
  const loop = takeLoop(vowels, 16000);
  writeFileSync(out, encodeWav(loop.samples, 16000));
  const quiet = path.join(dir, 'quiet.wav');
  execFileSync('sox', ['-n', '-r', '16000', '-c', '1', '-b', '16', quiet, 'trim', '0', '30']);
  return { speech: out, quiet, loopS: loop.loopS };
}

const micArgs = (file, loop = false) => ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-audio-capture=${file}${loop ? '' : '%noloop'}`];

/** Runs of the same non-closed vowel, at least `minSamples` long, in order of appearance. */
export function vowelRuns(samples, minSamples = 3) {
  const runs = [];
  let cur = null;
  for (const v of samples) {
    if (cur && cur.v === v) cur.n++;
    else { cur = { v, n: 1 }; runs.push(cur); }
  }
  const seq = runs.filter((r) => r.v !== 'closed' && r.n >= minSamples).map((r) => r.v);
  return seq.filter((v, i) => i === 0 || v !== seq[i - 1]);
}

test('voice: mouth follows the voice in order, distance gain, hearing radius, packet loss', { timeout: 240000 }, async (t) => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'cyberspace-voice-'));
  const wavs = makeSpeech(dir);
  const server = await startTestServer({ testDropAudioFraction: 0.1 });
  const users = [];
  t.after(async () => {
    for (const u of users) await u.close();
    await server.close();
    rmSync(dir, { recursive: true, force: true });
  });
  const B = await launchUser({ viewport: VIEWPORT, extraArgs: micArgs(wavs.quiet) });
  users.push(B);
  await B.page.goto(`${server.url}/r/voice-room?name=Bob`);
  await waitForState(B.page, () => window.cyberspace?.state().connected && window.cyberspace.state().audio?.transmitting !== undefined);
  // A's recording loops, so that A is still talking when B has walked out of range.
  const A = await launchUser({ viewport: VIEWPORT, extraArgs: micArgs(wavs.speech, true) });
  users.push(A);
  await A.page.goto(`${server.url}/r/voice-room?name=Alice`);
  await waitForState(B.page, () => window.cyberspace.state().peers.some((p) => p.name === 'Alice'));

  // A teaches the avatar its voice first (the paper's five vowels, in the guided take), as a
  // new user would: Voice setup, Start on the beat (the loop's "a" on the "a" prompt), the take
  // finishes by itself, Finish. A user whose take is refused (the dialog says why) records it
  // again: at most three takes.
  await waitForState(A.page, () => window.cyberspace.state().audio?.sender && window.cyberspace.voiceSetup);
  // (at 480 px the menu bar folds its items behind the Menu button: chooseMenuItem opens it first)
  await chooseMenuItem(A.page, '#voice-setup');
  let label = null;
  for (let take = 1; take <= 3 && !label; take++) {
    await startTakeOnCue(A.page, { loopS: wavs.loopS, selector: take === 1 ? '#voice-take-start' : '#voice-take-again' });
    const outcome = await waitForState(A.page, () => {
      const s = window.cyberspace.voiceSetup.state();
      return (s.step === 'preview' && `label:${s.result.label}`) || (s.step === 'refused' && `failed:${s.refusal.message}`);
    }, { timeoutMs: 40000 });
    if (outcome.startsWith('label:')) label = outcome.slice(6);
    else t.diagnostic(`take ${take} refused: ${outcome.slice(7)}`);
  }
  assert.ok(label, 'A enrolled within three takes');
  assert.equal(await A.page.evaluate(() => window.cyberspace.state().audio.voiceLabel), label);
  t.diagnostic(`A enrolled as ${label}`);
  await screenshot(A.page, '21-alice-enrolled');
  await A.page.getByRole('button', { name: 'Finish' }).click();

  // Follow A's mouth at B, and B's output level, until A's mouth went through a i u e o (the
  // recording loops, ~15 s a pass: at most two and a half passes).
  // Sampled in B's page every 40 ms and read in batches: one DevTools round trip per sample was
  // too slow on a loaded machine (a 1.7 s vowel then got fewer than the three samples of a run).
  await B.page.evaluate(() => {
    window.voiceTestSamples = [];
    window.voiceTestTimer = setInterval(() => {
      const s = window.cyberspace.state();
      window.voiceTestSamples.push({ vowel: s.peers.find((p) => p.name === 'Alice')?.vowel ?? null, loud: s.audio.outputLevelDb > -60 });
    }, 40);
  });
  let samples = [];
  const t0 = Date.now();
  const inOrder = (seq) => { let k = 0; for (const v of seq) if (v === VOWELS[k]) k++; return k; };
  while (Date.now() - t0 < 42000 && inOrder(vowelRuns(samples.map((x) => x.vowel))) < VOWELS.length) {
    await new Promise((r) => setTimeout(r, 500));
    samples = await B.page.evaluate(() => window.voiceTestSamples.slice());
  }
  await B.page.evaluate(() => clearInterval(window.voiceTestTimer));
  const vowels = samples.map((x) => x.vowel);
  const loudSamples = samples.filter((x) => x.loud).length;
  const seq = vowelRuns(vowels);
  await screenshot(B.page, '20-bob-hears-alice');
  const atB = await B.page.evaluate(() => window.cyberspace.state().peers.find((p) => p.name === 'Alice'));
  t.diagnostic(`vowel runs at B: ${seq.join(' ')}; loud samples ${loudSamples}; audio stats ${JSON.stringify(atB.audioStats)}`);
  assert.ok(loudSamples >= 10, `B's output carried A's voice (${loudSamples} loud samples)`);
  assert.ok(atB.audioStats.packets > 50, `audio packets arrived: ${atB.audioStats.packets}`);
  assert.ok(server.stats.audioDroppedByTest > 0, 'the server dropped some audio packets');
  assert.equal(atB.audioStats.decodeErrors, 0, 'no decoder errors');
  // A few packets may still be inside the decoder at the moment of reading.
  assert.ok(atB.audioStats.decoded >= atB.audioStats.packets * 0.95, `packets decoded: ${atB.audioStats.decoded} of ${atB.audioStats.packets}`);
  // In order: the five vowels appear as a subsequence of what B saw.
  assert.equal(inOrder(seq), VOWELS.length, `A's mouth at B went through a i u e o in order; saw ${seq.join(' ')}`);

  // B walks away from A: A's gain at B falls; beyond the hearing radius no audio arrives.
  const g0 = atB.gain;
  await B.page.keyboard.down('KeyS');
  await waitForState(B.page, () => {
    const s = window.cyberspace.state();
    const a = s.peers.find((p) => p.name === 'Alice');
    return Math.hypot(a.position[0] - s.self.position[0], a.position[2] - s.self.position[2]) > 30;
  }, { timeoutMs: 30000 });
  await B.page.keyboard.up('KeyS');
  const far = await B.page.evaluate(() => window.cyberspace.state().peers.find((p) => p.name === 'Alice'));
  assert.ok(g0 > 0 && far.gain < g0, `gain fell from ${g0} to ${far.gain}`);
  assert.equal(far.gain, 0);
  // The relay itself has B beyond A's hearing radius (it learnt so while B walked the last 5 m).
  const seat = (name) => [...server.sessions].find((s) => s.room && s.name === name);
  const apart = () => Math.hypot(seat('Alice').position[0] - seat('Bob').position[0], seat('Alice').position[2] - seat('Bob').position[2]);
  await waitUntil(() => apart() > server.limits.hearingRadiusM, { timeoutMs: 5000, what: `the server placing B beyond the hearing radius (${server.limits.hearingRadiusM} m)` });
  const before = far.audioStats.packets;
  // A talks on: 100 more packets (2 s) that would reach B if the radius let them through.
  const sentBefore = await A.page.evaluate(() => window.cyberspace.state().audio.sender.packets);
  await waitForState(A.page, (n) => window.cyberspace.state().audio.sender.packets >= n, { arg: sentBefore + 100, timeoutMs: 20000, what: 'A sending 100 more audio packets' });
  const later = await B.page.evaluate(() => window.cyberspace.state().peers.find((p) => p.name === 'Alice'));
  assert.equal(later.audioStats.packets, before, 'no audio packets from beyond the hearing radius');
  assert.equal(later.audible, false);
  const aState = await A.page.evaluate(() => window.cyberspace.state());
  assert.ok(aState.audio.sender.packets > atB.audioStats.packets, 'A kept talking meanwhile');
  assert.deepEqual(A.consoleErrors, []);
  assert.deepEqual(B.consoleErrors, []);
});
