// A VRM avatar reacts as the balloon does, and its spring bones swing (issue 21, import): the
// painted face exported as VRM by the fitting tool, with spring bones added as another app's file
// would carry them (the balloon's string on a joint at the knot, eight strands down its back:
// test/profiles/vrm-fixtures.js addSpringBones), stored as Sam's VRM avatar. Bob, facing Sam, sees
// the string hang still, swing when Sam walks away and settle again; for anger (F1) the VRM swells,
// leans and shivers exactly as Sam's (hidden) balloon would, and takes its red tint; for happiness
// (F3) it bounces and sways.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, mkdirSync } from 'node:fs';
import { launchUser, screenshot, waitForState, ARTIFACTS } from './helpers/browser.js';
import { startServerWithProfileStore } from './helpers/server.js';
import { openFitTool } from './helpers/fit-flow.js';
import { addSpringBones } from '../test/profiles/vrm-fixtures.js';

let server;

before(async () => {
  server = await startServerWithProfileStore('vrm-reactions-e2e-');
  mkdirSync(ARTIFACTS, { recursive: true });
});
after(() => server?.close());

/** Logs, in every frame Bob draws, Sam's VRM: the string's angle from straight down, and its pose against the hidden balloon's. */
async function installReactionLog(page, name) {
  await page.evaluate((peerName) => {
    const api = window.cyberspace;
    const r = api.debug.renderer();
    const THREE = r.THREE;
    const id = api.state().peers.find((p) => p.name === peerName).id;
    const log = [];
    window.reactionLog = log;
    const view = () => r.avatars.get(id);
    const a = new THREE.Vector3();
    const b = new THREE.Vector3();
    const orig = r.render.bind(r);
    r.render = (list) => {
      orig(list);
      const v = view();
      const vb = v?.vrmBody;
      if (!vb) return;
      const joint = vb.vrm.scene.getObjectByName('string_joint');
      const tip = vb.vrm.scene.getObjectByName('string_tip');
      a.setFromMatrixPosition(joint.matrixWorld);
      b.setFromMatrixPosition(tip.matrixWorld).sub(a).normalize();
      const body = v.body;
      const balloon = vb.tints.find((t) => t.balloon);
      log.push({
        t: performance.now(),
        stringDeg: Math.acos(Math.max(-1, Math.min(1, -b.y))) * 180 / Math.PI,
        // the VRM's pose and the balloon's, this frame
        pose: { position: vb.pivot.position.toArray(), quaternion: vb.pivot.quaternion.toArray(), scale: vb.pivot.scale.toArray() },
        body: { position: body.position.toArray(), quaternion: body.quaternion.toArray(), scale: body.scale.toArray() },
        balloonColour: balloon.material.color.toArray(), balloonBase: balloon.base.toArray(),
        springJoints: vb.springJoints, emotion: api.state().peers.find((p) => p.id === id)?.emotion,
      });
      if (log.length > 3000) log.shift();
    };
  }, name);
}

const lastFrame = (page) => page.evaluate(() => window.reactionLog.at(-1));
const framesSince = (page, t) => page.evaluate((since) => window.reactionLog.filter((f) => f.t > since), t);

test('a VRM avatar with spring bones: the string swings and settles; anger and happiness move and tint it as the balloon', { timeout: 235000 }, async () => {
  // the painted face as VRM (no photo needed), spring bones added, stored as Sam's VRM avatar
  const maker = await launchUser({ viewport: { width: 1280, height: 800 } });
  let exported;
  try {
    await openFitTool(maker.page, server.url);
    // a blue balloon (the lobby's look), so that anger's red shows
    await maker.page.evaluate(() => localStorage.setItem('cyberspace.look.v1', JSON.stringify({ balloonColor: '#3366cc', faceStyle: 'cartoon' })));
    await maker.page.reload();
    await waitForState(maker.page, () => document.body.dataset.ready === 'true' && window.cyberspace?.vrmExport, { timeoutMs: 60000 });
    await maker.page.getByLabel('Avatar face').selectOption('cartoon');
    await maker.page.getByLabel('Profile name').fill('Sam');
    const [dl] = await Promise.all([maker.page.waitForEvent('download', { timeout: 120000 }), maker.page.getByRole('button', { name: 'Download as VRM' }).click()]);
    exported = readFileSync(await dl.path());
  } finally {
    await maker.close();
  }
  const springy = addSpringBones(exported);
  const created = await (await fetch(`${server.url}/api/profiles`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ name: 'Sam', avatar: { kind: 'cartoon', style: 'cartoon' } }) })).json();
  const put = await fetch(`${server.url}/api/profiles/${created.id}/vrm`, { method: 'PUT', headers: { 'Content-Type': 'model/gltf-binary', Authorization: `Bearer ${created.token}` }, body: springy.glb });
  assert.equal(put.status, 200, await put.text());

  const sam = await launchUser({ viewport: { width: 480, height: 300 } });
  const bob = await launchUser({ viewport: { width: 800, height: 500 } });
  try {
    await sam.page.goto(`${server.url}/fit/profiles.html`);
    await sam.page.evaluate(({ id, token }) => {
      localStorage.setItem('cyberspace.profileTokens', JSON.stringify({ [id]: token }));
      localStorage.setItem('cyberspace.profileId', id);
    }, created);
    await sam.page.goto(`${server.url}/r/vrmreact?name=Sam&x=4&z=0&heading=3.14159`);
    await waitForState(sam.page, () => window.cyberspace?.state().connected, { timeoutMs: 60000 });
    await bob.page.goto(`${server.url}/r/vrmreact?name=Bob&x=4&z=3&heading=0`);
    await waitForState(bob.page, () => window.cyberspace?.state().peers.find((p) => p.name === 'Sam' && p.face === 'vrm'), { timeoutMs: 90000, what: 'Bob sees Sam\'s VRM avatar' });
    await installReactionLog(bob.page, 'Sam');
    await waitForState(bob.page, () => window.reactionLog.length >= 3, { timeoutMs: 30000 });

    // 1. spring bones: the file's joints run (the string's one and seven in each of eight strands),
    // and the string hangs still where Sam stands (not swinging in from where the file was parsed)
    const still = await lastFrame(bob.page);
    assert.equal(still.springJoints, 1 + 8 * 7);
    assert.ok(still.stringDeg < 3, `the string hangs straight down (${still.stringDeg} degrees)`);

    // Sam walks back for 1.5 s: the string trails, then settles
    const t0 = await bob.page.evaluate(() => performance.now());
    await sam.page.keyboard.down('KeyS');
    await sam.page.waitForTimeout(1500);
    await sam.page.keyboard.up('KeyS');
    const swung = await waitForState(bob.page, (since) => {
      const f = window.reactionLog.filter((x) => x.t > since);
      const peak = Math.max(0, ...f.map((x) => x.stringDeg));
      return peak > 10 && peak;
    }, { arg: t0, timeoutMs: 30000, what: 'the string swinging as Sam walks' });
    const settled = await waitForState(bob.page, (since) => {
      const f = window.reactionLog.filter((x) => x.t > since);
      const i = f.findIndex((x) => x.stringDeg > 10);
      return i >= 0 && f.slice(i + 1).some((x) => x.stringDeg < 3) && f.length;
    }, { arg: t0, timeoutMs: 60000, what: 'the string settling again' });
    console.log(`# spring bones: ${still.springJoints} joints; the string at ${still.stringDeg.toFixed(1)} degrees at rest, swung to ${swung.toFixed(0)} degrees as Sam walked, settled under 3 degrees within ${settled} frames`);
    await screenshot(bob.page, 'vrm-react-01-string');

    // 2. anger (F1): swelling to 1.4 over 3 s, leaning forward 6 degrees, a shiver, the red tint:
    // the VRM takes the hidden balloon's pose in every frame, and its balloon turns red
    const t1 = await bob.page.evaluate(() => performance.now());
    await sam.page.keyboard.press('F1');
    const angry = await waitForState(bob.page, (since) => {
      const f = window.reactionLog.filter((x) => x.t > since && x.emotion === 'anger');
      const last = f.at(-1);
      return last && last.pose.scale[0] > 1.25 && last;
    }, { arg: t1, timeoutMs: 40000, what: 'Sam\'s VRM avatar swelling with anger' });
    const frames = await framesSince(bob.page, t1);
    const worst = Math.max(...frames.map((f) => Math.max(
      ...f.pose.position.map((x, k) => Math.abs(x - f.body.position[k])),
      ...f.pose.quaternion.map((x, k) => Math.abs(x - f.body.quaternion[k])),
      ...f.pose.scale.map((x, k) => Math.abs(x - f.body.scale[k])),
    )));
    assert.ok(worst < 1e-9, `the VRM takes the balloon's pose in every frame (worst difference ${worst})`);
    const leanDeg = 2 * Math.asin(Math.abs(angry.pose.quaternion[0])) * 180 / Math.PI;
    assert.ok(leanDeg > 3, `leaning forward (${leanDeg} degrees)`);
    // anger's tint (static/models/emotions.json), blended in by 0.85 once risen
    const red = [0xe0 / 255, 0x1e / 255, 0x1e / 255];
    const from = (c) => Math.hypot(...c.map((x, k) => x - red[k]));
    assert.ok(from(angry.balloonColour) < 0.5 * from(angry.balloonBase), `the balloon turns red: ${angry.balloonBase.map((x) => x.toFixed(2))} -> ${angry.balloonColour.map((x) => x.toFixed(2))}`);
    console.log(`# anger: the VRM at scale ${angry.pose.scale[0].toFixed(2)}, leaning ${leanDeg.toFixed(1)} degrees, balloon ${angry.balloonBase.map((x) => x.toFixed(2))} -> ${angry.balloonColour.map((x) => x.toFixed(2))}; its pose the balloon's within ${worst} in ${frames.length} frames`);
    await screenshot(bob.page, 'vrm-react-02-anger');

    // 3. happiness (F3): the balloon's bounce and sway
    const t2 = await bob.page.evaluate(() => performance.now());
    await sam.page.keyboard.press('F3');
    const happy = await waitForState(bob.page, (since) => {
      const f = window.reactionLog.filter((x) => x.t > since && x.emotion === 'happiness' && x.pose.scale[0] < 1.1);
      if (f.length < 4) return false;
      const ys = f.map((x) => x.pose.position[1]);
      const rolls = f.map((x) => Math.abs(x.pose.quaternion[2]));
      return Math.max(...ys) - Math.min(...ys) > 0.01 && Math.max(...rolls) > 0.02 && { bounceM: Math.max(...ys) - Math.min(...ys), frames: f.length };
    }, { arg: t2, timeoutMs: 60000, what: 'Sam\'s VRM avatar bouncing and swaying with happiness' });
    console.log(`# happiness: the VRM bounced ${(happy.bounceM * 100).toFixed(1)} cm over ${happy.frames} frames`);
    await screenshot(bob.page, 'vrm-react-03-happy');
    assert.deepEqual(bob.consoleErrors, []);
    assert.deepEqual(sam.consoleErrors, []);
  } finally {
    await sam.close();
    await bob.close();
  }
});
