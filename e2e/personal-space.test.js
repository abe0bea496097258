// Balloons do not pass through each other or the scenery, and far names do not pile up (issue 18
// §4): walking straight into another avatar leaves the two centres at least 0.8 m apart, walking
// into a pillar stops at it, a label 47 m away is not drawn; two people side by side do not draw
// their names over each other, and the back of a balloon shows whose it is.
import test from 'node:test';
import assert from 'node:assert/strict';
import { launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startTestServer } from './helpers/server.js';

const VIEWPORT = { width: 800, height: 500 };
const distance = (a, b) => Math.hypot(a[0] - b[0], a[2] - b[2]);

test('walking into another avatar or a pillar stops short of it', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const users = [];
  t.after(async () => {
    for (const u of users) await u.close();
    await server.close();
  });
  // Bob stands on the open ground south of the fountain, facing south (heading pi faces +z);
  // Alice 4 m south of him, facing him (heading 0 faces -z).
  const B = await launchUser({ viewport: VIEWPORT });
  users.push(B);
  await B.page.goto(`${server.url}/r/personal-space?name=Bob&x=0&z=8&heading=3.14159`);
  const A = await launchUser({ viewport: VIEWPORT });
  users.push(A);
  await A.page.goto(`${server.url}/r/personal-space?name=Alice&x=0&z=12&heading=0`);
  // Carol stands far off, 47 m behind Alice: her name label is not drawn at Bob's, Alice's is.
  const C = await launchUser({ viewport: VIEWPORT });
  users.push(C);
  await C.page.goto(`${server.url}/r/personal-space?name=Carol&x=0&z=55&heading=0`);
  for (const u of [A, B, C]) await waitForState(u.page, () => window.cyberspace?.state().peers.length === 2);
  const labels = await waitForState(B.page, () => {
    const ps = window.cyberspace.state().peers;
    return ps.every((p) => p.labelOpacity !== null) && Object.fromEntries(ps.map((p) => [p.name, p.labelOpacity]));
  });
  t.diagnostic(`label opacity at Bob: ${JSON.stringify(labels)}`);
  assert.equal(labels.Alice, 1, 'the near label is fully drawn');
  assert.equal(labels.Carol, 0, 'the label 47 m away is not drawn');
  const byName = (s, name) => s.peers.find((p) => p.name === name);

  // Alice holds W for 2.5 s (3 m/s would take her 7.5 m, through Bob and on), sampling the
  // distance she sees between the two centres.
  await A.page.keyboard.down('KeyW');
  let nearest = Infinity;
  const t0 = Date.now();
  while (Date.now() - t0 < 2500) {
    const s = await A.page.evaluate(() => window.cyberspace.state());
    nearest = Math.min(nearest, distance(s.self.position, byName(s, 'Bob').position));
    await new Promise((r) => setTimeout(r, 50));
  }
  await A.page.keyboard.up('KeyW');
  const end = await A.page.evaluate(() => window.cyberspace.state());
  const gap = distance(end.self.position, byName(end, 'Bob').position);
  t.diagnostic(`Alice stopped ${gap.toFixed(3)} m from Bob (nearest ${nearest.toFixed(3)} m), at z = ${end.self.position[2].toFixed(3)}`);
  assert.ok(end.self.position[2] < 10, `Alice walked towards Bob: z = ${end.self.position[2]}`);
  assert.ok(nearest >= 0.8, `the centres stayed at least 0.8 m apart: nearest ${nearest.toFixed(3)} m`);
  // Bob sees the same: Alice in front of him, not inside him.
  const atB = await waitForState(B.page, (z) => {
    const a = window.cyberspace.state().peers.find((p) => p.name === 'Alice');
    return a && Math.abs(a.position[2] - z) < 0.01 && a;
  }, { arg: end.self.position[2] });
  assert.ok(distance(atB.position, [0, 0, 8]) >= 0.8, `at Bob: ${atB.position}`);
  await screenshot(B.page, '40-bob-sees-alice-stop-in-front');

  // A pillar of the ring (the first stands at x = 14, z = 0): Alice, from 4 m south of it,
  // walks into it and stops at its edge.
  await A.page.goto(`${server.url}/r/personal-space?name=Alice&x=14&z=4&heading=0`);
  await waitForState(A.page, () => window.cyberspace?.state().connected);
  await A.page.keyboard.down('KeyW');
  await waitForState(A.page, () => window.cyberspace.state().self.position[2] < 2);
  await new Promise((r) => setTimeout(r, 1500));
  await A.page.keyboard.up('KeyW');
  const p = (await A.page.evaluate(() => window.cyberspace.state().self)).position;
  t.diagnostic(`Alice stopped at the pillar at ${p.map((v) => v.toFixed(3))}`);
  assert.ok(distance(p, [14, 0, 0]) >= 0.8, `outside the pillar: ${p}`);
  assert.ok(p[2] > 0, `did not pass through it: z = ${p[2]}`);
  await screenshot(A.page, '41-alice-at-the-pillar');
});

// Two labels' plates overlap (each label's picture less its transparent 10 % above and below).
const plate = (r) => [r[0], r[1] + 0.1 * (r[3] - r[1]), r[2], r[3] - 0.1 * (r[3] - r[1])];
const overlap = (a, b) => {
  const [p, q] = [plate(a), plate(b)];
  return p[0] < q[2] && p[2] > q[0] && p[1] < q[3] && p[3] > q[1];
};

test('names of people side by side do not cover each other; a back shows its name', { timeout: 240000 }, async (t) => {
  const server = await startTestServer();
  const users = [];
  t.after(async () => {
    for (const u of users) await u.close();
    await server.close();
  });
  // Bob looks south (+z), past the ring of pillars; Alexandra and Konstantin stand side by side 12 m off, facing him: their labels
  // would lie on the same spot. Eve stands 4 m off to his right, her back to him.
  const join = async (query) => {
    const u = await launchUser({ viewport: VIEWPORT });
    users.push(u);
    await u.page.goto(`${server.url}/r/name-labels?${query}`);
    return u;
  };
  const B = await join('name=Bob&x=5&z=8&heading=3.14159');
  await join('name=Alexandra&x=4.58&z=20&heading=0');
  await join('name=Konstantin&x=5.42&z=20.2&heading=0');
  await join('name=Eve&x=6.6&z=12&heading=3.14159');
  const seen = await waitForState(B.page, () => {
    const ps = window.cyberspace?.state().peers ?? [];
    if (ps.length !== 3 || ps.some((p) => !p.shownPosition || Math.abs(p.shownPosition[2] - p.position[2]) > 0.01)) return null;
    const by = Object.fromEntries(ps.map((p) => [p.name, p]));
    // Wait for the labels to settle: both drawn, fully, in their places.
    return by.Alexandra.labelBox && by.Konstantin.labelBox && by.Alexandra.labelOpacity === 1 && by.Konstantin.labelOpacity === 1
      && Object.fromEntries(ps.map((p) => [p.name, { box: p.labelBox, place: p.labelPlace, opacity: p.labelOpacity, band: p.shown?.nameBand }]));
  }, { what: 'Alexandra, Konstantin and Eve in place at Bob with their labels drawn' });
  t.diagnostic(`labels at Bob: ${JSON.stringify(seen)}`);
  await screenshot(B.page, '42-bob-sees-two-names-side-by-side-and-a-back');
  assert.ok(!overlap(seen.Alexandra.box, seen.Konstantin.box), `the two labels do not overlap: ${seen.Alexandra.box} / ${seen.Konstantin.box}`);
  assert.deepEqual([seen.Alexandra.place, seen.Konstantin.place].sort(), [0, 1], 'the nearer keeps its place, the other is lifted one label up');
  assert.equal(seen.Eve.band, 'Eve', 'Eve\'s back, turned to Bob, shows her name');
});
