/**
 * Keeps the room page's panels from covering each other as they open, close and grow: the people
 * panel on the right below the menu bar (below the self-view on a narrow screen, which the
 * self-view otherwise moves aside for) ends above whatever sits under it (the chat, the emotion
 * bar, the help); the emotion bar, where it stacks on the chat (narrow screens), sits on its top
 * (`--chat-h`, web/css/app.css), and on a narrow screen the join and leave notices sit above that
 * whole stack (`--stack-h`). The joystick of a touch screen (web/ui/joystick.js) stands at the
 * bottom left, lifted above whatever is below it there; the people panel and the notices keep
 * clear of it too. On a narrow screen the help opens at the top (web/css/app.css), so it is not
 * part of the stack at the bottom there.
 * @module web/ui/hud-layout
 */

/** Narrower than this, the people panel spans the width below the self-view, the menu bar folds
 * behind a Menu button (web/ui/compact-menu.js) and the help opens at the top. */
export const WIDE_MIN_PX = 700;
const GAP_PX = 8;
/** The joystick's distance from the window's bottom where nothing is below it. */
const JOYSTICK_MARGIN_PX = 12;

/**
 * @param {object} o
 * @param {HTMLElement} o.root the HUD (gets the CSS variables --chat-h and --stack-h)
 * @param {HTMLElement} o.menubar
 * @param {HTMLElement} o.panel the people panel
 * @param {HTMLElement[]} o.below what the panel must end above (chat, emotion bar)
 * @param {HTMLElement} [o.help] at the bottom left with the others on a wide window
 * @param {HTMLElement} [o.joystick] the touch screen's joystick (hidden elsewhere)
 * @param {HTMLElement} o.chat
 * @param {{setSelfViewInset:(px:number)=>void, selfViewPlacement:()=>{x:number,y:number,width:number,height:number}, selfViewOn:boolean}} o.renderer
 * @returns {() => void} lays out again now (after a panel is toggled)
 */
export function keepHudLayout({ root, menubar, panel, below, help = null, joystick = null, chat, renderer }) {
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
    let top = menubar.getBoundingClientRect().bottom + GAP_PX;
    if (!wide && renderer.selfViewOn) {
      const sv = renderer.selfViewPlacement();
      top = Math.max(top, sv.y + sv.height + GAP_PX);
    }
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
  const ro = typeof ResizeObserver === 'function' ? new ResizeObserver(() => layout()) : null;
  for (const e of [chat, panel, menubar, help, joystick, ...below]) if (e) ro?.observe(e);
  window.addEventListener('resize', layout);
  root.addEventListener('hudlayout', layout);
  layout();
  return layout;
}
