/**
 * The fitting page's test API, `window.cyberspace.fit` (docs/testing.md): `state()`, plain data
 * about the photo, the fit, saving and timings, `clientPoint(i)`, where vertex i is on the page, and
 * `imageAt(x, y)`, the image pixel under a page point.
 * @module web/fit/fit-test-api
 */

/**
 * Sets `window.cyberspace.fit`, keeping whatever else `window.cyberspace` holds.
 * @param {import('./fit-page-state.js').FitContext} ctx read when called
 */
export function installFitTestApi(ctx) {
  const { st, doc, view, preview } = ctx;
  window.cyberspace = {
    ...(window.cyberspace ?? {}),
    fit: {
      /** Plain-data state for tests (docs/testing.md). */
      state: () => ({
        photo: st.photo ? { width: st.photo.width, height: st.photo.height } : null,
        faceFound: st.faceFound,
        photoMouth: st.photoMouth ?? null,
        vertices: doc.vertices(),
        saved: st.saved,
        profileId: st.profileId,
        method: st.method,
        busy: st.busy,
        error: st.error,
        awaitingEyeClicks: ctx.eyeClicks ? 2 - ctx.eyeClicks.length : 0,
        undo: doc.undoStack.length,
        redo: doc.redoStack.length,
        mirror: doc.mirror,
        zoom: view.zoom,
        texture: st.texture,
        timings: { autoFitMs: st.autoFitMs, detectMs: st.detectMs, loadModelMs: st.loadModelMs, saveMs: st.savedMs, previewBuildMs: preview.buildMs },
        textureBytes: st.textureBytes,
        previewReady: !!preview.avatar,
        lipsPainted: Boolean(preview.lipsPainted),
      }),
      /** Page (client) coordinates of a vertex, for tests that drag it. */
      clientPoint: (i) => view.toClient(doc.points[i * 2], doc.points[i * 2 + 1]),
      /** The image pixel under a page (client) point, e.g. the pointer's, for tests of zooming. */
      imageAt: (clientX, clientY) => view.toImage(clientX, clientY),
    },
  };
}
