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
    facePromise.then((standard) => loadProfileFaceParts({ THREE: renderer.THREE, standard, profileId }))
      .then((parts) => { if (renderer.avatars.has(id)) renderer.setProfileFace(id, parts); })
      .catch((err) => console.warn(`profile ${profileId} of user ${id}: ${err.message}; showing the standard face`));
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
