import test from 'node:test';
import assert from 'node:assert/strict';
import { noticePlace } from '../../../web/ui/hud-layout.js';

test('the notices stand beside the self-view where there is room, below it where not, left of the people panel', () => {
  // 1280 px, self-view 173 px at x 795 (the people panel open beside it at 980): beside, up to
  // 8 px before the self-view.
  assert.deepEqual(noticePlace({ windowWidthPx: 1280, topPx: 50, selfView: { x: 795, y: 52, width: 173, height: 173 }, panelLeftPx: 980 }),
    { x: 10, y: 50, width: 777 });
  // 800 px: the self-view moved aside for the panel to x 368: 350 px beside it are enough.
  assert.deepEqual(noticePlace({ windowWidthPx: 800, topPx: 50, selfView: { x: 368, y: 52, width: 120, height: 120 }, panelLeftPx: 500 }),
    { x: 10, y: 50, width: 350 });
  // A phone, 390 px: self-view at 268, 250 px beside it.
  assert.deepEqual(noticePlace({ windowWidthPx: 390, topPx: 51, selfView: { x: 268, y: 52, width: 110, height: 110 }, panelLeftPx: 390 }),
    { x: 10, y: 51, width: 250 });
  // 320 px: only 170 px beside the self-view (less than 240): below it, the whole width.
  assert.deepEqual(noticePlace({ windowWidthPx: 320, topPx: 51, selfView: { x: 198, y: 52, width: 110, height: 110 }, panelLeftPx: 320 }),
    { x: 10, y: 170, width: 300 });
  // No self-view, no panel: the width of the window less its edges.
  assert.deepEqual(noticePlace({ windowWidthPx: 1024, topPx: 50, selfView: null, panelLeftPx: 1024 }), { x: 10, y: 50, width: 1004 });
  // The panel alone limits it.
  assert.deepEqual(noticePlace({ windowWidthPx: 1024, topPx: 50, selfView: null, panelLeftPx: 724 }), { x: 10, y: 50, width: 706 });
});
