/**
 * Keyboard, mouse and touch input, turned into plain intents: movement (forward/turn), emotion
 * choices and camera orbit. Keys as in the paper: arrows / WASD move and turn, F1-F7 (or 1-6 and 0)
 * choose an emotion. On a touch screen (issue 18 §6) the on-screen joystick walks and turns like
 * the keys, one finger dragged on the canvas looks around (Walk Mode: turns; Fly Mode: orbits) and
 * two fingers pinch to zoom in Fly Mode, by the wheel's path. A mouse behaves as before.
 */

/** Emotion by key: F1 anger, F2 sadness, F3 happiness, F4 disgust, F5 surprise, F6 fear, F7 neutral. */
export const EMOTION_KEYS = Object.freeze({
  F1: 'anger', F2: 'sadness', F3: 'happiness', F4: 'disgust', F5: 'surprise', F6: 'fear', F7: 'neutral',
  Digit1: 'anger', Digit2: 'sadness', Digit3: 'happiness', Digit4: 'disgust', Digit5: 'surprise', Digit6: 'fear', Digit0: 'neutral',
});

const FORWARD = new Set(['ArrowUp', 'KeyW']);
const BACK = new Set(['ArrowDown', 'KeyS']);
const LEFT = new Set(['ArrowLeft', 'KeyA']);
const RIGHT = new Set(['ArrowRight', 'KeyD']);

/** Pixels of drag for full speed in Walk Mode. */
const DRAG_FULL_SPEED_PX = 120;
/** Radians of orbit (Fly Mode) or turn (a finger in Walk Mode) per pixel of drag. */
const LOOK_RAD_PER_PX = 0.006;

/**
 * Whether this device has a touch screen: a coarse pointer, touch events or touch points.
 * @returns {boolean}
 */
export function hasTouchScreen() {
  return Boolean(window.matchMedia?.('(pointer: coarse)').matches) || 'ontouchstart' in window || navigator.maxTouchPoints > 0;
}

/**
 * @param {object} opts
 * @param {HTMLElement} opts.surface the element that receives drags and wheel (the canvas)
 * @param {(emotion:string|null, keyCode:string) => void} opts.onEmotion the standard emotion of
 *   the key (null for F8-F12) and the key, for the user's own bindings
 * @param {() => 'walk'|'fly'} opts.mode current view mode
 * @param {(dYaw:number, dPitch:number, zoom:number) => void} opts.onOrbit Fly Mode camera
 * @param {() => {x:number, y:number}} [opts.stick] the on-screen joystick, -1..1 (x right, y up)
 * @param {Window|HTMLElement} [opts.keyTarget=window]
 */
export function createControls({ surface, onEmotion, mode, onOrbit, stick = () => ({ x: 0, y: 0 }), keyTarget = window }) {
  const down = new Set();
  let drag = null;
  /** Fingers on the surface by pointer id: their last point. */
  const fingers = new Map();
  /** The two fingers' distance at the last pinch step, px (null unless two are down). */
  let pinchPx = null;
  /** Heading change looked by a finger since intent() last took it, radians (positive: left). */
  let lookedYaw = 0;

  const typing = (ev) => {
    const t = ev.target;
    return t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.isContentEditable);
  };

  const windowOnKeyDown = (ev) => {
    if (typing(ev)) return;
    const emotion = EMOTION_KEYS[ev.code];
    // F8-F12 carry the user's own emotions, bound in the AU editor.
    const custom = !emotion && /^F([89]|1[012])$/.test(ev.code);
    if ((emotion || custom) && !ev.ctrlKey && !ev.metaKey && !ev.altKey) {
      ev.preventDefault(); // F1 would open help, F5 reload
      if (!ev.repeat) onEmotion(emotion ?? null, ev.code);
      return;
    }
    if (FORWARD.has(ev.code) || BACK.has(ev.code) || LEFT.has(ev.code) || RIGHT.has(ev.code)) {
      ev.preventDefault();
      down.add(ev.code);
    }
  };
  const windowOnKeyUp = (ev) => down.delete(ev.code);
  const windowOnBlur = () => { down.clear(); drag = null; fingers.clear(); pinchPx = null; };

  const surfaceOnPointerDown = (ev) => {
    if (ev.pointerType === 'touch') {
      fingers.set(ev.pointerId, { x: ev.clientX, y: ev.clientY });
      surface.setPointerCapture?.(ev.pointerId);
      pinchPx = fingers.size === 2 ? fingerSpreadPx(fingers) : null;
      return;
    }
    if (ev.button !== 0) return;
    drag = { x0: ev.clientX, y0: ev.clientY, x: ev.clientX, y: ev.clientY, id: ev.pointerId };
    surface.setPointerCapture?.(ev.pointerId);
  };
  const surfaceOnPointerMove = (ev) => {
    if (ev.pointerType === 'touch') {
      fingerMoved(ev);
      return;
    }
    if (!drag || ev.pointerId !== drag.id) return;
    if (mode() === 'fly') onOrbit(-(ev.clientX - drag.x) * LOOK_RAD_PER_PX, (ev.clientY - drag.y) * LOOK_RAD_PER_PX, 1);
    drag.x = ev.clientX;
    drag.y = ev.clientY;
  };
  const surfaceOnPointerUp = (ev) => {
    if (ev.pointerType === 'touch') {
      fingers.delete(ev.pointerId);
      pinchPx = fingers.size === 2 ? fingerSpreadPx(fingers) : null;
      return;
    }
    if (drag && ev.pointerId === drag.id) drag = null;
  };
  /** One finger looks around (Walk Mode: turns, Fly Mode: orbits); two pinch to zoom (Fly Mode). */
  function fingerMoved(ev) {
    const last = fingers.get(ev.pointerId);
    if (!last) return;
    const dx = ev.clientX - last.x;
    const dy = ev.clientY - last.y;
    fingers.set(ev.pointerId, { x: ev.clientX, y: ev.clientY });
    if (fingers.size === 1) {
      // Dragging right turns right, as a mouse drag orbits the Fly Mode camera.
      if (mode() === 'fly') onOrbit(-dx * LOOK_RAD_PER_PX, dy * LOOK_RAD_PER_PX, 1);
      else lookedYaw -= dx * LOOK_RAD_PER_PX;
    } else if (fingers.size === 2 && pinchPx) {
      const spreadPx = fingerSpreadPx(fingers);
      // Fingers apart bring the camera closer: the distance scales by the inverse of the spread.
      if (mode() === 'fly' && spreadPx > 0) onOrbit(0, 0, pinchPx / spreadPx);
      pinchPx = spreadPx;
    }
  }
  const surfaceOnWheel = (ev) => {
    if (mode() !== 'fly') return;
    ev.preventDefault();
    onOrbit(0, 0, Math.exp(ev.deltaY * 0.0012));
  };

  keyTarget.addEventListener('keydown', windowOnKeyDown);
  keyTarget.addEventListener('keyup', windowOnKeyUp);
  window.addEventListener('blur', windowOnBlur);
  surface.addEventListener('pointerdown', surfaceOnPointerDown);
  surface.addEventListener('pointermove', surfaceOnPointerMove);
  surface.addEventListener('pointerup', surfaceOnPointerUp);
  surface.addEventListener('pointercancel', surfaceOnPointerUp);
  surface.addEventListener('wheel', surfaceOnWheel, { passive: false });

  return {
    /**
     * The movement wanted now: keys, the on-screen joystick and a Walk Mode mouse drag, each used
     * like a joystick (up = forward, sideways = turn), and the heading a finger looked round by
     * since the last call (reading it takes it: call once per frame).
     * @returns {import('../world/movement.js').MoveIntent}
     */
    intent() {
      let forward = 0;
      let turn = 0;
      for (const k of down) {
        if (FORWARD.has(k)) forward += 1;
        if (BACK.has(k)) forward -= 1;
        if (LEFT.has(k)) turn += 1;
        if (RIGHT.has(k)) turn -= 1;
      }
      if (drag && mode() === 'walk') {
        forward += clamp((drag.y0 - drag.y) / DRAG_FULL_SPEED_PX);
        turn += clamp((drag.x0 - drag.x) / DRAG_FULL_SPEED_PX);
      }
      const s = stick();
      forward += s.y;
      turn -= s.x;
      const yaw = lookedYaw;
      lookedYaw = 0;
      return { forward: clamp(forward), turn: clamp(turn), yaw };
    },
    dispose() {
      keyTarget.removeEventListener('keydown', windowOnKeyDown);
      keyTarget.removeEventListener('keyup', windowOnKeyUp);
      window.removeEventListener('blur', windowOnBlur);
    },
  };
}

/** The distance between the first two fingers, px. @param {Map<number, {x:number, y:number}>} fingers */
function fingerSpreadPx(fingers) {
  const [a, b] = fingers.values();
  return Math.hypot(a.x - b.x, a.y - b.y);
}

function clamp(v) {
  return v < -1 ? -1 : v > 1 ? 1 : v;
}
