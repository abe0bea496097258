/**
 * The on-screen joystick of touch screens (issue 18 §6): a round pad at the bottom left whose knob,
 * dragged with one finger, walks and turns as W/S/A/D do, in proportion to how far it is pushed
 * (full speed at the rim). Where it sits above the chat and the emotion bar is set by
 * web/ui/hud-layout.js. Pointer Events with touch-action: none (web/css/app.css), so that the
 * browser neither scrolls nor zooms under the finger.
 * @module web/ui/joystick
 */
import { el } from './dom.js';

/** Share of the pad's radius, along each axis, that still reads as 0: a push straight up does not turn. */
export const JOYSTICK_DEAD_ZONE = 0.15;

/**
 * The stick's reading for a knob pushed (dx, dy) pixels from the pad's centre: each axis -1..1 (x
 * right, y up), 0 inside the dead zone and rising in proportion beyond it, the push clamped to the
 * rim first.
 * @param {number} dxPx right of the centre
 * @param {number} dyPx below the centre (screen coordinates)
 * @param {number} radiusPx how far the knob travels: full speed
 * @returns {{x:number, y:number}}
 */
export function stickVector(dxPx, dyPx, radiusPx) {
  const lengthPx = Math.hypot(dxPx, dyPx);
  const scale = lengthPx > radiusPx ? radiusPx / lengthPx : 1;
  const axis = (v) => {
    const a = Math.abs(v);
    return a <= JOYSTICK_DEAD_ZONE ? 0 : (Math.sign(v) * (a - JOYSTICK_DEAD_ZONE)) / (1 - JOYSTICK_DEAD_ZONE);
  };
  return { x: axis((dxPx * scale) / radiusPx), y: axis((-dyPx * scale) / radiusPx) || 0 };
}

/**
 * Puts the joystick into the HUD.
 * @param {object} o
 * @param {HTMLElement} o.root
 * @param {boolean} o.shown whether to show it from the start (a touch screen); show() brings it later
 * @returns {{element: HTMLElement, vector: () => {x:number, y:number}, show: () => void}}
 */
export function createJoystick({ root, shown }) {
  const knob = el('span', { class: 'joystick-knob' });
  const pad = el('div', { class: 'joystick', id: 'joystick', role: 'img', 'aria-label': 'Joystick: push up to walk forward, down to walk back, sideways to turn' }, knob);
  if (!shown) pad.hidden = true;
  root.append(pad);
  /** @type {{id:number, cx:number, cy:number, radiusPx:number}|null} */
  let held = null;
  let vector = { x: 0, y: 0 };

  const padOnPointerDown = (ev) => {
    if (held || (ev.pointerType === 'mouse' && ev.button !== 0)) return;
    const r = pad.getBoundingClientRect();
    held = { id: ev.pointerId, cx: r.left + r.width / 2, cy: r.top + r.height / 2, radiusPx: (r.width - knob.offsetWidth) / 2 };
    pad.setPointerCapture?.(ev.pointerId);
    pad.classList.add('is-held');
    padOnPointerMove(ev);
    ev.preventDefault();
  };
  const padOnPointerMove = (ev) => {
    if (!held || ev.pointerId !== held.id) return;
    const dx = ev.clientX - held.cx;
    const dy = ev.clientY - held.cy;
    const lengthPx = Math.hypot(dx, dy);
    const scale = lengthPx > held.radiusPx ? held.radiusPx / lengthPx : 1;
    knob.style.transform = `translate(${(dx * scale).toFixed(1)}px, ${(dy * scale).toFixed(1)}px)`;
    vector = stickVector(dx, dy, held.radiusPx);
  };
  const padOnPointerUp = (ev) => {
    if (!held || ev.pointerId !== held.id) return;
    held = null;
    vector = { x: 0, y: 0 };
    knob.style.transform = '';
    pad.classList.remove('is-held');
  };
  pad.addEventListener('pointerdown', padOnPointerDown);
  pad.addEventListener('pointermove', padOnPointerMove);
  pad.addEventListener('pointerup', padOnPointerUp);
  pad.addEventListener('pointercancel', padOnPointerUp);
  pad.addEventListener('lostpointercapture', padOnPointerUp);

  return {
    element: pad,
    /** The stick now: each axis -1..1, x right, y up; 0 while nobody holds it. */
    vector: () => vector,
    /** Shows the joystick (the first touch on a device that did not say it has a touch screen). */
    show() {
      if (!pad.hidden) return;
      pad.hidden = false;
      root.dispatchEvent(new Event('hudlayout'));
    },
  };
}
