/**
 * The voice menu of the room page: voice enrolment (the paper's five vowels, vowel by vowel or in
 * one take) and the live scope. Plain DOM around the panels of web/audio/.
 */
import { ENROL_VOWELS } from '../../protocol/voice-constants.js';
import { el } from './dom.js';
import { EnrolmentPanel, saveProfile } from '../audio/enrolment-panel.js';
import { ScopePanel } from '../audio/scope-panel.js';


/**
 * @param {object} opts
 * @param {HTMLElement} opts.root where dialogs and panels go
 * @param {() => import('../audio/voice-capture.js').VoiceCapture|null} opts.capture the running capture
 * @param {{names:string[], rest:number[]}} opts.mouthModel
 * @param {(result:object) => void} [opts.onEnrolled]
 */
export function createVoiceSetup({ root, capture, mouthModel, onEnrolled = () => {} }) {
  let dialog = null;
  let scope = null;
  let scopeHost = null;

  function close() {
    dialog?.remove();
    dialog = null;
  }

  function enrolled(result, profile) {
    saveProfile(profile, result);
    onEnrolled(result);
  }

  /** Opens the enrolment dialog. */
  function openEnrolment() {
    const c = capture();
    close();
    dialog = el('div', { class: 'voice-dialog', role: 'dialog', 'aria-label': 'Voice setup' });
    root.append(dialog);
    if (!c) {
      dialog.append(el('p', { text: 'The microphone is not available, so there is no voice to enrol.' }), el('button', { type: 'button', text: 'Close', onclick: close }));
      return;
    }
    const status = el('p', { class: 'voice-take-status', role: 'status', text: 'Say a — i — u — e — o, each held for a second, with a short pause between them.' });
    let frames = 0;
    const onProgress = (e) => { frames = e.detail.frames; status.textContent = `Recording… ${frames} voiced frames so far. Press Done after "o".`; };
    const done = el('button', { type: 'button', id: 'voice-take-done', text: 'Done', disabled: '' });
    const start = el('button', { type: 'button', id: 'voice-take-start', text: 'Record all five in one take' });
    start.addEventListener('click', () => {
      c.addEventListener('enrolprogress', onProgress);
      c.enrollBegin(-2);
      start.disabled = true;
      done.disabled = false;
      status.textContent = 'Recording… say a — i — u — e — o.';
    });
    done.addEventListener('click', async () => {
      done.disabled = true;
      c.removeEventListener('enrolprogress', onProgress);
      status.textContent = 'Learning your vowels…';
      try {
        const { result, profile } = await c.enrollFinish();
        status.textContent = result.model === 'speaker' ? 'Your five vowels are learnt.' : `Chosen voice: ${result.label}.`;
        enrolled(result, profile);
      } catch (err) {
        // The speaker model names the vowel that sounded like another (ERR_ENROL_CONFUSED).
        const which = err.errorName === 'ERR_ENROL_CONFUSED' && err.detail ? ` Your "${ENROL_VOWELS[err.detail.expected]}" sounded like your "${ENROL_VOWELS[err.detail.got]}".` : '';
        status.textContent = `Enrolment failed: ${err.message}.${which} Record again, a little louder and longer.`;
        start.disabled = false;
      }
    });
    const perVowel = el('button', { type: 'button', text: 'Vowel by vowel instead' });
    perVowel.addEventListener('click', () => {
      dialog.replaceChildren();
      const panel = new EnrolmentPanel(c);
      panel.addEventListener('enrolled', (e) => onEnrolled(e.detail.result));
      panel.addEventListener('cancel', close);
      panel.mount(dialog);
    });
    dialog.append(
      el('h2', { text: 'Teach the avatar your voice' }),
      status, start, done, perVowel,
      el('button', { type: 'button', text: 'Close', onclick: () => { c.removeEventListener('enrolprogress', onProgress); close(); } }),
    );
  }

  /** Shows or hides the scope panel. */
  function toggleScope() {
    const c = capture();
    if (!c) return false;
    if (!scope) {
      scopeHost = el('div', { class: 'voice-scope-host', id: 'voice-scope' });
      root.append(scopeHost);
      scope = new ScopePanel(c, { parameterNames: mouthModel.names, rest: mouthModel.rest });
      scope.mount(scopeHost);
      return true;
    }
    scopeHost.hidden = !scopeHost.hidden;
    return !scopeHost.hidden;
  }

  return { openEnrolment, toggleScope, close };
}
