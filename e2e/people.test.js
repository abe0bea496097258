// The people panel and the emotion bar (issue 18 §2, §5), each user in their own browser process.
// The panel: three users, two of them named Aiko; everyone's panel lists everyone with the same
// labels ("Aiko #1", "Aiko #5") and who is muted; joining and leaving show a notice; "Mute for me"
// silences a speaker for that listener only; "Go to" stops outside the other's personal space;
// Leave goes back to the lobby and the others see it at once. The emotion bar: mouse, keyboard
// and touch, next to the F-keys and digits, with the user's own emotion from the AU editor.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { framesDrawn, launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';
import { chooseMenuItem } from './helpers/room-menu.js';
import { STORAGE_KEYS } from '../protocol/storage-keys.js';
import { DEFAULT_LIMITS } from '../protocol/wire.js';

const WIDE = { width: 1280, height: 720 };
const PHONE = { width: 390, height: 844 };
/** Aiko's window until the screenshots: wide enough for the panel to open, cheaper to draw. */
const SMALLER = { width: 800, height: 500 };
/** Waits on what another page must see: three software-rendered pages share two cores. */
const LONG = { timeoutMs: 30000 };
/** Chromium's fake microphone (a beep a second): Bob's voice reaches the others. */
const FAKE_MIC = ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream'];

/** Aiko's emotion set: the standard six and her own "wink" on F8 (as the AU editor saves it). */
function emotionSetWithWink() {
  const std = JSON.parse(readFileSync(new URL('../static/models/emotions.json', import.meta.url), 'utf8'));
  const emotions = {};
  for (const [name, e] of Object.entries(std.emotions)) emotions[name] = { key: e.key, aus: { ...e.aus }, balloon: { ...e.balloon }, standard: true };
  emotions.wink = { key: 'F8', aus: { AU6: 0.6, AU12: 0.7, AU43: 0 }, balloon: { ...std.emotions.happiness.balloon } };
  return { version: 1, emotions };
}

const peerOf = (page, id) => page.evaluate((i) => window.cyberspace.state().peers.find((p) => p.id === i), id);
const row = (id) => `#people .person[data-id="${id}"]`;

/**
 * Logs, in the page, every join and leave notice shown from now on (window.toastLog): a notice
 * shows for 4 s, and on a loaded machine a test may look after it has gone.
 */
async function watchToasts(page) {
  await page.evaluate(() => {
    window.toastLog = [];
    new MutationObserver((records) => {
      for (const r of records) {
        for (const n of r.addedNodes) window.toastLog.push({ text: n.textContent, kind: n.dataset.kind, shownMs: Date.now(), goneMs: null, node: n });
        for (const n of r.removedNodes) { const e = window.toastLog.find((x) => x.node === n); if (e) e.goneMs = Date.now(); }
      }
    }).observe(document.getElementById('toasts'), { childList: true });
  });
}
const flat = (a, b) => Math.hypot(a[0] - b[0], a[2] - b[2]);

test('the people panel lists everyone alike, tells who came and went, sets volumes for me only, goes to people and leaves', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const aiko = await launchUser({ viewport: SMALLER });
  const bob = await launchUser({ viewport: PHONE, extraArgs: FAKE_MIC });
  // The second Aiko draws a small window: three software-rendered pages share two cores.
  const aiko2 = await launchUser({ viewport: { width: 760, height: 420 } });
  t.after(async () => { for (const u of [aiko, bob, aiko2]) await u.close(); await server.close(); });
  const A = aiko.page;
  const B = bob.page;
  const C = aiko2.page;

  await A.goto(`${server.url}/r/people?name=Aiko`);
  const a0 = await waitForState(A, () => window.cyberspace?.state().connected && window.cyberspace.state().faceModel && window.cyberspace.state(), LONG);
  assert.equal(await A.isVisible('#people'), true, 'the panel is open on a wide window');
  assert.equal(await A.getAttribute('#toggle-people', 'aria-checked'), 'true');
  assert.equal(await A.locator('#help .people').count(), 0, 'nobody is listed inside Help any more');

  // Bob joins: Aiko sees a notice with his name, in a status region, for a few seconds.
  await watchToasts(A);
  await B.goto(`${server.url}/r/people?name=Bob`);
  const b0 = await waitForState(B, () => window.cyberspace?.state().connected && window.cyberspace.state(), LONG);
  // The notice shows for 4 s: on a loaded machine Bob's page may report itself connected after it
  // has gone again, so the observer's log, not the notice's visibility now, is what is waited for.
  await waitForState(A, () => window.toastLog.some((x) => x.text === 'Bob joined' && x.kind === 'join'), { ...LONG, what: 'the join notice' });
  assert.equal(await A.getAttribute('#toasts', 'role'), 'status');
  const toast = await waitForState(A, () => {
    const e = window.toastLog.find((x) => x.text === 'Bob joined' && x.goneMs !== null);
    return e && { kind: e.kind, ms: e.goneMs - e.shownMs };
  }, { ...LONG, what: 'the join notice going' });
  t.diagnostic(`the join notice showed for ${toast.ms.toFixed(0)} ms`);
  assert.equal(toast.kind, 'join');
  assert.ok(toast.ms > 2000 && toast.ms < 9000, `the notice stays a few seconds (${toast.ms} ms; 4 s, and timers run late on a loaded machine)`);

  // A second Aiko joins: both Aikos get the suffix of their id, the same in everyone's panel.
  await C.goto(`${server.url}/r/people?name=Aiko`);
  const c0 = await waitForState(C, () => window.cyberspace?.state().connected && window.cyberspace.state().peers.length === 2 && window.cyberspace.state(), LONG);
  const aikoLabel = `Aiko #${a0.self.id}`;
  const aiko2Label = `Aiko #${c0.self.id}`;
  await waitForState(A, (text) => window.toastLog.some((x) => x.text === text), { ...LONG, arg: `${aiko2Label} joined`, what: 'the notice of the second Aiko' });
  const expected = [aikoLabel, aiko2Label, 'Bob'].sort();
  for (const [who, page] of [['Aiko', A], ['Bob', B], ['Aiko 2', C]]) {
    const people = await waitForState(page, () => window.cyberspace.state().people.length === 3 && window.cyberspace.state().people, LONG);
    assert.deepEqual(people.map((p) => p.label).sort(), expected, `${who}'s panel labels everyone alike`);
    assert.equal(people[0].self, true, `${who} is first in their own panel`);
  }
  assert.match(await A.textContent(row(a0.self.id)), new RegExp(`${aikoLabel} \\(you\\)`));
  assert.match(await A.textContent(row(c0.self.id)), new RegExp(aiko2Label));
  const drawnLabel = await B.evaluate((id) => window.cyberspace.debug.renderer().avatars.get(id).labelText, c0.self.id);
  assert.equal(drawnLabel, aiko2Label, 'the name above the balloon carries the suffix too');
  // And her chat messages: the chat shows them under the same label.
  await C.evaluate(() => window.cyberspace.chat('hello from the second Aiko'));
  await A.locator('#chat li', { hasText: `${aiko2Label}: hello from the second Aiko` }).waitFor({ timeout: 30000 });

  // Bob mutes: everyone's panel says so.
  await waitForState(B, () => window.cyberspace.state().audio !== null, LONG);
  await B.click('#toggle-mute');
  for (const page of [A, C]) {
    await page.locator(`${row(b0.self.id)} .person-muted`).waitFor({ state: 'visible', timeout: 30000 });
    const p = await page.evaluate((id) => window.cyberspace.state().people.find((x) => x.id === id), b0.self.id);
    assert.equal(p.muted, true);
  }
  assert.equal(await A.isVisible(`${row(a0.self.id)} .person-muted`), false, 'only Bob is marked muted');
  await B.click('#toggle-mute');
  await A.locator(`${row(b0.self.id)} .person-muted`).waitFor({ state: 'hidden', timeout: 30000 });

  // Bob's voice arrives at both Aikos; "Mute for me" at Aiko silences him for her only.
  const heard = (page) => waitForState(page, (id) => {
    const p = window.cyberspace.state().peers.find((x) => x.id === id);
    return p?.gain > 0 && p;
  }, { arg: b0.self.id, timeoutMs: 30000, what: "Bob's voice arriving with a gain above 0" });
  const atA = await heard(A);
  await heard(C);
  await A.click(`${row(b0.self.id)} .mute-for-me`);
  assert.equal(await A.getAttribute(`${row(b0.self.id)} .mute-for-me`, 'aria-pressed'), 'true');
  const silenced = await waitForState(A, (id) => {
    const p = window.cyberspace.state().peers.find((x) => x.id === id);
    return p.mutedForMe && p.gain === 0 && p;
  }, { ...LONG, arg: b0.self.id, what: 'Bob muted for Aiko: gain 0' });
  assert.equal(silenced.audible, false);
  assert.ok(silenced.distanceGain > 0, `his distance gain is unchanged (${silenced.distanceGain})`);
  const atC = await peerOf(C, b0.self.id);
  assert.equal(atC.mutedForMe, false, 'the other Aiko did not mute him');
  assert.ok(atC.gain > 0, `the other Aiko still hears Bob (gain ${atC.gain})`);
  const atB = await peerOf(B, a0.self.id);
  assert.equal(atB.mutedForMe, false, 'nothing changed at Bob');
  // The volume slider: half volume is half the distance gain.
  await A.click(`${row(b0.self.id)} .mute-for-me`);
  await A.locator(`${row(b0.self.id)} .person-volume`).fill('50');
  const half = await waitForState(A, (id) => {
    const p = window.cyberspace.state().peers.find((x) => x.id === id);
    // The voice session takes the new volume on its next gain update: wait for the gain itself.
    return !p.mutedForMe && p.userVolume === 0.5 && p.gain > 0 && Math.abs(p.gain - p.distanceGain * 0.5) < 1e-6 && p;
  }, { ...LONG, arg: b0.self.id, what: 'Bob at half volume: gain = 0.5 x distance gain' });
  assert.ok(Math.abs(half.gain - half.distanceGain * 0.5) < 1e-6, `gain ${half.gain} = 0.5 x distance gain ${half.distanceGain}`);
  t.diagnostic(`Bob's gain at Aiko: ${atA.gain.toFixed(3)} -> 0 muted for her -> ${half.gain.toFixed(3)} at 50 %; at the other Aiko ${atC.gain.toFixed(3)}`);

  // "Go to" Bob: Aiko glides over and stops outside his personal space, facing him.
  const startGap = flat(a0.self.position, (await peerOf(A, b0.self.id)).position);
  const t0 = Date.now();
  await A.click(`${row(b0.self.id)} .go-to`);
  const clickMs = Date.now() - t0;
  let closest = Infinity;
  await waitForState(A, () => window.cyberspace.state().self.goingTo !== null, { timeoutMs: 2000, what: 'the glide starting' }).catch(() => {});
  for (;;) {
    const s = await A.evaluate(() => window.cyberspace.state());
    closest = Math.min(closest, flat(s.self.position, s.peers.find((p) => p.id === b0.self.id).position));
    if (s.self.goingTo === null) break;
    assert.ok(Date.now() - t0 < 10000, 'the glide ends');
    await new Promise((r) => setTimeout(r, 30));
  }
  const glideMs = Date.now() - t0;
  const arrived = await A.evaluate(() => window.cyberspace.state());
  const bobAtA = arrived.peers.find((p) => p.id === b0.self.id);
  const gap = flat(arrived.self.position, bobAtA.position);
  t.diagnostic(`go to: ${startGap.toFixed(2)} m -> ${gap.toFixed(2)} m apart in ${glideMs} ms, the click itself ${clickMs} ms (closest ${closest.toFixed(2)} m; fps ${arrived.fps.toFixed(0)})`);
  assert.ok(gap >= 0.8 && gap <= 3, `Aiko stopped ${gap.toFixed(2)} m from Bob`);
  assert.ok(closest >= 0.8, `never closer than 0.8 m (closest ${closest.toFixed(2)} m)`);
  assert.equal(arrived.self.position[1], 0, 'back on the ground');
  const facing = Math.atan2(-(bobAtA.position[0] - arrived.self.position[0]), -(bobAtA.position[2] - arrived.self.position[2]));
  const turn = Math.abs(Math.atan2(Math.sin(facing - arrived.self.heading), Math.cos(facing - arrived.self.heading)));
  assert.ok(turn < 0.05, `she faces him (off by ${turn.toFixed(3)} rad)`);
  // Bob sees her arrive there too.
  const seen = await waitForState(B, (id) => {
    const s = window.cyberspace.state();
    const a = s.peers.find((p) => p.id === id);
    const d = Math.hypot(a.shownPosition[0] - s.self.position[0], a.shownPosition[2] - s.self.position[2]);
    return a.shownPosition[1] === 0 && Math.hypot(a.shownPosition[0] - a.position[0], a.shownPosition[2] - a.position[2]) < 0.01 && d;
  }, { ...LONG, arg: a0.self.id, what: 'Aiko standing next to Bob, at Bob' });
  assert.ok(seen >= 0.8 && seen <= 3, `at Bob, Aiko stands ${seen.toFixed(2)} m away`);

  // Bob opens his panel on the phone: it sits below his self-view and above the emotion bar.
  await chooseMenuItem(B, '#toggle-people');
  await B.locator('#people').waitFor({ state: 'visible' });
  const panelBox = await B.locator('#people').boundingBox();
  const barBox = await B.locator('#emotion-bar').boundingBox();
  const chatBox = await B.locator('#chat').boundingBox();
  const selfView = await B.evaluate(() => window.cyberspace.state().self.selfView);
  assert.ok(panelBox.y + panelBox.height <= barBox.y && barBox.y + barBox.height <= chatBox.y, `panel ${JSON.stringify(panelBox)} above the bar ${JSON.stringify(barBox)} above the chat ${JSON.stringify(chatBox)}`);
  assert.ok(!selfView || panelBox.y >= selfView.y + selfView.height, 'the panel does not cover the self-view');
  assert.ok(panelBox.x >= 0 && panelBox.x + panelBox.width <= PHONE.width, 'the panel fits the phone');
  await framesDrawn(B, 5);
  await screenshot(B, 'people-02-phone-panel-open');
  // At 1280x720 (with the help open, as it starts there), the panel covers nothing.
  await A.setViewportSize(WIDE);
  await waitForState(A, (w) => window.innerWidth === w, { ...LONG, arg: WIDE.width, what: 'the window at 1280 px' });
  if (await A.getAttribute('#toggle-help', 'aria-checked') !== 'true') await A.click('#toggle-help');
  await framesDrawn(A, 5);
  await screenshot(A, 'people-01-wide-panel-open');
  const wide = await A.evaluate(() => Object.fromEntries(['people', 'chat', 'help', 'emotion-bar'].map((id) => {
    const r = document.getElementById(id).getBoundingClientRect();
    return [id, { left: r.left, top: r.top, right: r.right, bottom: r.bottom, hidden: document.getElementById(id).hidden }];
  })));
  const overlap = (p, q) => !p.hidden && !q.hidden && p.left < q.right && q.left < p.right && p.top < q.bottom && q.top < p.bottom;
  for (const [p, q] of [['people', 'chat'], ['people', 'help'], ['people', 'emotion-bar'], ['emotion-bar', 'chat'], ['emotion-bar', 'help']]) {
    assert.ok(!overlap(wide[p], wide[q]), `at 1280x720 ${p} ${JSON.stringify(wide[p])} does not cover ${q} ${JSON.stringify(wide[q])}`);
  }
  const svA = await A.evaluate(() => window.cyberspace.state().self.selfView);
  assert.ok(svA.x + svA.width <= wide.people.left, 'the self-view moved aside for the panel');

  // The second Aiko leaves: back to the lobby with the room filled in; the others see her go.
  await watchToasts(B);
  const leftAt = Date.now();
  await C.click('#leave-room');
  await C.waitForURL((u) => u.pathname === '/' && u.searchParams.get('room') === 'people', { timeout: 30000 });
  assert.equal(await C.inputValue('#room'), 'people');
  const leaveText = `${aiko2Label} left`;
  const noticeAtA = await waitForState(A, (text) => window.toastLog.find((x) => x.text === text && x.kind === 'leave')?.shownMs, { ...LONG, arg: leaveText, what: 'the leave notice at Aiko' });
  // (Bob's notice by the page's notice log too: it shows for 4 s, and a loaded machine may look later.)
  await waitForState(B, (text) => window.toastLog.some((x) => x.text === text && x.kind === 'leave'), { ...LONG, arg: leaveText, what: 'the leave notice at Bob' });
  for (const page of [A, B]) await waitForState(page, () => window.cyberspace.state().people.length === 2, { ...LONG, what: 'two people left in the panel' });
  const goneMs = noticeAtA - leftAt;
  t.diagnostic(`Aiko saw the leave notice ${goneMs} ms after the click`);
  // A lost connection's seat is held resumeGraceMs (15 s) before the leave shows; a clean leave shows
  // at once (a few hundred ms quiet; 5.0 s was seen on a loaded 2-core CI machine): two thirds of
  // the grace still tell them apart.
  const grace = DEFAULT_LIMITS.resumeGraceMs;
  assert.ok(goneMs < grace * 2 / 3, `a clean leave, not a held seat (${goneMs} ms; a lost connection is held for ${grace / 1000} s)`);
  const after = await B.evaluate(() => window.cyberspace.state().people.map((p) => p.label).sort());
  assert.deepEqual(after, ['Aiko', 'Bob'], 'with one Aiko left her name needs no suffix');
  await framesDrawn(A, 3);
  await screenshot(A, 'people-03-wide-after-leave');

  // Aiko's volume for Bob (50 % above) is kept for her next visit: after a reload (a new id for
  // everyone's connection) she hears him at half volume still.
  await A.reload();
  const back = await waitForState(A, () => {
    const s = window.cyberspace?.state();
    const bob = s?.connected && s.peers.find((p) => p.name === 'Bob');
    return bob && s.people.some((p) => p.id === bob.id) && bob;
  }, { ...LONG, what: 'Aiko back in the room with Bob' });
  assert.equal(back.userVolume, 0.5, 'her volume for Bob survived the reload');
  assert.equal(await A.inputValue(`${row(back.id)} .person-volume`), '50', 'and the slider shows it');

  for (const u of [aiko, bob]) assert.deepEqual(u.consoleErrors.filter((e) => !/microphone|getUserMedia|NotFoundError/i.test(e)), [], 'no errors in the page');
});

test('the emotion bar: the six, neutral and her own, by mouse, keyboard and touch, next to the keys', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const aiko = await launchUser({ viewport: SMALLER });
  const bob = await launchUser({ viewport: PHONE });
  t.after(async () => { for (const u of [aiko, bob]) await u.close(); await server.close(); });
  const A = aiko.page;
  const B = bob.page;
  // Aiko has her own emotion from the AU editor.
  await A.goto(`${server.url}/?room=emotions`);
  await A.evaluate(([k, v]) => localStorage.setItem(k, v), [STORAGE_KEYS.EMOTIONS, JSON.stringify(emotionSetWithWink())]);
  await A.goto(`${server.url}/r/emotions?name=Aiko`);
  const a0 = await waitForState(A, () => window.cyberspace?.state().connected && window.cyberspace.state().emotionBar.choices.length === 8 && window.cyberspace.state(), { ...LONG, what: 'Aiko in the room with her emotion set loaded' });
  await B.goto(`${server.url}/r/emotions?name=Bob`);
  const b0 = await waitForState(B, () => window.cyberspace?.state().connected && window.cyberspace.state().peers.length === 1 && window.cyberspace.state(), LONG);
  await waitForState(A, () => window.cyberspace.state().peers.length === 1, LONG);

  // The emotion bar, by mouse: happiness for Aiko, seen by Bob (state and panel).
  assert.deepEqual(await A.evaluate(() => window.cyberspace.state().emotionBar.choices),
    ['anger', 'sadness', 'happiness', 'disgust', 'surprise', 'fear', 'neutral', 'wink'], 'the six, neutral and her own');
  await A.click('#emotion-bar [data-emotion="happiness"]');
  assert.equal(await A.evaluate(() => window.cyberspace.state().self.emotion), 'happiness');
  const pressed = () => A.$$eval('#emotion-bar button[aria-pressed="true"]', (bs) => bs.map((b) => b.dataset.emotion));
  assert.deepEqual(await pressed(), ['happiness']);
  await waitForState(B, (id) => window.cyberspace.state().peers.find((p) => p.id === id)?.emotion === 'happiness', { ...LONG, arg: a0.self.id, what: 'Bob seeing Aiko happy' });
  assert.equal((await B.evaluate((id) => window.cyberspace.state().people.find((p) => p.id === id), a0.self.id)).emotion, 'happiness', "in Bob's people panel too");
  await A.setViewportSize(WIDE);
  await waitForState(A, (w) => window.innerWidth === w, { ...LONG, arg: WIDE.width, what: 'the window at 1280 px' });
  if (await A.getAttribute('#toggle-help', 'aria-checked') !== 'true') await A.click('#toggle-help');
  await framesDrawn(A, 5);
  await screenshot(A, 'people-04-emotion-bar-wide');
  // Back on the button (the click on Help moved the focus).
  await A.focus('#emotion-bar [data-emotion="happiness"]');

  // By keyboard: Tab to the next button, Enter; Tab again, Space; and to her own emotion.
  await A.keyboard.press('Tab');
  assert.equal(await A.evaluate(() => document.activeElement?.dataset.emotion), 'disgust', 'Tab goes to the next emotion');
  await A.keyboard.press('Enter');
  assert.equal(await A.evaluate(() => window.cyberspace.state().self.emotion), 'disgust');
  await A.keyboard.press('Tab');
  await A.keyboard.press('Space');
  assert.equal(await A.evaluate(() => window.cyberspace.state().self.emotion), 'surprise');
  assert.deepEqual(await pressed(), ['surprise']);
  for (let i = 0; i < 3; i++) await A.keyboard.press('Tab');
  assert.equal(await A.evaluate(() => document.activeElement?.dataset.emotion), 'wink');
  await A.keyboard.press('Enter');
  const wink = await A.evaluate(() => window.cyberspace.state().self);
  assert.equal(wink.emotion, 'custom7', 'her own emotion goes out as a custom one');
  assert.equal(wink.emotionChoice, 'wink');
  assert.deepEqual(await pressed(), ['wink']);
  const winkAtB = await waitForState(B, (id) => {
    const p = window.cyberspace.state().peers.find((x) => x.id === id);
    return p?.emotion === 'custom7' && p;
  }, { ...LONG, arg: a0.self.id, what: 'Bob seeing her wink' });
  assert.equal(winkAtB.emotionLabel, 'wink', 'by its name');
  assert.equal((await B.evaluate((id) => window.cyberspace.state().people.find((p) => p.id === id), a0.self.id)).emotion, 'wink', "Bob's panel names it");
  // The keys still work, and the bar follows them.
  await A.keyboard.press('F1');
  assert.equal(await A.evaluate(() => window.cyberspace.state().self.emotion), 'anger');
  assert.deepEqual(await pressed(), ['anger']);
  await A.keyboard.press('Digit0');
  assert.deepEqual(await pressed(), ['neutral']);
  await A.keyboard.press('F8');
  assert.deepEqual(await pressed(), ['wink'], 'F8 is her wink, as the bar shows');

  // By touch, on Bob's phone: a tap on "surprise".
  const cdp = await bob.context.newCDPSession(B);
  await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 1 });
  const box = await B.locator('#emotion-bar [data-emotion="surprise"]').boundingBox();
  const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x, y, id: 0 }] });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await waitForState(B, () => window.cyberspace.state().self.emotion === 'surprise', { ...LONG, what: 'the tap choosing surprise' });
  await waitForState(A, (id) => window.cyberspace.state().peers.find((p) => p.id === id)?.emotion === 'surprise', { ...LONG, arg: b0.self.id, what: 'Aiko seeing Bob surprised' });
  assert.deepEqual(await B.$$eval('#emotion-bar button[aria-pressed="true"]', (bs) => bs.map((b) => b.dataset.emotion)), ['surprise']);
  await framesDrawn(B, 5);
  await screenshot(B, 'people-05-emotion-bar-phone');
  for (const u of [aiko, bob]) assert.deepEqual(u.consoleErrors.filter((e) => !/microphone|getUserMedia|NotFoundError/i.test(e)), [], 'no errors in the page');
});

