import test from 'node:test';
import assert from 'node:assert/strict';
import { ResolutionGovernor } from '../../../web/render/resolution-governor.js';

function feed(g, fps, seconds, t0 = 0) {
  let changed = 0;
  let t = t0;
  for (; t < t0 + seconds * 1000; t += 1000 / fps) changed += g.frame(t) ? 1 : 0;
  return { changed, t };
}

test('slow frames lower the resolution, never below minScale (a crowd in view)', () => {
  const g = new ResolutionGovernor({ minScale: 0.5 });
  g.setAvatarsInView(16);
  const { changed } = feed(g, 10, 10);
  assert.ok(changed >= 1);
  assert.equal(g.scale, 0.5);
  assert.equal(g.lowered, true);
});

test('with 4 or fewer avatars in view it never goes below 75 % of the page resolution', () => {
  for (const n of [0, 1, 4]) {
    const g = new ResolutionGovernor();
    g.setAvatarsInView(n);
    feed(g, 5, 10);
    assert.equal(g.scale, 0.75, `${n} avatars`);
  }
  const five = new ResolutionGovernor();
  five.setAvatarsInView(5);
  feed(five, 5, 10);
  assert.equal(five.scale, 0.5, '5 avatars: the crowd floor');
});

test('when a crowd leaves the view the floor rises at once', () => {
  const g = new ResolutionGovernor();
  g.setAvatarsInView(16);
  feed(g, 5, 10);
  assert.equal(g.scale, 0.5);
  assert.equal(g.setAvatarsInView(16), false, 'same count: nothing to do');
  assert.equal(g.setAvatarsInView(3), true, 'the renderer must resize');
  assert.equal(g.scale, 0.75);
  assert.equal(g.setAvatarsInView(12), false, 'a lower floor does not lower the scale by itself');
  assert.equal(g.scale, 0.75);
});

test('headroom raises it back to full; steady 57 fps leaves it alone', () => {
  const g = new ResolutionGovernor();
  const slow = feed(g, 30, 2);
  const lowered = g.scale;
  assert.ok(lowered < 1);
  feed(g, 60, 30, slow.t);
  assert.equal(g.scale, 1);
  assert.equal(g.lowered, false);
  const steady = new ResolutionGovernor();
  assert.equal(feed(steady, 57, 5).changed, 0);
  assert.equal(steady.scale, 1);
});
