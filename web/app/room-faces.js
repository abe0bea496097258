/**
 * The room page's faces: the standard face model (FACS AUs + mouth shapes) replaces the painted
 * faces once loaded, users' own faces come from their profiles, and this user's emotion set (AU
 * editor, /editor/) defines what the emotion keys send: redefined and custom emotions travel as AU
 * weights.
 * @module web/app/room-faces
 */
import { loadStandardFace } from '../render/face/face-fields.js';
import { loadProfileFaceParts } from '../fit/profile-avatar.js';
import { loadEmotionSet, standardSet } from '../world/emotion-set.js';
import { emotionChoices } from '../ui/emotion-bar.js';
import { TOAST_MS } from '../ui/toasts.js';

/**
 * Puts a user's VRM avatar (issue 21) in place of their balloon. three-vrm is loaded only when
 * someone wears a VRM. A file that cannot be shown leaves the face just set, with a notice.
 * @param {object} renderer the scene renderer
 * @param {number} id the user
 * @param {object} profile GET /api/profiles/<id> (vrm.url, expressions, name)
 * @param {{mouth: object, emotions: object}} standard loadStandardFace()
 */
async function loadProfileVrm(renderer, id, profile, standard) {
  try {
    const [{ loadVrm }, { VrmBody }] = await Promise.all([import('../render/vrm/vrm-load.js'), import('../render/vrm/vrm-avatar.js')]);
    const res = await fetch(profile.vrm.url);
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    const loaded = await loadVrm(await res.arrayBuffer());
    if (!loaded.vrm) throw new Error('no VRM data');
    // the wearer's own emotion set (saved with the profile), the standard six where it lacks them
    const saved = profile.expressions?.emotions ? profile.expressions : null;
    const emotionSet = { version: 1, emotions: { ...standardSet(standard.emotions).emotions, ...(saved?.emotions ?? {}) } };
    if (renderer.avatars.has(id)) renderer.setProfileVrm(id, new VrmBody(loaded, { mouthJson: standard.mouth, emotionSet }));
  } catch (err) {
    console.warn(`VRM avatar of ${profile.name} (user ${id}): ${err.message}; showing their face`);
    notice(`${profile.name}'s VRM avatar could not be shown here (${err.message}): you see their face instead.`);
  }
}

/** A short notice in the room's notice area (web/ui/toasts.js's), for a VRM that failed. */
function notice(text) {
  const box = document.getElementById('toasts');
  if (!box) return;
  const p = document.createElement('p');
  p.className = 'toast toast-vrm';
  p.dataset.kind = 'vrm';
  p.textContent = text;
  box.append(p);
  setTimeout(() => p.remove(), TOAST_MS);
}

/**
 * Starts loading the standard face and sets `ctx.loadProfile` at once, `ctx.emotionSet` and the
 * world's balloon reactions once the face model and AU list are loaded.
 * @param {import('./room-app.js').RoomContext} ctx reads renderer, world, emotionBar
 */
export function loadFaces(ctx) {
  const { renderer, world } = ctx;
  const facePromise = loadStandardFace();
  /** Fetches a user's own face from their profile (falls back to the painted faces on error). */
  ctx.loadProfile = (id, profileId) => {
    if (!profileId) return;
    facePromise.then(async (standard) => {
      const parts = await loadProfileFaceParts({ THREE: renderer.THREE, standard, profileId });
      if (!renderer.avatars.has(id)) return;
      renderer.setProfileFace(id, parts);
      if (parts.profile.vrm?.url) await loadProfileVrm(renderer, id, parts.profile, standard);
    }).catch((err) => console.warn(`profile ${profileId} of user ${id}: ${err.message}; showing the standard face`));
  };
  facePromise.then(async (face) => {
    renderer.setFaceModel(face);
    const auJson = await (await fetch('/static/models/au.json')).json();
    world.balloonReactions = Object.fromEntries(Object.entries(face.emotions.emotions).map(([name, e]) => [name, e.balloon]));
    const loaded = loadEmotionSet(localStorage, face.emotions, auJson);
    if (loaded.warning) console.warn(loaded.warning);
    ctx.emotionSet = { set: loaded.set, standard: standardSet(face.emotions) };
    // The emotion bar gains the user's own emotions (and the keys the set binds).
    ctx.emotionBar?.setChoices(emotionChoices(loaded.set));
  }).catch((err) => console.error(`face model unavailable: ${err.message}`));
}
