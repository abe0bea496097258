import test from 'node:test';
import assert from 'node:assert/strict';
import { shouldFold, UNFOLD_SPARE_PX } from '../../../web/ui/compact-menu.js';

test('the bar folds when it does not fit, and unfolds only with room to spare', () => {
  assert.equal(UNFOLD_SPARE_PX, 12);
  // First measurement (folded: null): folded as soon as one pixel is missing.
  assert.equal(shouldFold({ narrow: false, folded: null, overflowPx: 0 }), false);
  assert.equal(shouldFold({ narrow: false, folded: null, overflowPx: 1 }), true);
  assert.equal(shouldFold({ narrow: false, folded: false, overflowPx: 1 }), true);
  assert.equal(shouldFold({ narrow: false, folded: false, overflowPx: -300 }), false);
  // Folded: a bar that would just fit stays folded (no flapping about the limit) ...
  assert.equal(shouldFold({ narrow: false, folded: true, overflowPx: 0 }), true);
  assert.equal(shouldFold({ narrow: false, folded: true, overflowPx: -(UNFOLD_SPARE_PX - 1) }), true);
  // ... and unfolds with UNFOLD_SPARE_PX to spare.
  assert.equal(shouldFold({ narrow: false, folded: true, overflowPx: -UNFOLD_SPARE_PX }), false);
  // Below WIDE_MIN_PX it is always folded, whatever fits.
  assert.equal(shouldFold({ narrow: true, folded: false, overflowPx: -500 }), true);
  assert.equal(shouldFold({ narrow: true, folded: null, overflowPx: -500 }), true);
});
