import test from 'node:test';
import assert from 'node:assert/strict';
import { placeLabels, LABEL_PLACES } from '../../../web/render/label-declutter.js';

const box = (key, distance, x0, y0, w = 100, h = 20, drawn = false) => ({ key, distance, x0, y0, x1: x0 + w, y1: y0 + h, drawn });

test('labels apart keep their own place', () => {
  const p = placeLabels([box(1, 5, 0, 100), box(2, 6, 200, 100)]);
  assert.deepEqual([...p.entries()], [[1, 0], [2, 0]]);
});

test('of two labels on the same spot the nearer keeps it and the farther moves up', () => {
  const p = placeLabels([box(2, 9, 10, 100), box(1, 5, 0, 100)]);
  assert.equal(p.get(1), 0);
  assert.equal(p.get(2), 1);
});

test('a pile deeper than the places leaves the farthest undrawn', () => {
  const boxes = Array.from({ length: LABEL_PLACES + 2 }, (_, i) => box(i, 5 + i, 0, 300));
  const p = placeLabels(boxes);
  assert.deepEqual([...Array(LABEL_PLACES).keys()].map((i) => p.get(i)), [...Array(LABEL_PLACES).keys()]);
  assert.equal(p.get(LABEL_PLACES), -1);
  assert.equal(p.get(LABEL_PLACES + 1), -1);
});

test('a near tie does not swap who keeps the place: the label drawn last frame keeps it', () => {
  // Label 2 is 0.2 m farther but was drawn last frame; label 1 was not (it just came into view).
  const p = placeLabels([box(1, 5, 0, 100), box(2, 5.2, 10, 100, 100, 20, true)]);
  assert.equal(p.get(2), 0);
  assert.equal(p.get(1), 1);
  // Far enough nearer, the new label takes the place.
  const q = placeLabels([box(1, 4, 0, 100), box(2, 5.2, 10, 100, 100, 20, true)]);
  assert.equal(q.get(1), 0);
});

test('labels that only touch within their transparent margins keep their places', () => {
  const p = placeLabels([box(1, 5, 0, 100, 100, 20), box(2, 6, 50, 117, 100, 20)]);
  assert.equal(p.get(2), 0);
});

test('a lifted label comes down when its own place frees', () => {
  const p = placeLabels([box(1, 5, 500, 100, 100, 20, true), box(2, 9, 0, 100, 100, 20, true)]);
  assert.equal(p.get(2), 0);
});

test('no two drawn labels\' plates overlap, across grid cells', () => {
  const boxes = [];
  for (let i = 0; i < 60; i++) boxes.push(box(i, (i * 7) % 13, (i * 37) % 400, 200 + ((i * 11) % 50), 90 + (i % 5) * 20, 18));
  const p = placeLabels(boxes);
  const drawn = boxes.filter((b) => p.get(b.key) >= 0).map((b) => {
    const h = b.y1 - b.y0;
    const k = p.get(b.key);
    // The plates (the picture less its transparent 10 % above and below) must not overlap.
    return [b.x0, b.y0 - k * h + 0.1 * h, b.x1, b.y1 - k * h - 0.1 * h];
  });
  for (let i = 0; i < drawn.length; i++) {
    for (let j = i + 1; j < drawn.length; j++) {
      const [a, b] = [drawn[i], drawn[j]];
      assert.ok(!(a[0] < b[2] && a[2] > b[0] && a[1] < b[3] && a[3] > b[1]), `labels ${i} and ${j} overlap`);
    }
  }
  assert.ok(drawn.length > 10);
});
