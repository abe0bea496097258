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
import { createLevelMeter, showLevel } from './level-meter.js';

/** Voiced frames (32 ms each) collected per vowel before moving on: about 1 s. */
export const FRAMES_PER_VOWEL = 30;
/** A word with each vowel as it is meant (the prompts say "a" as in "father"). */
export const VOWEL_EXAMPLES = Object.freeze({ a: 'father', i: 'machine', u: 'rule', e: 'met', o: 'more' });
const HINTS = Object.fromEntries(Object.entries(VOWEL_EXAMPLES).map(([v, w]) => [v, `"${v}" as in "${w}"`]));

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

/** The enrolment UI. Emits `enrolled` ({result, profile}), `finish` (Done after that) and `cancel`. */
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
    this.meter = createLevelMeter(doc);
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
    this.finish.addEventListener('click', () => {
      if (this.learnt) { this.unmount(); this.dispatchEvent(new CustomEvent('finish')); } else this.complete();
    });
    this.cancel = el('button', { type: 'button', textContent: 'Cancel' });
    this.cancel.addEventListener('click', () => { this.unmount(); this.dispatchEvent(new CustomEvent('cancel')); });
    this.result = el('p', { className: 'voice-enrol-result', role: 'status' });
    this.root.append(el('h2', { textContent: 'Teach your avatar your voice' }), this.prompt, this.meter, this.list, this.finish, this.cancel, this.result);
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
    this.learnt = false;
    this.finish.textContent = 'Finish';
    this.counts[index] = 0;
    this.rows[index].bar.value = 0;
    const v = ENROL_VOWELS[index];
    this.prompt.textContent = `Say ${HINTS[v]} and hold it for about a second.`;
    this.rows.forEach((r, i) => r.li.classList.toggle('current', i === index));
    this.capture.enrollBegin(index);
  }

  captureOnFrame(f) {
    showLevel(this.meter, f);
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
        this.prompt.textContent = 'All five vowels recorded. Press Finish to teach them to your avatar.';
        this.finish.disabled = false;
      }
    }
  }

  /** Asks the worklet to learn the vowels; says so in plain words; saves and emits the profile. */
  async complete() {
    this.finish.disabled = true;
    this.result.textContent = 'Learning your vowels...';
    try {
      const { result, profile } = await this.capture.enrollFinish(this.finetuneSteps);
      // The figures (each vowel's separation, or the chosen set and its fit in mm) go to the
      // console, not to the user.
      console.info(`voice setup: enrolled (${result.model}, ${result.label})`, result.perVowel);
      this.result.textContent = 'Your five vowels are learnt: your avatar\u2019s mouth now follows your voice. Press Done.';
      saveProfile(profile, result);
      this.learnt = true;
      this.finish.textContent = 'Done';
      this.finish.disabled = false;
      this.dispatchEvent(new CustomEvent('enrolled', { detail: { result, profile } }));
    } catch (e) {
      console.warn(`voice setup: enrolment refused: ${e.errorName ?? ''} ${e.message}`, e.detail ?? '');
      if (e.errorName === 'ERR_ENROL_CONFUSED' && e.detail) {
        // The core names the vowel to redo (expected) and the one it sounded like (got).
        const redo = e.detail.expected;
        this.result.textContent = `Your "${ENROL_VOWELS[redo]}" sounded too much like your "${ENROL_VOWELS[e.detail.got]}": say ${HINTS[ENROL_VOWELS[redo]]} again, then press Finish.`;
        this.beginVowel(redo);
        return; // Finish comes back once that vowel is recorded again.
      }
      if (e.errorName === 'ERR_ENROL_FRAMES' && e.detail && e.detail.got < ENROL_VOWELS.length) {
        const redo = e.detail.got;
        this.result.textContent = `Your "${ENROL_VOWELS[redo]}" was too short: say ${HINTS[ENROL_VOWELS[redo]]} again and hold it, then press Finish.`;
        this.beginVowel(redo);
        return;
      }
      this.result.textContent = 'Something went wrong while learning your vowels. Press Retry next to each vowel and say it again, then Finish.';
      this.finish.disabled = false;
    }
  }
}
