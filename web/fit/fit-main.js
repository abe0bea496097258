/**
 * The fitting tool page (/fit/index.html): load a photo, auto-fit the standard wireframe with
 * facemesh (or place it from two eye clicks), refine by dragging coarse to fine, check it in 3D
 * with emotions and vowels, and save it as a profile. Test/debug API: window.cyberspace.fit
 * (docs/testing.md).
 * @module web/fit/fit-main
 */
import { FitDocument } from './fit-document.js';
import { FitView } from './fit-view.js';
import { FitPreview, PREVIEW_VOWELS } from './fit-preview.js';
import { detectFace, loadLandmarker } from './landmarks.js';
import { placeFromEyes, buildProfileFace } from './profile-face.js';
import { photoFromFile, acceptDrops, startCamera, encodeTexture, blobToBase64, PhotoError } from './photo-input.js';
import { createProfile, updateProfile, loadProfileFace, tokenFor, chooseProfile, chosenProfile } from './profile-client.js';
import { validateFace } from '../../protocol/profile-format.js';
import { collectCustomisations } from './customisations.js';
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';

const $ = (id) => document.getElementById(id);
const HIT_RADIUS_PX = 12; // screen pixels around a vertex that grab it

const st = {
  photo: null, faceFound: false, saved: false, profileId: null, method: null, busy: null,
  error: null, autoFitMs: null, detectMs: null, loadModelMs: null, savedMs: null, textureBytes: null,
  photoLoadedAt: null, texture: null,
};

function status(msg) { $('status').textContent = msg; }
function showError(code, message) {
  st.error = code ? { code, message } : null;
  $('error').hidden = !code;
  $('error').textContent = code ? `${message} (${code})` : '';
}

async function main() {
  const model = await (await fetch('/static/models/face-model.json')).json();
  const doc = new FitDocument(model);
  const view = new FitView($('fit-canvas'));
  const preview = new FitPreview($('preview'));
  let eyeClicks = null;
  let previewTimer = 0;
  let camSnap = null;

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

  function askForEyes(reason) {
    eyeClicks = [];
    view.eyeClicks = eyeClicks;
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
      status(`Face found in ${Math.round(st.autoFitMs)} ms. Refine: move/scale/rotate the mesh, then regions, then single vertices.`);
      changed();
    } catch (e) {
      showError('ERR_LANDMARKS', `the landmark model failed: ${e.message}`);
      askForEyes('');
    } finally {
      st.busy = null;
      updateButtons();
    }
  }

  async function usePhoto(canvas, { fit = true } = {}) {
    st.photo = canvas;
    st.faceFound = false;
    st.saved = false;
    st.method = null;
    st.photoLoadedAt = performance.now();
    doc.points = null;
    doc.undoStack = [];
    doc.redoStack = [];
    eyeClicks = null;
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

  // -- photo input
  $('file').addEventListener('change', (e) => { const f = e.target.files?.[0]; if (f) openFile(f); e.target.value = ''; });
  acceptDrops($('editor'), openFile);
  $('camera-start').addEventListener('click', async () => {
    try {
      $('camera').hidden = false;
      camSnap = await startCamera($('camera'));
      $('camera-snap').hidden = false;
    } catch (e) {
      $('camera').hidden = true;
      showError(e.code ?? 'ERR_CAMERA', e.message);
    }
  });
  $('camera-snap').addEventListener('click', () => {
    if (!camSnap) return;
    const canvas = camSnap();
    camSnap = null;
    $('camera').hidden = true;
    $('camera-snap').hidden = true;
    usePhoto(canvas);
  });
  $('autofit').addEventListener('click', autoFit);
  $('eyes').addEventListener('click', () => askForEyes(''));

  // -- editing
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
    if (eyeClicks) {
      eyeClicks.push(at);
      redraw();
      if (eyeClicks.length === 2) {
        doc.setPoints(placeFromEyes(model, eyeClicks[0], eyeClicks[1]));
        eyeClicks = null;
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

  // -- save / load
  $('name').value = localStorage.getItem(STORAGE_KEYS.NAME) ?? '';
  async function save() {
    const name = $('name').value.trim() || 'Me';
    const kind = $('avatar-kind').value;
    const avatar = kind === 'photo' ? { kind: 'photo' } : { kind: 'cartoon', style: kind };
    if (kind === 'photo' && !doc.points) { showError('ERR_FACE_MISSING', 'open a photo and fit it first, or choose a cartoon face'); return; }
    st.busy = 'save';
    updateButtons();
    showError(null);
    const t0 = performance.now();
    try {
      const custom = collectCustomisations(localStorage);
      // Listing is the owner's choice (issue 16 item 8): unlisted unless ticked.
      const body = { name, avatar, listed: $('listed').checked, ...custom.fields };
      if (doc.points) {
        const tex = await encodeTexture(st.photo, doc.vertices());
        const face = validateFace(buildProfileFace({
          model, points: tex.points, texture: { width: tex.width, height: tex.height }, source: tex.source,
          fit: { method: st.method ?? 'manual', faceFound: st.faceFound, edits: doc.edits, toolSeconds: Math.round((performance.now() - st.photoLoadedAt) / 100) / 10 },
        }));
        body.face = face;
        body.texture = { type: 'image/jpeg', base64: await blobToBase64(tex.blob) };
        st.textureBytes = tex.blob.size;
        st.texture = { width: tex.width, height: tex.height, crop: tex.source.crop, scale: tex.source.scale };
      }
      const own = st.profileId && tokenFor(st.profileId);
      const res = own ? await updateProfile(st.profileId, body) : await createProfile(body);
      st.profileId = res.id;
      chooseProfile(res.id);
      localStorage.setItem(STORAGE_KEYS.NAME, name);
      history.replaceState(null, '', `?profile=${res.id}`);
      st.saved = true;
      st.savedMs = performance.now() - t0;
      $('profile-info').textContent = `Profile ${res.id} (version ${res.version}) is chosen for joining rooms.${custom.notes.length ? ` Also saved: ${custom.notes.join('; ')}.` : ''}`;
      status(`Saved in ${Math.round(st.savedMs)} ms.`);
    } catch (e) {
      showError(e.code ?? 'ERR_SAVE', e.message);
      status('Not saved.');
    } finally {
      st.busy = null;
      updateButtons();
    }
  }
  $('save').addEventListener('click', save);

  async function loadSaved(id) {
    st.busy = 'load';
    status('Loading your saved fit…');
    try {
      const { profile, face, texture } = await loadProfileFace(id);
      st.profileId = id;
      $('name').value = profile.name;
      $('avatar-kind').value = profile.avatar.kind === 'photo' ? 'photo' : profile.avatar.style;
      $('listed').checked = profile.listed === true;
      if (face) {
        const c = document.createElement('canvas');
        c.width = texture.width;
        c.height = texture.height;
        c.getContext('2d').drawImage(texture, 0, 0);
        await usePhoto(c, { fit: false });
        doc.setPoints(face.points, { resetHistory: true });
        st.faceFound = face.fit?.faceFound ?? false;
        st.method = face.fit?.method ?? null;
        st.texture = { width: texture.width, height: texture.height };
        redraw();
        schedulePreview();
      }
      st.saved = true;
      $('profile-info').textContent = `Editing profile ${id} (version ${profile.version}).`;
      status('Saved fit restored. Refine and save again, or open another photo.');
    } catch (e) {
      showError(e.code ?? 'ERR_LOAD', `could not load profile ${id}: ${e.message}`);
      st.profileId = null;
    } finally {
      st.busy = null;
      updateButtons();
    }
  }

  window.cyberspace = {
    ...(window.cyberspace ?? {}),
    fit: {
      /** Plain-data state for tests (docs/testing.md). */
      state: () => ({
        photo: st.photo ? { width: st.photo.width, height: st.photo.height } : null,
        faceFound: st.faceFound,
        vertices: doc.vertices(),
        saved: st.saved,
        profileId: st.profileId,
        method: st.method,
        busy: st.busy,
        error: st.error,
        awaitingEyeClicks: eyeClicks ? 2 - eyeClicks.length : 0,
        undo: doc.undoStack.length,
        redo: doc.redoStack.length,
        mirror: doc.mirror,
        zoom: view.zoom,
        texture: st.texture,
        timings: { autoFitMs: st.autoFitMs, detectMs: st.detectMs, loadModelMs: st.loadModelMs, saveMs: st.savedMs, previewBuildMs: preview.buildMs },
        textureBytes: st.textureBytes,
        previewReady: !!preview.avatar,
      }),
      /** Page (client) coordinates of a vertex, for tests that drag it. */
      clientPoint: (i) => view.toClient(doc.points[i * 2], doc.points[i * 2 + 1]),
    },
  };

  updateButtons();
  redraw();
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
    showError('ERR_PREVIEW', `3D preview unavailable: ${e.message}`);
  }
  // ?profile=<id> edits that profile; ?new starts a new one; otherwise the chosen own profile
  const params = new URLSearchParams(location.search);
  const mine = chosenProfile();
  const toLoad = params.get('profile') ?? (!params.has('new') && mine && tokenFor(mine) ? mine : null);
  if (toLoad) await loadSaved(toLoad);
  else status('Open a frontal photo (file, drop, or webcam).');
  document.body.dataset.ready = 'true';
}

main().catch((e) => {
  showError('ERR_PAGE', e.message);
  console.error(e);
});
