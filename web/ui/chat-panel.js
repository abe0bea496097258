/**
 * The room's text chat and quick reactions: a panel with the messages seen (sender's name and
 * text), a line to type in, the reaction buttons, and a plain-words error line for a message that
 * cannot be sent (too long, empty, control characters, not connected). Plain DOM; every
 * user-supplied string goes through textContent, never innerHTML.
 * @module web/ui/chat-panel
 */
import { el } from './dom.js';
import { MAX_CHAT_CHARS, REACTIONS, checkChatText } from '../../protocol/wire.js';

/** Names of the reactions for screen readers and tooltips, in REACTIONS order. */
const REACTION_NAMES = ['thumbs up', 'applause', 'laughing', 'heart', 'wow', 'celebrate', 'wave', 'thinking'];

/**
 * @param {object} o
 * @param {HTMLElement} o.root
 * @param {(text: string) => void} o.onSend called with checked text; throws to refuse (its
 *   message is shown)
 * @param {(emoji: string) => void} o.onReact
 */
export function createChatPanel({ root, onSend, onReact }) {
  const log = el('ol', { class: 'chat-log', 'aria-live': 'polite', 'aria-label': 'Chat messages' });
  const input = el('input', { id: 'chat-input', type: 'text', maxlength: String(MAX_CHAT_CHARS * 2), autocomplete: 'off', placeholder: 'Say something…', 'aria-label': 'Chat message' });
  const error = el('p', { class: 'chat-error', id: 'chat-error', role: 'alert', hidden: '' });
  const count = el('span', { class: 'chat-count', 'aria-hidden': 'true' });
  const form = el('form', { class: 'chat-form', id: 'chat-form' }, input, el('button', { type: 'submit', id: 'chat-send', text: 'Send' }));
  const reactions = el('div', { class: 'reactions', role: 'group', 'aria-label': 'Reactions' },
    ...REACTIONS.map((emoji, i) => el('button', {
      type: 'button', class: 'reaction', 'data-emoji': emoji, title: REACTION_NAMES[i], 'aria-label': REACTION_NAMES[i], text: emoji,
      onclick: () => onReact(emoji),
    })));
  // Where the emoji come from the page's web font (web/css/app.css), set them again once it has
  // loaded: a button drawn before that can keep the box of a missing glyph.
  document.fonts?.load?.("18px 'Noto Emoji'", REACTIONS.join('')).then(() => {
    for (const b of reactions.children) b.textContent = b.dataset.emoji;
  }).catch(() => {});
  const panel = el('section', { class: 'chat', id: 'chat', 'aria-label': 'Chat' }, el('h2', { text: 'Chat' }), log, form, count, error, reactions);
  root.append(panel);

  const showError = (text) => {
    error.textContent = text;
    error.hidden = !text;
  };
  input.addEventListener('input', () => {
    const n = [...input.value.trim()].length;
    count.textContent = n > MAX_CHAT_CHARS * 0.8 ? `${n} / ${MAX_CHAT_CHARS}` : '';
    if (!error.hidden && n <= MAX_CHAT_CHARS) showError('');
  });
  form.addEventListener('submit', (ev) => {
    ev.preventDefault();
    const r = send(input.value);
    if (r.ok) {
      input.value = '';
      count.textContent = '';
    }
  });

  /**
   * Sends `text` as the form does; a refused message stays in the input with the reason shown.
   * @param {string} text
   * @returns {{ok: true}|{ok: false, error: string}}
   */
  function send(text) {
    const c = checkChatText(text);
    if ('error' in c) {
      showError(c.error);
      return { ok: false, error: c.error };
    }
    try {
      onSend(c.text);
    } catch (err) {
      showError(err.message);
      return { ok: false, error: err.message };
    }
    showError('');
    return { ok: true };
  }

  return {
    send,
    /** @param {{name: string, text: string, self: boolean}} m */
    add(m) {
      log.append(el('li', { class: m.self ? 'chat-self' : '' }, el('b', { text: `${m.name}${m.self ? ' (you)' : ''}: ` }), m.text));
      while (log.children.length > 50) log.firstElementChild.remove();
      log.scrollTop = log.scrollHeight;
    },
    /** @param {boolean} show */
    toggle(show = panel.hidden) {
      panel.hidden = !show;
      return show;
    },
    get hidden() { return panel.hidden; },
  };
}
