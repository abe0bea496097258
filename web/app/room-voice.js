/**
 * The room page's voice: loads the mouth model, starts the voice session (the microphone is asked
 * for at once; playback may wait for a click, the autoplay policy) and the voice setup panel, and
 * binds the HUD's voice controls and the keys M (mute) and V (push-to-talk). Also the Audio
 * settings panel (menu: Audio): microphone, speaker, output volume, the ambient sound and "my
 * voice moves my balloon" (issue 19, prosody), kept across reloads; and the microphone notice: what went wrong, with Retry, the controls that need
 * a microphone hidden meanwhile.
 * @module web/app/room-voice
 */
import { VoiceSession, loadMouthModel } from '../voice-chat/voice-session.js';
import { createVoiceSetup } from '../ui/voice-setup.js';
import { createAudioSettings } from '../ui/audio-settings.js';
import { loadAudioChoices, saveAudioChoices } from '../audio/audio-choices.js';
import { MIC_STATE } from '../audio/microphone-keeper.js';
import { meterFraction } from '../audio/level-meter.js';
import { playTestSound } from '../audio/test-sound.js';
import { el } from '../ui/dom.js';

/** Said under the microphone notice while the controls that need one are hidden. */
const HIDDEN_CONTROLS = 'Mute, Push-to-talk and Voice setup come back once a microphone works.';

/**
 * Sets `ctx.voice` once the mouth model is loaded; shows the voice as unavailable on failure.
 * Sets `ctx.audioSettings` (the panel) at once.
 * @param {import('./room-app.js').RoomContext} ctx reads renderer, conn, world, hud, storage,
 *   view and saveView
 */
export function startVoice(ctx) {
  const { renderer, conn, world, hud, storage, view } = ctx;
  let voiceSetup = null;
  const audio = loadAudioChoices(storage);
  const hudRoot = document.getElementById('hud');
  const menuButton = el('button', { type: 'button', role: 'menuitemcheckbox', 'aria-checked': 'false', 'aria-controls': 'audio-settings', id: 'toggle-audio-settings', text: 'Audio' });
  const settings = createAudioSettings({
    root: hudRoot,
    choices: audio,
    ambience: view.ambience,
    voiceMotion: audio.voiceMotion,
    speakerSupported: typeof AudioContext !== 'undefined' && typeof AudioContext.prototype.setSinkId === 'function',
    onMicrophone: (id) => { audio.microphoneId = id; saveAudioChoices(storage, audio); ctx.voice?.setMicrophone(id); },
    onSpeaker: (id) => { audio.speakerId = id; saveAudioChoices(storage, audio); ctx.voice?.setSpeaker(id); },
    onVolume: (v) => { audio.outputVolume = v; saveAudioChoices(storage, audio); ctx.voice?.setOutputVolume(v); },
    onAmbience: (on) => { view.ambience = on; ctx.saveView(); ctx.voice?.setAmbience(on); },
    onVoiceMotion: (on) => { audio.voiceMotion = on; saveAudioChoices(storage, audio); ctx.voice?.setVoiceMotion(on); },
    onTestSound: () => { const v = ctx.voice; if (v) { v.resume(); playTestSound(v.playback, v.master); } },
    onToggle: (open) => {
      menuButton.setAttribute('aria-checked', String(open));
      if (open) showMicLevel();
    },
  });
  menuButton.addEventListener('click', () => settings.toggle());
  hud.addMenuItem(menuButton);
  ctx.audioSettings = settings;

  // The panel's meter follows the microphone while the panel is open; a lost microphone reads
  // zero at once (MicrophoneKeeper.levelDb), never its last loud frame.
  function showMicLevel() {
    if (!settings.isOpen()) return;
    const mic = ctx.voice?.mic;
    settings.setMicrophone(mic?.levelDb ?? -Infinity, {
      label: mic?.label, problem: mic?.problem?.message ?? null, starting: !mic || mic.state === MIC_STATE.STARTING,
    });
    requestAnimationFrame(showMicLevel);
  }

  loadMouthModel().then((mouthModel) => {
    renderer.setMouthModel(mouthModel);
    // This listener's own volume for each speaker (people panel) multiplies the distance gain.
    const voice = new VoiceSession({ conn, mouthModel, isPeer: (id) => world.peers.has(id), userGain: (id) => ctx.people?.userGain(id) ?? 1, audio });
    ctx.voice = voice;
    voiceSetup = createVoiceSetup({
      root: hudRoot,
      capture: () => (voice.micWorks ? voice.capture : null),
      mouthModel,
      onEnrolled: (result) => { voice.voiceLabel = result.label; },
    });
    let labelsShown = false;
    voice.addEventListener('change', () => {
      hud.setVoice(voiceUi());
      // Device names are only given once the microphone is allowed.
      if (voice.micWorks && !labelsShown) {
        labelsShown = true;
        settings.refreshDevices();
      }
      // The others see a mic-off badge while this user is muted (PRESENCE).
      if (world.self.muted !== voice.muted) {
        world.self.muted = voice.muted;
        conn.sendPresence({ look: world.self.look, muted: voice.muted });
        ctx.refreshPeople();
      }
    });
    hud.setVoice(voiceUi());
    if (view.ambience) voice.setAmbience(true);
    return voice.start();
  }).catch((err) => {
    console.error(`voice unavailable: ${err.message}`);
    hud.setVoice({ available: false, error: 'Voice is not available in this browser: you can see everyone, but not hear or be heard.' });
  });
  const voiceUi = () => {
    const { voice } = ctx;
    const micReady = !micMissing(voice);
    return {
      available: true,
      micReady,
      muted: voice.muted,
      pushToTalk: voice.pushToTalk,
      needsGesture: voice.needsGesture,
      error: voice.micError ? `${voice.micError}${micReady ? '' : ` ${HIDDEN_CONTROLS}`}` : null,
      onMute: (m) => voice.setMuted(m),
      onPushToTalk: (on) => voice.setPushToTalk(on),
      onTalk: (down) => voice.setTalkKey(down),
      onEnableAudio: () => voice.resume(),
      onRetry: () => voice.mic?.retry(),
      onVoiceSetup: () => voiceSetup.openEnrolment(),
      onScope: () => voiceSetup.toggleScope(),
    };
  };
  window.addEventListener('keydown', (ev) => {
    const { voice } = ctx;
    if (!voice || ev.target?.tagName === 'INPUT' || ev.target?.tagName === 'SELECT') return;
    // Without a microphone there is nothing to mute or to talk with (the notice says so).
    if (micMissing(voice)) return;
    if (ev.code === 'KeyM' && !ev.repeat) voice.setMuted(!voice.muted);
    if (ev.code === 'KeyV') voice.setTalkKey(true);
  });
  window.addEventListener('keyup', (ev) => { if (ctx.voice && ev.code === 'KeyV') ctx.voice.setTalkKey(false); });
  // A click anywhere unlocks audio where the browser waited for a gesture.
  window.addEventListener('pointerdown', () => { if (ctx.voice?.needsGesture) ctx.voice.resume(); });
}

/**
 * Whether the microphone is known not to work (lost or refused): the controls that need one are
 * hidden meanwhile. While it starts they stay, so that Mute can be pressed before it is up.
 * @param {VoiceSession} voice
 */
function micMissing(voice) {
  const state = voice.mic?.state;
  return state === MIC_STATE.LOST || state === MIC_STATE.REFUSED;
}

/**
 * The audio part of `state()` (docs/testing.md): the microphone, the output and the panel.
 * @param {import('./room-app.js').RoomContext} ctx
 * @returns {object|null}
 */
export function audioSettingsState(ctx) {
  const { voice } = ctx;
  if (!voice) return null;
  const mic = voice.mic;
  return {
    mic: {
      state: mic?.state ?? MIC_STATE.STARTING,
      problem: mic?.problem?.code ?? null,
      level: meterFraction(mic?.levelDb ?? -Infinity),
      levelDb: Number.isFinite(mic?.levelDb) ? mic.levelDb : null,
      deviceId: mic?.deviceId ?? null,
      label: mic?.label ?? null,
      wanted: voice.microphoneId,
    },
    outputVolume: voice.outputVolume,
    speaker: { ...voice.speakerChoice },
    ambience: { on: Boolean(voice.ambience), playing: Boolean(voice.ambience?.playing()) && voice.playback.state === 'running', level: voice.ambience?.level() ?? 0 },
    settings: ctx.audioSettings.shown(),
  };
}
