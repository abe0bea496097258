/**
 * Keyboard and mouse input, turned into plain intents: movement (forward/turn), emotion choices
 * and camera orbit. Keys as in the paper: arrows / WASD move and turn, F1-F7 (or 1-6 and 0)
 * choose an emotion.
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

/**
 * @param {object} opts
 * @param {HTMLElement} opts.surface the element that receives drags and wheel (the canvas)
 * @param {(emotion:string|null, keyCode:string) => void} opts.onEmotion the standard emotion of
 *   the key (null for F8-F12) and the key, for the user's own bindings
 * @param {() => 'walk'|'fly'} opts.mode current view mode
 * @param {(dYaw:number, dPitch:number, zoom:number) => void} opts.onOrbit Fly Mode camera
 * @param {Window|HTMLElement} [opts.keyTarget=window]
 */
export function createControls({ surface, onEmotion, mode, onOrbit, keyTarget = window }) {
  const down = new Set();
  let drag = null;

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
  const windowOnBlur = () => { down.clear(); drag = null; };

  const surfaceOnPointerDown = (ev) => {
    if (ev.button !== 0) return;
    drag = { x0: ev.clientX, y0: ev.clientY, x: ev.clientX, y: ev.clientY, id: ev.pointerId };
    surface.setPointerCapture?.(ev.pointerId);
  };
  const surfaceOnPointerMove = (ev) => {
    if (!drag || ev.pointerId !== drag.id) return;
    if (mode() === 'fly') onOrbit(-(ev.clientX - drag.x) * 0.006, (ev.clientY - drag.y) * 0.006, 1);
    drag.x = ev.clientX;
    drag.y = ev.clientY;
  };
  const surfaceOnPointerUp = (ev) => {
    if (drag && ev.pointerId === drag.id) drag = null;
  };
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
     * The movement wanted now: keys, plus a Walk Mode drag used like a joystick (up = forward,
     * sideways = turn).
     * @returns {{forward:number, turn:number}}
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
      return { forward: clamp(forward), turn: clamp(turn) };
    },
    dispose() {
      keyTarget.removeEventListener('keydown', windowOnKeyDown);
      keyTarget.removeEventListener('keyup', windowOnKeyUp);
      window.removeEventListener('blur', windowOnBlur);
    },
  };
}

function clamp(v) {
  return v < -1 ? -1 : v > 1 ? 1 : v;
}
