/**
 * The fitting page's state and its display: what the page holds besides the fit itself (the
 * photo, how the fit was made, timings, the saved profile), the status line and the error line,
 * and the {@link FitContext} that the page's modules share, with the redraw and button updates
 * every change of the fit goes through.
 * @module web/fit/fit-page-state
 */

/** The element with this id. */
export const $ = (id) => document.getElementById(id);

/**
 * The page state, the status line and the error line, usable before the face model is loaded.
 * @typedef {object} FitPage
 * @property {object} st photo, faceFound, saved, profileId, method, busy, error, autoFitMs,
 *   detectMs, loadModelMs, savedMs, textureBytes, photoLoadedAt, texture (docs/testing.md)
 * @property {(msg:string) => void} status shows one line of progress
 * @property {(code:string|null, message?:string) => void} showError shows an error in plain
 *   words (what happened and what to do) and records it with its code in `st.error`; a null code
 *   clears it
 */

/** The message as a sentence: a capital first letter and a full stop. */
function sentence(message = '') {
  const m = String(message).trim();
  if (!m) return 'Something went wrong. Reload the page and try again.';
  return m[0].toUpperCase() + m.slice(1) + (/[.!?]$/.test(m) ? '' : '.');
}

/** @returns {FitPage} */
export function createFitPage() {
  const st = {
    photo: null, faceFound: false, saved: false, profileId: null, method: null, busy: null,
    error: null, autoFitMs: null, detectMs: null, loadModelMs: null, savedMs: null, textureBytes: null,
    photoLoadedAt: null, texture: null,
  };
  const status = (msg) => { $('status').textContent = msg; };
  const showError = (code, message) => {
    st.error = code ? { code, message } : null;
    $('error').hidden = !code;
    // Plain words for the person; the code stays in the test API, the element's data-code and the
    // console.
    $('error').textContent = code ? sentence(message) : '';
    $('error').dataset.code = code ?? '';
    if (code) console.info(`fit tool: ${code}: ${message}`);
  };
  return { st, status, showError };
}

/**
 * What the fitting page's modules share.
 * @typedef {FitPage & {
 *   model: object,
 *   doc: import('./fit-document.js').FitDocument,
 *   view: import('./fit-view.js').FitView,
 *   preview: import('./fit-preview.js').FitPreview,
 *   eyeClicks: number[][]|null,
 *   redraw: () => void,
 *   schedulePreview: () => void,
 *   changed: () => void,
 *   updateButtons: () => void,
 * }} FitContext
 * `eyeClicks` is the image points clicked so far while the page waits for two eye clicks (null
 * otherwise); `changed()` is called after every edit of the fit: it marks it unsaved, redraws, and
 * rebuilds the 3D preview a moment later.
 */

/**
 * @param {FitPage} page
 * @param {{model:object, doc:object, view:object, preview:object}} parts the face model, the fit
 *   being edited, the 2D view over the photo and the 3D preview
 * @returns {FitContext}
 */
export function createFitContext(page, { model, doc, view, preview }) {
  const { st } = page;
  let previewTimer = 0;
  const redraw = () => view.draw(doc);
  const schedulePreview = () => {
    clearTimeout(previewTimer);
    previewTimer = setTimeout(() => { if (st.photo && doc.points) preview.show(st.photo, doc.vertices()); }, 60);
  };
  const changed = () => { st.saved = false; redraw(); schedulePreview(); updateButtons(); };
  const updateButtons = () => {
    $('autofit').disabled = !st.photo || !!st.busy;
    $('eyes').disabled = !st.photo || !!st.busy;
    $('undo').disabled = !doc.undoStack.length;
    $('redo').disabled = !doc.redoStack.length;
    $('save').disabled = !!st.busy;
    $('drop-hint').hidden = !!st.photo;
  };
  return { ...page, model, doc, view, preview, eyeClicks: null, redraw, schedulePreview, changed, updateButtons };
}
