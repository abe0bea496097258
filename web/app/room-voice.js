/**
 * The room page's voice: loads the mouth model, starts the voice session (the microphone is asked
 * for at once; playback may wait for a click, the autoplay policy) and the voice setup panel, and
 * binds the HUD's voice controls and the keys M (mute) and V (push-to-talk).
 * @module web/app/room-voice
 */
import { VoiceSession, loadMouthModel } from '../voice-chat/voice-session.js';
import { createVoiceSetup } from '../ui/voice-setup.js';

/**
 * Sets `ctx.voice` once the mouth model is loaded; shows the voice as unavailable on failure.
 * @param {import('./room-app.js').RoomContext} ctx reads renderer, conn, world, hud
 */
export function startVoice(ctx) {
  const { renderer, conn, world, hud } = ctx;
  let voiceSetup = null;
  loadMouthModel().then((mouthModel) => {
    renderer.setMouthModel(mouthModel);
    // This listener's own volume for each speaker (people panel) multiplies the distance gain.
    const voice = new VoiceSession({ conn, mouthModel, isPeer: (id) => world.peers.has(id), userGain: (id) => ctx.people?.userGain(id) ?? 1 });
    ctx.voice = voice;
    voiceSetup = createVoiceSetup({
      root: document.getElementById('hud'),
      capture: () => (voice.micError ? null : voice.capture),
      mouthModel,
      onEnrolled: (result) => { voice.voiceLabel = result.label; },
    });
    voice.addEventListener('change', () => {
      hud.setVoice(voiceUi());
      // The others see a mic-off badge while this user is muted (PRESENCE).
      if (world.self.muted !== voice.muted) {
        world.self.muted = voice.muted;
        conn.sendPresence({ look: world.self.look, muted: voice.muted });
        ctx.refreshPeople();
      }
    });
    hud.setVoice(voiceUi());
    return voice.start();
  }).catch((err) => {
    console.error(`voice unavailable: ${err.message}`);
    hud.setVoice({ available: false, error: err.message });
  });
  const voiceUi = () => {
    const { voice } = ctx;
    return {
      available: true,
      muted: voice.muted,
      pushToTalk: voice.pushToTalk,
      needsGesture: voice.needsGesture,
      error: voice.micError ? `Voice: ${voice.micError}` : null,
      onMute: (m) => voice.setMuted(m),
      onPushToTalk: (on) => voice.setPushToTalk(on),
      onEnableAudio: () => voice.resume(),
      onVoiceSetup: () => voiceSetup.openEnrolment(),
      onScope: () => voiceSetup.toggleScope(),
    };
  };
  window.addEventListener('keydown', (ev) => {
    const { voice } = ctx;
    if (!voice || ev.target?.tagName === 'INPUT') return;
    if (ev.code === 'KeyM' && !ev.repeat) voice.setMuted(!voice.muted);
    if (ev.code === 'KeyV') voice.setTalkKey(true);
  });
  window.addEventListener('keyup', (ev) => { if (ctx.voice && ev.code === 'KeyV') ctx.voice.setTalkKey(false); });
  // A click anywhere unlocks audio where the browser waited for a gesture.
  window.addEventListener('pointerdown', () => { if (ctx.voice?.needsGesture) ctx.voice.resume(); });
}
