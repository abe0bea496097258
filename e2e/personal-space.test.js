// Balloons do not pass through each other or the scenery, and far names do not pile up (issue 18
// §4): walking straight into another avatar leaves the two centres at least 0.8 m apart, walking
// into a pillar stops at it, a label 47 m away is not drawn.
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
