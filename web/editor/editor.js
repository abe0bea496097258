/**
 * The AU editor page (/editor/): a slider per Action Unit on a live 3D preview of the face, mouth
 * key-shape sliders to check that expressions blend with speech, the balloon reaction parameters,
 * and a store of named emotions (redefine the six, add custom ones, bind keys, reset to standard).
 * The 3D preview is web/render/face/editor-viewport.js.
 * Exposes window.auEditor = {ready, state()} for tests.
 */
import { loadStandardFace } from '../render/face/face-fields.js';
import { FACE_TEXTURE_STYLES } from '../render/face/face-texture.js';
import { EditorViewport } from '../render/face/editor-viewport.js';
import { loadProfileFaceParts } from '../fit/profile-avatar.js';
import { envelope, mouthFromKeyShapes, blendWithSpeech, mouthOpenness, addAus, createBlinker } from '../render/face/expression.js';
import { balloonPose } from '../world/balloon-reaction.js';
import { loadEmotionSet, saveEmotionSet, defineEmotion, removeEmotion, standardSet, emotionForKey, validateEmotion, BINDABLE_KEYS } from '../world/emotion-set.js';
import { ENROL_VOWELS } from '../../protocol/voice-constants.js';
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';

const $ = (id) => document.getElementById(id);
const VOWELS = ENROL_VOWELS;

function slider({ name, title, min = 0, max = 1, step = 0.01, value = 0, onInput }) {
  const label = document.createElement('label');
  const span = document.createElement('span');
  span.className = 'name';
  span.textContent = title;
  const input = document.createElement('input');
  Object.assign(input, { type: 'range', min, max, step, value });
  input.setAttribute('aria-label', title);
  input.dataset.name = name;
  const out = document.createElement('output');
  out.value = Number(value).toFixed(2);
  input.addEventListener('input', () => { out.value = Number(input.value).toFixed(2); onInput(Number(input.value)); });
  label.append(span, input, out);
  return { label, input, set(v) { input.value = v; out.value = Number(v).toFixed(2); } };
}

async function main() {
  const face = await loadStandardFace();
  const { au, mouth, emotions } = face;
  let { set, warning } = loadEmotionSet(localStorage, emotions, au);
  const status = (msg) => { $('status').textContent = msg; };
  if (warning) status(warning);

  // 3D preview: the face on a small balloon, orbitable
  const viewport = new EditorViewport($('preview'));
  // Your own face when this browser has a profile (the fitting tool, /fit/), else the standard one.
  const profileId = localStorage.getItem(STORAGE_KEYS.PROFILE_ID);
  let own = null;
  if (profileId) {
    try {
      own = await loadProfileFaceParts({ THREE: viewport.THREE, standard: face, profileId });
    } catch (e) {
      status(`Your profile's face could not be loaded (${e.message}); showing the standard face.`);
    }
  }
  const avatar = viewport.showFace(face, own);
  window.cyberspace = { ...window.cyberspace, editor: { ...window.cyberspace?.editor, ownFace: own?.kind ?? null } };

  // editor state
  const current = { emotion: 'happiness', aus: {}, vowels: {}, balloon: {}, key: null };
  const auSliders = {};
  for (const [name, def] of Object.entries(au.actionUnits)) {
    const s = slider({ name, title: `${name} ${def.name}`, onInput: (v) => { current.aus[name] = v; playing = null; } });
    s.label.title = `${def.muscle}: ${def.description}`;
    auSliders[name] = s;
    $('aus').append(s.label);
  }
  const vowelSliders = {};
  for (const v of VOWELS) {
    const s = slider({ name: v, title: `/${v}/`, onInput: (x) => { current.vowels[v] = x; } });
    vowelSliders[v] = s;
    $('mouth').append(s.label);
  }
  const balloonInputs = {};
  for (const [p, help] of Object.entries(emotions.balloonParameters)) {
    const label = document.createElement('label');
    const span = document.createElement('span');
    span.className = 'name';
    span.textContent = p;
    label.title = help;
    const input = document.createElement('input');
    input.type = p === 'tint' ? 'color' : 'number';
    if (p !== 'tint') input.step = '0.01';
    input.setAttribute('aria-label', `balloon ${p}`);
    input.addEventListener('input', () => { current.balloon[p] = p === 'tint' ? input.value : Number(input.value); });
    label.append(span, input);
    balloonInputs[p] = input;
    $('balloon').append(label);
  }
  for (const k of ['none', ...BINDABLE_KEYS]) $('key').append(new Option(k, k));
  /** The key list says which emotion each key belongs to now ("F3 — happiness"). */
  function refreshKeyList() {
    for (const o of $('key').options) {
      const owner = o.value !== 'none' && emotionForKey(set, o.value);
      o.textContent = owner ? `${o.value} — ${owner}` : o.value;
    }
  }
  for (const s of FACE_TEXTURE_STYLES) $('style').append(new Option(s, s));

  function refreshEmotionList() {
    const sel = $('emotion');
    sel.replaceChildren(...Object.keys(set.emotions).map((n) => new Option(`${n}${set.emotions[n].key ? ` (${set.emotions[n].key})` : ''}`, n)));
    sel.value = current.emotion;
    refreshKeyList();
  }
  function selectEmotion(name) {
    const def = set.emotions[name];
    current.emotion = name;
    current.aus = { ...def.aus };
    current.balloon = { ...emotions.emotions.happiness.balloon, ...def.balloon };
    current.key = def.key;
    for (const [n, s] of Object.entries(auSliders)) s.set(current.aus[n] ?? 0);
    for (const [p, input] of Object.entries(balloonInputs)) input.value = current.balloon[p] ?? 0;
    $('key').value = def.key ?? 'none';
    refreshEmotionList();
  }
  const commit = (name) => {
    set = defineEmotion(set, name, { key: current.key, aus: current.aus, balloon: current.balloon }, au);
    saveEmotionSet(localStorage, set);
    current.emotion = name;
    refreshEmotionList();
  };
  const guard = (fn) => () => { try { fn(); } catch (e) { status(e.message); } };
  // A key already bound to another emotion is never taken without asking: the question offers to
  // move the key or to save without one.
  const question = $('key-question');
  function saveAsking(name, done) {
    const owner = current.key && emotionForKey(set, current.key);
    if (!owner || owner === name) {
      commit(name);
      done();
      return;
    }
    const key = current.key;
    question.replaceChildren();
    const text = document.createElement('p');
    text.textContent = `${key} already shows ${owner}. Give ${key} to ${name} instead?`;
    const move = Object.assign(document.createElement('button'), { type: 'button', textContent: `Move ${key} to ${name}` });
    const keep = Object.assign(document.createElement('button'), { type: 'button', textContent: `Save ${name} without a key` });
    const close = () => { question.hidden = true; question.replaceChildren(); };
    move.addEventListener('click', guard(() => { close(); commit(name); done(); }));
    keep.addEventListener('click', guard(() => {
      close();
      current.key = null;
      $('key').value = 'none';
      commit(name);
      done();
    }));
    question.append(text, move, keep);
    question.hidden = false;
    keep.focus();
    status(`${key} is ${owner}'s key: choose below.`);
  }
  $('emotion').addEventListener('change', () => selectEmotion($('emotion').value));
  $('key').addEventListener('change', () => { current.key = $('key').value === 'none' ? null : $('key').value; });
  $('save').addEventListener('click', guard(() => { const n = current.emotion; saveAsking(n, () => status(`saved ${n}`)); }));
  $('save-as').addEventListener('click', guard(() => {
    const n = $('new-name').value.trim();
    // Validate the name before asking about the key (a bad name gets its own message first).
    validateEmotion(n, { key: null, aus: current.aus, balloon: current.balloon }, au);
    saveAsking(n, () => status(`saved new emotion ${n}`));
  }));
  $('remove').addEventListener('click', guard(() => {
    set = removeEmotion(set, current.emotion, emotions);
    saveEmotionSet(localStorage, set);
    const name = set.emotions[current.emotion] ? current.emotion : 'happiness';
    status(name === current.emotion ? `reset ${name} to standard` : `deleted ${current.emotion}`);
    selectEmotion(name);
  }));
  $('reset-all').addEventListener('click', () => { set = standardSet(emotions); saveEmotionSet(localStorage, set); selectEmotion('happiness'); status('all emotions reset to standard'); });
  $('view').addEventListener('change', () => viewport.setView($('view').value));
  $('style').addEventListener('change', () => viewport.setStyle($('style').value));
  let playing = null;
  $('play').addEventListener('click', () => { playing = { start: performance.now() / 1000 }; });
  addEventListener('keydown', (e) => {
    const name = emotionForKey(set, e.key);
    if (!name || e.target instanceof HTMLInputElement) return;
    e.preventDefault();
    selectEmotion(name);
    playing = { start: performance.now() / 1000 };
  });
  selectEmotion(current.emotion);

  const timing = emotions.timing;
  // blinking keeps the preview alive; off while the AU43 slider itself is being edited
  const blink = createBlinker({ seed: 1 });
  function frame() {
    const now = performance.now() / 1000;
    let level = 1;
    let t = 10;
    if (playing) {
      t = now - playing.start;
      level = envelope(t, timing);
      if (t > timing.onsetS + timing.apexS + timing.offsetS) playing = null;
    }
    const m = mouthFromKeyShapes(current.vowels, mouth);
    const aus = blendWithSpeech(Object.fromEntries(Object.entries(current.aus).map(([k, w]) => [k, w * level])), mouthOpenness(m, mouth));
    avatar.setExpression({ aus: current.aus.AU43 ? aus : addAus(aus, { AU43: blink(now) }), mouth: m });
    const pose = balloonPose({ ...emotions.emotions.happiness.balloon, ...current.balloon }, t, playing ? level : 0);
    viewport.render(pose);
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
  window.auEditor.state = () => ({ emotion: current.emotion, key: current.key, ...avatar.getExpression(), saved: set });
  return { setupMs: face.setupMs };
}

window.auEditor = {
  ready: main(),
  /** Replaced once the editor is up: what the preview shows and the saved set. */
  state: () => null,
};
const ready = window.auEditor.ready;
ready.catch((e) => { console.error('AU editor failed:', e); document.getElementById('status').textContent = `failed: ${e.message}`; });
