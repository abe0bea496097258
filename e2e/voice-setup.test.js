// Voice setup that guides (issue 18 §11), in real Chromium against the real server, with fake
// microphones. A good take (five held vowels, voiced by the formant synthesiser
// bench/voice/formant-synth.js for one Peterson & Barney speaker, laid out on the take's timeline)
// goes countdown 3-2-1, "Now say a" ... "Now say o" in order, is accepted, saved, and shows "Hear
// and see it" with Finish, which closes the dialog and says "Voice set up". A take of ordinary
// speech, looped (real recorded speech: Debian's Asterisk prompts, or espeak-ng where they are
// missing), is refused naming the vowels to redo in plain words, and nothing is saved. Screenshots
// of each step at 1280x720 in e2e/artifacts/voice-setup-*.png.
import test from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { HELD_S, startTakeOnCue, takeLoop } from './helpers/voice-take.js';
import { mulberry32, vowel as synthVowel } from '../bench/voice/formant-synth.js';
import { encodeWav } from '../tools/lipsync/wav.js';
import { ENROL_VOWELS } from '../protocol/voice-constants.js';
import { STORAGE_KEYS } from '../protocol/storage-keys.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const RATE = 16000;
const VIEWPORT = { width: 1280, height: 720 };
const micArgs = (file) => ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream', `--use-file-for-fake-audio-capture=${file}`];

/** Five held vowels of Peterson & Barney's speaker w50 (pb52.csv), on the take's timeline, looped. */
function heldVowelsWav(dir) {
  const rows = readFileSync(path.join(ROOT, 'static/models/voice/pb52.csv'), 'utf8').trim().split('\n').slice(1).map((l) => l.split(','));
  const CODES = { a: 'aa', i: 'iy', u: 'uw', e: 'eh', o: 'ao' };
  const rand = mulberry32(50);
  const vowels = ENROL_VOWELS.map((v) => {
    const [, , , , , f0, f1, f2, f3] = rows.find((r) => `${r[0]}${r[2]}` === 'w50' && r[3] === CODES[v]);
    return synthVowel({ rateHz: RATE, seconds: HELD_S, f0: +f0, formants: [+f1, +f2, +f3], rand, amp: 0.3 });
  });
  const loop = takeLoop(vowels, RATE);
  const file = path.join(dir, 'held-vowels.wav');
  writeFileSync(file, encodeWav(loop.samples, RATE));
  return { file, loopS: loop.loopS };
}

/** About 20 s of ordinary speech: a real speaker's Asterisk prompts, or espeak-ng sentences. */
function speechWav(dir) {
  const file = path.join(dir, 'speech.wav');
  const ast = '/usr/share/asterisk/sounds/es_MX_f_Allison';
  if (existsSync(ast)) {
    const prompts = readdirSync(ast).filter((f) => /^(conf|vm)-.*\.wav$/.test(f)).sort().slice(0, 12).map((f) => path.join(ast, f));
    execFileSync('sox', [...prompts, '-r', String(RATE), '-c', '1', '-b', '16', file, 'trim', '0', '20']);
    return { file, source: `Asterisk prompts of es_MX_f_Allison (${prompts.length} files)` };
  }
  const raw = path.join(dir, 'speech-raw.wav');
  execFileSync('espeak-ng', ['-v', 'en', '-w', raw, 'The quick brown fox jumps over the lazy dog. She sells sea shells by the sea shore, and the shells she sells are surely sea shells. Peter Piper picked a peck of pickled peppers.']);
  execFileSync('sox', [raw, '-r', String(RATE), '-c', '1', '-b', '16', file]);
  return { file, source: 'espeak-ng English sentences' };
}

/** Records, in the page, every text the big line of the dialog shows, in order. */
function watchPrompts(page) {
  return page.evaluate(() => {
    window.voiceSetupSeen = [];
    const note = () => {
      const t = document.querySelector('.voice-setup .voice-big')?.textContent ?? '';
      const seen = window.voiceSetupSeen;
      if (t && seen[seen.length - 1] !== t) seen.push(t);
    };
    new MutationObserver(note).observe(document.body, { subtree: true, childList: true, characterData: true });
  });
}

async function joinWithMic(server, wav, name) {
  const user = await launchUser({ viewport: VIEWPORT, extraArgs: micArgs(wav) });
  await user.page.goto(`${server.url}/r/voice-setup-${name.toLowerCase()}?name=${name}`);
  // The voice is up once its encoder sends (the voice setup is made with it).
  await waitForState(user.page, () => window.cyberspace?.state().connected && window.cyberspace.state().audio?.sender && window.cyberspace.voiceSetup, { timeoutMs: 90000, what: 'the room and its voice' });
  return user;
}

test('voice setup: a guided take of five held vowels is accepted, previewed and finished; looping speech is refused', { timeout: 240000 }, async (t) => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'cyberspace-voice-setup-'));
  const held = heldVowelsWav(dir);
  const speech = speechWav(dir);
  t.diagnostic(`speech: ${speech.source}`);
  const server = await startTestServer();
  const users = [];
  t.after(async () => {
    for (const u of users) await u.close();
    await server.close();
    rmSync(dir, { recursive: true, force: true });
  });

  await t.test('five held vowels: countdown and prompts in order, accepted, Hear and see it, Finish', async () => {
    const V = await joinWithMic(server, held.file, 'Vera');
    users.push(V);
    const { page } = V;
    assert.equal(await page.evaluate((k) => localStorage.getItem(k), STORAGE_KEYS.VOICE_PROFILE), null);
    await page.getByRole('menuitem', { name: 'Voice setup' }).click();
    await waitForState(page, () => window.cyberspace.voiceSetup.state().step === 'intro');
    await screenshot(page, 'voice-setup-1-intro');
    await watchPrompts(page);

    let outcome = null;
    for (let takeNo = 1; takeNo <= 2 && outcome?.step !== 'preview'; takeNo++) {
      const cue = await startTakeOnCue(page, { loopS: held.loopS, selector: takeNo === 1 ? '#voice-take-start' : '#voice-take-again' });
      t.diagnostic(`take ${takeNo}: "a" heard at ${cue.onset.toFixed(3)} s, countdown cued at ${cue.cue.toFixed(3)} s, Start pressed at ${cue.pressedAt.toFixed(3)} s`);
      // No screenshot while this take runs: one takes seconds on a loaded machine and stalls the
      // page meanwhile, so that its prompts would show late (the countdown's and the prompt's
      // screenshots are the speech take's, where timing does not matter).
      outcome = await waitForState(page, () => {
        const s = window.cyberspace.voiceSetup.state();
        return ['preview', 'refused'].includes(s.step) && s;
      }, { timeoutMs: 30000, what: 'the take accepted or refused' });
      if (outcome.step !== 'preview') t.diagnostic(`take ${takeNo} refused: ${outcome.refusal.message} ${JSON.stringify(outcome.check)}`);
    }
    assert.equal(outcome.step, 'preview', `the take was accepted (${outcome.refusal?.message ?? ''})`);
    t.diagnostic(`check: ${outcome.check.vowels.map((v) => `${v.vowel} voiced ${v.voiced} steadiness ${v.steadiness.toFixed(2)}`).join(', ')}`);
    assert.ok(outcome.check.ok && outcome.check.vowels.every((v) => v.problem === null));

    // The countdown and the five prompts appeared in order, in the dialog and in the state (of
    // the accepted take: from its "3" on). On a loaded machine the page may skip a step's drawing
    // when its timer runs late (a 0.6 s pause, or "2"), never the order.
    const seen = await page.evaluate(() => window.voiceSetupSeen);
    const take = seen.slice(seen.lastIndexOf('3'));
    const prompts = ENROL_VOWELS.map((v) => `Now say ${v}`);
    const order = ['3', '2', '1', ...prompts];
    const shown = take.filter((x) => order.includes(x));
    assert.deepEqual(shown.filter((x) => prompts.includes(x)), prompts, `the five prompts in order: ${seen.join(' | ')}`);
    assert.equal(shown[0], '3', 'the countdown first');
    assert.deepEqual([...shown].sort((x, y) => order.indexOf(x) - order.indexOf(y)), shown, `countdown then prompts, in order: ${take.join(' | ')}`);
    assert.ok(shown.indexOf('Now say o') < take.indexOf('Hear and see it'), 'the preview after the last prompt');
    const history = outcome.history.filter((h) => /^prompt/.test(h));
    assert.deepEqual(history.slice(-5), ['prompt:a', 'prompt:i', 'prompt:u', 'prompt:e', 'prompt:o']);

    // Saved; the preview shows the five mouths the take gave and lights them as the voice goes on.
    const saved = await page.evaluate((k) => JSON.parse(localStorage.getItem(k) ?? 'null'), STORAGE_KEYS.VOICE_PROFILE);
    assert.ok(saved?.profile, 'the profile is saved');
    assert.equal(outcome.result.model, 'speaker');
    assert.equal(await page.locator('.voice-card').count(), 5);
    assert.equal(await page.getByText('Hear and see it').count(), 1);
    const text = await page.locator('.voice-setup').innerText();
    for (const jargon of [/ERR_/, /voiced frames/i, /chosen voice/i, /distinctness/i, /\bmm\b/, /pols-/]) assert.doesNotMatch(text, jargon);
    const lit = await waitForState(page, () => {
      const p = window.cyberspace.voiceSetup.state().preview;
      return p.seen.length >= 3 && p;
    }, { timeoutMs: 30000, what: 'three of the five vowels lighting up in the preview' });
    t.diagnostic(`preview: read during the take as ${lit.before.join(' ')}; lit now: ${lit.seen.join(' ')}`);
    await screenshot(page, 'voice-setup-6-hear-and-see-it');

    await page.getByRole('button', { name: 'Finish' }).click();
    await waitForState(page, () => !window.cyberspace.voiceSetup.state().open && window.cyberspace.voiceSetup.state().finished);
    assert.equal(await page.locator('.voice-setup').count(), 0, 'the dialog closed');
    await page.locator('.toast[data-kind="voice"]', { hasText: 'Voice set up' }).waitFor({ timeout: 3000 });
    await screenshot(page, 'voice-setup-7-finished');
    assert.deepEqual(V.consoleErrors, []);
    await V.close(); // one browser at a time on two cores
  });

  await t.test('looping ordinary speech: refused, the vowels to redo named in plain words, nothing saved', async () => {
    const S = await joinWithMic(server, speech.file, 'Sam');
    users.push(S);
    const { page } = S;
    const before = await page.evaluate((k) => localStorage.getItem(k), STORAGE_KEYS.VOICE_PROFILE);
    const labelBefore = await page.evaluate(() => window.cyberspace.state().audio?.voiceLabel ?? null);
    await page.getByRole('menuitem', { name: 'Voice setup' }).click();
    // Started with the countdown cued 12 s ahead, so that its screenshot shows it (a screenshot
    // takes seconds here, and the countdown only 3).
    await page.evaluate(() => window.cyberspace.voiceSetup.cue(window.cyberspace.voiceSetup.state().audioTime + 12));
    await page.locator('#voice-take-start').click();
    await waitForState(page, () => window.cyberspace.voiceSetup.state().countdown === 3, { timeoutMs: 30000 });
    await screenshot(page, 'voice-setup-2-countdown');
    await waitForState(page, () => window.cyberspace.voiceSetup.state().step === 'prompt', { timeoutMs: 20000 });
    await screenshot(page, 'voice-setup-3-prompt');
    const s = await waitForState(page, () => {
      const x = window.cyberspace.voiceSetup.state();
      return ['refused', 'preview'].includes(x.step) && x;
    }, { timeoutMs: 40000, what: 'the speech take refused or accepted' });
    t.diagnostic(`check: ${JSON.stringify(s.check?.vowels.map((v) => [v.vowel, v.voiced, Number(v.steadiness?.toFixed?.(2)), v.problem]))}`);
    assert.equal(s.step, 'refused', 'looping speech is not five held vowels');
    assert.equal(s.refusal.code, 'TAKE_NOT_HELD');
    assert.ok(s.refusal.redo.length >= 1, 'at least one vowel to redo');
    // The message names a vowel in plain words, and there is a Redo button for each named vowel.
    const message = await page.locator('.voice-take-status').innerText();
    t.diagnostic(`message: ${message}`);
    assert.match(message, /\u201c[aiueo]\u201d/);
    assert.doesNotMatch(message, /ERR_|TAKE_NOT_HELD|frames|steadiness|cepstr/i);
    for (const v of s.refusal.redo) assert.equal(await page.getByRole('button', { name: `Redo ${v}` }).count(), 1, `Redo ${v}`);
    assert.equal(await page.getByRole('button', { name: 'Record all five again' }).count(), 1);
    await screenshot(page, 'voice-setup-8-refused');
    assert.equal(await page.evaluate((k) => localStorage.getItem(k), STORAGE_KEYS.VOICE_PROFILE), before, 'nothing saved');
    assert.equal(await page.evaluate(() => window.cyberspace.state().audio?.voiceLabel ?? null), labelBefore);

    // Redo one vowel: a short countdown, that vowel's prompt, and the check again.
    const v = s.refusal.redo[0];
    const steps = (await page.evaluate(() => window.cyberspace.voiceSetup.state().history)).length;
    await page.getByRole('button', { name: `Redo ${v}` }).click();
    await waitForState(page, () => window.cyberspace.voiceSetup.state().step !== 'refused', { timeoutMs: 10000 });
    const again = await waitForState(page, () => {
      const x = window.cyberspace.voiceSetup.state();
      return ['refused', 'preview'].includes(x.step) && x;
    }, { timeoutMs: 30000 });
    assert.deepEqual(again.history.slice(steps).filter((h) => /^(countdown|prompt)/.test(h)), ['countdown:1', `prompt:${v}`], `the redo: ${again.history.slice(steps).join(' ')}`);
    assert.equal(again.step, 'refused', 'speech is refused again');
    assert.equal(await page.evaluate((k) => localStorage.getItem(k), STORAGE_KEYS.VOICE_PROFILE), before, 'still nothing saved');
    await page.getByRole('button', { name: 'Cancel' }).click();
    assert.equal(await page.locator('.voice-setup').count(), 0);
    assert.deepEqual(S.consoleErrors, []);
  });
});
