/**
 * Keeps the room page's panels from covering each other as they open, close and grow: the people
 * panel on the right below the menu bar (below the self-view on a narrow screen, which the
 * self-view otherwise moves aside for) ends above whatever sits under it (the chat, the emotion
 * bar, the help); the emotion bar, where it stacks on the chat (narrow screens), sits on its top
 * (`--chat-h`, web/css/app.css), and on a narrow screen the join and leave notices sit above that
 * whole stack (`--stack-h`). The joystick of a touch screen (web/ui/joystick.js) stands at the
 * bottom left, lifted above whatever is below it there; the people panel and the notices keep
 * clear of it too. On a narrow screen the help opens at the top (web/css/app.css), so it is not
 * part of the stack at the bottom there. The notices do not cover each other or the self-view: the
 * microphone notice stands at the top left beside the self-view (below it where the room beside
 * it is too narrow), clear of the people panel; the join and leave notices, on a wide window,
 * stack below it.
 * @module web/ui/hud-layout
 */

/** Narrower than this, the people panel spans the width below the self-view, the menu bar folds
 * behind a Menu button (web/ui/compact-menu.js) and the help opens at the top. */
export const WIDE_MIN_PX = 700;
const GAP_PX = 8;
/** The notices' distance from the window's left and right edges. */
const EDGE_PX = 10;
/** Narrower than this beside the self-view, the notices go below it. */
const NOTICE_MIN_WIDTH_PX = 240;
/** The joystick's distance from the window's bottom where nothing is below it. */
const JOYSTICK_MARGIN_PX = 12;

/**
 * Where the notices at the top left go: beside the self-view, or below it where the room beside it
 * is narrower than NOTICE_MIN_WIDTH_PX; left of the people panel in any case.
 * @param {object} o
 * @param {number} o.windowWidthPx
 * @param {number} o.topPx below the menu bar
 * @param {{x:number, y:number, width:number, height:number}|null} o.selfView its rectangle, null while hidden
 * @param {number} o.panelLeftPx the people panel's left edge (the window's width while it is closed,
 *   or spans the width)
 * @returns {{x:number, y:number, width:number}} CSS px: left edge, top, and the width there is
 */
export function noticePlace({ windowWidthPx, topPx, selfView, panelLeftPx }) {
  let right = Math.min(windowWidthPx - EDGE_PX, panelLeftPx - GAP_PX);
  let y = topPx;
  if (selfView) {
    if (Math.min(right, selfView.x - GAP_PX) - EDGE_PX >= NOTICE_MIN_WIDTH_PX) right = Math.min(right, selfView.x - GAP_PX);
    else y = Math.max(y, selfView.y + selfView.height + GAP_PX);
  }
  return { x: EDGE_PX, y, width: Math.max(0, Math.floor(right - EDGE_PX)) };
}

/**
 * @param {object} o
 * @param {HTMLElement} o.root the HUD (gets the CSS variables --chat-h and --stack-h)
 * @param {HTMLElement} o.menubar
 * @param {HTMLElement} o.panel the people panel
 * @param {HTMLElement[]} o.below what the panel must end above (chat, emotion bar)
 * @param {HTMLElement} [o.help] at the bottom left with the others on a wide window
 * @param {HTMLElement} [o.joystick] the touch screen's joystick (hidden elsewhere)
 * @param {HTMLElement} o.chat
 * @param {HTMLElement} [o.micNotice] what went wrong with the microphone (web/ui/hud.js)
 * @param {HTMLElement} [o.toasts] the join and leave notices (web/ui/toasts.js)
 * @param {{setSelfViewInset:(px:number)=>void, selfViewPlacement:()=>{x:number,y:number,width:number,height:number}, selfViewOn:boolean}} o.renderer
 * @returns {() => void} lays out again now (after a panel is toggled)
 */
export function keepHudLayout({ root, menubar, panel, below, help = null, joystick = null, chat, micNotice = null, toasts = null, renderer }) {
  const shown = (e) => e && !e.hidden && e.offsetHeight;
  function layout() {
    const w = window.innerWidth;
    const h = window.innerHeight;
    const wide = w >= WIDE_MIN_PX;
    root.style.setProperty('--chat-h', `${chat.hidden ? 0 : chat.offsetHeight}px`);
    const bottomStack = wide && help ? [...below, help] : below.slice();
    if (shown(joystick)) {
      // Above everything under its column, or at the bottom where nothing is.
      const j = joystick.getBoundingClientRect();
      let liftPx = JOYSTICK_MARGIN_PX;
      for (const e of bottomStack) {
        if (!shown(e)) continue;
        const r = e.getBoundingClientRect();
        if (r.width && r.left < j.right && r.right > j.left) liftPx = Math.max(liftPx, h - r.top + GAP_PX);
      }
      joystick.style.bottom = `${Math.round(liftPx)}px`;
      bottomStack.push(joystick);
    }
    // How high the bottom stack (chat, emotion bar, help, joystick) reaches: the notices sit above
    // it on a narrow window.
    const stackTop = Math.min(h, ...bottomStack.filter(shown).map((e) => e.getBoundingClientRect().top));
    root.style.setProperty('--stack-h', `${Math.max(0, Math.round(h - stackTop))}px`);
    const open = !panel.hidden;
    renderer.setSelfViewInset(open && wide ? panel.offsetWidth + 10 : 0);
    const barBottom = menubar.getBoundingClientRect().bottom + GAP_PX;
    const sv = renderer.selfViewOn ? renderer.selfViewPlacement() : null;
    const noticesBottom = layoutNotices({ w, wide, top: barBottom, sv, panelLeft: open && wide ? panel.getBoundingClientRect().left : w });
    let top = barBottom;
    if (!wide && sv) top = Math.max(top, sv.y + sv.height + GAP_PX);
    // On a narrow window the panel spans the width: below the microphone notice too.
    if (!wide) top = Math.max(top, noticesBottom);
    panel.style.top = `${Math.round(top)}px`;
    if (!open) return;
    const p = panel.getBoundingClientRect();
    let bottom = h - 10;
    for (const e of bottomStack) {
      if (!e || e.hidden) continue;
      const r = e.getBoundingClientRect();
      if (r.width && r.left < p.right && r.right > p.left && r.top > top) bottom = Math.min(bottom, r.top - GAP_PX);
    }
    panel.style.maxHeight = `${Math.max(96, Math.floor(bottom - top))}px`;
  }
  /**
   * Places the microphone notice at the top left, beside the self-view (below it where the room
   * beside it is narrower than NOTICE_MIN_WIDTH_PX) and clear of the people panel, and on a wide
   * window the join and leave notices below it (on a narrow one they sit above the bottom stack,
   * web/css/app.css).
   * @returns {number} where the microphone notice ends (plus a gap), or `top` while it is hidden
   */
  function layoutNotices({ w, wide, top, sv, panelLeft }) {
    const { x, y, width } = noticePlace({ windowWidthPx: w, topPx: top, selfView: sv, panelLeftPx: panelLeft });
    let bottom = y;
    if (micNotice) {
      micNotice.style.left = `${x}px`;
      micNotice.style.top = `${Math.round(y)}px`;
      // No wider than the style sheet allows, nor than the room there.
      micNotice.style.maxWidth = '';
      const cssMaxPx = parseFloat(getComputedStyle(micNotice).maxWidth);
      micNotice.style.maxWidth = `${Number.isFinite(cssMaxPx) ? Math.min(cssMaxPx, width) : width}px`;
      if (shown(micNotice)) bottom = micNotice.getBoundingClientRect().bottom + GAP_PX;
    }
    if (toasts) {
      toasts.style.left = wide ? `${x}px` : '';
      toasts.style.top = wide ? `${Math.round(bottom)}px` : '';
      toasts.style.width = wide ? `${width}px` : '';
    }
    return bottom;
  }

  const ro = typeof ResizeObserver === 'function' ? new ResizeObserver(() => layout()) : null;
  for (const e of [chat, panel, menubar, help, joystick, micNotice, ...below]) if (e) ro?.observe(e);
  window.addEventListener('resize', layout);
  root.addEventListener('hudlayout', layout);
  layout();
  return layout;
}
