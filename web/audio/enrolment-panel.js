/**
 * Enrolment screen (plain DOM): prompts for a, i, u, e, o in turn with a level meter and a
 * progress bar, a retry button per vowel, then asks the worklet to pick the best stored voice
 * and shows it. The resulting profile is kept in localStorage (see {@link saveProfile}).
 *
 *   const panel = new EnrolmentPanel(capture);
 *   panel.mount(document.querySelector('#enrol'));
 *   panel.addEventListener('enrolled', (e) => profileStore.put(e.detail.profile));
 *
 * @module web/audio/enrolment-panel
 */
import { ENROL_VOWELS, FINETUNE_STEPS_DEFAULT } from '../../protocol/voice-constants.js';
import { STORAGE_KEYS } from '../../protocol/storage-keys.js';

/** Voiced frames (32 ms each) collected per vowel before moving on: about 1 s. */
export const FRAMES_PER_VOWEL = 30;
const HINTS = { a: '"a" as in "father"', i: '"i" as in "machine"', u: '"u" as in "rule"', e: '"e" as in "met"', o: '"o" as in "more"' };

/**
 * Keeps an enrolled profile in localStorage (STORAGE_KEYS.VOICE_PROFILE, base64).
 * @param {ArrayBuffer} profile
 * @param {{label:string}} result
 * @param {Storage} [storage=localStorage]
 */
export function saveProfile(profile, result, storage = globalThis.localStorage) {
  const bytes = new Uint8Array(profile);
  let s = '';
  for (const b of bytes) s += String.fromCharCode(b);
  storage?.setItem(STORAGE_KEYS.VOICE_PROFILE, JSON.stringify({ label: result.label, savedAt: Date.now(), profile: btoa(s) }));
}

/**
 * Reads the profile saved by {@link saveProfile}.
 * @param {Storage} [storage=localStorage]
 * @returns {{label:string, profile:ArrayBuffer}|null}
 */
export function loadSavedProfile(storage = globalThis.localStorage) {
  const raw = storage?.getItem(STORAGE_KEYS.VOICE_PROFILE);
  if (!raw) return null;
  try {
    const o = JSON.parse(raw);
    const s = atob(o.profile);
    const b = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) b[i] = s.charCodeAt(i);
    return { label: o.label, profile: b.buffer };
  } catch {
    storage.removeItem(STORAGE_KEYS.VOICE_PROFILE);
    return null;
  }
}

/** The enrolment UI. Emits `enrolled` ({result, profile}) and `cancel`. */
export class EnrolmentPanel extends EventTarget {
  /**
   * @param {import('./voice-capture.js').VoiceCapture} capture a started capture
   * @param {object} [options]
   * @param {number} [options.framesPerVowel=30]
   * @param {number} [options.finetuneSteps=FINETUNE_STEPS_DEFAULT]
   */
  constructor(capture, { framesPerVowel = FRAMES_PER_VOWEL, finetuneSteps = FINETUNE_STEPS_DEFAULT } = {}) {
    super();
    this.capture = capture;
    this.framesPerVowel = framesPerVowel;
    this.finetuneSteps = finetuneSteps;
    this.counts = ENROL_VOWELS.map(() => 0);
    this.current = -1;
    this.onFrame = (e) => this.captureOnFrame(e.detail);
    this.onProgress = (e) => this.captureOnProgress(e.detail);
  }

  /**
   * Builds the panel inside `element` and starts with the first vowel.
   * @param {HTMLElement} element
   */
  mount(element) {
    const doc = element.ownerDocument;
    const el = (tag, props = {}, ...kids) => {
      const n = Object.assign(doc.createElement(tag), props);
      n.append(...kids);
      return n;
    };
    this.root = el('section', { className: 'voice-enrol', role: 'dialog', ariaLabel: 'Voice enrolment' });
    this.prompt = el('p', { className: 'voice-enrol-prompt', role: 'status' });
    this.meter = el('meter', { min: -70, max: 0, low: -50, high: -10, value: -70, title: 'input level' });
    this.meter.setAttribute('aria-label', 'input level');
    this.list = el('ol', { className: 'voice-enrol-vowels' });
    this.rows = ENROL_VOWELS.map((v, i) => {
      const bar = el('progress', { max: this.framesPerVowel, value: 0 });
      bar.setAttribute('aria-label', `progress for ${v}`);
      const retry = el('button', { type: 'button', textContent: `Retry ${v}` });
      retry.addEventListener('click', () => this.beginVowel(i));
      const li = el('li', {}, el('span', { textContent: v }), bar, retry);
      this.list.append(li);
      return { bar, retry, li };
    });
    this.finish = el('button', { type: 'button', textContent: 'Finish', disabled: true });
    this.finish.addEventListener('click', () => this.complete());
    this.cancel = el('button', { type: 'button', textContent: 'Cancel' });
    this.cancel.addEventListener('click', () => { this.unmount(); this.dispatchEvent(new CustomEvent('cancel')); });
    this.result = el('p', { className: 'voice-enrol-result', role: 'status' });
    this.root.append(el('h2', { textContent: 'Teach the avatar your voice' }), this.prompt, this.meter, this.list, this.finish, this.cancel, this.result);
    element.append(this.root);
    this.capture.addEventListener('frame', this.onFrame);
    this.capture.addEventListener('enrolprogress', this.onProgress);
    this.beginVowel(0);
  }

  /** Removes the panel and stops capturing enrolment frames. */
  unmount() {
    this.capture.removeEventListener('frame', this.onFrame);
    this.capture.removeEventListener('enrolprogress', this.onProgress);
    if (this.current >= 0) this.capture.enrollBegin(-1);
    this.current = -1;
    this.root?.remove();
  }

  /** Starts (or restarts) the vowel at `index` (0..4). */
  beginVowel(index) {
    this.current = index;
    this.counts[index] = 0;
    this.rows[index].bar.value = 0;
    const v = ENROL_VOWELS[index];
    this.prompt.textContent = `Say ${HINTS[v]} and hold it for about a second.`;
    this.rows.forEach((r, i) => r.li.classList.toggle('current', i === index));
    this.capture.enrollBegin(index);
  }

  captureOnFrame(f) {
    this.meter.value = Math.max(-70, Math.min(0, f.levelDb));
  }

  captureOnProgress({ vowel, frames }) {
    if (vowel !== this.current) return;
    this.counts[vowel] = frames;
    this.rows[vowel].bar.value = Math.min(frames, this.framesPerVowel);
    if (frames >= this.framesPerVowel) {
      const next = this.counts.findIndex((c) => c < this.framesPerVowel);
      if (next >= 0) this.beginVowel(next);
      else {
        this.capture.enrollBegin(-1);
        this.current = -1;
        this.prompt.textContent = 'All five vowels recorded.';
        this.finish.disabled = false;
      }
    }
  }

  /** Asks the worklet for the best voice; shows it; saves and emits the profile. */
  async complete() {
    this.finish.disabled = true;
    this.result.textContent = 'Learning your vowels...';
    try {
      const { result, profile } = await this.capture.enrollFinish(this.finetuneSteps);
      if (result.model === 'speaker') {
        // How far each vowel lies from the nearest other, in pooled standard deviations.
        const sep = result.perVowel.map((p) => `${p.vowel} ${p.separation.toFixed(1)}`).join(', ');
        this.result.textContent = `Your five vowels are learnt. Distinctness per vowel: ${sep}.`;
      } else {
        const fit = result.perVowel.map((p) => `${p.vowel} ${p.rmsMm.toFixed(2)} mm`).join(', ');
        this.result.textContent = `Chosen voice: ${result.label}. Fit per vowel: ${fit}.`;
      }
      saveProfile(profile, result);
      this.dispatchEvent(new CustomEvent('enrolled', { detail: { result, profile } }));
    } catch (e) {
      if (e.errorName === 'ERR_ENROL_CONFUSED' && e.detail) {
        // The core names the vowel to redo (expected) and the one it sounded like (got).
        const redo = e.detail.expected;
        this.result.textContent = `Your "${ENROL_VOWELS[redo]}" sounded like your "${ENROL_VOWELS[e.detail.got]}": say ${HINTS[ENROL_VOWELS[redo]]} again, then Finish.`;
        this.beginVowel(redo);
        return; // Finish comes back once that vowel is recorded again.
      }
      this.result.textContent = `Enrolment failed: ${e.message}. Retry the vowels that were too short.`;
      this.finish.disabled = false;
    }
  }
}
