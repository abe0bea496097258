import test from 'node:test';
import assert from 'node:assert/strict';
import { Worker } from 'node:worker_threads';
import { InterestGrid } from '../../signaling-server/interest-grid.js';

/** Runs forEachNear in a worker, so that a hang fails the test instead of hanging the runner. */
function forEachNearInWorker(x, z, radiusM, timeoutMs = 3000) {
  const src = `
    const { parentPort, workerData: [x, z, r, url] } = require('node:worker_threads');
    import(url).then(({ InterestGrid }) => {
      const g = new InterestGrid(15);
      g.place({ position: [x, 0, z] });
      let n = 0;
      g.forEachNear(x, z, r, () => n++);
      parentPort.postMessage(n);
    });`;
  const url = new URL('../../signaling-server/interest-grid.js', import.meta.url).href;
  const w = new Worker(src, { eval: true, workerData: [x, z, radiusM, url] });
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => { w.terminate(); reject(new Error(`forEachNear(${x}, ${z}, ${radiusM}) still running after ${timeoutMs} ms`)); }, timeoutMs);
    w.once('message', (n) => { clearTimeout(timer); w.terminate(); resolve(n); });
    w.once('error', (e) => { clearTimeout(timer); reject(e); });
  });
}

test('forEachNear visits everyone within the radius (and cells around it only)', () => {
  const g = new InterestGrid(15);
  const members = [];
  let seed = 7;
  const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  for (let i = 0; i < 300; i++) {
    const m = { id: i, position: [(rand() - 0.5) * 400, 0, (rand() - 0.5) * 400] };
    members.push(m);
    g.place(m);
  }
  for (const r of [10, 25, 60]) {
    const seen = new Set();
    g.forEachNear(12, -30, r, (m) => seen.add(m));
    for (const m of members) {
      const d = Math.hypot(m.position[0] - 12, m.position[2] + 30);
      if (d <= r) assert.ok(seen.has(m), `member ${m.id} at ${d.toFixed(1)} m missed for radius ${r}`);
    }
    assert.ok(seen.size < members.length / 2, `radius ${r}: visited ${seen.size} of ${members.length}`);
  }
});

test('moving and removing keep cells exact', () => {
  const g = new InterestGrid(10);
  const m = { position: [1, 0, 1] };
  g.place(m);
  m.position = [55, 0, 55];
  g.place(m);
  const near = [];
  g.forEachNear(0, 0, 5, (x) => near.push(x));
  assert.equal(near.length, 0);
  g.forEachNear(55, 55, 1, (x) => near.push(x));
  assert.deepEqual(near, [m]);
  g.remove(m);
  assert.equal(g.cells.size, 0);
});

test('forEachNear returns at once for any coordinates: huge, non-finite, huge radius (issue 16 item 3)', async () => {
  // Before the fix, x = 1e18 never returned: cx++ past 2^53 leaves cx unchanged (the relay hung).
  assert.equal(await forEachNearInWorker(1e18, 0, 60), 1);
  assert.equal(await forEachNearInWorker(-1e18, 1e18, 1e17), 1);
  const g = new InterestGrid(15);
  const near = { position: [1, 0, 1] };
  const edge = { position: [1e18, 0, -1e18] };
  const lost = { position: [NaN, 0, Infinity] };
  for (const m of [near, edge, lost]) g.place(m);
  const visit = (x, z, r) => {
    const seen = [];
    const t0 = performance.now();
    g.forEachNear(x, z, r, (m) => seen.push(m));
    return { seen, ms: performance.now() - t0 };
  };
  for (const [x, z, r] of [[1e18, 0, 60], [0, 1e18, 60], [-1e38, 1e38, 60], [0, 0, 1e30], [3e38, -3e38, 3e38]]) {
    const { ms } = visit(x, z, r);
    assert.ok(ms < 50, `forEachNear(${x}, ${z}, ${r}) took ${ms.toFixed(1)} ms`);
  }
  assert.deepEqual(visit(NaN, 0, 60).seen, []);
  assert.deepEqual(visit(0, Infinity, 60).seen, []);
  assert.deepEqual(visit(0, 0, -1).seen, []);
  assert.deepEqual(visit(0, 0, NaN).seen, []);
  // A huge radius walks the occupied cells: everyone, each once.
  assert.deepEqual(new Set(visit(0, 0, 1e30).seen), new Set([near, edge, lost]));
  assert.equal(visit(0, 0, 1e30).seen.length, 3);
  // Non-finite coordinates are kept in cell (0, 0); a huge one at the clamped edge, found only there.
  assert.deepEqual(new Set(visit(0, 0, 20).seen), new Set([near, lost]));
  assert.deepEqual(visit(1e18, -1e18, 20).seen, [edge]);
  g.remove(edge);
  g.remove(lost);
  g.remove(near);
  assert.equal(g.cells.size, 0);
});

test('a crowd that walks, joins and leaves: every query finds exactly the members in range, each once', () => {
  const g = new InterestGrid(10);
  let seed = 7;
  const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  const live = new Set();
  const all = Array.from({ length: 120 }, (_, id) => ({ id, position: [0, 0, 0] }));
  for (let step = 0; step < 3000; step++) {
    const m = all[Math.floor(rand() * all.length)];
    const r = rand();
    if (r < 0.15) { g.remove(m); live.delete(m); } else {
      // mostly small steps (same cell), sometimes a jump across the map
      const far = r > 0.9;
      m.position = [far ? (rand() - 0.5) * 200 : m.position[0] + (rand() - 0.5) * 6, 0, far ? (rand() - 0.5) * 200 : m.position[2] + (rand() - 0.5) * 6];
      g.place(m);
      live.add(m);
    }
    if (step % 100 === 0) {
      const [x, z, rad] = [(rand() - 0.5) * 150, (rand() - 0.5) * 150, 5 + rand() * 40];
      const seen = [];
      g.forEachNear(x, z, rad, (o) => seen.push(o));
      assert.equal(new Set(seen).size, seen.length, 'no member visited twice');
      for (const o of seen) assert.ok(live.has(o), `member ${o.id} left but was visited`);
      for (const o of live) if (Math.hypot(o.position[0] - x, o.position[2] - z) <= rad) assert.ok(seen.includes(o), `member ${o.id} in range missed`);
      assert.equal(g.size, live.size);
    }
  }
  for (const m of all) g.remove(m);
  assert.equal(g.cells.size, 0);
  assert.equal(g.size, 0);
});
