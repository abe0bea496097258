// Two relays and nats-server started by the test; users on different relays in one room see each
// other move and emote; one relay killed: its users are back within 5 s.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { launchUser, screenshot, waitForState } from './helpers/browser.js';
import { startNats, freePort } from '../test/helpers/nats.js';

const VIEWPORT = { width: 640, height: 400 };

async function startRelay(port, natsUrl, urls) {
  const proc = spawn(process.execPath, ['signaling-server/index.js'], {
    env: { ...process.env, PORT: String(port), HOST: '127.0.0.1', CYBERSPACE_NATS: natsUrl, CYBERSPACE_CLUSTER_URLS: urls, CYBERSPACE_DB: ':memory:' },
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let out = '';
  proc.stdout.on('data', (d) => { out += d; });
  proc.stderr.on('data', (d) => { out += d; });
  const deadline = Date.now() + 15000;
  while (!out.includes('cyberspace is up')) {
    if (proc.exitCode !== null || Date.now() > deadline) throw new Error(`relay on ${port} did not start:\n${out}`);
    await new Promise((r) => setTimeout(r, 50));
  }
  return { proc, port, log: () => out };
}

test('cluster: users on two relays meet; a killed relay\'s users are back within 5 s', { timeout: 180000 }, async (t) => {
  const nats = await startNats();
  const ports = [await freePort(), await freePort()];
  const urls = ports.map((p) => `ws://127.0.0.1:${p}/ws`).join(',');
  const relays = [await startRelay(ports[0], nats.url, urls), await startRelay(ports[1], nats.url, urls)];
  const users = [];
  t.after(async () => {
    for (const u of users) await u.close();
    for (const r of relays) r.proc.kill('SIGKILL');
    await nats.stop();
  });
  const A = await launchUser({ viewport: VIEWPORT });
  users.push(A);
  const B = await launchUser({ viewport: VIEWPORT });
  users.push(B);
  await A.page.goto(`http://127.0.0.1:${ports[0]}/r/cluster-room?name=Ann`);
  await B.page.goto(`http://127.0.0.1:${ports[1]}/r/cluster-room?name=Ben`);
  for (const u of [A, B]) await waitForState(u.page, () => window.cyberspace?.state().peers.length === 1);

  // Ann (relay 1) walks and gets angry; Ben (relay 2) sees it.
  const start = await A.page.evaluate(() => window.cyberspace.state().self.position);
  await A.page.keyboard.down('KeyW');
  await waitForState(A.page, (s0) => Math.hypot(window.cyberspace.state().self.position[0] - s0[0], window.cyberspace.state().self.position[2] - s0[2]) > 1.5, { arg: start });
  await A.page.keyboard.up('KeyW');
  const moved = await A.page.evaluate(() => window.cyberspace.state().self);
  await waitForState(B.page, (p) => {
    const ann = window.cyberspace.state().peers.find((x) => x.name === 'Ann');
    return ann && Math.hypot(ann.position[0] - p[0], ann.position[2] - p[2]) < 0.01;
  }, { arg: moved.position });
  await A.page.keyboard.press('F1');
  await waitForState(B.page, () => window.cyberspace.state().peers.find((x) => x.name === 'Ann')?.emotion === 'anger');
  await B.page.keyboard.press('F3');
  await waitForState(A.page, () => window.cyberspace.state().peers.find((x) => x.name === 'Ben')?.emotion === 'happiness');
  await screenshot(B.page, '30-cluster-ben-sees-ann');

  // Relay 1 is killed: Ann's page moves to relay 2 and Ben sees her again, angry, where she was.
  const t0 = Date.now();
  relays[0].proc.kill('SIGKILL');
  await waitForState(A.page, () => !window.cyberspace.state().connected, { timeoutMs: 5000 });
  await waitForState(A.page, () => window.cyberspace.state().connected && window.cyberspace.state().peers.some((p) => p.name === 'Ben'), { timeoutMs: 8000 });
  const ann = await waitForState(B.page, () => {
    const s = window.cyberspace.state();
    const anns = s.peers.filter((p) => p.name === 'Ann');
    return anns.length === 1 && anns[0].emotion === 'anger' && anns[0];
  }, { timeoutMs: 8000 });
  const backMs = Date.now() - t0;
  t.diagnostic(`Ann back (seen by Ben on relay 2) ${backMs} ms after relay 1 was killed`);
  assert.ok(backMs <= 5000, `back within 5 s: ${backMs} ms`);
  assert.ok(Math.hypot(ann.position[0] - moved.position[0], ann.position[2] - moved.position[2]) < 0.01, 'at her position');
  await screenshot(A.page, '31-cluster-ann-moved-to-relay-2');
  assert.deepEqual(B.consoleErrors, []);
});
