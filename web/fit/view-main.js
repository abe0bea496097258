/**
 * Profile viewer (/fit/view.html?profile=<id>): draws a saved profile the way a peer in the room
 * does (face and texture fetched by profile id, personal fields computed, the face on a balloon),
 * so the HTTP path peers use is exercised end to end. Test API: window.cyberspace.fitView.state().
 * @module web/fit/view-main
 */
import * as THREE from 'three';
import { loadStandardFace } from '../render/face/face-fields.js';
import { preferredDeform } from '../render/face/face-avatar.js';
import { placeFaceOnBalloon } from '../render/face/balloon-face.js';
import { ExpressionTimeline } from '../render/face/expression.js';
import { createProfileFaceAvatar } from './profile-avatar.js';

const $ = (id) => document.getElementById(id);
const st = { loaded: false, profileId: null, avatar: null, texture: null, error: null, loadMs: null };
window.cyberspace = { ...(window.cyberspace ?? {}), fitView: { state: () => JSON.parse(JSON.stringify(st)) } };

async function main() {
  const id = new URLSearchParams(location.search).get('profile');
  st.profileId = id;
  const face = await loadStandardFace();
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  const host = $('stage');
  renderer.setSize(host.clientWidth || 640, host.clientHeight || 640);
  host.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x9cc7ee);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, 2, 3);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(35, renderer.domElement.width / renderer.domElement.height, 0.1, 50);
  camera.position.set(0, 0.05, 2.6);
  const body = new THREE.Mesh(new THREE.SphereGeometry(0.55, 40, 28), new THREE.MeshLambertMaterial({ color: 0xf0b070 }));
  body.scale.set(0.92, 1.08, 0.92);
  scene.add(body);
  const t0 = performance.now();
  const made = await createProfileFaceAvatar({ THREE, standard: face, profileId: id, avatarOptions: { deform: preferredDeform(renderer) } });
  st.loadMs = performance.now() - t0;
  const { avatar } = made;
  st.texture = made.texture;
  placeFaceOnBalloon(avatar.object, { radiusM: 0.55, scale: [0.92, 1.08, 0.92], front: '+z' });
  scene.add(avatar.object);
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
  renderer.setAnimationLoop(() => {
    avatar.setExpression({ aus: timeline.sample(performance.now() / 1000) });
    renderer.render(scene, camera);
  });
  st.loaded = true;
  $('status').textContent = `Loaded in ${Math.round(st.loadMs)} ms (${made.kind === 'photo' ? 'photo face' : `cartoon: ${made.profile.avatar.style}`}).`;
}

main().catch((e) => {
  st.error = { code: e.code ?? 'ERR_VIEW', message: e.message };
  $('error').hidden = false;
  $('error').textContent = `${e.message} (${st.error.code})`;
});
