/**
 * The fitting page's refine step: pointer input on the fitting canvas (the two eye clicks, then
 * coarse-to-fine drags of the whole mesh, a region or a vertex; hover highlight; pan and zoom),
 * the fall-off and mirror controls, and undo/redo by button and key.
 * @module web/fit/fit-editing
 */
import { placeFromEyes } from './profile-face.js';
import { $ } from './fit-page-state.js';

/** Screen pixels around a vertex that grab it. */
const HIT_RADIUS_PX = 12;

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
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    if (!st.photo) return;
    canvas.setPointerCapture(e.pointerId);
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
    doc.beginDrag(m, at, { vertex: grab, falloffPx: m === 'region' ? falloff() * faceWidthPx : 0 });
    if (m === 'region') view.highlight = doc.regions[doc.regionOf[grab]] ?? [grab];
  });
  canvas.addEventListener('pointermove', (e) => {
    if (pan) { view.panBy(e.clientX - pan[0], e.clientY - pan[1]); pan = [e.clientX, e.clientY]; redraw(); return; }
    if (!doc.points) return;
    const at = view.toImage(e.clientX, e.clientY);
    if (doc.drag) { doc.dragTo(at); redraw(); return; }
    const m = mode();
    const h = m === 'region' || m === 'vertex' ? doc.nearest(at[0], at[1], HIT_RADIUS_PX / view.scale()) : -1;
    if (h !== view.hover) { view.hover = h; redraw(); }
  });
  const endPointer = () => {
    pan = null;
    view.highlight = null;
    if (doc.endDrag()) changed(); else redraw();
  };
  canvas.addEventListener('pointerup', endPointer);
  canvas.addEventListener('pointercancel', endPointer);
  canvas.addEventListener('wheel', (e) => { e.preventDefault(); view.zoomAt(Math.exp(-e.deltaY * 0.0015), e.clientX, e.clientY); redraw(); }, { passive: false });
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
