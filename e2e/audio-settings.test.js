// Audio settings and a microphone that is never silently lost (issue 18 §8, §9, §16's ambient
// sound). One user with Chromium's fake devices and a looping vowel as the microphone: in the
// lobby the microphone test's meter rises and the preview avatar's mouth opens, the device lists
// hold the fake microphones and speakers, Stop lets go of the microphone; in the room the chosen
// microphone is used, switching keeps Mute, an output volume of 0.3 and the ambient sound survive
// a reload, and a microphone that stops says so within a second with the meter at zero, Retry
// brings it back, a taken-away permission comes back by itself when given again, and so does an
// ended microphone when a device appears. A second user whose browser refuses the microphone is
// told how to allow it, with Retry, and sees no Mute, Push-to-talk or Voice setup.
// Screenshots at 1280x720: e2e/artifacts/audio-*.png.
import test from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { framesDrawn, launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { chooseMenuItem } from './helpers/room-menu.js';

/** A sustained "a" then a short pause: looped, the fake microphone never stops talking. */
function makeVowel(dir) {
  const raw = path.join(dir, 'a-raw.wav');
  const wav = path.join(dir, 'a.wav');
  execFileSync('espeak-ng', ['-v', 'ja', '-s', '80', '-w', raw, '[[a:a:a:]]']);
  execFileSync('sox', [raw, '-r', '16000', '-c', '1', '-b', '16', wav, 'pad', '0', '0.3']);
  return wav;
}

const FAKE_DEVICES = '--use-fake-device-for-media-stream';
/** The page is not asked: the microphone is granted (without this flag headless Chromium refuses it). */
const FAKE_UI = '--use-fake-ui-for-media-stream';
/** A wait on a condition with a generous limit: the machines these run on are shared and often
 * loaded (starting the voice core, a reload, a new microphone can take many seconds there). */
const waitFor = (page, predicate, o = {}) => waitForState(page, predicate, { timeoutMs: 60000, ...o });

/** What the room's state says about the microphone, and whether the notice and Mute are shown. */
const micSeen = () => {
  const s = window.cyberspace?.state();
  const notice = document.getElementById('mic-notice');
  const mute = document.getElementById('toggle-mute');
  return s?.audio?.mic ? {
    ...s.audio.mic,
    notice: notice && !notice.hidden ? notice.textContent : null,
    // Drawn, not only marked hidden: a class's display must not bring a hidden button back.
    muteShown: Boolean(mute && mute.offsetParent !== null && mute.getBoundingClientRect().width > 0),
    muted: s.self.muted,
  } : null;
};

test('audio settings: lobby microphone test, devices, volume and ambience kept, a lost microphone said and brought back', { timeout: 240000 }, async (t) => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'cyberspace-audio-'));
  const wav = makeVowel(dir);
  const server = await startTestServer();
  const user = await launchUser({ extraArgs: [FAKE_DEVICES, FAKE_UI, `--use-file-for-fake-audio-capture=${wav}`] });
  t.after(async () => { await user.close(); await server.close(); rmSync(dir, { recursive: true, force: true }); });
  const { page } = user;
  // Clicks wait as long as the conditions do (a loaded machine draws the room slowly).
  page.setDefaultTimeout(60000);

  // Lobby: the test before joining.
  await page.goto(`${server.url}/?room=audio-room`);
  await page.getByLabel('Your name').fill('Mika');
  assert.equal(await page.evaluate(() => window.cyberspace.lobby.previewReady()), true, 'the avatar preview is drawn');
  const idle = await page.evaluate(() => window.cyberspace.lobby.micTest());
  assert.equal(idle.state, 'off', 'the microphone is not opened before the user asks');
  await page.getByRole('button', { name: 'Test microphone' }).click();
  const heard = await waitFor(page, () => {
    const m = window.cyberspace.lobby.micTest();
    return m.state === 'capturing' && m.meter > 0.3 && m.mouthOpenMm > 3 && m;
  }, { what: 'the lobby test\'s meter up and the preview\'s mouth open' });
  assert.ok(heard.level > 0.3 && heard.mouthOpenMm > 3, `meter ${heard.meter.toFixed(2)}, mouth open ${heard.mouthOpenMm.toFixed(1)} mm`);
  assert.match(await page.locator('#mic-test-status').innerText(), /Listening/);

  await page.getByRole('button', { name: 'Audio settings…' }).click();
  const lists = await waitFor(page, () => {
    const s = window.cyberspace.lobby.audioSettings();
    return s.open && s.microphones.some((d) => d.label === 'Fake Audio Input 2') && s;
  }, { what: 'the lobby\'s Audio settings listing the fake microphones' });
  const micLabels = lists.microphones.map((d) => d.label);
  assert.equal(micLabels[0].startsWith('System default'), true, 'the system default first');
  for (const l of ['Fake Audio Input 1', 'Fake Audio Input 2']) assert.ok(micLabels.includes(l), `${l} in ${micLabels}`);
  assert.ok(lists.speakers, 'Chromium lets a page choose the speaker (setSinkId): the list is shown');
  for (const l of ['Fake Audio Output 1', 'Fake Audio Output 2']) assert.ok(lists.speakers.some((d) => d.label === l), `${l} in the speakers`);
  assert.equal(await page.locator('#audio-speaker').isVisible(), true);
  // The options are what the user sees in the select.
  assert.deepEqual(await page.locator('#audio-microphone option').allInnerTexts(), micLabels);

  // Choosing a microphone restarts the test on it.
  const input2 = lists.microphones.find((d) => d.label === 'Fake Audio Input 2').id;
  await page.selectOption('#audio-microphone', input2);
  await waitFor(page, () => {
    const m = window.cyberspace.lobby.micTest();
    return m.state === 'capturing' && m.label === 'Fake Audio Input 2' && m.meter > 0.3;
  }, { what: 'the test on Fake Audio Input 2' });
  // The picture: taken while the vowel sounds (the recording pauses between takes).
  await waitFor(page, () => { const m = window.cyberspace.lobby.micTest(); return m.mouthOpenMm > 3 && m.meter > 0.5; }, { what: 'the preview mouth open' });
  await screenshot(page, 'audio-1-lobby-mic-test');

  // Stop lets go of the microphone: the meter empties and the mouth closes.
  await page.getByRole('button', { name: 'Stop test' }).click();
  const stopped = await waitFor(page, () => { const m = window.cyberspace.lobby.micTest(); return m.state === 'off' && !m.microphoneOpen && m; });
  assert.equal(stopped.meter, 0, 'the meter is empty');
  assert.ok(stopped.mouthOpenMm <= 0.5, `the preview's mouth closes (${stopped.mouthOpenMm} mm)`);

  // Join: the room uses the microphone chosen in the lobby.
  await page.getByRole('button', { name: 'Test microphone' }).click();
  await waitFor(page, () => window.cyberspace.lobby.micTest().state === 'capturing');
  await page.click('#join-form button[type="submit"]');
  await page.waitForURL(/\/r\/audio-room\?name=Mika$/);
  const inRoom = await waitFor(page, () => {
    const m = window.cyberspace?.state().audio?.mic;
    return m?.state === 'capturing' && m.level > 0.2 && m;
  }, { what: 'the room capturing with a level' });
  assert.equal(inRoom.label, 'Fake Audio Input 2', 'the lobby\'s choice of microphone');
  assert.equal(inRoom.wanted, input2);

  // The settings panel from the room's menu: switching microphones keeps Mute.
  await page.click('#toggle-mute');
  await waitFor(page, () => window.cyberspace.state().self.muted === true);
  await page.click('#toggle-audio-settings');
  await waitFor(page, () => window.cyberspace.state().audio.settings.open && window.cyberspace.state().audio.settings.microphones.length > 2);
  const input1 = (await page.evaluate(() => window.cyberspace.state().audio.settings.microphones)).find((d) => d.label === 'Fake Audio Input 1').id;
  await page.selectOption('#audio-microphone', input1);
  const switched = await waitFor(page, () => {
    const s = window.cyberspace.state();
    return s.audio.mic.state === 'capturing' && s.audio.mic.label === 'Fake Audio Input 1' && s;
  }, { what: 'capturing from Fake Audio Input 1' });
  assert.equal(switched.self.muted, true, 'still muted after switching microphones');
  assert.equal(switched.audio.transmitting, false);
  await page.click('#toggle-mute');
  await waitFor(page, () => window.cyberspace.state().audio.transmitting === true);

  // The speaker: the voices' output goes to the one chosen (AudioContext.setSinkId applied it).
  const speakers = await page.evaluate(() => window.cyberspace.state().audio.settings.speakers);
  const output2 = speakers.find((d) => d.label === 'Fake Audio Output 2').id;
  await page.selectOption('#audio-speaker', output2);
  const sunk = await waitFor(page, (id) => {
    const sp = window.cyberspace.state().audio.speaker;
    return (sp.applied === id || sp.error) && sp;
  }, { arg: output2, what: 'the speaker choice applied' });
  assert.equal(sunk.error, null, `setSinkId succeeded (${sunk.error})`);
  assert.equal(sunk.applied, output2, 'the voices play on Fake Audio Output 2');

  // Output volume 0.3 and the ambient sound, on.
  await page.locator('#audio-volume').fill('30');
  await page.check('#audio-ambience');
  const set = await waitFor(page, () => {
    const a = window.cyberspace.state().audio;
    return a.outputVolume === 0.3 && a.ambience.playing && a;
  }, { what: 'volume 0.3 and the ambience playing' });
  assert.equal(set.settings.volume, 0.3);
  assert.equal(await page.locator('#audio-volume-value').innerText(), '30 %');
  // The picture while the vowel sounds (the recording pauses between takes).
  await waitFor(page, () => window.cyberspace.state().audio.settings.level > 0.4, { what: 'the panel\'s meter moving' });
  await screenshot(page, 'audio-2-room-settings');

  // A reload keeps them.
  await page.reload();
  const kept = await waitFor(page, () => {
    const a = window.cyberspace?.state().audio;
    return a?.mic.state === 'capturing' && a;
  }, { what: 'the room back after the reload' });
  assert.equal(kept.outputVolume, 0.3, 'the output volume survives a reload');
  assert.equal(kept.ambience.on, true, 'the ambient sound is still on');
  assert.equal(kept.mic.label, 'Fake Audio Input 1', 'the microphone chosen in the room');
  await waitFor(page, () => window.cyberspace.state().audio.ambience.playing, { what: 'the ambience playing after the reload' });
  await page.click('#toggle-audio-settings');
  assert.equal(await page.locator('#audio-volume').inputValue(), '30');
  assert.equal(await page.locator('#audio-ambience').isChecked(), true);
  await page.uncheck('#audio-ambience');
  await waitFor(page, () => { const a = window.cyberspace.state().audio.ambience; return !a.on && !a.playing; }, { what: 'the ambience stopped' });
  await page.click('#audio-close');

  // The microphone's track ends (as when it is unplugged): the notice at once, the meter at zero.
  // Timed in the page, from the 'ended' event to the notice shown (a loaded machine's round trips
  // to the test runner are not the page's reaction time).
  await waitFor(page, () => window.cyberspace.state().audio.mic.level > 0.2);
  const lost = await page.evaluate(() => new Promise((resolve) => {
    const notice = document.getElementById('mic-notice');
    const track = window.cyberspace.debug.voice().capture.stream.getAudioTracks()[0];
    const t0 = performance.now();
    const seen = new MutationObserver(() => {
      if (notice.hidden) return;
      seen.disconnect();
      resolve({ ms: performance.now() - t0, mic: window.cyberspace.state().audio.mic });
    });
    seen.observe(notice, { attributes: true, childList: true, subtree: true, characterData: true });
    setTimeout(() => resolve({ ms: Infinity, mic: window.cyberspace.state().audio.mic }), 5000);
    track.stop();
    track.dispatchEvent(new Event('ended'));
  }));
  assert.ok(lost.ms < 1000, `the notice within a second of the track ending (${lost.ms.toFixed(0)} ms)`);
  assert.equal(lost.mic.state, 'lost');
  assert.equal(lost.mic.problem, 'MIC_ENDED');
  assert.equal(lost.mic.level, 0, 'the meter drops to zero, not frozen at the last value');
  const seenLost = await page.evaluate(micSeen);
  assert.match(seenLost.notice, /^Your microphone stopped: /);
  assert.equal(seenLost.muteShown, false, 'Mute is hidden while there is no microphone');
  assert.equal(await page.locator('#mic-retry').isVisible(), true, 'Retry is offered');
  const self = await page.evaluate(() => window.cyberspace.state().self);
  assert.equal(self.vowel, 'closed', 'your avatar\'s mouth rests instead of freezing mid-word');
  assert.equal(self.speaking, false);
  await screenshot(page, 'audio-3-microphone-stopped');
  await page.click('#mic-retry');
  const back = await waitFor(page, () => {
    const m = window.cyberspace.state().audio.mic;
    return m.state === 'capturing' && m.level > 0.2 && document.getElementById('mic-notice').hidden && m;
  }, { what: 'capturing again after Retry' });
  assert.equal(back.label, 'Fake Audio Input 1');
  assert.equal((await page.evaluate(micSeen)).muteShown, true, 'Mute is back');

  // The permission taken away (site settings): said at once; given again, the microphone returns
  // by itself.
  const cdp = await user.context.newCDPSession(page);
  await cdp.send('Browser.setPermission', { permission: { name: 'microphone' }, setting: 'denied', origin: server.url });
  const revoked = await waitFor(page, () => { const m = window.cyberspace.state().audio.mic; return m.state === 'refused' && m; }, { what: 'the revoked microphone said' });
  assert.equal(revoked.problem, 'MIC_REVOKED');
  assert.equal(revoked.level, 0);
  assert.match((await page.evaluate(micSeen)).notice, /site-settings icon left of the address/);
  await cdp.send('Browser.setPermission', { permission: { name: 'microphone' }, setting: 'granted', origin: server.url });
  await waitFor(page, () => window.cyberspace.state().audio.mic.state === 'capturing' && document.getElementById('mic-notice').hidden, { what: 'capturing again once allowed' });

  // An ended microphone reconnects by itself when a device appears (devicechange).
  await page.evaluate(() => {
    const track = window.cyberspace.debug.voice().capture.stream.getAudioTracks()[0];
    track.stop();
    track.dispatchEvent(new Event('ended'));
  });
  await waitFor(page, () => window.cyberspace.state().audio.mic.state === 'lost');
  await page.evaluate(() => navigator.mediaDevices.dispatchEvent(new Event('devicechange')));
  await waitFor(page, () => { const m = window.cyberspace.state().audio.mic; return m.state === 'capturing' && m.level > 0.2; }, { what: 'capturing again after a devicechange' });

  // On a phone's 390x844 the panel is reached through the Menu button and fits the screen.
  await page.setViewportSize({ width: 390, height: 844 });
  await chooseMenuItem(page, '#toggle-audio-settings');
  const box = await page.locator('#audio-settings').boundingBox();
  assert.ok(box.x >= 0 && box.x + box.width <= 390 && box.y + box.height <= 844, `the panel fits the phone's screen (${JSON.stringify(box)})`);
  await screenshot(page, 'audio-6-phone-settings');
  assert.deepEqual(user.consoleErrors, [], 'no errors in the console');
});

test('audio settings: a refused microphone says how to allow it, offers Retry and hides what cannot work', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  // Fake devices but no fake permission prompt: headless Chromium refuses the microphone.
  const user = await launchUser({ extraArgs: [FAKE_DEVICES] });
  t.after(async () => { await user.close(); await server.close(); });
  const { page } = user;
  page.setDefaultTimeout(60000);
  await page.goto(`${server.url}/r/audio-refused?name=Noa`);
  const refused = await waitFor(page, () => { const m = window.cyberspace?.state().audio?.mic; return m?.state === 'refused' && m; }, { what: 'the microphone refused' });
  assert.equal(refused.problem, 'MIC_REFUSED');
  assert.equal(refused.level, 0);
  const notice = page.locator('#mic-notice');
  await notice.waitFor({ state: 'visible' });
  const text = await notice.innerText();
  assert.match(text, /blocked for this site/);
  assert.match(text, /click the site-settings icon left of the address/);
  assert.match(text, /Mute, Push-to-talk and Voice setup come back once a microphone works/);
  assert.equal(await page.locator('#mic-retry').isVisible(), true, 'Retry is offered');
  for (const id of ['#toggle-mute', '#toggle-ptt', '#voice-setup']) assert.equal(await page.locator(id).isVisible(), false, `${id} is hidden`);
  await page.keyboard.press('KeyM');
  assert.equal(await page.evaluate(() => window.cyberspace.state().self.muted), false, 'M does nothing without a microphone');
  await framesDrawn(page);
  await screenshot(page, 'audio-4-microphone-refused');
  // Retry asks again; still refused, the words stay.
  await page.click('#mic-retry');
  await waitFor(page, () => window.cyberspace.state().audio.mic.state === 'refused' && !document.getElementById('mic-notice').hidden);

  // The lobby's test says the same.
  await page.goto(`${server.url}/?room=audio-refused`);
  await page.getByRole('button', { name: 'Test microphone' }).click();
  await waitFor(page, () => window.cyberspace.lobby.micTest().state === 'refused');
  assert.match(await page.locator('#mic-test-status').innerText(), /site-settings icon left of the address/);
  assert.equal(await page.locator('#mic-test-retry').isVisible(), true);
  assert.equal(await page.evaluate(() => window.cyberspace.lobby.micTest().meter), 0);
  await screenshot(page, 'audio-5-lobby-refused');
  // On a phone the lobby's Audio settings fit the screen.
  await page.setViewportSize({ width: 390, height: 844 });
  await page.click('#lobby-audio-settings');
  const box = await page.locator('#audio-settings').boundingBox();
  assert.ok(box.x >= 0 && box.x + box.width <= 390 && box.y + box.height <= 844, `the panel fits the phone's screen (${JSON.stringify(box)})`);
  await screenshot(page, 'audio-7-phone-lobby-settings');
});
