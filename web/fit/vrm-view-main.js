/**
 * The VRM viewer page (/fit/vrm.html): opens a VRM (or .glb) file from this computer, shows it
 * with @pixiv/three-vrm, lists its meta and licence, and plays each expression. Nothing is
 * uploaded. Test API: `window.cyberspace.vrmView.state()` (docs/vrm.md).
 * @module web/fit/vrm-view-main
 */
import { loadVrm } from '../render/vrm/vrm-load.js';
import { VrmView } from '../render/vrm/vrm-view.js';

const $ = (id) => document.getElementById(id);
const st = { loaded: false, busy: false, error: null, summary: null, loadMs: null, fileName: null };
let view = null;
window.cyberspace = {
  ...(window.cyberspace ?? {}),
  vrmView: {
    /** Plain data: loaded, busy, error {code, message}, summary (vrm-load.js), loadMs, fileName. */
    state: () => JSON.parse(JSON.stringify(st)),
    /** Shows expression `name` (null: none) for `seconds`, as its button does for 1.5 s. */
    play: (name, seconds) => view?.play(name, seconds),
  },
};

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
    b.addEventListener('click', () => view?.play(name));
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
