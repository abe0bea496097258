/**
 * The fitting page's download step (issue 21): the fit on the page (saved or not) as a VRM or glTF
 * file, with the face chosen under Save (the photo, or a cartoon style) and the name typed there.
 * @module web/fit/fit-vrm
 */
import { mountVrmDownload, partsFromFit, paintedParts, emotionSetFor, storedBalloonColour } from './vrm-download.js';
import { VrmExportError } from '../vrm/vrm-meta.js';
import { loadStandardFace } from '../render/face/face-fields.js';
import { loadFaceWasm } from '../render/face/face-wasm.js';
import { $ } from './fit-page-state.js';

/**
 * Mounts the download controls into #vrm-host.
 * @param {import('./fit-page-state.js').FitContext} ctx
 */
export function wireVrmDownload(ctx) {
  const { st, doc, preview } = ctx;
  let standardPromise = null;
  const standard = async () => {
    if (preview.face && preview.wasm) return { face: preview.face, wasm: preview.wasm };
    standardPromise ??= Promise.all([loadStandardFace(), loadFaceWasm()]).then(([face, wasm]) => ({ face, wasm }));
    return standardPromise;
  };
  mountVrmDownload($('vrm-host'), {
    getParts: async () => {
      const { face: std, wasm } = await standard();
      const kind = $('avatar-kind').value;
      let parts;
      if (kind === 'photo') {
        if (!st.photo || !doc.points) throw new VrmExportError('ERR_FACE_MISSING', 'open a photo and fit it first, or choose a cartoon face under Save');
        parts = await partsFromFit({ standard: std, wasm, photo: st.photo, points: doc.vertices() });
      } else {
        parts = paintedParts(std, kind);
      }
      return { parts, name: $('name').value.trim() || 'Me', emotionSet: emotionSetFor(std), mouth: std.mouth, balloonColour: storedBalloonColour() };
    },
  });
}
