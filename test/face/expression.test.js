// Expression timing and blending: smooth onset/apex/offset, no pops when switching, key-shape mixing.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { smootherstep, envelope, ExpressionTimeline, mouthFromKeyShapes, blendWithSpeech, mouthOpenness, addAus } from '../../web/render/face/expression.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const mouth = JSON.parse(readFileSync(join(ROOT, 'static/models/mouth.json'), 'utf8'));
const timing = { onsetS: 0.4, apexS: 1.0, offsetS: 0.5 };

test('smootherstep: ends fixed, flat at both ends, monotonic', () => {
  assert.equal(smootherstep(0), 0);
  assert.equal(smootherstep(1), 1);
  assert.equal(smootherstep(0.5), 0.5);
  const h = 1e-4;
  assert.ok(smootherstep(h) / h < 1e-6, 'zero slope at 0');
  assert.ok((1 - smootherstep(1 - h)) / h < 1e-6, 'zero slope at 1');
  for (let x = 0; x < 1; x += 0.01) assert.ok(smootherstep(x + 0.01) >= smootherstep(x));
});

test('envelope: onset, apex, offset, and no step larger than the steepest smooth slope', () => {
  assert.equal(envelope(-1, timing), 0);
  assert.equal(envelope(0.2, timing), 0.5);
  assert.equal(envelope(0.4, timing), 1);
  assert.equal(envelope(1.3, timing), 1);
  assert.equal(envelope(1.65, timing), 0.5);
  assert.equal(envelope(2.0, timing), 0);
  const dt = 1 / 60;
  // smootherstep's max slope is 15/8 per unit time; over the 0.4 s onset that is 4.69 per s
  const maxStep = (15 / 8 / 0.4) * dt * 1.001;
  for (let t = 0; t < 2.2; t += dt) assert.ok(Math.abs(envelope(t + dt, timing) - envelope(t, timing)) <= maxStep, `jump at ${t}`);
});

test('timeline: switching emotion mid-apex cross-fades without a pop', () => {
  const tl = new ExpressionTimeline({ onsetS: 0.3, apexS: 5, offsetS: 0.5 });
  tl.trigger({ AU6: 0.8, AU12: 1 }, 0);
  assert.deepEqual(tl.sample(1), { AU6: 0.8, AU12: 1 });
  tl.trigger({ AU1: 1, AU15: 0.8 }, 1);
  const dt = 1 / 60;
  let prev = tl.sample(1);
  assert.deepEqual(prev, { AU6: 0.8, AU12: 1, AU1: 0, AU15: 0 });
  for (let t = 1 + dt; t < 1.5; t += dt) {
    const cur = tl.sample(t);
    for (const k of ['AU6', 'AU12', 'AU1', 'AU15']) assert.ok(Math.abs((cur[k] ?? 0) - (prev[k] ?? 0)) < 0.11, `${k} jumps at ${t}`);
    prev = cur;
  }
  assert.deepEqual(tl.sample(2), { AU1: 1, AU15: 0.8 });
});

test('timeline: held expression is released smoothly', () => {
  const tl = new ExpressionTimeline({ onsetS: 0.3, apexS: 2, offsetS: 0.5 });
  tl.trigger({ AU4: 1 }, 0, { apexS: Infinity });
  assert.equal(tl.sample(100).AU4, 1);
  tl.release(100);
  assert.equal(tl.sample(100).AU4, 1);
  assert.ok(tl.sample(100.25).AU4 > 0.4 && tl.sample(100.25).AU4 < 0.6);
  assert.equal(tl.sample(101).AU4, 0);
});

test('mouthFromKeyShapes: pure key shapes, mixtures, and the closed remainder', () => {
  assert.deepEqual(mouthFromKeyShapes({ a: 1 }, mouth).map((x) => Math.round(x * 100) / 100), mouth.keyShapes.a);
  assert.deepEqual(mouthFromKeyShapes({}, mouth), mouth.keyShapes.closed);
  const half = mouthFromKeyShapes({ a: 0.5, i: 0.5 }, mouth);
  half.forEach((v, i) => assert.ok(Math.abs(v - (mouth.keyShapes.a[i] + mouth.keyShapes.i[i]) / 2) < 1e-9));
  assert.throws(() => mouthFromKeyShapes({ x: 1 }, mouth), /unknown key shape "x"/);
});

test('speech takes over the lip-opening AUs but keeps the smile', () => {
  assert.equal(mouthOpenness(mouth.keyShapes.a, mouth), 1);
  assert.equal(mouthOpenness(mouth.keyShapes.closed, mouth), 0);
  const aus = { AU12: 1, AU6: 0.8, AU26: 0.8, AU25: 0.5 };
  assert.deepEqual(blendWithSpeech(aus, 0), aus);
  assert.deepEqual(blendWithSpeech(aus, 1), { AU12: 1, AU6: 0.8, AU26: 0, AU25: 0 });
  assert.deepEqual(addAus({ AU1: 0.7 }, { AU1: 0.6, AU2: -1 }), { AU1: 1, AU2: 0 });
});

test('blinker: irregular, smooth, deterministic blinks of the given length', async () => {
  const { createBlinker } = await import('../../web/render/face/expression.js');
  const a = createBlinker({ seed: 7 });
  const b = createBlinker({ seed: 7 });
  const dt = 1 / 120;
  let blinks = 0; let prev = 0; let closedFor = 0;
  for (let t = 0; t < 60; t += dt) {
    const w = a(t);
    assert.equal(w, b(t), 'same seed, same blinks');
    assert.ok(Math.abs(w - prev) < 0.2, `jump at ${t}`);
    if (w > 0.5 && prev <= 0.5) blinks++;
    if (w > 0.5) closedFor += dt;
    prev = w;
  }
  assert.ok(blinks >= 10 && blinks <= 22, `${blinks} blinks in 60 s at a 4 s mean`);
  assert.ok(closedFor / blinks < 0.12, 'each blink is brief');
});

test('blinker: every 2-6 s (AU45), counted; an emotion change blinks at once and the rhythm resumes from it', async () => {
  const { createBlinker, BLINK_INTERVAL_S } = await import('../../web/render/face/expression.js');
  assert.deepEqual(BLINK_INTERVAL_S, { min: 2, max: 6 });
  const blink = createBlinker({ seed: 11 });
  const dt = 1 / 200;
  const starts = [];
  let prev = 0;
  for (let t = 0; t < 300; t += dt) {
    const w = blink(t);
    if (w > 0 && prev === 0) starts.push(t);
    prev = w;
  }
  const gaps = starts.slice(1).map((s, i) => s - starts[i]);
  assert.ok(Math.min(...gaps) >= 2 - 2 * dt && Math.max(...gaps) <= 6 + 2 * dt, `gaps ${Math.min(...gaps).toFixed(2)}..${Math.max(...gaps).toFixed(2)} s`);
  assert.ok(Math.max(...gaps) - Math.min(...gaps) > 3, 'irregular: gaps spread over the range');
  assert.equal(blink.count(300), starts.length, 'count: the blinks begun');
  const recent = blink.recent(300);
  assert.equal(recent.length, 8, 'the last eight kept');
  recent.forEach((s, i) => assert.ok(Math.abs(s - starts.at(i - 8)) <= dt, `recent[${i}] ${s} vs ${starts.at(i - 8)}`));
  // a trigger between blinks closes the lids at once and starts a new interval
  const b = createBlinker({ seed: 11 });
  let t = 0;
  while (b(t) > 0 || b(t + 0.3) > 0) t += 0.5; // a moment with no blink near
  const n = b.count(t);
  b.trigger(t);
  assert.equal(b.count(t), n + 1, 'counted at once');
  assert.ok(b(t + 0.09) > 0.9, `closed half-way through: ${b(t + 0.09)}`);
  assert.equal(b(t + 0.2), 0, 'open again after 0.18 s');
  let next = t + 0.2;
  while (b(next) === 0) next += dt;
  assert.ok(next - t >= 2 - dt && next - t <= 6 + dt, `next natural blink ${(next - t).toFixed(2)} s after the triggered one`);
  // a trigger during a blink does not add one
  const during = b.count(next + 0.05);
  b.trigger(next + 0.05);
  assert.equal(b.count(next + 0.05), during);
});

test('gazeAt: straight ahead, to the side, above, behind', async () => {
  const { gazeAt } = await import('../../web/render/face/expression.js');
  assert.deepEqual(gazeAt([0, 0, 2]), { yawDeg: 0, pitchDeg: 0 });
  assert.ok(Math.abs(gazeAt([1, 0, 1]).yawDeg - 30) < 1e-9, 'clamped to 30');
  assert.ok(Math.abs(gazeAt([0.2, 0, 1]).yawDeg - Math.atan(0.2) * 180 / Math.PI) < 1e-9);
  assert.ok(gazeAt([0, 0.3, 1]).pitchDeg > 16);
  assert.deepEqual(gazeAt([0, 0, -1]), { yawDeg: 0, pitchDeg: 0 });
});
