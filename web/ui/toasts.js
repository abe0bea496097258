/**
 * Short notices (who joined, who left): a few seconds each, at most a few at once, in a live
 * region (role=status) so that screen readers announce them without taking the focus. Plain DOM;
 * text goes through textContent.
 * @module web/ui/toasts
 */
import { el } from './dom.js';

/** A notice stays this long, ms. */
export const TOAST_MS = 4000;
/** At most this many show at once; the oldest goes first. */
const MAX_SHOWN = 4;

/**
 * @param {{root: HTMLElement}} o
 * @returns {{show: (text: string, kind?: string) => HTMLElement}}
 */
export function createToasts({ root }) {
  const box = el('div', { class: 'toasts', id: 'toasts', role: 'status', 'aria-live': 'polite' });
  root.append(box);
  return {
    /**
     * Shows `text` for TOAST_MS.
     * @param {string} text
     * @param {string} [kind] e.g. 'join', 'leave' (data-kind, for styling and tests)
     */
    show(text, kind = 'info') {
      const t = el('p', { class: `toast toast-${kind}`, 'data-kind': kind, text });
      box.append(t);
      while (box.children.length > MAX_SHOWN) box.firstElementChild.remove();
      setTimeout(() => t.remove(), TOAST_MS);
      return t;
    },
  };
}
