/**
 * The room page's test API, `window.cyberspace` (docs/testing.md): `state()`, a plain-data
 * snapshot of what this client knows and shows, `setMode()`, and `debug`, internals for the
 * benchmarks (bench/voice-chat/).
 * @module web/app/room-test-api
 */

import { audioSettingsState } from './room-voice.js';

/**
 * Sets `window.cyberspace`.
 * @param {import('./room-app.js').RoomContext} ctx reads world, renderer, room, conn, mode,
 *   setMode, people, emotionBar, joystick and voice when called
 * @param {import('./room-frame-loop.js').FrameLoop} loop
 */
export function installTestApi(ctx, loop) {
  const { world, renderer, room, conn } = ctx;
  window.cyberspace = {
    /** Plain-data snapshot of what this client knows and shows (docs/testing.md). */
    state() {
      const { voice } = ctx;
      const r = world.report(performance.now());
      const labels = ctx.people.labels();
      for (const p of r.peers) {
        const l = ctx.people.listening(p.id);
        Object.assign(p, { label: labels.get(p.id) ?? p.name, userVolume: l.volume, mutedForMe: l.mutedForMe });
      }
      r.self.label = labels.get(world.self.id) ?? world.self.name;
      r.self.goingTo = ctx.people.goingTo();
      r.self.emotionChoice = ctx.emotionBar.current;
      if (voice) {
        const heard = loop.displayedHeardTime();
        for (const p of r.peers) {
          const v = voice.peerVoice(p.id, heard);
          Object.assign(p, { audible: v.audible, gain: v.gain, distanceGain: v.distanceGain, mouth: v.mouth, vowel: v.vowel, playoutDelayMs: v.playoutDelayMs, speaking: v.speaking, audioStats: v.stats ?? null });
          // the voice's prosody as heard and the motion it gives (issue 19; docs/prosody.md)
          p.prosody = v.prosody ? v.prosody.report() : null;
        }
        const f = voice.localFrame;
        Object.assign(r.self, { mouth: f ? Array.from(f.mouth) : voice.mouthModel.rest.slice(), vowel: f?.vowel ?? 'closed', f0Hz: f?.f0Hz ?? 0, speaking: voice.localSpeaking, muted: voice.muted });
        r.self.prosody = voice.selfProsody().report();
      }
      const audio = voice ? {
        outputLevelDb: voice.outputLevelDb(), needsGesture: voice.needsGesture, micError: voice.micError,
        transmitting: voice.transmitting, upstreamKbps: voice.upstreamKbps(), sender: voice.sender ? { ...voice.sender.stats } : null,
        voiceLabel: voice.voiceLabel ?? null, mediaAttached: voice.mediaAttached, sent: { ...voice.sent }, voiceMotion: voice.voiceMotion,
        muteButton: ctx.hud.muteButtonShown(),
        ...audioSettingsState(ctx),
      } : null;
      const selfFace = renderer.shownFace(world.self.id);
      r.self.aus = selfFace?.aus ?? {};
      r.self.blink = selfFace?.blink ?? null;
      r.self.eyes = renderer.shownEyes(world.self.id);
      r.self.face = renderer.avatars.get(world.self.id)?.vrmBody ? 'vrm' : renderer.profileFaces.get(world.self.id)?.kind ?? (renderer.faceModel ? 'standard' : 'painted');
      if (selfFace) r.self.mouth = Array.from(selfFace.mouth);
      for (const p of r.peers) {
        const shown = renderer.shownFace(p.id);
        p.aus = shown?.aus ?? {};
        p.blink = shown?.blink ?? null;
        p.emotionAtS = shown?.emotionAtS ?? null;
        p.eyes = renderer.shownEyes(p.id);
        const vrmBody = renderer.avatars.get(p.id)?.vrmBody;
        p.face = vrmBody ? 'vrm' : renderer.profileFaces.get(p.id)?.kind ?? (renderer.faceModel ? 'standard' : 'painted');
        if (vrmBody) p.vrm = vrmBody.weights(); // the expression weights the VRM avatar shows now (issue 21)
        if (shown) p.mouthShown = Array.from(shown.mouth);
        p.labelOpacity = renderer.labelOpacity(p.id);
        Object.assign(p, renderer.labelPlacement(p.id));
        p.shown = renderer.shownPresence(p.id);
      }
      r.self.shown = renderer.shownPresence(world.self.id);
      r.self.selfView = renderer.selfViewRect();
      const people = ctx.people.panel.shown();
      const emotionBar = { choices: [...ctx.emotionBar.element.children].map((b) => b.dataset.emotion), current: ctx.emotionBar.current };
      const { yaw, pitch, distance } = renderer.orbit;
      const joystick = { shown: !ctx.joystick.element.hidden, ...ctx.joystick.vector() };
      return { ...r, people, emotionBar, room, connected: conn.connected, mode: ctx.mode, orbit: { yaw, pitch, distance }, joystick, fps: loop.fps(), faceModel: Boolean(renderer.faceModel), quality: renderer.quality, renderSize: renderer.renderSize(), audio, camera: ctx.camera?.report() ?? null };
    },
    setMode: ctx.setMode,
    /**
     * Sends a chat message as the chat panel does.
     * @param {string} text
     * @returns {{ok: true}|{ok: false, error: string}} a refused message is not sent; the page shows why
     */
    chat: (text) => ctx.chat.send(text),
    /**
     * Sends a quick reaction (one of protocol/wire.js REACTIONS).
     * @param {string} emoji
     * @returns {boolean} whether it was sent
     */
    react: (emoji) => ctx.react(emoji),
    /** Internals for benchmarks only (bench/voice-chat/): the voice session, or null. */
    debug: { renderer: () => renderer, voice: () => ctx.voice, lastDrawn: () => loop.lastDrawn(), avatarsInView: () => renderer.avatarsInView(), frameStats: () => renderer.frameStats(), camera: () => ctx.camera },
  };
}
