/**
 * Live scope panel (plain DOM, no three.js): what the voice analysis hears, in plain words —
 * the vowel it reads and how sure it is that you are speaking, your level, the shape of your
 * voice's spectrum (the 20 cepstrum coefficients as bars; their technical names in the bars'
 * tooltips) and the 13 mouth measures as bars around their rest values. Toggle it from the menu with {@link ScopePanel#toggle}.
 *
 *   const scope = new ScopePanel(capture, { parameterNames, rest });
 *   scope.mount(document.querySelector('#scope'));
 *
 * @module web/audio/scope-panel
 */
import { CEPSTRUM_LEN, MOUTH_LEN } from '../../protocol/voice-constants.js';

/** Scope panel bound to a VoiceCapture's `frame` events. */
export class ScopePanel {
  /**
   * @param {import('./voice-capture.js').VoiceCapture} capture
   * @param {object} [options]
   * @param {string[]} [options.parameterNames] the 13 names from static/models/mouth.json
   * @param {number[]} [options.rest] their rest values (mm); bars show the offset from rest
   * @param {number} [options.mouthRangeMm=12] offset shown as a full bar
   * @param {number} [options.cepstrumRange=2] |c| shown as a full bar
   */
  constructor(capture, { parameterNames = Array.from({ length: MOUTH_LEN }, (_, i) => `p${i}`), rest = new Array(MOUTH_LEN).fill(0), mouthRangeMm = 12, cepstrumRange = 2 } = {}) {
    this.capture = capture;
    this.names = parameterNames;
    this.rest = rest;
    this.mouthRange = mouthRangeMm;
    this.cepRange = cepstrumRange;
    this.onFrame = (e) => this.update(e.detail);
    this.visible = true;
  }

  /**
   * Builds the panel inside `element`.
   * @param {HTMLElement} element
   */
  mount(element) {
    const doc = element.ownerDocument;
    const el = (tag, props = {}, style = {}) => {
      const n = Object.assign(doc.createElement(tag), props);
      Object.assign(n.style, style);
      return n;
    };
    this.root = el('section', { className: 'voice-scope', ariaLabel: 'What the voice analysis hears' }, { font: '12px system-ui, sans-serif', display: 'grid', gap: '6px' });
    this.vowel = el('div', { className: 'voice-scope-vowel', role: 'status' }, { fontSize: '28px' });
    this.level = el('meter', { min: -80, max: 0, value: -80 }, { width: '100%' });
    this.level.setAttribute('aria-label', 'input level');
    this.levelText = el('div');
    const bars = (n, labels, title, className) => {
      const box = el('div', { title, className }, { display: 'flex', alignItems: 'center', height: '80px', gap: '2px', borderBottom: '1px solid #888' });
      const list = [];
      for (let i = 0; i < n; i++) {
        const col = el('div', { title: labels[i] }, { flex: '1', height: '100%', position: 'relative' });
        const bar = el('div', {}, { position: 'absolute', left: '0', right: '0', top: '50%', height: '0', background: '#4a8' });
        col.append(bar);
        box.append(col);
        list.push(bar);
      }
      return { box, list };
    };
    this.cep = bars(CEPSTRUM_LEN, Array.from({ length: CEPSTRUM_LEN }, (_, i) => `c${i + 1} (LPC cepstrum coefficient)`), 'The shape of your voice\'s spectrum: it changes with each vowel', 'voice-scope-spectrum');
    this.mouth = bars(MOUTH_LEN, this.names, 'How far each point of the lips and jaw is from rest', 'voice-scope-mouth');
    this.root.append(this.vowel, this.level, this.levelText,
      el('div', { textContent: 'Your voice\'s sound (changes with each vowel)' }), this.cep.box,
      el('div', { textContent: 'Your mouth: lips and jaw, against rest' }), this.mouth.box);
    element.append(this.root);
    this.capture.addEventListener('frame', this.onFrame);
  }

  /** Removes the panel. */
  unmount() {
    this.capture.removeEventListener('frame', this.onFrame);
    this.root?.remove();
  }

  /** Shows or hides the panel (analysis continues). @param {boolean} [show] */
  toggle(show = !this.visible) {
    this.visible = show;
    if (this.root) this.root.hidden = !show;
  }

  static setBar(bar, v) {
    const h = Math.min(1, Math.abs(v)) * 50;
    bar.style.height = `${h}%`;
    bar.style.top = v >= 0 ? `${50 - h}%` : '50%';
  }

  /** Draws one frame (called for every `frame` event). @param {import('./voice-capture.js').VoiceFrameEvent} f */
  update(f) {
    if (!this.visible || !this.root) return;
    this.vowel.textContent = f.vowel === 'closed' ? 'Mouth closed' : `Vowel ${f.vowel}`;
    this.vowel.title = `speaking: ${Math.round(f.gate * 100)} % sure (voice gate ${f.gate.toFixed(2)})`;
    this.level.value = Math.max(-80, f.levelDb);
    this.levelText.textContent = `Level ${Math.round(f.levelDb)} dB`;
    this.levelText.title = `${f.levelDb.toFixed(1)} dBFS, rms ${f.rms.toFixed(4)}`;
    for (let i = 0; i < CEPSTRUM_LEN; i++) ScopePanel.setBar(this.cep.list[i], f.cepstrum[i] / this.cepRange);
    for (let i = 0; i < MOUTH_LEN; i++) ScopePanel.setBar(this.mouth.list[i], (f.mouth[i] - this.rest[i]) / this.mouthRange);
  }
}
