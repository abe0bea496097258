import { normaliseName, isValidRoomName } from '../../protocol/wire.js';
import { RoomConnection } from '../net/room-connection.js';
import { WorldState } from '../world/world-state.js';
import { step, wrapAngle } from '../world/movement.js';
import { createControls } from '../input/controls.js';
import { SceneRenderer } from '../render/scene-renderer.js';
import { createHud } from '../ui/hud.js';
import { VoiceSession, loadMouthModel } from '../voice-chat/voice-session.js';
import { createVoiceSetup } from '../ui/voice-setup.js';
import { loadStandardFace } from '../render/face/face-fields.js';
import { loadProfileFaceParts } from '../fit/profile-avatar.js';
import { chosenProfile, tokenFor } from '../fit/profile-client.js';
import { profileJoinProof } from '../../protocol/profile-proof.js';
import { loadEmotionSet, standardSet } from '../world/emotion-set.js';
import { EmotionId } from '../../protocol/wire.js';
import { STORAGE_KEYS, passcodeKey } from '../../protocol/storage-keys.js';

/** State is sent at this rate while moving (the issue asks 10-20 Hz). */
const STATE_SEND_HZ = 15;
/** An idle avatar's state heartbeat. */
const IDLE_STATE_INTERVAL_MS = 1000;

/**
 * The room page: joins the room from the URL (/r/<room>?name=<name>), runs the frame loop and
 * exposes `window.cyberspace` for tests (docs/testing.md).
 */
export async function startRoomApp() {
  const room = decodeURIComponent(location.pathname.split('/')[2] ?? '');
  const params = new URLSearchParams(location.search);
  const name = normaliseName(params.get('name') ?? localStorage.getItem(STORAGE_KEYS.NAME) ?? '');
  if (!isValidRoomName(room)) return showFatal(`"${room}" is not a valid room name: use letters, digits, _ and -.`);
  if (name === null) {
    location.replace(`/?room=${encodeURIComponent(room)}`);
    return;
  }
  localStorage.setItem(STORAGE_KEYS.NAME, name);
  document.title = `${room} · Cyberspace`;

  const canvas = document.getElementById('view');
  const renderer = new SceneRenderer(canvas, { quality: params.get('quality') ?? 'auto' });
  const world = new WorldState();
  world.self.name = name;
  // Everyone starts somewhere on a circle around the fountain, facing it, unless the link says
  // where (?x=&z=&heading=, e.g. "meet me by the tower").
  const a = Math.random() * Math.PI * 2;
  world.self.position = [Math.sin(a) * 6, 0, Math.cos(a) * 6];
  world.self.heading = wrapAngle(a);
  const at = ['x', 'z', 'heading'].map((k) => Number(params.get(k)));
  if (params.has('x') && params.has('z') && at.slice(0, 2).every(Number.isFinite)) {
    world.self.position = [at[0], 0, at[1]];
    world.self.heading = Number.isFinite(at[2]) ? wrapAngle(at[2]) : 0;
  }

  const roomLink = `${location.origin}/r/${encodeURIComponent(room)}`;
  const hud = createHud({ root: document.getElementById('hud'), room, roomLink, onMode: setMode, onSelfView: (on) => renderer.setSelfView(on) });
  let mode = 'walk';
  function setMode(m) {
    mode = m === 'fly' ? 'fly' : 'walk';
    renderer.setMode(mode);
    hud.setMode(mode);
  }

  const wsUrl = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
  // A private room's passcode comes from the lobby (kept for this tab only, never in the URL).
  const passcode = sessionStorage.getItem(passcodeKey(room)) ?? '';
  const conn = new RoomConnection({
    url: wsUrl,
    alternates: await clusterRelays(),
    room,
    name,
    passcode,
    ...await ownProfile(),
    currentState: () => ({
      position: world.self.position,
      heading: world.self.heading,
      expression: { emotion: world.self.expression.emotion, intensity: world.self.expression.intensity },
    }),
  });

  const refreshPeople = () => hud.setPeople([
    { name, self: true, emotion: world.self.expression.emotion },
    ...[...world.peers.values()].map((p) => ({ name: p.name, self: false, emotion: p.expression.emotion })),
  ]);

  conn.on('welcome', (w) => {
    const now = performance.now();
    const { removed } = world.applySnapshot(w.selfId, w.users, now);
    for (const id of removed) renderer.removeAvatar(id);
    for (const id of [...renderer.avatars.keys()]) if (id !== w.selfId) renderer.removeAvatar(id);
    renderer.addAvatar(w.selfId, name, true);
    voice?.retainSpeakers(new Set(world.peers.keys()));
    loadProfile(w.selfId, conn.profileId);
    for (const p of world.peers.values()) {
      renderer.addAvatar(p.id, p.name, false);
      loadProfile(p.id, w.users.find((u) => u.id === p.id)?.profileId);
    }
    refreshPeople();
  });
  conn.on('peerJoined', (u) => {
    if (u.id === world.self.id) return;
    world.addPeer(u, performance.now());
    renderer.addAvatar(u.id, u.name, false);
    loadProfile(u.id, u.profileId);
    refreshPeople();
  });
  conn.on('peerLeft', (id) => {
    world.removePeer(id);
    renderer.removeAvatar(id);
    refreshPeople();
  });
  conn.on('state', (s) => world.applyState(s, performance.now()));
  conn.on('expression', (e) => {
    world.applyExpression(e, performance.now());
    refreshPeople();
  });
  conn.on('status', (s) => hud.setStatus(s));
  conn.on('error', (e) => console.warn(`server: ${e.message}`));
  conn.connect();
  // Leaving the page says goodbye, so the others see you go at once (a lost connection instead
  // keeps your seat for a while).
  window.addEventListener('pagehide', () => conn.close());

  // The standard face model (FACS AUs + mouth shapes) replaces the painted faces once loaded.
  // The user's emotion set (AU editor, /editor/): redefined and custom emotions travel as AU weights.
  let emotionSet = null;
  const facePromise = loadStandardFace();
  /** Fetches a user's own face from their profile (falls back to the painted faces on error). */
  const loadProfile = (id, profileId) => {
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
    emotionSet = { set: loaded.set, standard: standardSet(face.emotions) };
  }).catch((err) => console.error(`face model unavailable: ${err.message}`));

  // Voice: the microphone is asked for at once; playback may wait for a click (autoplay policy).
  let voice = null;
  let voiceSetup = null;
  loadMouthModel().then((mouthModel) => {
    renderer.setMouthModel(mouthModel);
    voice = new VoiceSession({ conn, mouthModel, isPeer: (id) => world.peers.has(id) });
    voiceSetup = createVoiceSetup({
      root: document.getElementById('hud'),
      capture: () => (voice.micError ? null : voice.capture),
      mouthModel,
      onEnrolled: (result) => { voice.voiceLabel = result.label; },
    });
    voice.addEventListener('change', () => hud.setVoice(voiceUi()));
    hud.setVoice(voiceUi());
    return voice.start();
  }).catch((err) => {
    console.error(`voice unavailable: ${err.message}`);
    hud.setVoice({ available: false, error: err.message });
  });
  const voiceUi = () => ({
    available: true,
    muted: voice.muted,
    pushToTalk: voice.pushToTalk,
    needsGesture: voice.needsGesture,
    error: voice.micError,
    onMute: (m) => voice.setMuted(m),
    onPushToTalk: (on) => voice.setPushToTalk(on),
    onEnableAudio: () => voice.resume(),
    onVoiceSetup: () => voiceSetup.openEnrolment(),
    onScope: () => voiceSetup.toggleScope(),
  });
  window.addEventListener('keydown', (ev) => {
    if (!voice || ev.target?.tagName === 'INPUT') return;
    if (ev.code === 'KeyM' && !ev.repeat) voice.setMuted(!voice.muted);
    if (ev.code === 'KeyV') voice.setTalkKey(true);
  });
  window.addEventListener('keyup', (ev) => { if (voice && ev.code === 'KeyV') voice.setTalkKey(false); });
  window.addEventListener('keydown', (ev) => {
    if (ev.code === 'KeyC' && !ev.repeat && ev.target?.tagName !== 'INPUT' && !ev.ctrlKey && !ev.metaKey) hud.toggleSelfView();
  });
  // A click anywhere unlocks audio where the browser waited for a gesture.
  window.addEventListener('pointerdown', () => { if (voice?.needsGesture) voice.resume(); });

  const controls = createControls({
    surface: canvas,
    mode: () => mode,
    onOrbit: (dy, dp, z) => renderer.adjustOrbit(dy, dp, z),
    onEmotion: (standardEmotion, keyCode) => {
      const e = resolveEmotion(standardEmotion, keyCode, emotionSet);
      if (!e) return;
      world.setSelfEmotion(e.name, performance.now(), 1, e.aus, e.balloon);
      conn.sendExpression({ emotion: e.id, intensity: 1, aus: e.aus, balloon: e.balloon });
      refreshPeople();
    },
  });

  let lastFrameMs = performance.now();
  let lastSentMs = 0;
  let unsentMove = false;
  let frames = 0;
  let fpsWindowStart = lastFrameMs;
  let fps = 0;
  // A frame drawn now reaches the screen at the next vsync: mouths are drawn for the sound heard
  // at that moment, not at this one. The vsync period is the shortest recent frame interval.
  const recentIntervalsMs = [];
  let vsyncMs = 1000 / 60;
  const displayedHeardTime = () => voice.heardTime() + vsyncMs / 1000;
  /** The rAF time of the last frame drawn and the heard time its mouths were drawn for. */
  let lastDrawn = null;

  function frame(nowMs) {
    const dtS = (nowMs - lastFrameMs) / 1000;
    lastFrameMs = nowMs;
    recentIntervalsMs.push(dtS * 1000);
    if (recentIntervalsMs.length > 60) recentIntervalsMs.shift();
    vsyncMs = Math.max(4, Math.min(...recentIntervalsMs));
    const next = step(world.self, controls.intent(), dtS);
    if (next.moved) {
      world.self.position = next.position;
      world.self.heading = next.heading;
      unsentMove = true;
    }
    // Idle avatars still send one state a second, so that viewers far away, who get positions at
    // a reduced rate (interest management), converge on where everyone stands.
    if ((unsentMove && nowMs - lastSentMs >= 1000 / STATE_SEND_HZ) || nowMs - lastSentMs >= IDLE_STATE_INTERVAL_MS) {
      // Also sends the final resting state one interval after the last movement.
      if (conn.sendState(world.self)) {
        lastSentMs = nowMs;
        unsentMove = next.moved;
      }
    }
    const nowS = nowMs / 1000;
    const selfMouth = voice?.localFrame && voice.transmitting ? { mouth: voice.localFrame.mouth, speaking: voice.localSpeaking } : null;
    const list = [{ id: world.self.id, state: world.self, pose: world.self.animator.pose(nowS), emotion: world.self.expression.emotion, aus: world.self.expression.aus, mouth: selfMouth?.mouth, speaking: selfMouth?.speaking }];
    const shown = new Map();
    const heard = voice ? displayedHeardTime() : 0;
    lastDrawn = { frameMs: nowMs, heardS: heard };
    for (const p of world.peers.values()) {
      const state = p.buffer.sample(nowMs);
      shown.set(p.id, state);
      const v = voice?.peerVoice(p.id, heard);
      list.push({ id: p.id, state, pose: p.animator.pose(nowS), emotion: p.expression.emotion, aus: p.expression.aus, mouth: v?.mouth, speaking: v?.speaking });
    }
    voice?.update(world.self, shown);
    renderer.render(list);
    frames++;
    if (nowMs - fpsWindowStart >= 1000) {
      fps = (frames * 1000) / (nowMs - fpsWindowStart);
      frames = 0;
      fpsWindowStart = nowMs;
    }
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);

  window.cyberspace = {
    /** Plain-data snapshot of what this client knows and shows (docs/testing.md). */
    state() {
      const r = world.report(performance.now());
      if (voice) {
        const heard = displayedHeardTime();
        for (const p of r.peers) {
          const v = voice.peerVoice(p.id, heard);
          Object.assign(p, { audible: v.audible, gain: v.gain, mouth: v.mouth, vowel: v.vowel, playoutDelayMs: v.playoutDelayMs, speaking: v.speaking, audioStats: v.stats ?? null });
        }
        const f = voice.localFrame;
        Object.assign(r.self, { mouth: f ? Array.from(f.mouth) : voice.mouthModel.rest.slice(), vowel: f?.vowel ?? 'closed', speaking: voice.localSpeaking, muted: voice.muted });
      }
      const audio = voice ? {
        outputLevelDb: voice.outputLevelDb(), needsGesture: voice.needsGesture, micError: voice.micError,
        transmitting: voice.transmitting, upstreamKbps: voice.upstreamKbps(), sender: voice.sender ? { ...voice.sender.stats } : null,
        voiceLabel: voice.voiceLabel ?? null, mediaAttached: voice.mediaAttached, sent: { ...voice.sent },
      } : null;
      const selfFace = renderer.shownFace(world.self.id);
      r.self.aus = selfFace?.aus ?? {};
      r.self.face = renderer.profileFaces.get(world.self.id)?.kind ?? (renderer.faceModel ? 'standard' : 'painted');
      if (selfFace) r.self.mouth = Array.from(selfFace.mouth);
      for (const p of r.peers) {
        const shown = renderer.shownFace(p.id);
        p.aus = shown?.aus ?? {};
        p.face = renderer.profileFaces.get(p.id)?.kind ?? (renderer.faceModel ? 'standard' : 'painted');
        if (shown) p.mouthShown = Array.from(shown.mouth);
      }
      r.self.selfView = renderer.selfViewRect();
      return { ...r, room, connected: conn.connected, mode, fps, faceModel: Boolean(renderer.faceModel), quality: renderer.quality, renderSize: renderer.renderSize(), audio };
    },
    setMode,
    /** Internals for benchmarks only (bench/voice-chat/): the voice session, or null. */
    debug: { renderer: () => renderer, voice: () => voice, lastDrawn: () => lastDrawn, avatarsInView: () => renderer.avatarsInView(), frameStats: () => renderer.frameStats() },
  };
  setMode('walk');
  refreshPeople();
}

/** Wire id of the first custom emotion (ids 0-6 are neutral and the six basic emotions). */
const CUSTOM_EMOTION_ID = 7;

/**
 * The emotion a key stands for: the user's binding when the AU editor has one, else the standard.
 * AU weights and the balloon reaction are sent only when they differ from the standard definition
 * (redefined or custom), so that the others see exactly this user's expression.
 * @returns {{name:string, id:number, aus:Record<string, number>}|null}
 */
function resolveEmotion(standardEmotion, keyCode, emotionSet) {
  const bound = emotionSet && Object.entries(emotionSet.set.emotions).find(([, d]) => d.key === keyCode);
  const name = bound?.[0] ?? standardEmotion;
  if (!name) return null;
  if (name === 'neutral') return { name, id: 0, aus: {} };
  const id = EmotionId[name] ?? CUSTOM_EMOTION_ID;
  const def = bound?.[1];
  const standard = emotionSet?.standard.emotions[name];
  const same = def && standard && JSON.stringify(def.aus) === JSON.stringify(standard.aus);
  const sameBalloon = def && standard && JSON.stringify(def.balloon) === JSON.stringify(standard.balloon);
  return {
    name: id === CUSTOM_EMOTION_ID ? `custom${id}` : name,
    id,
    aus: def && !same ? { ...def.aus } : {},
    balloon: def?.balloon && !sameBalloon ? { ...standard?.balloon, ...def.balloon } : null,
  };
}

/** WebSocket URLs of the other relays of this deployment (empty for a single server). */
async function clusterRelays() {
  try {
    const r = await fetch('/cluster.json');
    return r.ok ? (await r.json()).relays : [];
  } catch {
    return [];
  }
}

/**
 * The chosen profile and the proof that this browser may wear it (protocol/profile-proof.js, from
 * the owner token it holds); none when it holds no token for it or cannot compute the proof.
 * @returns {Promise<{profileId: string, profileProof: string}>}
 */
async function ownProfile() {
  const profileId = chosenProfile() ?? '';
  if (!profileId) return { profileId: '', profileProof: '' };
  const token = tokenFor(profileId);
  if (!token) {
    console.warn(`profile ${profileId} was made in another browser: joining with the standard face`);
    return { profileId: '', profileProof: '' };
  }
  try {
    return { profileId, profileProof: await profileJoinProof(profileId, token) };
  } catch (err) {
    console.warn(`profile ${profileId}: ${err.message}`);
    return { profileId: '', profileProof: '' };
  }
}

function showFatal(text) {
  const p = document.createElement('p');
  p.className = 'fatal';
  p.textContent = text;
  document.body.replaceChildren(p);
}
