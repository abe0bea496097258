import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { ROOT } from '../../voice/helpers.js';
import { paintedMouth, sameWeights } from '../../../web/render/avatar-view.js';
import { MOUTH_INDEX } from '../../../protocol/mouth-layout.js';

const mouthJson = JSON.parse(readFileSync(path.join(ROOT, 'static/models/mouth.json'), 'utf8'));
const rest = mouthJson.parameters.map((p) => p.rest);

test('the painted mouth is scaled against the loaded mouth model\'s rest, by parameter name', () => {
  assert.deepEqual(paintedMouth(rest, rest), { visible: false, scaleX: 1, scaleY: 0 }, 'closed at rest, rest width');
  const a = mouthJson.keyShapes.a;
  const open = a[MOUTH_INDEX.upper_inner_y] - a[MOUTH_INDEX.lower_inner_y];
  const width = a[MOUTH_INDEX.corner_l_x] - a[MOUTH_INDEX.corner_r_x];
  const m = paintedMouth(a, rest);
  assert.equal(m.visible, true);
  assert.ok(Math.abs(m.scaleX - width / 49.12) < 1e-12, `${m.scaleX}`);
  assert.equal(m.scaleY, Math.min(1.6, open / 12));
  // Another face's rest (a wider mouth) makes the same frame look narrower.
  const wide = rest.slice();
  wide[MOUTH_INDEX.corner_r_x] -= 5;
  wide[MOUTH_INDEX.corner_l_x] += 5;
  assert.ok(Math.abs(paintedMouth(a, wide).scaleX - width / 59.12) < 1e-12);
  assert.deepEqual(paintedMouth(a, null), { visible: false, scaleX: 1, scaleY: 1 }, 'no mouth model yet: no painted mouth');
  assert.equal(paintedMouth(null, rest).visible, false);
});

test('a custom emotion\'s AU weights are compared by value (no string built per avatar per frame)', () => {
  assert.equal(sameWeights(null, null), true);
  assert.equal(sameWeights(null, undefined), true, 'no custom weights either way: unchanged');
  assert.equal(sameWeights({ AU12: 0.5 }, null), false);
  assert.equal(sameWeights(null, { AU12: 0.5 }), false);
  assert.equal(sameWeights({ AU12: 0.5, AU6: 0.2 }, { AU6: 0.2, AU12: 0.5 }), true, 'key order does not matter');
  assert.equal(sameWeights({ AU12: 0.5 }, { AU12: 0.6 }), false);
  assert.equal(sameWeights({ AU12: 0.5 }, { AU12: 0.5, AU6: 0 }), false, 'an extra weight is a change');
  assert.equal(sameWeights({ AU12: 0.5, AU6: 0 }, { AU12: 0.5 }), false);
});

test('name labels are opaque near the viewer and fade out with distance', async () => {
  const { labelOpacity, LABEL_FULL_M, LABEL_HIDE_M } = await import('../../../web/render/avatar-view.js');
  assert.equal(labelOpacity(0), 1);
  assert.equal(labelOpacity(LABEL_FULL_M), 1);
  assert.equal(labelOpacity(LABEL_HIDE_M), 0);
  assert.equal(labelOpacity(LABEL_HIDE_M + 10), 0);
  const mid = labelOpacity((LABEL_FULL_M + LABEL_HIDE_M) / 2);
  assert.ok(Math.abs(mid - 0.5) < 1e-12, `${mid}`);
  assert.ok(labelOpacity(20) > labelOpacity(30), 'farther is fainter');
  assert.equal(labelOpacity(NaN), 1, 'an unknown distance shows the label');
});
