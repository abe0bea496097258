/**
 * The guided one-take enrolment, without DOM: a 3-2-1 countdown, then a timed prompt for each of
 * a i u e o (protocol/voice-take.js `takeSchedule`), run on the capture's own clock (its
 * AudioContext time, the clock of every frame's `captureTime`). While vowel k's window is open the
 * worklet captures for vowel k (`enrollBegin(k, at)`, planned on the audio clock; the per-vowel
 * capture the vowel-by-vowel panel uses, so one vowel can be recorded again on its own), and the
 * frames of that window are kept here. When the last window closes, `checkTake` looks at them: a take that is not five held
 * vowels is refused, naming the vowels to redo, and nothing is learnt or saved. A take that
 * passes goes to the core (`enrollFinish`), which may still refuse two vowels that sound alike.
 *
 *   const take = new GuidedTake(capture);
 *   take.addEventListener('change', () => render(take.state));
 *   take.addEventListener('done', (e) => saveProfile(e.detail.profile, e.detail.result));
 *   take.start();            // and after a refusal: take.redo(3) or take.start()
 *
 * @module web/audio/guided-take
 */
import { ENROL_VOWELS, FINETUNE_STEPS_DEFAULT } from '../../protocol/voice-constants.js';
import { ENROL_CAPTURE_GATE, TAKE_CHECK, TAKE_TIMING, checkTake, redoSchedule, takeSchedule } from '../../protocol/voice-take.js';

/** How often the timeline is looked at, ms (prompts and windows follow within this). */
export const TICK_MS = 20;
/**
 * How long after the last window the check waits at most for a frame from after it, s (a frame
 * reaches the page about two hops after its centre, the speaker model's look-ahead, plus the
 * message; a capture that stopped sending frames is checked after this).
 */
const SETTLE_S = 1.5;
/** Ticks past SETTLE_S without such a frame before the check runs anyway. */
const LATE_TICKS = 10;

/**
 * @typedef {object} TakeState
 * @property {'idle'|'countdown'|'prompt'|'pause'|'checking'|'learning'|'refused'|'done'|'cancelled'} phase
 * @property {number|null} countdown 3, 2, 1 during the countdown
 * @property {number|null} prompt index of the vowel to say now
 * @property {number|null} next index of the vowel that comes next
 * @property {number} vowelProgress 0..1 through the current prompt
 * @property {number} progress 0..1 through the whole take (or the redo)
 * @property {boolean[]} recorded which vowels have a window recorded
 * @property {ReturnType<typeof checkTake>|null} check the last check
 * @property {{reason:'check'|'confused'|'short'|'error', redo:number[], like?:number, code:string}|null} refusal
 *   why the take was refused: the check (code TAKE_NOT_HELD), two vowels alike or one too short
 *   for the core (its error names), or another error; `redo`: the vowels to record again
 * @property {object|null} result the core's enrolment result once learnt
 */

export class GuidedTake extends EventTarget {
  /**
   * @param {import('./voice-capture.js').VoiceCapture} capture a started capture
   * @param {object} [o]
   * @param {typeof TAKE_TIMING} [o.timing]
   * @param {typeof TAKE_CHECK} [o.check]
   * @param {number} [o.finetuneSteps]
   */
  constructor(capture, { timing = TAKE_TIMING, check = TAKE_CHECK, finetuneSteps = FINETUNE_STEPS_DEFAULT } = {}) {
    super();
    this.capture = capture;
    this.timing = timing;
    this.checkOptions = check;
    this.finetuneSteps = finetuneSteps;
    /** @type {({start:number, end:number, frames:object[]}|null)[]} each vowel's window */
    this.windows = ENROL_VOWELS.map(() => null);
    /** @type {TakeState} */
    this.state = { phase: 'idle', countdown: null, prompt: null, next: null, vowelProgress: 0, progress: 0, recorded: ENROL_VOWELS.map(() => false), check: null, refusal: null, result: null };
    /** The steps shown, in order ('countdown:3', 'prompt:a', 'pause:i', 'checking', ...). */
    this.history = [];
    this.timer = null;
    this.onFrame = (e) => this.captureOnFrame(e.detail);
    capture.addEventListener('frame', this.onFrame);
  }

  /** The capture's clock, s. */
  now() { return this.capture.context.currentTime; }

  /**
   * Starts a whole take: the countdown begins now, or at `at` (capture clock, s) if that is later.
   * @param {number} [at]
   */
  start(at) {
    this.windows = ENROL_VOWELS.map(() => null);
    this.run(takeSchedule(Math.max(this.now(), at ?? -Infinity), this.timing));
  }

  /** Records vowel `index` again (a one-second countdown, then its prompt). */
  redo(index) {
    this.run(redoSchedule(this.now(), index, this.timing));
  }

  /** Stops whatever runs; nothing is learnt. */
  cancel() {
    const running = this.timer !== null || ['countdown', 'prompt', 'pause', 'checking'].includes(this.state.phase);
    this.stopTimer();
    // At once, and the worklet drops the captures still planned.
    if (running) this.capture.enrollBegin(-1);
    this.set({ phase: 'cancelled' });
  }

  /** Cancels and stops listening to the capture. */
  dispose() {
    if (this.timer !== null || ['countdown', 'prompt', 'pause', 'checking'].includes(this.state.phase)) this.cancel();
    this.capture.removeEventListener('frame', this.onFrame);
  }

  run(schedule) {
    this.stopTimer();
    this.schedule = schedule;
    // The worklet opens and closes each vowel's capture at its window's times on the audio clock,
    // and the frames kept here are those whose capture time falls in the same windows: the core
    // and the check see the same frames, however late this thread runs.
    this.capture.enrollBegin(-1);
    for (const p of schedule.prompts) {
      this.windows[p.index] = { start: p.window[0], end: p.window[1], frames: [] };
      this.capture.enrollBegin(p.index, p.window[0]);
      this.capture.enrollBegin(-1, p.window[1]);
    }
    this.latestFrameTime = -Infinity;
    this.lateTicks = 0;
    this.set({ refusal: null, result: null });
    this.timer = setInterval(() => this.tick(), TICK_MS);
    this.tick();
  }

  stopTimer() {
    if (this.timer !== null) clearInterval(this.timer);
    this.timer = null;
  }

  tick() {
    const t = this.now();
    const s = this.schedule;
    const last = s.prompts[s.prompts.length - 1];
    const progress = Math.max(0, Math.min(1, (t - s.start) / (s.end - s.start)));
    const recorded = this.windows.map((w) => Boolean(w) && (t >= w.end || !s.prompts.some((p) => this.windows[p.index] === w)));
    if (t < s.prompts[0].at) {
      const c = [...s.countdown].reverse().find((x) => t >= x.at) ?? s.countdown[0];
      this.set({ phase: 'countdown', countdown: c.n, prompt: null, next: s.prompts[0].index, vowelProgress: 0, progress, recorded });
    } else if (t < last.until) {
      const i = s.prompts.findIndex((p, k) => t >= p.at && t < (s.prompts[k + 1]?.at ?? Infinity));
      const p = s.prompts[i];
      if (t < p.until) this.set({ phase: 'prompt', countdown: null, prompt: p.index, next: s.prompts[i + 1]?.index ?? null, vowelProgress: (t - p.at) / (p.until - p.at), progress, recorded });
      else this.set({ phase: 'pause', countdown: null, prompt: null, next: s.prompts[i + 1]?.index ?? null, vowelProgress: 1, progress, recorded });
    } else if (this.latestFrameTime <= s.end && (t < s.end + SETTLE_S || ++this.lateTicks < LATE_TICKS)) {
      // Until a frame from after the last window has arrived (every frame of the windows is then
      // in; frames come in order), or, if none comes (the capture stopped), a while after the
      // end: several ticks, for a page that stalled has its timer fire before the frames queued.
      this.set({ phase: 'checking', countdown: null, prompt: null, next: null, vowelProgress: 1, progress, recorded });
    } else {
      this.stopTimer();
      this.finish();
    }
  }

  captureOnFrame(f) {
    const t = f.captureTime;
    this.latestFrameTime = t;
    for (const w of this.windows) if (w && t >= w.start && t <= w.end) w.frames.push(f);
  }

  /** Runs the check; learns the take when it passes. */
  async finish() {
    const check = checkTake(this.windows.map((w) => w?.frames ?? []), this.checkOptions);
    if (!check.ok) {
      console.info(`voice setup: take refused (TAKE_NOT_HELD): ${check.vowels.map((v) => `${v.vowel} ${v.problem ?? 'ok'} voiced=${v.voiced} steadiness=${Number.isFinite(v.steadiness) ? v.steadiness.toFixed(2) : '-'}`).join(', ')}`);
      this.set({ phase: 'refused', check, refusal: { reason: 'check', code: 'TAKE_NOT_HELD', redo: check.redo } });
      return;
    }
    this.set({ phase: 'learning', check });
    try {
      const { result, profile } = await this.capture.enrollFinish(this.finetuneSteps);
      this.set({ phase: 'done', result });
      this.dispatchEvent(new CustomEvent('done', { detail: { result, profile } }));
    } catch (err) {
      console.warn(`voice setup: enrolment refused: ${err.errorName ?? ''} ${err.message}`, err.detail ?? '');
      if (err.errorName === 'ERR_ENROL_CONFUSED' && err.detail) {
        this.set({ phase: 'refused', refusal: { reason: 'confused', code: err.errorName, redo: [err.detail.expected], like: err.detail.got } });
      } else if (err.errorName === 'ERR_ENROL_FRAMES' && err.detail && err.detail.got < ENROL_VOWELS.length) {
        // The core's own count of a vowel's voiced frames (detail.got: the vowel) was too small.
        this.set({ phase: 'refused', refusal: { reason: 'short', code: err.errorName, redo: [err.detail.got] } });
      } else {
        this.set({ phase: 'refused', refusal: { reason: 'error', code: err.errorName ?? 'ERR_PAGE', redo: [] } });
      }
    }
  }

  /**
   * What the avatar's mouth did in each vowel's window during the take (the model before this
   * enrolment): the mean mouth of the voiced frames and the vowel read most often.
   * @returns {{mouth:number[]|null, vowel:string|null}[]}
   */
  readings() {
    return this.windows.map((w) => {
      const voiced = (w?.frames ?? []).filter((f) => f.gate >= ENROL_CAPTURE_GATE);
      if (!voiced.length) return { mouth: null, vowel: null };
      const mouth = Array.from(voiced[0].mouth, (_, i) => voiced.reduce((s, f) => s + f.mouth[i], 0) / voiced.length);
      const counts = new Map();
      for (const f of voiced) counts.set(f.vowel, (counts.get(f.vowel) ?? 0) + 1);
      const vowel = [...counts].sort((a, b) => b[1] - a[1])[0][0];
      return { mouth, vowel };
    });
  }

  set(patch) {
    const before = this.stepName();
    Object.assign(this.state, patch);
    const after = this.stepName();
    if (after !== before && after) this.history.push(after);
    this.dispatchEvent(new CustomEvent('change'));
  }

  stepName() {
    const s = this.state;
    if (s.phase === 'idle') return null;
    if (s.phase === 'countdown') return `countdown:${s.countdown}`;
    if (s.phase === 'prompt') return `prompt:${ENROL_VOWELS[s.prompt]}`;
    if (s.phase === 'pause') return `pause:${s.next === null ? '' : ENROL_VOWELS[s.next]}`;
    return s.phase;
  }
}
