/**
 * The voice menu of the room page: Voice setup (teach the avatar your five vowels) and the live
 * scope. Voice setup guides one take (web/audio/guided-take.js): a 3-2-1 countdown, then "Now say
 * a (as in father)" ... for each vowel with a progress bar and a live level meter; it finishes by
 * itself, refuses a take that is not five held vowels naming the vowel to redo (Redo e, or the
 * whole take again), and after a good take shows "Hear and see it": the five mouths the take
 * gave, lighting up as the avatar makes them live, and Finish. The vowel-by-vowel panel
 * (web/audio/enrolment-panel.js) stays one click away. Every message is in plain words; codes
 * go to the console and to the test API `window.cyberspace.voiceSetup.state()` (docs/testing.md).
 * @module web/ui/voice-setup
 */
import { ENROL_VOWELS } from '../../protocol/voice-constants.js';
import { el } from './dom.js';
import { createMouthSketch } from './mouth-sketch.js';
import { EnrolmentPanel, VOWEL_EXAMPLES, saveProfile } from '../audio/enrolment-panel.js';
import { GuidedTake } from '../audio/guided-take.js';
import { createLevelMeter, showLevel } from '../audio/level-meter.js';
import { ScopePanel } from '../audio/scope-panel.js';

/** How long the "Voice set up" notice stays, ms. */
const NOTICE_MS = 4000;
/** Frames in a row of one vowel before the preview counts it as made (about 0.1 s). */
const PREVIEW_RUN_FRAMES = 6;
/** Frames the test API keeps (about 8 s at the speaker model's hop). */
const RECENT_FRAMES = 500;

const q = (v) => `\u201c${v}\u201d`;
/** "a", "a and i", "a, i and o" */
function listVowels(indices) {
  const names = indices.map((k) => q(ENROL_VOWELS[k]));
  return names.length <= 1 ? names.join('') : `${names.slice(0, -1).join(', ')} and ${names[names.length - 1]}`;
}

/**
 * What to tell the user about a refused take, in plain words.
 * @param {import('../audio/guided-take.js').TakeState} s
 * @returns {string}
 */
export function refusalMessage(s) {
  const r = s.refusal;
  if (!r) return '';
  if (r.reason === 'confused') {
    const v = ENROL_VOWELS[r.redo[0]];
    return `Your ${q(v)} sounded too much like your ${q(ENROL_VOWELS[r.like])}. Press Redo ${v} and say ${q(v)} as in ${q(VOWEL_EXAMPLES[v])}.`;
  }
  if (r.reason === 'short') {
    const v = ENROL_VOWELS[r.redo[0]];
    return `We did not hear your ${q(v)} long enough \u2014 press Redo ${v} and hold it until the bar is full.`;
  }
  if (r.reason === 'error') return 'Something went wrong while learning your vowels. Please record the take again.';
  const vowels = s.check?.vowels ?? [];
  const quiet = r.redo.filter((k) => vowels[k]?.problem === 'quiet');
  const unsteady = r.redo.filter((k) => vowels[k]?.problem === 'unsteady');
  if (quiet.length === ENROL_VOWELS.length) return 'We did not hear you. Check that the microphone bar below moves when you speak, then press Record all five again.';
  const parts = [];
  if (unsteady.length) parts.push(`your ${listVowels(unsteady)} ${unsteady.length === 1 ? 'was' : 'were'} not held steady`);
  if (quiet.length) parts.push(`we did not hear your ${listVowels(quiet)} long enough`);
  const what = parts.join(', and ');
  if (r.redo.length >= 3) {
    // Not a few vowels gone wrong but not vowels at all (ordinary speech, music, noise).
    return `That did not sound like five held vowels: ${what}. Say each vowel on its own and hold it, like a long \u201caaaa\u201d, until its bar is full \u2014 press Record all five again.`;
  }
  const redo = r.redo.map((k) => `Redo ${ENROL_VOWELS[k]}`).join(' and ');
  const how = quiet.length ? ', and say it a little louder and hold it until the bar is full' : '';
  return `${what[0].toUpperCase()}${what.slice(1)} \u2014 press ${redo}${how}.`;
}

/**
 * The "before" of the preview: what the avatar's mouth showed for each vowel during the take,
 * before it had learnt them.
 * @param {{vowel:string|null}[]} readings a i u e o
 */
export function beforeText(readings) {
  const mixed = readings.flatMap((r, k) => (r.vowel && r.vowel !== ENROL_VOWELS[k] ? [`${q(r.vowel === 'closed' ? 'closed lips' : r.vowel)} for your ${q(ENROL_VOWELS[k])}`] : []));
  if (!mixed.length) return 'Before this setup your avatar\u2019s mouth already read all five well; now it knows your voice.';
  const list = mixed.length === 1 ? mixed[0] : `${mixed.slice(0, -1).join(', ')} and ${mixed[mixed.length - 1]}`;
  return `Before this setup your avatar\u2019s mouth showed ${list}; now it has learnt your five vowels.`;
}

/**
 * @param {object} opts
 * @param {HTMLElement} opts.root where dialogs and panels go
 * @param {() => import('../audio/voice-capture.js').VoiceCapture|null} opts.capture the running capture
 * @param {{names:string[], rest:number[], keyShapes?:Record<string, number[]>}} opts.mouthModel
 * @param {(result:object) => void} [opts.onEnrolled]
 */
export function createVoiceSetup({ root, capture, mouthModel, onEnrolled = () => {} }) {
  let dialog = null;
  let scope = null;
  let scopeHost = null;
  /** @type {GuidedTake|null} */
  let take = null;
  let capt = null;
  let onFrame = null;
  let step = 'closed';
  let mode = null;
  let lastFrame = null;
  let finished = false;
  let savedResult = null;
  let preview = null;
  /** @type {EnrolmentPanel|null} the vowel-by-vowel panel, when open */
  let panel = null;
  /** Test hook: the capture-clock time the next Start anchors its countdown at (see cue()). */
  let cueAt = null;
  /** The frames of the last few seconds while the dialog is open ({captureTime, levelDb, gate}), for tests. */
  const recent = [];
  const startTake = () => { const at = cueAt ?? undefined; cueAt = null; take.start(at); };

  function close() {
    take?.dispose();
    take = null;
    panel?.unmount();
    panel = null;
    if (capt && onFrame) capt.removeEventListener('frame', onFrame);
    onFrame = null;
    dialog?.remove();
    dialog = null;
    preview = null;
    mode = null;
    step = 'closed';
  }

  /** A notice in the room's notices (join/leave) box, or a box of its own. */
  function notice(text) {
    let box = document.getElementById('toasts');
    if (!box) {
      box = root.querySelector('.voice-notices') ?? el('div', { class: 'voice-notices', role: 'status', 'aria-live': 'polite' });
      root.append(box);
    }
    const t = el('p', { class: 'toast toast-voice', 'data-kind': 'voice', text });
    box.append(t);
    setTimeout(() => t.remove(), NOTICE_MS);
  }

  /** Opens the voice setup dialog. */
  function openEnrolment() {
    const c = capture();
    close();
    finished = false;
    installTestApi();
    dialog = el('div', { class: 'voice-dialog voice-setup', role: 'dialog', 'aria-label': 'Voice setup' });
    root.append(dialog);
    if (!c) {
      step = 'no-microphone';
      dialog.append(
        el('h2', { text: 'Teach your avatar your voice' }),
        el('p', { role: 'alert', text: 'Voice setup needs your microphone, and it is not available. Allow the microphone for this site (the icon at the left of the address bar), reload the page, then open Voice setup again.' }),
        el('button', { type: 'button', text: 'Close', onclick: close }),
      );
      return;
    }
    capt = c;
    mode = 'take';
    take = new GuidedTake(c);
    take.addEventListener('change', render);
    take.addEventListener('done', (e) => {
      const { result, profile } = e.detail;
      saveProfile(profile, result);
      savedResult = result;
      console.info(`voice setup: enrolled (${result.model}, ${result.label})`);
      onEnrolled(result);
    });
    const meter = createLevelMeter(document);
    onFrame = (e) => {
      lastFrame = e.detail;
      recent.push({ captureTime: e.detail.captureTime, levelDb: e.detail.levelDb, gate: e.detail.gate });
      if (recent.length > RECENT_FRAMES) recent.splice(0, recent.length - RECENT_FRAMES);
      showLevel(meter, e.detail);
      preview?.frame(e.detail);
    };
    c.addEventListener('frame', onFrame);

    const title = el('h2', { text: 'Teach your avatar your voice' });
    const body = el('div', { class: 'voice-setup-body' });
    const levelRow = el('div', { class: 'voice-level-row' }, el('span', { text: 'Microphone' }), meter);
    const buttons = el('div', { class: 'voice-setup-buttons' });
    dialog.append(title, body, levelRow, buttons);

    const chips = ENROL_VOWELS.map((v) => el('li', { class: 'voice-chip', 'data-vowel': v, text: v }));
    const chipList = el('ol', { class: 'voice-chips', 'aria-label': 'The five vowels' }, ...chips);
    const big = el('p', { class: 'voice-big', 'aria-live': 'assertive' });
    const small = el('p', { class: 'voice-small' });
    const vowelBar = el('progress', { class: 'voice-vowel-progress', max: '1', value: '0', 'aria-label': 'Hold the vowel until this bar is full' });
    const takeBar = el('progress', { id: 'voice-take-progress', class: 'voice-take-progress', max: '1', value: '0', 'aria-label': 'Progress through the take' });
    const message = el('p', { class: 'voice-take-status', role: 'status' });

    const button = (text, attrs, onclick) => el('button', { type: 'button', text, ...attrs, onclick });
    const startButton = () => button('Start', { id: 'voice-take-start', class: 'primary' }, startTake);
    const cancelButton = () => button('Cancel', { class: 'voice-cancel' }, () => { take?.cancel(); close(); });
    const perVowelButton = () => button('One vowel at a time instead', { class: 'voice-per-vowel' }, openPerVowel);

    function showIntro() {
      step = 'intro';
      body.replaceChildren(
        el('p', { text: 'Your avatar\u2019s mouth follows your voice better once it has heard you say five vowels. After a 3-2-1 countdown each vowel is shown in turn: say it and hold it until its bar is full, about a second each. It takes about 12 seconds.' }),
        el('p', { class: 'voice-small', text: 'Speak now to check your microphone: the level bar below should move.' }),
      );
      buttons.replaceChildren(startButton(), perVowelButton(), cancelButton());
    }

    let shownPhase = null;
    function render() {
      const s = take.state;
      if (['countdown', 'prompt', 'pause', 'checking', 'learning'].includes(s.phase)) {
        step = s.phase;
        if (!['countdown', 'prompt', 'pause', 'checking', 'learning'].includes(shownPhase)) {
          body.replaceChildren(chipList, big, small, vowelBar, takeBar, message);
          buttons.replaceChildren(cancelButton());
          message.textContent = '';
          message.setAttribute('role', 'status');
          chips.forEach((chip) => chip.classList.remove('failed', 'passed'));
        }
        chips.forEach((chip, k) => {
          chip.classList.toggle('current', s.prompt === k);
          chip.classList.toggle('next', s.phase !== 'prompt' && s.next === k);
          chip.classList.toggle('done', s.recorded[k] && s.prompt !== k);
        });
        takeBar.value = s.progress;
        vowelBar.value = s.phase === 'prompt' ? s.vowelProgress : s.phase === 'countdown' ? 0 : 1;
        if (s.phase === 'countdown') {
          big.textContent = String(s.countdown);
          small.textContent = `Get ready to say ${q(ENROL_VOWELS[s.next])} as in ${q(VOWEL_EXAMPLES[ENROL_VOWELS[s.next]])}.`;
        } else if (s.phase === 'prompt') {
          const v = ENROL_VOWELS[s.prompt];
          big.textContent = `Now say ${v}`;
          small.textContent = `(as in ${VOWEL_EXAMPLES[v]}) \u2014 hold it until the bar is full`;
        } else if (s.phase === 'pause') {
          const v = ENROL_VOWELS[s.next];
          big.textContent = 'Pause';
          small.textContent = `Next: ${v} (as in ${VOWEL_EXAMPLES[v]})`;
        } else if (s.phase === 'checking') {
          big.textContent = 'Listening back\u2026';
          small.textContent = 'Checking that each vowel was held.';
        } else {
          big.textContent = 'Learning your vowels\u2026';
          small.textContent = '';
        }
      } else if (s.phase === 'refused' && shownPhase !== 'refused') {
        showRefused(s);
      } else if (s.phase === 'done' && shownPhase !== 'done') {
        showPreview();
      }
      shownPhase = s.phase;
    }

    function showRefused(s) {
      step = 'refused';
      const text = refusalMessage(s);
      const failed = new Set(s.refusal.redo);
      chips.forEach((chip, k) => {
        chip.classList.remove('current', 'next');
        chip.classList.toggle('failed', failed.has(k));
        chip.classList.toggle('passed', !failed.has(k) && s.refusal.reason === 'check');
      });
      message.textContent = text;
      message.setAttribute('role', 'alert');
      body.replaceChildren(el('p', { class: 'voice-big', text: 'Let\u2019s try that again' }), chipList, message);
      // A few vowels to redo: their Redo buttons lead; most or all of them: the whole take again.
      const whole = failed.size >= 3 || failed.size === 0;
      const redo = [...failed].sort().map((k) => button(`Redo ${ENROL_VOWELS[k]}`, { class: whole ? 'voice-redo' : 'primary voice-redo', 'data-vowel': ENROL_VOWELS[k] }, () => take.redo(k)));
      const again = button('Record all five again', { id: 'voice-take-again', ...(whole && { class: 'primary' }) }, startTake);
      buttons.replaceChildren(...(whole ? [again, ...redo] : [...redo, again]), perVowelButton(), cancelButton());
    }

    function showPreview() {
      step = 'preview';
      const readings = take.readings();
      const cards = ENROL_VOWELS.map((v, k) => {
        const sketch = createMouthSketch(document, { size: 50, label: `mouth for ${v}` });
        sketch.set(readings[k].mouth ?? mouthModel.keyShapes?.[v] ?? mouthModel.rest);
        const card = el('li', { class: 'voice-card', 'data-vowel': v }, sketch.svg, el('span', { class: 'voice-card-vowel', text: v }));
        return card;
      });
      const live = createMouthSketch(document, { size: 72, label: 'your avatar\u2019s mouth now' });
      live.set(lastFrame?.mouth ?? mouthModel.rest);
      const seen = ENROL_VOWELS.map(() => false);
      let run = { vowel: null, n: 0 };
      let now = null;
      preview = {
        before: readings.map((r) => r.vowel),
        seen,
        now: () => now,
        frame(f) {
          live.set(f.mouth);
          run = f.vowel === run.vowel ? { vowel: f.vowel, n: run.n + 1 } : { vowel: f.vowel, n: 1 };
          const k = ENROL_VOWELS.indexOf(f.vowel);
          now = k >= 0 && run.n >= PREVIEW_RUN_FRAMES ? f.vowel : (f.vowel === 'closed' ? null : now);
          cards.forEach((c, j) => c.classList.toggle('now', now === ENROL_VOWELS[j]));
          if (k >= 0 && run.n >= PREVIEW_RUN_FRAMES && !seen[k]) {
            seen[k] = true;
            cards[k].classList.add('seen');
          }
        },
      };
      body.replaceChildren(
        el('p', { class: 'voice-big', text: 'Hear and see it' }),
        el('p', { text: 'These are the mouths your take gave each vowel. Say them again, or a few words: each one lights up when your avatar makes it, and the mirror at the top right shows your avatar\u2019s face.' }),
        el('div', { class: 'voice-preview' }, el('ol', { class: 'voice-cards', 'aria-label': 'The five vowels\u2019 mouths' }, ...cards), el('div', { class: 'voice-live' }, live.svg, el('span', { text: 'now' }))),
        el('p', { class: 'voice-before', text: beforeText(readings) }),
      );
      buttons.replaceChildren(
        button('Finish', { id: 'voice-setup-finish', class: 'primary' }, () => { finished = true; close(); notice('Voice set up'); }),
        button('Record again', { id: 'voice-take-again' }, () => { preview = null; startTake(); }),
      );
    }

    function openPerVowel() {
      take?.cancel();
      take?.dispose();
      take = null;
      mode = 'vowels';
      step = 'vowels';
      dialog.replaceChildren();
      panel = new EnrolmentPanel(c);
      panel.addEventListener('enrolled', (e) => { savedResult = e.detail.result; onEnrolled(e.detail.result); });
      panel.addEventListener('finish', () => { finished = true; close(); notice('Voice set up'); });
      panel.addEventListener('cancel', close);
      panel.mount(dialog);
    }

    showIntro();
  }

  /** Plain data for tests (docs/testing.md). */
  function state() {
    const s = take?.state;
    const check = s?.check ? { ok: s.check.ok, vowels: s.check.vowels.map((v) => ({ vowel: v.vowel, voiced: v.voiced, steadiness: v.steadiness, problem: v.problem })) } : null;
    return {
      open: Boolean(dialog),
      mode,
      step,
      countdown: s?.phase === 'countdown' ? s.countdown : null,
      prompt: s?.phase === 'prompt' ? ENROL_VOWELS[s.prompt] : null,
      next: s && s.next !== null && ['countdown', 'pause'].includes(s.phase) ? ENROL_VOWELS[s.next] : null,
      progress: s?.progress ?? 0,
      history: take ? [...take.history] : [],
      check,
      refusal: s?.refusal ? { code: s.refusal.code, reason: s.refusal.reason, redo: s.refusal.redo.map((k) => ENROL_VOWELS[k]), message: dialog?.querySelector('.voice-take-status')?.textContent ?? '' } : null,
      result: savedResult ? { model: savedResult.model, label: savedResult.label } : null,
      preview: preview ? { before: [...preview.before], seen: ENROL_VOWELS.filter((_, k) => preview.seen[k]), now: preview.now() } : null,
      finished,
      level: lastFrame ? { db: lastFrame.levelDb, gate: lastFrame.gate, captureTime: lastFrame.captureTime } : null,
      audioTime: capt?.context?.currentTime ?? null,
    };
  }

  function installTestApi() {
    if (typeof window === 'undefined') return;
    window.cyberspace ??= {};
    window.cyberspace.voiceSetup = {
      state,
      /**
       * Test hook: the next press of Start (or Record all five again) begins its countdown at
       * capture-clock time `t` (s, `state().audioTime`'s clock) instead of at the press, if that
       * is later; what a test with a looping fake microphone needs to put a recorded "a" on the
       * "a" prompt. Returns whether a take can be started.
       */
      cue(t) { cueAt = t; return Boolean(take); },
      /** The microphone's frames of the last few seconds while the dialog is open: {captureTime, levelDb, gate}. */
      frames() { return recent.slice(); },
    };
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

  installTestApi();
  return { openEnrolment, toggleScope, close, state };
}
