/**
 * The fitting page's save step: saves the fit (the photo texture cropped to the face, the fitted
 * mesh) with the name, avatar choice, listing and this browser's customisations as a new or this
 * user's own profile, and restores a saved profile's fit for editing.
 * @module web/fit/fit-save-load
 */
import { buildProfileFace } from './profile-face.js';
import { encodeTexture, blobToBase64 } from './photo-input.js';
import { createProfile, updateProfile, loadProfileFace, tokenFor, chooseProfile } from './profile-client.js';
import { validateFace } from '../../protocol/profile-format.js';
import { collectCustomisations } from './customisations.js';
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';
import { $ } from './fit-page-state.js';

/**
 * Fills in the name field and binds the Save button.
 * @param {import('./fit-page-state.js').FitContext} ctx
 * @param {import('./fit-photo-flow.js').PhotoFlow} photo
 * @returns {{loadSaved: (id:string) => Promise<void>}} restores profile `id`'s fit
 */
export function wireSaveLoad(ctx, photo) {
  const { st, model, doc, status, showError, redraw, schedulePreview, updateButtons } = ctx;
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
      $('profile-info').textContent = `Saved as "${name}": the rooms you join from this browser show this face.${custom.notes.length ? ` Also saved: ${custom.notes.join('; ')}.` : ''}`;
      $('profile-info').dataset.profile = `${res.id} v${res.version}`;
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
        await photo.usePhoto(c, { fit: false });
        doc.setPoints(face.points, { resetHistory: true });
        photo.checkMouth();
        st.faceFound = face.fit?.faceFound ?? false;
        st.method = face.fit?.method ?? null;
        st.texture = { width: texture.width, height: texture.height };
        redraw();
        schedulePreview();
      }
      st.saved = true;
      $('profile-info').textContent = `Editing your saved face "${profile.name}".`;
      $('profile-info').dataset.profile = `${id} v${profile.version}`;
      status('Saved fit restored. Refine and save again, or open another photo.');
    } catch (e) {
      showError(e.code ?? 'ERR_LOAD', `your saved face could not be loaded (${e.message}): open a photo to make a new one`);
      st.profileId = null;
    } finally {
      st.busy = null;
      updateButtons();
    }
  }

  return { loadSaved };
}
