import test from 'node:test';
import assert from 'node:assert/strict';
import { PlayoutClock } from '../../../web/voice-chat/playout-clock.js';

/** Deterministic jitter: a fixed pseudo-random sequence. */
function* jitter(seed = 1) {
  let x = seed;
  for (;;) { x = (x * 1103515245 + 12345) % 2147483648; yield x / 2147483648; }
}

test('steady network: delay settles at the transit spread plus the margin', () => {
  const c = new PlayoutClock({ marginS: 0.015 });
  const j = jitter();
  for (let i = 0; i < 300; i++) c.observe(i * 0.02, 100 + i * 0.02 + 0.05 + j.next().value * 0.03);
  // Spread of 0-30 ms: the p95 of it plus 15 ms.
  assert.ok(c.bufferDelayS > 0.035 && c.bufferDelayS < 0.05, `buffer delay ${c.bufferDelayS}`);
  assert.ok(Math.abs(c.offsetS - (100.05 + c.bufferDelayS)) < 0.01);
});

test('a late burst grows the delay at once; it shrinks only at a talk-spurt start', () => {
  const c = new PlayoutClock({ marginS: 0.01 });
  for (let i = 0; i < 100; i++) c.observe(i * 0.02, 10 + i * 0.02);
  const calm = c.offsetS;
  c.observe(100 * 0.02, 10 + 100 * 0.02 + 0.08); // one packet 80 ms late: under 5%, it is let go
  assert.equal(c.offsetS, calm, 'one late packet in a hundred does not delay everyone');
  for (let i = 101; i < 111; i++) c.observe(i * 0.02, 10 + i * 0.02 + 0.08); // a burst: 10 more
  assert.ok(c.offsetS >= calm + 0.07, 'grew for the late burst');
  const grown = c.offsetS;
  for (let i = 111; i < 300; i++) c.observe(i * 0.02, 10 + i * 0.02);
  assert.equal(c.offsetS, grown, 'no shrinking in mid-speech');
  // 150+ packets later the late one left the window; after a pause the delay drops back.
  c.observe(400 * 0.02, 10 + 400 * 0.02);
  assert.ok(c.offsetS < grown - 0.05, `shrank at the spurt start: ${c.offsetS} vs ${grown}`);
});

test('the delay never exceeds maxJitterS beyond the fastest transit', () => {
  const c = new PlayoutClock({ maxJitterS: 0.2, marginS: 0.01 });
  for (let i = 0; i < 100; i++) c.observe(i * 0.02, 5 + i * 0.02 + (i % 2 ? 1.5 : 0));
  assert.ok(c.bufferDelayS <= 0.2 + 0.01 + 1e-9, `${c.bufferDelayS}`);
});
