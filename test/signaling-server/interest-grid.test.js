import test from 'node:test';
import assert from 'node:assert/strict';
import { InterestGrid } from '../../signaling-server/interest-grid.js';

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
