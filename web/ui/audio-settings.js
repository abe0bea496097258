/**
 * The Audio settings panel, in the room (a menu item opens it) and in the lobby: which
 * microphone (with its live level and whether it works), which speaker (where the browser lets a
 * page choose: AudioContext.setSinkId; elsewhere a line says the system's speaker plays), the
 * output volume of every voice, a test sound, the room's quiet ambient sound, and whether the
 * voice's prosody moves the own balloon (issue 19). The panel only
 * shows and reports choices: its owner applies and keeps them. Plain DOM; device labels go
 * through textContent.
 * @module web/ui/audio-settings
 */
import { el } from './dom.js';
import { clearLevel, createLevelMeter, LEVEL_METER_DB, meterFraction } from '../audio/level-meter.js';

/** Device ids that name "whatever the system uses" rather than a device (Chromium lists them). */
const SYSTEM_IDS = new Set(['default', 'communications']);

/**
 * The devices of one kind as the panel lists them: the system default first (value ''), then
 * each device, named "Microphone 2" where the browser keeps labels back (before permission).
 * @param {MediaDeviceInfo[]} devices
 * @param {'audioinput'|'audiooutput'} kind
 * @param {string} noun 'Microphone' | 'Speaker'
 * @returns {{id: string, label: string}[]}
 */
export function deviceOptions(devices, kind, noun) {
  const list = devices.filter((d) => d.kind === kind);
  const system = list.find((d) => d.deviceId === 'default');
  const systemName = system?.label ? system.label.replace(/^Default\s*-\s*/, '') : '';
  const out = [{ id: '', label: systemName ? `System default (${systemName})` : 'System default' }];
  let n = 0;
  for (const d of list) {
    if (SYSTEM_IDS.has(d.deviceId) || !d.deviceId) continue;
    n++;
    out.push({ id: d.deviceId, label: d.label || `${noun} ${n}` });
  }
  return out;
}

/**
 * @param {object} o
 * @param {HTMLElement} o.root where the panel goes
 * @param {import('../audio/audio-choices.js').AudioChoices} o.choices what is chosen now
 * @param {boolean} [o.ambience] the ambient sound switch's state; undefined: no switch
 * @param {boolean} [o.voiceMotion] the "my voice moves my balloon" switch's state; undefined: no switch
 * @param {boolean} o.speakerSupported whether this browser can play on a chosen speaker
 * @param {(id: string|null) => void} o.onMicrophone null: the system default
 * @param {(id: string|null) => void} o.onSpeaker null: the system default
 * @param {(volume: number) => void} o.onVolume 0..1
 * @param {(on: boolean) => void} [o.onAmbience]
 * @param {(on: boolean) => void} [o.onVoiceMotion]
 * @param {() => void} [o.onTestSound]
 * @param {(open: boolean) => void} [o.onToggle]
 * @param {boolean} [o.floating=true] a panel over the room; false: a section in the page (lobby)
 * @param {MediaDevices} [o.mediaDevices=navigator.mediaDevices]
 */
export function createAudioSettings({
  root, choices, ambience, voiceMotion, speakerSupported, onMicrophone, onSpeaker, onVolume, onAmbience = () => {},
  onVoiceMotion = () => {}, onTestSound, onToggle = () => {}, floating = true, mediaDevices = navigator.mediaDevices,
}) {
  const current = { ...choices, ambience };
  const micSelect = el('select', { id: 'audio-microphone', onchange: () => { current.microphoneId = micSelect.value || null; onMicrophone(current.microphoneId); } });
  const meter = createLevelMeter(document, 'Microphone level');
  meter.id = 'audio-mic-level';
  const micStatus = el('p', { class: 'audio-mic-status', id: 'audio-mic-status', role: 'status', text: '' });
  const speakerSelect = el('select', { id: 'audio-speaker', onchange: () => { current.speakerId = speakerSelect.value || null; onSpeaker(current.speakerId); } });
  const speakerRow = speakerSupported
    ? el('div', { class: 'audio-row' }, el('label', { for: 'audio-speaker', text: 'Speaker' }), speakerSelect)
    : el('p', { class: 'audio-note', id: 'audio-speaker-note', text: 'Sound plays on your system\u2019s speaker: this browser lets the system choose it (change it in your system\u2019s sound settings).' });
  const volume = el('input', { type: 'range', id: 'audio-volume', min: '0', max: '100', step: '1', value: String(Math.round(current.outputVolume * 100)), 'aria-describedby': 'audio-volume-value' });
  const volumeValue = el('output', { id: 'audio-volume-value', for: 'audio-volume' });
  const showVolume = () => { volumeValue.textContent = `${volume.value} %`; };
  volume.addEventListener('input', () => { showVolume(); current.outputVolume = Number(volume.value) / 100; onVolume(current.outputVolume); });
  showVolume();
  const testSound = onTestSound ? el('button', { type: 'button', id: 'audio-test-sound', class: 'audio-secondary', text: 'Play a test sound', onclick: () => onTestSound() }) : null;
  const ambienceBox = el('input', { type: 'checkbox', id: 'audio-ambience', onchange: () => { current.ambience = ambienceBox.checked; onAmbience(current.ambience); } });
  ambienceBox.checked = Boolean(ambience);
  const motionBox = el('input', { type: 'checkbox', id: 'audio-voice-motion', 'aria-describedby': 'audio-voice-motion-note', onchange: () => onVoiceMotion(motionBox.checked) });
  motionBox.checked = Boolean(voiceMotion);
  const closeButton = el('button', { type: 'button', class: 'audio-close', id: 'audio-close', text: floating ? 'Close' : 'Done', onclick: () => toggle(false) });

  const panel = el(floating ? 'aside' : 'section', { class: `audio-settings${floating ? ' audio-settings-floating' : ''}`, id: 'audio-settings', role: floating ? 'dialog' : 'region', 'aria-labelledby': 'audio-settings-title', hidden: '' },
    el('h2', { id: 'audio-settings-title', text: 'Audio settings' }),
    el('div', { class: 'audio-row' }, el('label', { for: 'audio-microphone', text: 'Microphone' }), micSelect),
    el('div', { class: 'audio-level' }, meter, micStatus),
    speakerRow,
    el('div', { class: 'audio-row' }, el('label', { for: 'audio-volume', text: 'Output volume' }), el('span', { class: 'audio-volume' }, volume, volumeValue)),
    ...(testSound ? [el('div', { class: 'audio-buttons' }, testSound)] : []),
    ...(ambience === undefined ? [] : [el('label', { class: 'audio-check', for: 'audio-ambience' }, ambienceBox, ' Quiet ambient sound in the room (the fountain, birds far off)')]),
    ...(voiceMotion === undefined ? [] : [
      el('label', { class: 'audio-check', for: 'audio-voice-motion' }, motionBox, ' My voice moves my balloon'),
      el('p', { class: 'audio-note', id: 'audio-voice-motion-note', text: 'Your pitch, loudness and pace make your balloon sway and hop, and stressed syllables raise your brows, for everyone. Only the pitch of each moment is sent; nothing guesses your feelings.' }),
    ]),
    el('div', { class: 'audio-buttons audio-buttons-end' }, closeButton));
  root.append(panel);
  panel.addEventListener('keydown', (ev) => { if (ev.key === 'Escape' && floating) toggle(false); });

  let inputs = [];
  let outputs = [];
  function fill(select, options, chosen, noun) {
    const wanted = chosen ?? '';
    const list = options.slice();
    // A device chosen before but not plugged in now keeps its place, named as such: choosing
    // nothing else brings it back when it returns.
    if (wanted && !list.some((o) => o.id === wanted)) list.push({ id: wanted, label: `${noun} chosen before (not connected now)` });
    select.replaceChildren(...list.map((o) => el('option', { value: o.id, text: o.label })));
    select.value = wanted;
  }
  async function refreshDevices() {
    let devices = [];
    try {
      devices = await mediaDevices.enumerateDevices();
    } catch (err) {
      console.warn(`audio devices cannot be listed: ${err.message}`);
    }
    inputs = deviceOptions(devices, 'audioinput', 'Microphone');
    outputs = deviceOptions(devices, 'audiooutput', 'Speaker');
    fill(micSelect, inputs, current.microphoneId, 'Microphone');
    if (speakerSupported) fill(speakerSelect, outputs, current.speakerId, 'Speaker');
  }
  mediaDevices?.addEventListener?.('devicechange', () => refreshDevices());

  function toggle(show = panel.hidden) {
    panel.hidden = !show;
    if (show) refreshDevices();
    onToggle(show);
    return show;
  }

  return {
    element: panel,
    toggle,
    /** @returns {boolean} */
    isOpen: () => !panel.hidden,
    refreshDevices,
    /**
     * The microphone's level now (dBFS; -Infinity: no sound, the meter empties) and what it is
     * doing, in words (`problem` is shown instead while there is one).
     * @param {number} levelDb
     * @param {{label?: string|null, problem?: string|null, starting?: boolean}} s
     */
    setMicrophone(levelDb, { label = null, problem = null, starting = false } = {}) {
      if (levelDb > LEVEL_METER_DB.min) meter.value = Math.min(LEVEL_METER_DB.max, levelDb);
      else clearLevel(meter);
      const text = problem ?? (starting ? 'Starting the microphone…' : label ? `Working: ${label}` : 'Not in use');
      if (micStatus.textContent !== text) micStatus.textContent = text;
      micStatus.classList.toggle('audio-problem', Boolean(problem));
    },
    /** Plain data of what the panel shows, for the test API. */
    shown: () => ({
      open: !panel.hidden,
      microphones: inputs.map((o) => ({ ...o })),
      speakers: speakerSupported ? outputs.map((o) => ({ ...o })) : null,
      microphone: micSelect.value || null,
      speaker: speakerSupported ? speakerSelect.value || null : null,
      volume: Number(volume.value) / 100,
      ambience: ambience === undefined ? null : ambienceBox.checked,
      voiceMotion: voiceMotion === undefined ? null : motionBox.checked,
      level: meterFraction(meter.value),
      status: micStatus.textContent,
    }),
  };
}
