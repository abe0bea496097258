/**
 * "Download as VRM" and "Download as glTF" (issue 21) for the fitting tool and the profile page:
 * the body and licence choices, progress while the file is made, errors in plain words, and the
 * download itself. What goes in the file comes from `getParts()`: the fit on the page
 * (`partsFromFit`) or a saved profile (`partsFromProfile`). The file is written by
 * web/render/vrm/vrm-export.js. Test API: `window.cyberspace.vrmExport.state()` (docs/vrm.md).
 * @module web/fit/vrm-download
 */
import { exportAvatar, three } from '../render/vrm/vrm-export.js';
import { LICENCES, DEFAULT_LICENCE, VrmExportError } from '../vrm/vrm-meta.js';
import { paintFaceTexture } from '../render/face/face-texture.js';
import { computeFaceFields } from '../render/face/face-fields.js';
import { paintNeutralLips } from '../render/face/photo-lips.js';
import { buildProfileFace, personalModel } from './profile-face.js';
import { encodeTexture } from './photo-input.js';
import { loadProfileFaceParts } from './profile-avatar.js';
import { loadEmotionSet, standardSet } from '../world/emotion-set.js';
import { normaliseLook } from '../../protocol/look.js';
import { STORAGE_KEYS, readStoredJson } from '../../protocol/storage-keys.js';

/**
 * The parts of a painted face (a cartoon style or the neutral face) on the standard model.
 * @param {{model: object, fields: object}} standard loadStandardFace()
 * @param {string} style one of protocol/look.js FACE_STYLES
 * @returns {import('../render/vrm/vrm-scene.js').VrmSceneParts}
 */
export function paintedParts(standard, style) {
  const { model } = standard;
  return { model, fields: standard.fields, positions: model.positions, uvs: model.uvs, image: paintFaceTexture(model, { style }) };
}

/**
 * The parts of the fit shown in the fitting tool: the photo cropped as Save would store it, the
 * personal model and its fields, closed lips painted over an open or smiling photo mouth.
 * @param {object} o
 * @param {{model: object, au: object, fields: object}} o.standard loadStandardFace()
 * @param {object} o.wasm the face wasm (loadFaceWasm)
 * @param {HTMLCanvasElement} o.photo
 * @param {number[][]} o.points the 468 fitted points in photo pixels
 * @returns {Promise<import('../render/vrm/vrm-scene.js').VrmSceneParts>}
 */
export async function partsFromFit({ standard, wasm, photo, points }) {
  const { model, au } = standard;
  const tex = await encodeTexture(photo, points);
  const face = buildProfileFace({ model, points: tex.points, texture: { width: tex.width, height: tex.height } });
  const { positions, uvs, photoMouth } = personalModel(model, face);
  const bitmap = await createImageBitmap(tex.blob);
  const canvas = document.createElement('canvas');
  canvas.width = bitmap.width;
  canvas.height = bitmap.height;
  canvas.getContext('2d').drawImage(bitmap, 0, 0);
  bitmap.close();
  const image = photoMouth.open || photoMouth.smiling ? paintNeutralLips(canvas, tex.points) : canvas;
  return { model, fields: computeFaceFields({ wasm, model, au, positions }), positions, uvs, image };
}

/**
 * The parts of a saved profile, as the room draws it (web/fit/profile-avatar.js).
 * @param {{model: object, au: object, fields: object}} standard
 * @param {string} profileId
 * @returns {Promise<{parts: import('../render/vrm/vrm-scene.js').VrmSceneParts, profile: object}>}
 */
export async function partsFromProfile(standard, profileId) {
  const p = await loadProfileFaceParts({ THREE: three, standard, profileId });
  if (p.kind !== 'photo') return { parts: paintedParts(standard, p.style), profile: p.profile };
  return { parts: { model: standard.model, fields: p.fields, positions: p.positions, uvs: p.uvs, image: p.texture.image }, profile: p.profile };
}

/**
 * The emotion set to export: a profile's saved one if it is valid, else this browser's; the
 * standard six where it lacks them.
 * @param {{emotions: object, au: object}} standard
 * @param {object|null} [saved] a profile's `expressions`
 * @returns {{emotions: object}}
 */
export function emotionSetFor(standard, saved = null) {
  let set = null;
  if (saved) {
    const fromProfile = loadEmotionSet({ getItem: () => JSON.stringify(saved) }, standard.emotions, standard.au);
    if (!fromProfile.warning) set = fromProfile.set;
  }
  set ??= loadEmotionSet(localStorage, standard.emotions, standard.au).set;
  // a set saved without some of the six keeps the standard definition of those
  return { ...set, emotions: { ...standardSet(standard.emotions).emotions, ...set.emotions } };
}

/** The balloon colour of the lobby's look in this browser, or null. */
export function storedBalloonColour() {
  return normaliseLook(readStoredJson(localStorage, STORAGE_KEYS.LOOK))?.balloonColor ?? null;
}

/** Builds the fieldset's controls. */
function controls(host) {
  const fieldset = document.createElement('fieldset');
  fieldset.id = 'vrm-download';
  fieldset.innerHTML = `
    <legend>Take your avatar elsewhere</legend>
    <div class="row">
      <label>Body <select id="vrm-body" aria-label="Body">
        <option value="balloon">on the balloon</option>
        <option value="head">a plain head</option>
      </select></label>
    </div>
    <div class="row"><label>Licence <select id="vrm-licence" aria-label="Licence"></select></label></div>
    <div class="row">
      <button id="download-vrm" type="button">Download as VRM</button>
      <button id="download-glb" type="button">Download as glTF</button>
    </div>
    <progress id="vrm-progress" max="1" value="0" hidden aria-label="Making the file"></progress>
    <p id="vrm-status" class="hint" role="status"></p>
    <p id="vrm-error" class="error" role="alert" hidden></p>
    <p class="hint">VRM works in VRoid Hub, VSeeFace, cluster and other VRM apps; glTF (.glb) in any 3D tool. The licence goes into the VRM file.</p>`;
  host.replaceChildren(fieldset);
  const licence = fieldset.querySelector('#vrm-licence');
  for (const [key, { label }] of Object.entries(LICENCES)) licence.append(new Option(label, key, key === DEFAULT_LICENCE, key === DEFAULT_LICENCE));
  return fieldset;
}

/**
 * Mounts the download controls into `host`.
 * @param {HTMLElement} host
 * @param {object} o
 * @param {() => Promise<{parts: object, name: string, emotionSet: object, mouth: object, balloonColour?: string|null}>} o.getParts
 *   what to export (mouth: static/models/mouth.json), read when a button is pressed (may throw a
 *   VrmExportError or another coded error)
 * @returns {{state: () => object}}
 */
export function mountVrmDownload(host, { getParts }) {
  const el = controls(host);
  const $ = (id) => el.querySelector(`#${id}`);
  const st = { busy: null, step: null, fraction: 0, error: null, last: null };
  const showError = (code, message) => {
    st.error = code ? { code, message } : null;
    $('vrm-error').hidden = !code;
    $('vrm-error').dataset.code = code ?? '';
    $('vrm-error').textContent = code ? `${message[0].toUpperCase()}${message.slice(1)}${/[.!?]$/.test(message) ? '' : '.'}` : '';
    if (code) console.info(`vrm export: ${code}: ${message}`);
  };
  const progress = (step, fraction) => {
    st.step = step;
    st.fraction = fraction;
    $('vrm-progress').value = fraction;
    $('vrm-status').textContent = step;
  };
  async function download(format) {
    if (st.busy) return;
    st.busy = format;
    showError(null);
    $('download-vrm').disabled = $('download-glb').disabled = true;
    $('vrm-progress').hidden = false;
    progress('Preparing the face…', 0);
    try {
      const { parts, name, emotionSet, mouth, balloonColour } = await getParts();
      const result = await exportAvatar({
        parts, emotionSet, mouth, name, format, licence: $('vrm-licence').value, body: $('vrm-body').value,
        balloonColour: balloonColour ?? undefined, onProgress: progress,
      });
      const url = URL.createObjectURL(result.blob);
      const a = document.createElement('a');
      a.href = url;
      a.download = result.fileName;
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 60000);
      st.last = { format, fileName: result.fileName, ...result.summary };
      const kb = Math.round(result.summary.bytes / 1024);
      $('vrm-status').textContent = `Downloaded ${result.fileName} (${kb} KB, ${result.summary.expressions.length} expressions) in ${(result.summary.ms / 1000).toFixed(1)} s.${result.summary.warnings.length ? ` Note: ${result.summary.warnings.join('; ')}.` : ''}`;
    } catch (e) {
      const code = e.code ?? 'ERR_VRM_EXPORT';
      showError(code, `the ${format === 'vrm' ? 'VRM' : 'glTF'} file could not be made: ${e.message}`);
      $('vrm-status').textContent = 'Nothing downloaded.';
      if (!(e instanceof VrmExportError)) console.error(e);
    } finally {
      st.busy = null;
      $('vrm-progress').hidden = true;
      $('download-vrm').disabled = $('download-glb').disabled = false;
    }
  }
  $('download-vrm').addEventListener('click', () => download('vrm'));
  $('download-glb').addEventListener('click', () => download('glb'));
  const api = { state: () => ({ ...st, error: st.error && { ...st.error }, last: st.last && { ...st.last } }) };
  window.cyberspace = { ...(window.cyberspace ?? {}), vrmExport: api };
  return api;
}
