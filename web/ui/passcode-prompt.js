/**
 * The passcode prompt of a private room: a shared link to a private room asks for the passcode
 * (and again, saying so, after a wrong one) instead of ending on an error. Plain DOM.
 * @module web/ui/passcode-prompt
 */
import { el } from './dom.js';

/**
 * Shows the prompt (replacing one already shown).
 * @param {object} o
 * @param {HTMLElement} o.root
 * @param {string} o.room
 * @param {boolean} o.wrong whether a passcode was given and refused
 * @param {(passcode: string) => void} o.onPasscode called with what was typed, once
 */
export function askPasscode({ root, room, wrong, onPasscode }) {
  document.getElementById('passcode-prompt')?.remove();
  const input = el('input', { id: 'passcode-input', type: 'password', autocomplete: 'off', 'aria-label': 'Passcode' });
  const form = el('form', { class: 'passcode-prompt', id: 'passcode-prompt', role: 'dialog', 'aria-label': 'Passcode' },
    el('h2', { text: `"${room}" is a private room` }),
    el('p', { text: wrong ? 'That passcode does not open it. Check it with whoever shared the link and try again.' : 'Type the passcode you were given to join.' }),
    input,
    el('div', { class: 'passcode-actions' },
      el('button', { type: 'submit', id: 'passcode-join', text: 'Join' }),
      el('a', { href: `/?room=${encodeURIComponent(room)}`, text: 'Back to the lobby' })));
  form.addEventListener('submit', (ev) => {
    ev.preventDefault();
    if (!input.value) return;
    form.remove();
    onPasscode(input.value);
  });
  root.append(form);
  input.focus();
}
