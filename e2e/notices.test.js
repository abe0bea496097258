// Notices do not cover each other (issue 18 §3, §9): with no microphone (headless Chromium without
// a fake device finds none) the microphone notice shows at the top left; when Eve joins, the join
// notice shows too. At 800x500 (the people panel open, the self-view moved aside for it) and on a
// phone (390x844) the microphone notice, the join notice, the self-view and the people panel
// (where open) do not intersect, and each lies inside the window.
import test from 'node:test';
import assert from 'node:assert/strict';
import { launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';

const LONG = { timeoutMs: 60000 };
const SMALL = { width: 800, height: 500 };
const PHONE = { width: 390, height: 844 };

/**
 * The boxes of what shows at the top, as [left, top, right, bottom], once the join notice saying
 * `text` is up (it stays 4 s; an earlier one, such as Pia's own, may still be showing).
 */
function noticeBoxes(text) {
  const toast = [...document.querySelectorAll('#toasts .toast[data-kind="join"]')].find((e) => e.textContent === text);
  const notice = document.getElementById('mic-notice');
  if (!toast || notice.hidden) return null;
  const box = (e) => { const r = e.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; };
  const sv = window.cyberspace.state().self.selfView;
  const panel = document.getElementById('people');
  return {
    'microphone notice': box(notice),
    'join notice': box(toast),
    'self-view': sv && [sv.x, sv.y, sv.x + sv.width, sv.y + sv.height],
    'people panel': panel.hidden ? null : box(panel),
    text: toast.textContent,
    windowSize: [window.innerWidth, window.innerHeight],
  };
}

const intersect = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];

function assertApart(boxes, where) {
  const named = Object.entries(boxes).filter(([k, v]) => Array.isArray(v) && k !== 'windowSize' && v);
  const [w, h] = boxes.windowSize;
  for (const [name, b] of named) assert.ok(b[0] >= 0 && b[1] >= 0 && b[2] <= w && b[3] <= h, `${where}: the ${name} ${JSON.stringify(b)} is inside the window`);
  for (let i = 0; i < named.length; i++) {
    for (let j = i + 1; j < named.length; j++) {
      const [p, a] = named[i];
      const [q, b] = named[j];
      assert.equal(intersect(a, b), false, `${where}: the ${p} ${JSON.stringify(a)} and the ${q} ${JSON.stringify(b)} do not overlap`);
    }
  }
}

test('the microphone notice, the join notice, the self-view and the people panel do not cover each other', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const ann = await launchUser({ viewport: SMALL });
  const pia = await launchUser({ viewport: PHONE, mobile: true });
  const users = [ann, pia];
  t.after(async () => { for (const u of users) await u.close(); await server.close(); });
  const inRoom = () => window.cyberspace?.state().connected && window.cyberspace.state().faceModel && window.cyberspace.state().audio?.micError;
  await ann.page.goto(`${server.url}/r/notices?name=Ann&x=0&z=9&heading=0`);
  await pia.page.goto(`${server.url}/r/notices?name=Pia&x=3&z=9&heading=0`);
  for (const { page } of users) await waitForState(page, inRoom, { ...LONG, what: 'in the room, with the microphone notice' });
  assert.equal(await ann.page.isVisible('#people'), true, 'the people panel is open at 800 px');
  assert.notEqual((await ann.page.evaluate(() => window.cyberspace.state().self.selfView)), null, 'the self-view shows');

  // Both watch for the join notice, and measure at once when it shows.
  const seen = users.map(({ page }) => waitForState(page, noticeBoxes, { ...LONG, arg: 'Eve joined', what: 'Eve\'s join notice beside the microphone notice' }));
  const eve = await launchUser({ viewport: { width: 320, height: 200 } });
  users.push(eve);
  await eve.page.goto(`${server.url}/r/notices?name=Eve&x=-3&z=6`);
  const [small, phone] = await Promise.all(seen);
  await screenshot(ann.page, 'notices-800x500');
  await screenshot(pia.page, 'notices-390x844');
  assert.equal(small.text, 'Eve joined');
  assertApart(small, '800x500');
  assertApart(phone, '390x844');
  // At 800 px the join notice stacks below the microphone notice.
  assert.ok(small['join notice'][1] >= small['microphone notice'][3], 'below the microphone notice');
});
