// Expression from the voice (issue 19; docs/prosody.md): with "My voice moves my balloon" on, a
// speaker's prosody sways and hops its balloon and stressed syllables raise its brows, at every
// listener. Two users, one browser process each, face to face 3 m apart: B listens, its own
// microphone silent; A speaks through Chromium's fake microphone, in turn a lively utterance
// (a falling phrase line, every third syllable stressed by a high pitch and a louder peak) and a
// monotone one of the same syllables at one pitch and the same RMS level, both made here by the
// evaluation formant synthesiser (bench/voice/prosody-speech.js), each looping: 8 s of
// syllables, 2 s of silence. At B, A's prosody (window.cyberspace.state(), peers[].prosody: what
// B's own tracker makes of the pitch and level that A's mouth frames carry) and A's face as drawn
// (peers[].aus) must show more sway and hop, and brow raises, for the lively voice than for the
// monotone one. Silence: B has the option on too, and A sees nothing of B's silent microphone.
import test from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { chooseMenuItem } from './helpers/room-menu.js';
import { encodeWav } from '../tools/lipsync/wav.js';
import { syllableTrain, withSilence } from '../bench/voice/prosody-speech.js';

const RATE = 16000;
const VIEWPORT = { width: 640, height: 400 };
/** How long B watches each voice (s): more than one pass of the 10 s loop. */
const WATCH_S = 12;

const rms = (x) => Math.sqrt(x.reduce((a, v) => a + v * v, 0) / x.length);

function makeVoices(dir) {
  const out = {};
  for (const style of ['lively', 'monotone']) {
    const u = syllableTrain({ style, syllables: 32, seed: 5 });
    // a loop of 10 s: 8 s of syllables, then 2 s of silence
    const loop = new Float32Array(10 * RATE);
    loop.set(u.samples);
    out[style] = { file: path.join(dir, `${style}.wav`), rms: rms(u.samples) };
    writeFileSync(out[style].file, encodeWav(loop, RATE));
  }
  out.quiet = { file: path.join(dir, 'quiet.wav'), rms: 0 };
  writeFileSync(out.quiet.file, encodeWav(withSilence([], 30 * RATE), RATE));
  return out;
}

/** Audio settings (the menu bar's Audio item) -> "My voice moves my balloon", then Close. */
async function turnOn(page) {
  await chooseMenuItem(page, '#toggle-audio-settings');
  await page.check('#audio-voice-motion');
  assert.equal(await page.evaluate(() => window.cyberspace.state().audio.settings.voiceMotion), true);
  await page.click('#audio-close');
  await waitForState(page, () => window.cyberspace.state().audio.voiceMotion === true);
}

const micArgs = (file) => ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-audio-capture=${file}`];

/** At B, every ~100 ms for WATCH_S: A's prosody and A's brows as drawn; the maxima and counts. */
async function watch(B, aName) {
  const seen = { samples: 0, maxSwayDeg: 0, maxLiftM: 0, maxBrow: 0, maxAu1: 0, maxAu2: 0, maxLiveliness: 0, levelDb: null, rangeSt: 0, rateHz: 0, first: null, last: null, faces: new Set() };
  const t0 = Date.now();
  while (Date.now() - t0 < WATCH_S * 1000) {
    const a = await B.page.evaluate((name) => {
      const p = window.cyberspace.state().peers.find((x) => x.name === name);
      return p && { prosody: p.prosody, aus: p.aus, face: p.face };
    }, aName);
    if (a?.prosody) {
      const pr = a.prosody;
      seen.samples++;
      seen.first ??= pr;
      seen.last = pr;
      seen.maxSwayDeg = Math.max(seen.maxSwayDeg, pr.swayDeg ?? 0, pr.peak?.swayDeg ?? 0);
      seen.maxLiftM = Math.max(seen.maxLiftM, pr.peak?.liftM ?? 0);
      seen.maxBrow = Math.max(seen.maxBrow, pr.peak?.brow ?? 0);
      seen.maxLiveliness = Math.max(seen.maxLiveliness, pr.liveliness ?? 0);
      seen.maxAu1 = Math.max(seen.maxAu1, a.aus.AU1 ?? 0);
      seen.maxAu2 = Math.max(seen.maxAu2, a.aus.AU2 ?? 0);
      if (pr.levelDb !== null && pr.levelDb !== undefined) seen.levelDb = pr.levelDb;
      seen.rangeSt = Math.max(seen.rangeSt, pr.rangeSt ?? 0);
      seen.rateHz = Math.max(seen.rateHz, pr.rateHz ?? 0);
      seen.faces.add(a.face);
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  const stresses = (seen.last?.stresses ?? 0) - (seen.first?.stresses ?? 0);
  const nuclei = (seen.last?.nuclei ?? 0) - (seen.first?.nuclei ?? 0);
  return { ...seen, faces: [...seen.faces], stresses, nuclei };
}

test('prosody: a lively voice sways, hops and raises the brows more than a monotone one at the listener; silence none', { timeout: 240000 }, async (t) => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'cyberspace-prosody-'));
  const voices = makeVoices(dir);
  // the same level, by construction
  assert.ok(Math.abs(20 * Math.log10(voices.lively.rms / voices.monotone.rms)) < 0.1, 'lively and monotone at the same RMS');
  const server = await startTestServer();
  const users = [];
  t.after(async () => {
    for (const u of users) await u.close();
    await server.close();
    rmSync(dir, { recursive: true, force: true });
  });
  const B = await launchUser({ viewport: VIEWPORT, extraArgs: micArgs(voices.quiet.file) });
  users.push(B);
  // B at z = -3 facing A (+z), A at the origin facing B (-z)
  await B.page.goto(`${server.url}/r/prosody?name=Bea&x=0&z=-3&heading=${Math.PI}`);
  await waitForState(B.page, () => window.cyberspace?.state().connected && window.cyberspace.state().audio?.sender, { timeoutMs: 60000, what: 'B joined and sending' });
  await turnOn(B.page);

  const results = {};
  for (const style of ['lively', 'monotone']) {
    const name = `A-${style}`;
    const A = await launchUser({ viewport: VIEWPORT, extraArgs: micArgs(voices[style].file) });
    users.push(A);
    await A.page.goto(`${server.url}/r/prosody?name=${name}&x=0&z=0&heading=0`);
    await waitForState(A.page, () => window.cyberspace?.state().connected && window.cyberspace.state().audio?.sender, { timeoutMs: 60000, what: `${name} joined and sending` });
    assert.equal(await A.page.evaluate(() => window.cyberspace.state().audio.voiceMotion), false, 'off until the user turns it on');
    await turnOn(A.page);
    // B sees A's mouth frames carry a pitch byte (not OFF) once A speaks or sends its quiet frame
    await waitForState(B.page, (n) => window.cyberspace.state().peers.find((p) => p.name === n)?.prosody?.on === true, { arg: name, timeoutMs: 30000, what: `B receiving ${name}'s prosody` });
    await waitForState(A.page, () => window.cyberspace.state().peers.find((p) => p.name === 'Bea')?.prosody?.on === true, { timeoutMs: 30000, what: `${name} receiving B's (silent) prosody` });
    const seen = await watch(B, name);
    const own = await A.page.evaluate(() => window.cyberspace.state().self.prosody);
    // and what A sees of B, who has the option on and says nothing
    const silent = await A.page.evaluate(() => window.cyberspace.state().peers.find((p) => p.name === 'Bea')?.prosody);
    if (style === 'lively') await screenshot(B.page, 'prosody-1-bea-sees-lively');
    results[style] = { ...seen, own, silent };
    t.diagnostic(`${style}: B's silence at A: ${JSON.stringify(silent)}`);
    t.diagnostic(`${style}: ${seen.samples} samples; sway max ${seen.maxSwayDeg.toFixed(2)} deg, hop max ${(seen.maxLiftM * 100).toFixed(1)} cm, brow max ${seen.maxBrow.toFixed(2)} (AU1 drawn ${seen.maxAu1.toFixed(2)}, AU2 ${seen.maxAu2.toFixed(2)}), liveliness max ${seen.maxLiveliness.toFixed(2)}; ${seen.nuclei} nuclei, ${seen.stresses} stressed in ${WATCH_S} s; range ${seen.rangeSt.toFixed(1)} st, rate ${seen.rateHz.toFixed(1)}/s, level ${seen.levelDb?.toFixed(1)} dBFS; faces ${seen.faces.join(',')}; A's own: ${JSON.stringify(own)}`);
    assert.deepEqual(A.consoleErrors, [], `${name}: no errors in the console`);
    await A.close();
    users.splice(users.indexOf(A), 1);
    await waitForState(B.page, (n) => !window.cyberspace.state().peers.some((p) => p.name === n), { arg: name, timeoutMs: 30000, what: `${name} gone` });
  }

  const { lively, monotone } = results;
  // What B measured of A's voice: the lively one wide in pitch, the monotone one not; both at the
  // same level (the wire's level byte) and the same rate of syllables.
  assert.ok(lively.rangeSt >= 4, `lively pitch range ${lively.rangeSt.toFixed(1)} st`);
  assert.ok(monotone.rangeSt <= 1.5, `monotone pitch range ${monotone.rangeSt.toFixed(1)} st`);
  assert.ok(Math.abs(lively.levelDb - monotone.levelDb) < 4, `levels ${lively.levelDb} and ${monotone.levelDb} dBFS`);
  assert.ok(lively.nuclei >= 20 && monotone.nuclei >= 20, `syllables found: ${lively.nuclei} and ${monotone.nuclei}`);
  // The motion B shows.
  assert.ok(lively.maxSwayDeg > 2 * monotone.maxSwayDeg, `sway ${lively.maxSwayDeg.toFixed(2)} vs ${monotone.maxSwayDeg.toFixed(2)} deg`);
  assert.ok(lively.maxLiftM > 1.5 * monotone.maxLiftM, `hop ${lively.maxLiftM.toFixed(3)} vs ${monotone.maxLiftM.toFixed(3)} m`);
  assert.ok(lively.stresses >= 4, `${lively.stresses} stressed syllables in the lively voice`);
  assert.ok(monotone.stresses <= 1, `${monotone.stresses} stressed syllables in the monotone voice`);
  assert.ok(lively.maxBrow >= 0.3, `brow raise ${lively.maxBrow.toFixed(2)} for the lively voice`);
  if (lively.faces.includes('standard')) {
    // the brows as drawn on A's face at B (the face model's AU1 and AU2)
    assert.ok(lively.maxAu1 >= 0.2 && lively.maxAu2 >= 0.2, `AU1 ${lively.maxAu1.toFixed(2)}, AU2 ${lively.maxAu2.toFixed(2)} drawn`);
    assert.ok(monotone.maxAu1 < lively.maxAu1, `monotone AU1 ${monotone.maxAu1.toFixed(2)}`);
  }
  // Silence (B's microphone, seen by A): nothing at all, though B shares its prosody.
  for (const { silent } of [lively, monotone]) {
    assert.equal(silent?.on, true, 'B\'s mouth frames carry the pitch byte (unvoiced)');
    assert.deepEqual([silent.nuclei, silent.stresses, silent.liveliness, silent.swayDeg, silent.liftM, silent.brow], [0, 0, 0, 0, 0, 0], `B's silence at A: ${JSON.stringify(silent)}`);
    assert.deepEqual(silent.peak, { swayDeg: 0, liftM: 0, brow: 0 });
  }
  const selfB = await B.page.evaluate(() => window.cyberspace.state().self.prosody);
  assert.ok(selfB.on && selfB.nuclei === 0 && selfB.peak.swayDeg === 0, `B's own: ${JSON.stringify(selfB)}`);
  // A's own view of itself agrees on the kind of voice.
  assert.ok(lively.own.on && lively.own.rangeSt > monotone.own.rangeSt + 3, `A's own range: ${lively.own.rangeSt} vs ${monotone.own.rangeSt}`);
  assert.deepEqual(B.consoleErrors, [], 'B: no errors in the console');
});
