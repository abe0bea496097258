// Pacing of the camera's AU weights on the wire (web/camera/camera-send-policy.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CameraSendPolicy, CAMERA_SENDS_PER_SECOND } from '../../../web/camera/camera-send-policy.js';
import { DEFAULT_LIMITS, encodeExpression, decodeExpression } from '../../../protocol/wire.js';

test('the camera stays under the relay\'s EXPRESSION limit with a token a second to spare for emotion keys', () => {
  assert.equal(CAMERA_SENDS_PER_SECOND, DEFAULT_LIMITS.maxExpressionsPerSecond - 1);
  const p = new CameraSendPolicy();
  let sent = 0;
  // 30 estimates a second for 10 s, each different
  for (let k = 0; k < 300; k++) if (p.decide({ AU12: (k % 2) * 0.5 }, k / 30)) sent++;
  assert.ok(sent <= CAMERA_SENDS_PER_SECOND * 10 + 1, `${sent} sent in 10 s`);
  assert.ok(sent >= CAMERA_SENDS_PER_SECOND * 10 - 2, `${sent} sent in 10 s`);
});

test('a still face sends only a keep-alive; a change goes out at the next slot', () => {
  const p = new CameraSendPolicy({ perSecond: 4, keepAliveS: 2 });
  assert.deepEqual(p.decide({ AU12: 0.6, AU1: 0 }, 0), { AU12: 0.6 });
  assert.equal(p.decide({ AU12: 0.61 }, 0.5), null);   // jitter under minChange
  assert.equal(p.decide({ AU12: 0.6 }, 1.9), null);
  assert.deepEqual(p.decide({ AU12: 0.6 }, 2.0), { AU12: 0.6 }); // keep-alive
  assert.equal(p.decide({ AU12: 0.2 }, 2.1), null);    // too soon after the last
  assert.deepEqual(p.decide({ AU12: 0.2 }, 2.25), { AU12: 0.2 });
  assert.deepEqual(p.decide({ AU12: 0 }, 2.5), {});    // back to neutral: an empty set is sent
});

test('an emotion key held silences the camera; released, the camera sends again at once', () => {
  const p = new CameraSendPolicy();
  assert.ok(p.decide({ AU1: 0.5 }, 0));
  assert.equal(p.decide({ AU1: 0.9 }, 1, { emotionHeld: true }), null);
  assert.deepEqual(p.decide({ AU1: 0.5 }, 1.3), { AU1: 0.5 });
});

test('what the policy sends fits the EXPRESSION message and comes back within its 1/255 steps', () => {
  const p = new CameraSendPolicy();
  const aus = p.decide({ AU1: 0.33, AU2: 0.5, AU4: 0.01, AU6: 1, AU12: 0.87, AU15: 0.2, AU25: 0.4, AU26: 0.6, AU43: 0.05 }, 0);
  const back = decodeExpression(encodeExpression({ emotion: 7, intensity: 1, aus, label: 'camera' }));
  assert.equal(back.label, 'camera');
  assert.deepEqual(Object.keys(back.aus), Object.keys(aus));
  for (const k of Object.keys(aus)) assert.ok(Math.abs(back.aus[k] - aus[k]) <= 0.5 / 255 + 1e-9, `${k}`);
});
