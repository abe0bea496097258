/**
 * The fitting page's photo step: a photo from a file, a drop or the webcam, the automatic fit
 * (facemesh landmarks), and the fallback of placing the mesh from two eye clicks.
 * @module web/fit/fit-photo-flow
 */
import { detectFace, loadLandmarker } from './landmarks.js';
import { photoFromFile, acceptDrops, startCamera, PhotoError } from './photo-input.js';
import { $ } from './fit-page-state.js';
import { photoMouth } from '../render/face/personal-model.js';

/**
 * The photo step's actions, which the buttons and other modules call.
 * @typedef {object} PhotoFlow
 * @property {(reason:string) => void} askForEyes waits for two eye clicks (fit-editing.js takes them)
 * @property {() => Promise<void>} autoFit fits the mesh to the photo's face
 * @property {(canvas:HTMLCanvasElement, opts?:{fit?:boolean}) => Promise<void>} usePhoto starts
 *   over on this photo, auto-fitting it unless `fit` is false
 */

/**
 * Binds the photo controls (file, drop, webcam, Auto-fit, eye clicks).
 * @param {import('./fit-page-state.js').FitContext} ctx
 * @returns {PhotoFlow}
 */
export function wirePhotoInput(ctx) {
  const { st, doc, view, status, showError, redraw, changed, updateButtons } = ctx;
  let camSnap = null;

  function askForEyes(reason) {
    ctx.eyeClicks = [];
    view.eyeClicks = ctx.eyeClicks;
    status(`${reason}Click the centre of the subject's right eye (on your left), then the left eye.`);
    redraw();
  }

  async function autoFit() {
    st.busy = 'autofit';
    updateButtons();
    status('Finding the face…');
    const t0 = performance.now();
    try {
      const { loadMs } = await loadLandmarker();
      st.loadModelMs ??= loadMs;
      const { points, detectMs } = await detectFace(st.photo);
      st.detectMs = detectMs;
      st.autoFitMs = performance.now() - t0;
      if (!points) {
        st.faceFound = false;
        askForEyes('No face found. ');
        return;
      }
      st.faceFound = true;
      st.method = 'auto';
      doc.setPoints(points);
      checkMouth();
      status(`Face found in ${Math.round(st.autoFitMs)} ms. Refine: move/scale/rotate the mesh, then regions, then single vertices.`);
      changed();
    } catch (e) {
      showError('ERR_LANDMARKS', `the face could not be found automatically (${e.message}): click the centres of the eyes to place the face by hand`);
      askForEyes('');
    } finally {
      st.busy = null;
      updateButtons();
    }
  }

  /**
   * Says so when the photo's mouth is open or smiling (web/render/face/personal-model.js
   * photoMouth): emotions start from a neutral, closed mouth, so the avatar gets one, and a
   * neutral photo reads better still.
   */
  function checkMouth() {
    const m = doc.points ? photoMouth(doc.vertices()) : null;
    st.photoMouth = m && { open: m.open, smiling: m.smiling, openRatio: m.openRatio, smileRatio: m.smileRatio };
    const shows = m && [m.smiling && 'a smile', m.open && 'an open mouth'].filter(Boolean).join(' and ');
    $('mouth-notice').hidden = !shows;
    if (shows) {
      $('mouth-notice-text').textContent = `This photo shows ${shows}. Your avatar's emotions and speech start from a neutral face with closed lips, so it is given a closed, neutral mouth, and a smile in the photo can still show through anger or sadness. For the best result, use a photo with a neutral face and lips closed.`;
    }
  }

  async function usePhoto(canvas, { fit = true } = {}) {
    $('mouth-notice').hidden = true;
    st.photoMouth = null;
    st.photo = canvas;
    st.faceFound = false;
    st.saved = false;
    st.method = null;
    st.photoLoadedAt = performance.now();
    doc.points = null;
    doc.undoStack = [];
    doc.redoStack = [];
    ctx.eyeClicks = null;
    view.eyeClicks = [];
    view.setPhoto(canvas);
    showError(null);
    redraw();
    updateButtons();
    if (fit) await autoFit();
  }

  async function openFile(file) {
    try {
      await usePhoto(await photoFromFile(file));
    } catch (e) {
      if (!(e instanceof PhotoError)) throw e;
      showError(e.code, e.message);
      status('Choose another photo.');
    }
  }

  $('file').addEventListener('change', (e) => { const f = e.target.files?.[0]; if (f) openFile(f); e.target.value = ''; });
  acceptDrops($('editor'), openFile);
  $('camera-start').addEventListener('click', async () => {
    try {
      $('camera').hidden = false;
      $('camera-guide').hidden = false;
      camSnap = await startCamera($('camera'));
      $('camera-snap').hidden = false;
    } catch (e) {
      $('camera').hidden = true;
      $('camera-guide').hidden = true;
      showError(e.code ?? 'ERR_CAMERA', e.message);
    }
  });
  $('camera-snap').addEventListener('click', () => {
    if (!camSnap) return;
    const canvas = camSnap();
    camSnap = null;
    $('camera').hidden = true;
    $('camera-guide').hidden = true;
    $('camera-snap').hidden = true;
    usePhoto(canvas);
  });
  $('mouth-webcam').addEventListener('click', () => $('camera-start').click());
  $('autofit').addEventListener('click', autoFit);
  $('eyes').addEventListener('click', () => askForEyes(''));

  return { askForEyes, autoFit, usePhoto, checkMouth };
}
