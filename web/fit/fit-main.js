/**
 * The fitting tool page (/fit/index.html): load a photo, auto-fit the standard wireframe with
 * facemesh (or place it from two eye clicks), refine by dragging coarse to fine, check it in 3D
 * with emotions and vowels, and save it as a profile. Test/debug API: window.cyberspace.fit
 * (docs/testing.md).
 *
 * This is the page's composition root: it builds the shared context (fit-page-state.js) and hands
 * it to the steps' modules: photo (fit-photo-flow.js), refine (fit-editing.js), save and load
 * (fit-save-load.js) and the test API (fit-test-api.js).
 * @module web/fit/fit-main
 */
import { FitDocument } from './fit-document.js';
import { FitView } from './fit-view.js';
import { FitPreview, PREVIEW_VOWELS } from './fit-preview.js';
import { chosenProfile, tokenFor } from './profile-client.js';
import { $, createFitPage, createFitContext } from './fit-page-state.js';
import { wirePhotoInput } from './fit-photo-flow.js';
import { wireEditing } from './fit-editing.js';
import { wireSaveLoad } from './fit-save-load.js';
import { installFitTestApi } from './fit-test-api.js';
import { wireVrmDownload } from './fit-vrm.js';

/**
 * Loads the face model, wires the page, then restores the profile to edit, if any.
 * @param {import('./fit-page-state.js').FitPage} page
 */
async function main(page) {
  const model = await (await fetch('/static/models/face-model.json')).json();
  const ctx = createFitContext(page, {
    model,
    doc: new FitDocument(model),
    view: new FitView($('fit-canvas')),
    preview: new FitPreview($('preview')),
  });
  const photo = wirePhotoInput(ctx);
  wireEditing(ctx);
  const { loadSaved } = wireSaveLoad(ctx, photo);
  installFitTestApi(ctx);

  ctx.updateButtons();
  ctx.redraw();
  await mountPreview(ctx);
  wireVrmDownload(ctx);
  // ?profile=<id> edits that profile; ?new starts a new one; otherwise the chosen own profile
  const params = new URLSearchParams(location.search);
  const mine = chosenProfile();
  const toLoad = params.get('profile') ?? (!params.has('new') && mine && tokenFor(mine) ? mine : null);
  if (toLoad) await loadSaved(toLoad);
  else ctx.status('Open a frontal photo (file, drop, or webcam).');
  document.body.dataset.ready = 'true';
}

/**
 * The check step: starts the 3D preview and adds a button per emotion and vowel it plays.
 * @param {import('./fit-page-state.js').FitContext} ctx
 */
async function mountPreview({ preview, showError }) {
  try {
    await preview.init();
    for (const name of preview.emotionNames()) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = name;
      b.addEventListener('click', () => preview.playEmotion(name));
      $('emotions').append(b);
    }
    for (const v of PREVIEW_VOWELS) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = `/${v}/`;
      b.addEventListener('click', () => preview.playVowel(v));
      $('vowels').append(b);
    }
  } catch (e) {
    showError('ERR_PREVIEW', `the 3D preview cannot be shown in this browser (${e.message}); fitting and saving still work`);
  }
}

const page = createFitPage();
main(page).catch((e) => {
  page.showError('ERR_PAGE', e.message);
  console.error(e);
});
