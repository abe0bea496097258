/**
 * "Use a VRM avatar" (issue 21, import): picks a .vrm file from this computer and stores it with
 * the chosen own profile (web/fit/profile-client.js uploadVrm; the server checks it and stores
 * nothing it refuses), with the refusals in plain words. Test API:
 * `window.cyberspace.vrmUpload.state()` (docs/vrm.md).
 * @module web/fit/vrm-upload
 */
import { uploadVrm, removeVrm, getProfile, chosenProfile, tokenFor } from './profile-client.js';
import { DEFAULT_PROFILE_LIMITS } from '../../protocol/profile-format.js';

const MB = 1024 * 1024;
const L = DEFAULT_PROFILE_LIMITS;

/** What each refusal means for the person choosing the file. */
const ADVICE = {
  ERR_VRM_TOO_LARGE: `that file is too large: a VRM avatar may have at most ${L.maxVrmBytes / MB} MB (reduce its textures, e.g. in VRoid Studio's export settings)`,
  ERR_VRM_FORMAT: 'that is not a VRM file, or it is damaged: choose the .vrm file your VRM app exported',
  ERR_VRM_NOT_VRM: 'that glTF file has no VRM data (no expressions, no humanoid): export it as VRM',
  ERR_VRM_EXTERNAL: 'that file refers to other files or web addresses: choose a self-contained .vrm file',
  ERR_VRM_VERTICES: `that avatar has too many vertices: at most ${L.maxVrmVertices.toLocaleString('en')} (choose a lighter version)`,
  ERR_VRM_TEXTURE: `a texture of that avatar is too large (at most ${L.maxVrmTextureSide} pixels a side), damaged, or not PNG or JPEG`,
  ERR_UNAUTHORIZED: 'this browser does not own the chosen face: choose one of yours, or fit a new one',
  ERR_NETWORK: 'the server could not be reached: check the connection and try again',
};

/**
 * Mounts the control into `host`.
 * @param {HTMLElement} host
 * @param {{profileId?: () => string|null}} [o] the profile to store it with (default: the chosen one)
 * @returns {{state: () => object}}
 */
export function mountVrmUpload(host, { profileId = () => chosenProfile() } = {}) {
  const fieldset = document.createElement('fieldset');
  fieldset.id = 'vrm-upload';
  fieldset.innerHTML = `
    <legend>Use a VRM avatar</legend>
    <div class="row">
      <label class="button">Choose a .vrm file <input id="vrm-upload-file" type="file" accept=".vrm,model/gltf-binary" aria-label="Use a VRM avatar"></label>
      <button id="vrm-upload-remove" type="button" hidden>Remove the VRM avatar</button>
    </div>
    <p id="vrm-upload-status" class="hint" role="status"></p>
    <p id="vrm-upload-error" class="error" role="alert" hidden></p>
    <p class="hint">Stored with the chosen face (at most ${L.maxVrmBytes / MB} MB, ${L.maxVrmVertices.toLocaleString('en')} vertices, textures up to ${L.maxVrmTextureSide} px). It is only read as data, never run.</p>`;
  host.replaceChildren(fieldset);
  const $ = (id) => fieldset.querySelector(`#${id}`);
  const st = { busy: false, error: null, stored: null };
  const showError = (code, detail) => {
    st.error = code ? { code, message: detail } : null;
    $('vrm-upload-error').hidden = !code;
    $('vrm-upload-error').dataset.code = code ?? '';
    const text = code ? (ADVICE[code] ?? detail) : '';
    $('vrm-upload-error').textContent = text ? `${text[0].toUpperCase()}${text.slice(1)}.` : '';
    if (code) console.info(`vrm upload: ${code}: ${detail}`);
  };
  const show = (vrm) => {
    st.stored = vrm;
    $('vrm-upload-remove').hidden = !vrm;
    $('vrm-upload-status').textContent = vrm
      ? `Stored: ${vrm.name ?? 'a VRM avatar'} (VRM ${vrm.specVersion}, ${vrm.vertices.toLocaleString('en')} vertices, ${Math.round(vrm.bytes / 1024)} KB).`
      : 'No VRM avatar stored with this face.';
  };
  const refresh = async () => {
    const id = profileId();
    if (!id || !tokenFor(id)) { show(null); return; }
    try { show((await getProfile(id)).vrm ?? null); } catch (e) { showError(e.code ?? 'ERR_NETWORK', e.message); }
  };
  $('vrm-upload-file').addEventListener('change', async (e) => {
    const file = e.target.files?.[0];
    e.target.value = '';
    if (!file) return;
    const id = profileId();
    showError(null);
    if (!id || !tokenFor(id)) { showError('ERR_UNAUTHORIZED', 'no own profile chosen'); return; }
    st.busy = true;
    $('vrm-upload-status').textContent = `Checking and storing ${file.name}…`;
    try {
      show((await uploadVrm(id, file)).vrm);
    } catch (err) {
      showError(err.code ?? 'ERR_NETWORK', err.message);
      await refresh();
    } finally {
      st.busy = false;
    }
  });
  $('vrm-upload-remove').addEventListener('click', async () => {
    const id = profileId();
    showError(null);
    try { await removeVrm(id); show(null); } catch (err) { showError(err.code ?? 'ERR_NETWORK', err.message); }
  });
  refresh();
  const api = { state: () => JSON.parse(JSON.stringify(st)), refresh };
  window.cyberspace = { ...(window.cyberspace ?? {}), vrmUpload: api };
  return api;
}
