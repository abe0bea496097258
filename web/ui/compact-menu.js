/**
 * The menu bar on a narrow window (issue 18 §6): narrower than WIDE_MIN_PX the bar keeps the brand,
 * the room, the microphone button and a Menu button, which opens the other items as a vertical list
 * (the ARIA menu button pattern: aria-expanded, aria-controls; arrow keys, Home and End move
 * through the list, Escape closes it and goes back to the button; choosing an item or touching
 * elsewhere closes it too). On a wide window the items stand in the bar as before. The HUD root
 * gets the class `hud-narrow` meanwhile, which web/css/app.css lays the narrow window out by.
 * @module web/ui/compact-menu
 */
import { el } from './dom.js';
import { WIDE_MIN_PX } from './hud-layout.js';

/**
 * @param {object} o
 * @param {HTMLElement} o.root the HUD (gets `hud-narrow`)
 * @param {HTMLElement} o.bar the menu bar
 * @param {HTMLElement} o.items the items that fold away (needs an id), a child of the bar
 * @param {HTMLElement} o.pinned an item that stays on the bar when narrow (the microphone), a child
 *   of `items` whose place there it goes back to when wide
 * @returns {{button: HTMLElement, narrow: () => boolean, open: (focus?: 'first'|'last'|null) => void, close: () => void, isOpen: () => boolean}}
 */
export function createCompactMenu({ root, bar, items, pinned }) {
  const button = el('button', {
    type: 'button', class: 'menu-button', id: 'menu-button', role: 'menuitem', 'aria-haspopup': 'menu',
    'aria-expanded': 'false', 'aria-controls': items.id, title: 'Open the menu: view, voice, people, help',
  }, el('span', { class: 'menu-button-icon', 'aria-hidden': 'true', text: '☰' }), el('span', { text: 'Menu' }));
  bar.append(button);
  const home = pinned.nextSibling;
  let narrow = null;

  const entries = () => [...items.querySelectorAll('button')].filter((b) => !b.hidden && b.offsetParent !== null);
  const isOpen = () => button.getAttribute('aria-expanded') === 'true';

  function fit() {
    const now = window.innerWidth < WIDE_MIN_PX;
    if (now === narrow) return;
    narrow = now;
    root.classList.toggle('hud-narrow', narrow);
    bar.classList.toggle('is-compact', narrow);
    button.hidden = !narrow;
    // A menu when folded away; in the wide bar its items are the menu bar's own.
    items.setAttribute('role', narrow ? 'menu' : 'none');
    if (narrow) {
      items.setAttribute('aria-label', 'Menu');
      bar.insertBefore(pinned, button);
    } else {
      items.removeAttribute('aria-label');
      items.insertBefore(pinned, home);
      close();
    }
  }

  /** @param {'first'|'last'|null} [focus] where the focus goes in the list */
  function open(focus = null) {
    if (!narrow) return;
    items.classList.add('is-open');
    button.setAttribute('aria-expanded', 'true');
    if (focus) entries().at(focus === 'first' ? 0 : -1)?.focus();
  }

  function close() {
    const hadFocus = items.contains(document.activeElement);
    items.classList.remove('is-open');
    button.setAttribute('aria-expanded', 'false');
    // The focus would be lost on a hidden item: back to the button that opened the list.
    if (hadFocus && narrow) button.focus();
  }

  button.addEventListener('click', () => (isOpen() ? close() : open()));
  button.addEventListener('keydown', (ev) => {
    if (ev.key === 'ArrowDown' || ev.key === 'ArrowUp') {
      ev.preventDefault();
      open(ev.key === 'ArrowDown' ? 'first' : 'last');
    } else if (ev.key === 'Escape' && isOpen()) {
      ev.preventDefault();
      close();
    }
  });
  items.addEventListener('keydown', (ev) => {
    if (!narrow || !isOpen()) return;
    const list = entries();
    const at = list.indexOf(document.activeElement);
    const to = { ArrowDown: at + 1, ArrowUp: at - 1, Home: 0, End: list.length - 1 }[ev.key];
    if (ev.key === 'Escape') {
      ev.preventDefault();
      ev.stopPropagation();
      close();
      button.focus();
    } else if (to !== undefined && list.length) {
      ev.preventDefault();
      list[(to + list.length) % list.length].focus();
    }
  });
  // Choosing an item closes the list (after the item's own click handler, which runs first).
  items.addEventListener('click', (ev) => {
    if (narrow && isOpen() && ev.target.closest('button')) close();
  });
  document.addEventListener('pointerdown', (ev) => {
    if (isOpen() && !bar.contains(ev.target)) close();
  });
  bar.addEventListener('focusout', (ev) => {
    if (isOpen() && ev.relatedTarget && !bar.contains(ev.relatedTarget)) close();
  });
  window.addEventListener('resize', fit);
  fit();

  return { button, narrow: () => narrow, open, close, isOpen };
}
