/**
 * The fitting page's refine step: pointer input on the fitting canvas (the two eye clicks, then
 * coarse-to-fine drags of the whole mesh, a region or a vertex; hover highlight; pan, and zoom by
 * wheel, trackpad pinch or a two-finger pinch, always about the pointer or the fingers),
 * the fall-off and mirror controls, and undo/redo by button and key.
 * @module web/fit/fit-editing
 */
import { placeFromEyes } from './profile-face.js';
import { $ } from './fit-page-state.js';

/** Screen pixels around a vertex that grab it. */
const HIT_RADIUS_PX = 12;

/**
 * The zoom factor of one wheel event. Wheels and trackpads scroll in pixels (or lines, or pages);
 * a trackpad pinch arrives as a wheel event with `ctrlKey` set (Chrome, Edge, Firefox), its
 * deltaY about 100 ln(1 / pinch scale), so that gets its own gain, which follows the fingers
 * (one event is held to x1.65, for Ctrl + a mouse wheel).
 * @param {{deltaY: number, deltaMode: number, ctrlKey: boolean}} e
 * @param {number} pagePx pixels of one page (deltaMode 2)
 * @returns {number} > 1 zooms in
 */
export function wheelZoomFactor({ deltaY, deltaMode, ctrlKey }, pagePx) {
  const px = deltaY * (deltaMode === 1 ? 16 : deltaMode === 2 ? pagePx : 1);
  // a pinch comes as many small events; Ctrl + a mouse wheel's notch (100) stays one calm step
  return ctrlKey ? Math.exp(-Math.max(-50, Math.min(50, px)) * 0.01) : Math.exp(-px * 0.0015);
}

/**
 * Binds the refine controls and the canvas.
 * @param {import('./fit-page-state.js').FitContext} ctx reads and clears `ctx.eyeClicks`
 */
export function wireEditing(ctx) {
  const { st, model, doc, view, status, redraw, changed } = ctx;
  const mode = () => document.querySelector('input[name=mode]:checked').value;
  const falloff = () => Number($('falloff').value);
  $('falloff').addEventListener('input', () => { $('falloff-out').value = falloff().toFixed(2); });
  $('mirror').addEventListener('change', () => { doc.mirror = $('mirror').checked; });
  const canvas = $('fit-canvas');
  let pan = null;
  // pointers down on the canvas (client position); two of them pinch: zoom and pan together
  const down = new Map();
  let pinch = null;
  const twoFingers = () => {
    const [a, b] = [...down.values()];
    return { dist: Math.hypot(b[0] - a[0], b[1] - a[1]), mid: [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2] };
  };
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    if (!st.photo) return;
    canvas.setPointerCapture(e.pointerId);
    down.set(e.pointerId, [e.clientX, e.clientY]);
    if (down.size === 2) {
      // a second finger: a pinch, and whatever the first one started is taken back
      doc.cancelDrag();
      pan = null;
      view.highlight = null;
      pinch = twoFingers();
      redraw();
      return;
    }
    if (down.size > 2 || pinch) return;
    if (e.button !== 0 || e.shiftKey) { pan = [e.clientX, e.clientY]; return; }
    const at = view.toImage(e.clientX, e.clientY);
    const { eyeClicks } = ctx;
    if (eyeClicks) {
      eyeClicks.push(at);
      redraw();
      if (eyeClicks.length === 2) {
        doc.setPoints(placeFromEyes(model, eyeClicks[0], eyeClicks[1]));
        ctx.eyeClicks = null;
        view.eyeClicks = [];
        st.method = 'eyes';
        status('Mesh placed from the eyes. Now refine it: whole mesh, regions, vertices.');
        changed();
      } else status('Now click the centre of the subject\'s left eye (on your right).');
      return;
    }
    if (!doc.points) return;
    const m = mode();
    const grab = doc.nearest(at[0], at[1], HIT_RADIUS_PX / view.scale());
    if ((m === 'region' || m === 'vertex') && grab < 0) return;
    const faceWidthPx = doc.pose().scale * model.rig.standardSize.widthMm;
    doc.beginDrag(m, at, { vertex: grab, falloffPx: m === 'region' ? falloff() * faceWidthPx : 0, screenPxPerImagePx: view.clientScale() });
    if (m === 'region') view.highlight = doc.regions[doc.regionOf[grab]] ?? [grab];
  });
  canvas.addEventListener('pointermove', (e) => {
    if (down.has(e.pointerId)) down.set(e.pointerId, [e.clientX, e.clientY]);
    if (pinch) {
      if (down.size !== 2) return;
      // zoom about the old midpoint, then carry it to the new one: the image point between the
      // fingers stays between them
      const now = twoFingers();
      if (pinch.dist > 0 && now.dist > 0) view.zoomAt(now.dist / pinch.dist, pinch.mid[0], pinch.mid[1]);
      view.panBy(now.mid[0] - pinch.mid[0], now.mid[1] - pinch.mid[1]);
      pinch = now;
      redraw();
      return;
    }
    if (pan) { view.panBy(e.clientX - pan[0], e.clientY - pan[1]); pan = [e.clientX, e.clientY]; redraw(); return; }
    if (!doc.points) return;
    const at = view.toImage(e.clientX, e.clientY);
    if (doc.drag) { doc.dragTo(at); redraw(); return; }
    const m = mode();
    const h = m === 'region' || m === 'vertex' ? doc.nearest(at[0], at[1], HIT_RADIUS_PX / view.scale()) : -1;
    if (h !== view.hover) { view.hover = h; redraw(); }
  });
  const endPointer = (e) => {
    down.delete(e.pointerId);
    if (pinch) { if (!down.size) pinch = null; return; }
    pan = null;
    view.highlight = null;
    if (doc.endDrag()) changed(); else redraw();
  };
  canvas.addEventListener('pointerup', endPointer);
  canvas.addEventListener('pointercancel', endPointer);
  // wheel and trackpad pinch zoom about the pointer: the image point under it stays under it
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    view.zoomAt(wheelZoomFactor(e, canvas.getBoundingClientRect().height), e.clientX, e.clientY);
    redraw();
  }, { passive: false });
  // Safari's trackpad pinch comes as gesture events instead
  let gestureScale = 1;
  canvas.addEventListener('gesturestart', (e) => { e.preventDefault(); gestureScale = 1; });
  canvas.addEventListener('gesturechange', (e) => {
    e.preventDefault();
    if (e.scale > 0) view.zoomAt(e.scale / gestureScale, e.clientX, e.clientY);
    gestureScale = e.scale;
    redraw();
  });
  $('zoom-in').addEventListener('click', () => { view.zoomAt(1.4); redraw(); });
  $('zoom-out').addEventListener('click', () => { view.zoomAt(1 / 1.4); redraw(); });
  $('zoom-reset').addEventListener('click', () => { view.resetView(); redraw(); });
  const undo = () => { if (doc.undo()) changed(); };
  const redo = () => { if (doc.redo()) changed(); };
  $('undo').addEventListener('click', undo);
  $('redo').addEventListener('click', redo);
  window.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement && e.target.type === 'text') return;
    const k = e.key.toLowerCase();
    if ((e.ctrlKey || e.metaKey) && k === 'z') { e.preventDefault(); if (e.shiftKey) redo(); else undo(); }
    if ((e.ctrlKey || e.metaKey) && k === 'y') { e.preventDefault(); redo(); }
  });
}
