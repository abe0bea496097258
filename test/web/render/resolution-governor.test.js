import test from 'node:test';
import assert from 'node:assert/strict';
import { ResolutionGovernor } from '../../../web/render/resolution-governor.js';

function feed(g, fps, seconds, t0 = 0) {
  let changed = 0;
  let t = t0;
  for (; t < t0 + seconds * 1000; t += 1000 / fps) changed += g.frame(t) ? 1 : 0;
  return { changed, t };
}

test('slow frames lower the resolution, never below minScale', () => {
  const g = new ResolutionGovernor({ minScale: 0.5 });
  const { changed } = feed(g, 10, 10);
  assert.ok(changed >= 1);
  assert.equal(g.scale, 0.5);
});

test('headroom raises it back to full; steady 57 fps leaves it alone', () => {
  const g = new ResolutionGovernor();
  const slow = feed(g, 30, 2);
  const lowered = g.scale;
  assert.ok(lowered < 1);
  feed(g, 60, 30, slow.t);
  assert.equal(g.scale, 1);
  const steady = new ResolutionGovernor();
  assert.equal(feed(steady, 57, 5).changed, 0);
  assert.equal(steady.scale, 1);
});
