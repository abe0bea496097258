/**
 * The VRM viewer page (/fit/vrm.html): opens a VRM (or .glb) file from this computer, shows it
 * with @pixiv/three-vrm, lists its meta and licence, and plays each expression. Nothing is
 * uploaded. Test API: `window.cyberspace.vrmView.state()` (docs/vrm.md).
 * @module web/fit/vrm-view-main
 */
import { loadVrm } from '../render/vrm/vrm-load.js';
import { VrmView } from '../render/vrm/vrm-view.js';
import { VrmFaceDriver } from '../render/vrm/vrm-face-driver.js';
import { ExpressionTimeline, mouthFromKeyShapes } from '../render/face/expression.js';
import { standardSet } from '../world/emotion-set.js';
import { ENROL_VOWELS } from '../../protocol/voice-constants.js';

const $ = (id) => document.getElementById(id);
const st = { loaded: false, busy: false, error: null, summary: null, loadMs: null, fileName: null, driven: null };
let view = null;
window.cyberspace = {
  ...(window.cyberspace ?? {}),
  vrmView: {
    /** Plain data: loaded, busy, error {code, message}, summary (vrm-load.js), loadMs, fileName. */
    state: () => JSON.parse(JSON.stringify(st)),
    /** Shows expression `name` (null: none) for `seconds`, as its button does for 1.5 s. */
    play: (name, seconds) => { view?.setDrive(null); st.driven = null; view?.play(name, seconds); },
    /** Drives the avatar as the room drives a face: an emotion of emotions.json and/or a vowel held. */
    drive: ({ emotion, vowel } = {}) => drive({ emotion, vowel }),
  },
};

// Driving as the room does (web/render/vrm/vrm-face-driver.js): an emotion's AU envelope and a
// vowel's mouth, the built-in face's inputs, turned into the avatar's expressions.
const models = Promise.all(['mouth.json', 'emotions.json'].map((f) => fetch(`/static/models/${f}`).then((r) => r.json())))
  .then(([mouthJson, emotionsJson]) => ({ mouthJson, emotionSet: standardSet(emotionsJson), emotionsJson }));
let driver = null;
let timeline = null;
let vowel = null;
async function drive({ emotion, vowel: v }) {
  const { mouthJson, emotionSet, emotionsJson } = await models;
  if (!view?.vrm) return;
  if (!driver || driver.vrm !== view.vrm) {
    driver = new VrmFaceDriver(view.vrm, { mouthJson, emotionSet });
    timeline = new ExpressionTimeline(emotionsJson.timing);
  }
  const now = performance.now() / 1000;
  if (emotion) timeline.trigger(emotionSet.emotions[emotion].aus, now);
  if (v) vowel = { name: v, untilS: now + 1.5 };
  view.setDrive((dtS) => {
    const t = performance.now() / 1000;
    const mouth = vowel && t < vowel.untilS ? mouthFromKeyShapes({ [vowel.name]: 1 }, mouthJson) : mouthJson.keyShapes.closed;
    driver.update({ aus: timeline.sample(t), mouth }, { dtS });
    st.driven = Object.fromEntries(Object.entries(driver.weights).map(([k, w]) => [k, Math.round(w * 1000) / 1000]));
  });
}
models.then(({ emotionSet }) => {
  const buttons = [
    ...Object.keys(emotionSet.emotions).map((name) => [name, { emotion: name }]),
    ...ENROL_VOWELS.map((x) => [`/${x}/`, { vowel: x }]),
  ].map(([label, what]) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = label;
    b.addEventListener('click', () => drive(what));
    return b;
  });
  $('vrm-drive').replaceChildren(...buttons);
}).catch((e) => showError('ERR_PAGE', `the face models could not be loaded (${e.message})`));

function showError(code, message) {
  st.error = code ? { code, message } : null;
  $('error').hidden = !code;
  $('error').dataset.code = code ?? '';
  $('error').textContent = code ? `${message[0].toUpperCase()}${message.slice(1)}.` : '';
}

try {
  view = new VrmView($('vrm-stage'));
  view.start();
} catch (e) {
  showError('ERR_PREVIEW', `3D cannot be shown in this browser (${e.message})`);
}

/** Lists the meta and one button per expression. */
function describe(summary) {
  const m = summary.meta;
  $('vrm-meta').textContent = m
    ? `${m.name} by ${m.authors.join(', ')} · may be worn by: ${m.avatarPermission} · use: ${m.commercialUsage} · ${summary.expressions.length} expressions`
    : 'A glTF file without VRM data: no expressions or licence.';
  $('vrm-expressions').replaceChildren(...summary.expressions.map(({ name }) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = name;
    b.addEventListener('click', () => window.cyberspace.vrmView.play(name));
    return b;
  }));
}

$('vrm-file').addEventListener('change', async (e) => {
  const file = e.target.files?.[0];
  if (!file) return;
  st.busy = true;
  st.loaded = false;
  showError(null);
  $('status').textContent = `Reading ${file.name}…`;
  const t0 = performance.now();
  try {
    const loaded = await loadVrm(await file.arrayBuffer());
    view?.show(loaded);
    Object.assign(st, { loaded: true, summary: loaded.summary, loadMs: Math.round(performance.now() - t0), fileName: file.name });
    describe(loaded.summary);
    $('status').textContent = `${file.name}: read in ${st.loadMs} ms.`;
  } catch (err) {
    showError(err.code ?? 'ERR_VRM_PARSE', err.message);
    $('status').textContent = 'Nothing shown.';
  } finally {
    st.busy = false;
  }
});
$('status').textContent = 'Open a VRM file (nothing is uploaded).';
document.body.dataset.ready = 'true';
