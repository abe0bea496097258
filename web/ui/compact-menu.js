/**
 * The menu bar when it does not fit (issue 18 §6): on a narrow window (below WIDE_MIN_PX), and on
 * any window too narrow for the whole bar (a tablet, a small laptop window), the bar keeps the
 * brand, the room, the microphone button and a Menu button, which opens the other items as a
 * vertical list (the ARIA menu button pattern: aria-expanded, aria-controls; arrow keys, Home and
 * End move through the list, Escape closes it and goes back to the button; choosing an item or
 * touching elsewhere closes it too). Where the whole bar fits, the items stand in it as before.
 * Whether it fits is measured (the items' own widths, which change with their text, the fonts
 * and the items shown), with a margin before unfolding again so that it does not flap. The bar
 * gets the class `is-compact` while folded and the HUD root `hud-narrow` below WIDE_MIN_PX, which
 * web/css/app.css lays them out by.
 * @module web/ui/compact-menu
 */
import { el } from './dom.js';
import { WIDE_MIN_PX } from './hud-layout.js';

/** Folded because it did not fit, the bar unfolds again only with this much room to spare, px:
 * a window resized by a pixel or two about the limit, or an item's text changing ("Mute"
 * becoming "Unmute", "Live"), does not fold and unfold it over and over. Small, so that the
 * 1280 px window, whose bar fits with about 45 px to spare, unfolds once the fonts have loaded. */
export const UNFOLD_SPARE_PX = 12;

/**
 * Whether the bar is folded behind the Menu button.
 * @param {{narrow:boolean, folded:boolean|null, overflowPx:number}} o narrow: below WIDE_MIN_PX;
 *   folded: now (null before the first measurement); overflowPx: how much wider than the window
 *   the whole bar is (negative: room to spare)
 * @returns {boolean}
 */
export function shouldFold({ narrow, folded, overflowPx }) {
  if (narrow) return true;
  return folded ? overflowPx > -UNFOLD_SPARE_PX : overflowPx > 0;
}

/**
 * @param {object} o
 * @param {HTMLElement} o.root the HUD (gets `hud-narrow` below WIDE_MIN_PX)
 * @param {HTMLElement} o.bar the menu bar
 * @param {HTMLElement} o.items the items that fold away (needs an id), a child of the bar
 * @param {HTMLElement} o.pinned an item that stays on the bar when folded (the microphone), a child
 *   of `items` whose place there it goes back to when unfolded
 * @returns {{button: HTMLElement, narrow: () => boolean, folded: () => boolean, fit: () => void,
 *   open: (focus?: 'first'|'last'|null) => void, close: () => void, isOpen: () => boolean}}
 *   narrow: below WIDE_MIN_PX; folded: the items are behind the Menu button (narrow, or the whole
 *   bar does not fit); fit: measures again now
 */
export function createCompactMenu({ root, bar, items, pinned }) {
  const button = el('button', {
    type: 'button', class: 'menu-button', id: 'menu-button', role: 'menuitem', 'aria-haspopup': 'menu',
    'aria-expanded': 'false', 'aria-controls': items.id, title: 'Open the menu: view, voice, people, help',
  }, el('span', { class: 'menu-button-icon', 'aria-hidden': 'true', text: '☰' }), el('span', { text: 'Menu' }));
  bar.append(button);
  const home = pinned.nextSibling;
  let narrow = null;
  let folded = null;

  const entries = () => [...items.querySelectorAll('button')].filter((b) => !b.hidden && b.offsetParent !== null);
  const isOpen = () => button.getAttribute('aria-expanded') === 'true';

  /**
   * How many pixels the whole bar, unfolded, is wider than the window (negative: room to spare),
   * the room's name counted at its least width (it shortens with an ellipsis). Measured unfolded
   * with nothing stretched (`is-measuring`), then put back within the same task, so no frame ever
   * shows it so.
   */
  function overflowPx() {
    if (folded) {
      bar.classList.remove('is-compact');
      button.hidden = true;
    }
    bar.classList.add('is-measuring');
    const box = bar.getBoundingClientRect();
    const parts = [...bar.children].flatMap((e) => (e === items ? [...items.children] : [e]));
    const ends = parts.filter((e) => e.getClientRects().length).map((e) => e.getBoundingClientRect().right);
    const needPx = Math.max(box.left, ...ends) + bar.scrollLeft - box.left + parseFloat(getComputedStyle(bar).paddingRight);
    const over = Math.ceil(needPx - bar.clientWidth);
    bar.classList.remove('is-measuring');
    if (folded) {
      bar.classList.add('is-compact');
      button.hidden = false;
    }
    // The measurement's own changes are no reason to measure again.
    itemsChanged.takeRecords();
    return over;
  }

  function fit() {
    narrow = window.innerWidth < WIDE_MIN_PX;
    root.classList.toggle('hud-narrow', narrow);
    const now = shouldFold({ narrow, folded, overflowPx: narrow ? 0 : overflowPx() });
    if (now === folded) return;
    folded = now;
    const hadFocus = document.activeElement === pinned;
    bar.classList.toggle('is-compact', folded);
    button.hidden = !folded;
    // A menu when folded away; in the whole bar its items are the menu bar's own.
    items.setAttribute('role', folded ? 'menu' : 'none');
    if (folded) {
      items.setAttribute('aria-label', 'Menu');
      bar.insertBefore(pinned, button);
    } else {
      items.removeAttribute('aria-label');
      items.insertBefore(pinned, home);
      close();
    }
    // Moving the microphone button would lose its focus (it was just pressed, say).
    if (hadFocus) pinned.focus();
    itemsChanged.takeRecords();
    root.dispatchEvent(new Event('hudlayout'));
  }

  // Measured again once per frame at most, when the window, the bar or an item changes (text,
  // items added or hidden, fonts loaded); never inside a ResizeObserver callback, whose loop a
  // fold would restart.
  let fitQueued = false;
  const fitSoon = () => {
    if (fitQueued) return;
    fitQueued = true;
    requestAnimationFrame(() => { fitQueued = false; fit(); });
  };
  const itemsChanged = new MutationObserver(fitSoon);

  /** @param {'first'|'last'|null} [focus] where the focus goes in the list */
  function open(focus = null) {
    if (!folded) return;
    items.classList.add('is-open');
    button.setAttribute('aria-expanded', 'true');
    if (focus) entries().at(focus === 'first' ? 0 : -1)?.focus();
  }

  function close() {
    const hadFocus = items.contains(document.activeElement);
    items.classList.remove('is-open');
    button.setAttribute('aria-expanded', 'false');
    // The focus would be lost on a hidden item: back to the button that opened the list.
    if (hadFocus && folded) button.focus();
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
    if (!folded || !isOpen()) return;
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
    if (folded && isOpen() && ev.target.closest('button')) close();
  });
  document.addEventListener('pointerdown', (ev) => {
    if (isOpen() && !bar.contains(ev.target)) close();
  });
  bar.addEventListener('focusout', (ev) => {
    if (isOpen() && ev.relatedTarget && !bar.contains(ev.relatedTarget)) close();
  });
  window.addEventListener('resize', fit);
  if (typeof ResizeObserver === 'function') new ResizeObserver(fitSoon).observe(bar);
  itemsChanged.observe(bar, { childList: true, subtree: true, characterData: true, attributes: true, attributeFilter: ['hidden'] });
  document.fonts?.addEventListener?.('loadingdone', fitSoon);
  fit();

  return { button, narrow: () => narrow, folded: () => folded, fit, open, close, isOpen };
}
