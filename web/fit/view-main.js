/**
 * Profile viewer (/fit/view.html?profile=<id>): draws a saved profile the way a peer in the room
 * does (face and texture fetched by profile id, personal fields computed, the face on a balloon),
 * so the HTTP path peers use is exercised end to end. The three.js stage is
 * web/render/face/balloon-stage.js. Test API: window.cyberspace.fitView.state().
 * @module web/fit/view-main
 */
import { loadStandardFace } from '../render/face/face-fields.js';
import { BalloonStage } from '../render/face/balloon-stage.js';
import { ExpressionTimeline } from '../render/face/expression.js';
import { createProfileFaceAvatar } from './profile-avatar.js';

const $ = (id) => document.getElementById(id);
const st = { loaded: false, profileId: null, avatar: null, texture: null, error: null, loadMs: null };
window.cyberspace = { ...(window.cyberspace ?? {}), fitView: { state: () => JSON.parse(JSON.stringify(st)) } };

async function main() {
  const id = new URLSearchParams(location.search).get('profile');
  st.profileId = id;
  const face = await loadStandardFace();
  const stage = new BalloonStage($('stage'));
  const t0 = performance.now();
  const made = await createProfileFaceAvatar({ THREE: stage.THREE, standard: face, profileId: id, avatarOptions: { deform: stage.deform } });
  st.loadMs = performance.now() - t0;
  const { avatar } = made;
  st.texture = made.texture;
  stage.show(avatar);
  $('title').textContent = made.profile.name;
  st.avatar = made.profile.avatar;
  const timeline = new ExpressionTimeline(face.emotions.timing);
  for (const [name, e] of Object.entries(face.emotions.emotions)) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = name;
    b.addEventListener('click', () => timeline.trigger(e.aus, performance.now() / 1000));
    $('emotions').append(b);
  }
  stage.start(() => avatar.setExpression({ aus: timeline.sample(performance.now() / 1000) }));
  st.loaded = true;
  $('status').textContent = `Loaded in ${Math.round(st.loadMs)} ms (${made.kind === 'photo' ? 'photo face' : `cartoon: ${made.profile.avatar.style}`}).`;
}

main().catch((e) => {
  st.error = { code: e.code ?? 'ERR_VIEW', message: e.message };
  $('error').hidden = false;
  $('error').textContent = `${e.message} (${st.error.code})`;
});
