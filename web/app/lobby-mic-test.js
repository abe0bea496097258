/**
 * The lobby's microphone test and Audio settings, before joining: "Test microphone" opens the
 * chosen microphone through the same analysis the room uses (VoiceCapture, the speaker model),
 * shows its level and moves the look preview's mouth with the voice; what goes wrong is said in
 * plain words with Retry (MicrophoneKeeper). The microphone is released by Stop, by Join and when
 * the page goes. The Audio settings chosen here (web/audio/audio-choices.js; the ambient sound
 * with the view choices) are the room's.
 * @module web/app/lobby-mic-test
 */
import { VoiceCapture } from '../audio/voice-capture.js';
import { loadSavedProfile } from '../audio/enrolment-panel.js';
import { MicrophoneKeeper, MIC_STATE } from '../audio/microphone-keeper.js';
import { clearLevel, createLevelMeter, LEVEL_METER_DB, meterFraction } from '../audio/level-meter.js';
import { loadAudioChoices, saveAudioChoices } from '../audio/audio-choices.js';
import { loadViewChoices, saveViewChoices } from './view-choices.js';
import { playTestSound } from '../audio/test-sound.js';
import { createAudioSettings } from '../ui/audio-settings.js';
import { mouthOpeningMm } from '../../protocol/mouth-layout.js';
import { el } from '../ui/dom.js';

const IDLE_TEXT = 'Check your microphone before you join: you see its level, and your avatar\u2019s mouth above moves with your voice.';
const LISTENING_TEXT = 'Listening: speak, and watch the meter and your avatar\u2019s mouth.';

/**
 * Mounts the test into `host`.
 * @param {HTMLElement} host
 * @param {object} o
 * @param {Storage|null} o.storage
 * @param {Promise<{setMouth: (m: ArrayLike<number>|null) => void, mouth: () => number[]}|null>} o.preview
 *   the look picker's avatar preview (null where it cannot be drawn)
 * @returns {{stop: () => Promise<void>, state: () => object, settings: () => object}}
 */
export function mountMicTest(host, { storage, preview }) {
  const audio = loadAudioChoices(storage);
  const startButton = el('button', { type: 'button', id: 'mic-test-start', class: 'mic-test-start', text: 'Test microphone', onclick: () => (keeper ? stop() : start()) });
  const meter = createLevelMeter(document, 'Microphone level');
  meter.id = 'mic-test-level';
  const status = el('p', { class: 'mic-test-status', id: 'mic-test-status', role: 'status', text: IDLE_TEXT });
  const retry = el('button', { type: 'button', id: 'mic-test-retry', class: 'mic-test-settings', text: 'Retry', hidden: '', onclick: () => keeper?.retry() });
  const settingsButton = el('button', { type: 'button', id: 'lobby-audio-settings', class: 'mic-test-settings', 'aria-expanded': 'false', 'aria-controls': 'audio-settings', text: 'Audio settings…', onclick: () => panel.toggle() });
  const box = el('fieldset', { class: 'mic-test-box', id: 'mic-test-box' },
    el('legend', { text: 'Microphone and sound' }),
    el('div', { class: 'mic-test' }, startButton, meter, status, el('div', { class: 'mic-test-buttons' }, retry, settingsButton)));
  host.append(box);
  const panel = createAudioSettings({
    root: document.body,
    choices: audio,
    ambience: loadViewChoices(storage).ambience,
    speakerSupported: typeof AudioContext !== 'undefined' && typeof AudioContext.prototype.setSinkId === 'function',
    // Beside the lobby's card, where the preview and the test's meter stay in view.
    floating: true,
    onMicrophone: (id) => { audio.microphoneId = id; saveAudioChoices(storage, audio); keeper?.useDevice(id); },
    onSpeaker: (id) => { audio.speakerId = id; saveAudioChoices(storage, audio); },
    onVolume: (v) => { audio.outputVolume = v; saveAudioChoices(storage, audio); },
    onAmbience: (on) => { const view = loadViewChoices(storage); view.ambience = on; saveViewChoices(storage, view); },
    onTestSound: () => testSound(),
    onToggle: (open) => { settingsButton.setAttribute('aria-expanded', String(open)); if (open) drawSoon(); },
  });

  /** @type {MicrophoneKeeper|null} */
  let keeper = null;
  let shownPreview = null;
  preview.then((p) => { shownPreview = p; });

  /** The last test's capture: whether its microphone is still open (tests: released on Stop). */
  let lastCapture = null;
  async function start() {
    // The room's analysis: the speaker model, with the voice enrolled in Voice setup if there is one.
    const capture = new VoiceCapture({ profile: loadSavedProfile(storage)?.profile ?? null });
    lastCapture = capture;
    keeper = new MicrophoneKeeper({ capture, deviceId: audio.microphoneId });
    const k = keeper;
    k.addEventListener('change', () => { if (k === keeper) showState(); });
    startButton.textContent = 'Stop test';
    showState();
    await k.start();
    // Device names are only given once the microphone is allowed.
    if (k.state === MIC_STATE.CAPTURING) panel.refreshDevices();
    drawSoon();
  }

  /** Releases the microphone (Stop, Join, leaving the page). */
  async function stop() {
    const k = keeper;
    keeper = null;
    startButton.textContent = 'Test microphone';
    showState();
    shownPreview?.setMouth(null);
    await k?.stop();
  }

  function showState() {
    const problem = keeper?.problem?.message ?? null;
    const text = !keeper ? IDLE_TEXT : problem ?? (keeper.state === MIC_STATE.CAPTURING ? LISTENING_TEXT : 'Starting the microphone…');
    if (status.textContent !== text) status.textContent = text;
    status.classList.toggle('mic-test-problem', Boolean(problem));
    retry.hidden = !problem;
    if (!keeper || keeper.state !== MIC_STATE.CAPTURING) {
      clearLevel(meter);
      shownPreview?.setMouth(null);
    }
  }

  // Once per animation frame while testing: the meter and the preview's mouth from the newest
  // analysed frame; a lost microphone reads zero and closes the mouth (MicrophoneKeeper.levelDb).
  let drawPending = false;
  function drawSoon() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(() => { drawPending = false; drawLevel(); });
  }
  function drawLevel() {
    const k = keeper;
    const levelDb = k?.levelDb ?? -Infinity;
    if (levelDb > LEVEL_METER_DB.min) meter.value = Math.min(LEVEL_METER_DB.max, levelDb);
    else clearLevel(meter);
    meter.classList.toggle('voiced', levelDb > LEVEL_METER_DB.low);
    shownPreview?.setMouth(Number.isFinite(levelDb) ? k.latest.mouth : null);
    panel.setMicrophone(levelDb, { label: k?.label, problem: k?.problem?.message ?? null, starting: k?.state === MIC_STATE.STARTING });
    if (k) drawSoon();
  }

  let soundContext = null;
  async function testSound() {
    soundContext ??= new AudioContext();
    await soundContext.resume();
    if (audio.speakerId && typeof soundContext.setSinkId === 'function') await soundContext.setSinkId(audio.speakerId).catch((err) => console.warn(`speaker: ${err.name}`));
    const volume = new GainNode(soundContext, { gain: audio.outputVolume });
    volume.connect(soundContext.destination);
    setTimeout(() => volume.disconnect(), playTestSound(soundContext, volume) * 1000 + 100);
  }

  window.addEventListener('pagehide', () => { stop(); soundContext?.close(); });

  return {
    stop,
    /** What the test shows, for the test API (docs/testing.md). */
    state() {
      const levelDb = keeper?.levelDb ?? -Infinity;
      const mouth = shownPreview?.mouth() ?? null;
      return {
        state: keeper?.state ?? MIC_STATE.OFF,
        problem: keeper?.problem?.code ?? null,
        level: meterFraction(levelDb),
        meter: meterFraction(meter.value),
        levelDb: Number.isFinite(levelDb) ? levelDb : null,
        deviceId: keeper?.deviceId ?? null,
        label: keeper?.label ?? null,
        mouthOpenMm: mouth ? mouthOpeningMm(mouth) : null,
        microphoneOpen: Boolean(lastCapture?.stream?.getTracks().some((t) => t.readyState === 'live')),
      };
    },
    settings: () => panel.shown(),
  };
}
