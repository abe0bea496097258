/**
 * Keeps the room page's panels from covering each other as they open, close and grow: the people
 * panel on the right below the menu bar (below the self-view on a narrow screen, which the
 * self-view otherwise moves aside for) ends above whatever sits under it (the chat, the emotion
 * bar, the help); the emotion bar, where it stacks on the chat (narrow screens), sits on its top
 * (`--chat-h`, web/css/app.css), and on a narrow screen the join and leave notices sit above that
 * whole stack (`--stack-h`).
 * @module web/ui/hud-layout
 */

/** Narrower than this, the people panel spans the width below the self-view. */
export const WIDE_MIN_PX = 700;
const GAP_PX = 8;

/**
 * @param {object} o
 * @param {HTMLElement} o.root the HUD (gets the CSS variables --chat-h and --stack-h)
 * @param {HTMLElement} o.menubar
 * @param {HTMLElement} o.panel the people panel
 * @param {HTMLElement[]} o.below what the panel must end above (chat, emotion bar, help)
 * @param {HTMLElement} o.chat
 * @param {{setSelfViewInset:(px:number)=>void, selfViewPlacement:()=>{x:number,y:number,width:number,height:number}, selfViewOn:boolean}} o.renderer
 * @returns {() => void} lays out again now (after a panel is toggled)
 */
export function keepHudLayout({ root, menubar, panel, below, chat, renderer }) {
  function layout() {
    const w = window.innerWidth;
    const h = window.innerHeight;
    root.style.setProperty('--chat-h', `${chat.hidden ? 0 : chat.offsetHeight}px`);
    // How high the bottom stack (chat, emotion bar, help) reaches: the notices sit above it on a
    // narrow window.
    const stackTop = Math.min(h, ...below.filter((e) => e && !e.hidden && e.offsetHeight).map((e) => e.getBoundingClientRect().top));
    root.style.setProperty('--stack-h', `${Math.max(0, Math.round(h - stackTop))}px`);
    const wide = w >= WIDE_MIN_PX;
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
    for (const e of below) {
      if (!e || e.hidden) continue;
      const r = e.getBoundingClientRect();
      if (r.width && r.left < p.right && r.right > p.left && r.top > top) bottom = Math.min(bottom, r.top - GAP_PX);
    }
    panel.style.maxHeight = `${Math.max(96, Math.floor(bottom - top))}px`;
  }
  const ro = typeof ResizeObserver === 'function' ? new ResizeObserver(() => layout()) : null;
  for (const e of [chat, panel, menubar, ...below]) if (e) ro?.observe(e);
  window.addEventListener('resize', layout);
  root.addEventListener('hudlayout', layout);
  layout();
  return layout;
}
