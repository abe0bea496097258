/**
 * The camera panel of the room (issue 19, "Camera-driven expression"): switched on only by the
 * user, it shows the camera's self-view, the AU bars of the estimate, head angles, the rate, the
 * "Look neutral" calibration step and the one switch that turns the camera on and off. It says
 * what leaves the browser: AU weights only, never a video frame. Plain DOM.
 * @module web/ui/camera-panel
 */
import { el } from './dom.js';

/** Readable names of the AUs shown. */
const AU_LABELS = {
  AU1: 'Inner brows up', AU2: 'Outer brows up', AU4: 'Brows down', AU6: 'Cheeks up', AU12: 'Smile',
  AU15: 'Lip corners down', AU25: 'Lips apart', AU26: 'Jaw open', AU43: 'Eyes closed',
};

/**
 * @param {object} o
 * @param {HTMLElement} o.root where the panel goes (the HUD)
 * @param {HTMLVideoElement} o.video the camera's self-view
 * @param {string[]} o.aus the AUs to draw bars for
 * @param {() => void} o.onSwitch the on/off switch pressed
 * @param {() => void} o.onCalibrate "Look neutral" pressed
 * @param {(open: boolean) => void} [o.onToggle] the panel opened or closed
 */
export function createCameraPanel({ root, video, aus, onSwitch, onCalibrate, onToggle = () => {} }) {
  const switchButton = el('button', { type: 'button', id: 'camera-switch', class: 'camera-switch', 'aria-pressed': 'false', onclick: () => onSwitch() }, 'Turn camera on');
  const calibrateButton = el('button', { type: 'button', id: 'camera-calibrate', disabled: '', onclick: () => onCalibrate() }, 'Look neutral (1 s)');
  const status = el('p', { id: 'camera-status', class: 'camera-status', role: 'status' }, 'The camera is off.');
  const figures = el('p', { id: 'camera-figures', class: 'camera-figures' });
  const bars = new Map();
  const list = el('ul', { class: 'camera-aus', 'aria-label': 'What the camera reads' });
  for (const name of aus) {
    const fill = el('span', { class: 'camera-au-fill' });
    const value = el('span', { class: 'camera-au-value', text: '0.00' });
    list.append(el('li', { class: 'camera-au', 'data-au': name }, el('span', { class: 'camera-au-name', text: `${AU_LABELS[name] ?? name} (${name})` }), el('span', { class: 'camera-au-bar' }, fill), value));
    bars.set(name, { fill, value });
  }
  video.classList.add('camera-video');
  const panel = el('aside', { class: 'camera-panel', id: 'camera-panel', role: 'dialog', 'aria-labelledby': 'camera-panel-title', hidden: '' },
    el('h2', { id: 'camera-panel-title', text: 'Camera expression' }),
    el('p', { class: 'camera-privacy', text: 'Off until you turn it on. Your face is read in this browser: only the weights below are sent to the room, never a picture. Emotion keys win while they are held; your voice still shapes the mouth.' }),
    el('div', { class: 'camera-row' }, switchButton, calibrateButton),
    el('div', { class: 'camera-view' }, video),
    status, list, figures,
    el('button', { type: 'button', class: 'camera-close', id: 'camera-close', onclick: () => toggle(false) }, 'Close'));
  root.append(panel);
  // Not in the menu bar: the whole bar must still fit a 1280 px window (e2e/menu-fit.test.js), and
  // it has no room left. The button sits on the self-view (placeToggle), the mirror it belongs to.
  const toggleButton = el('button', { type: 'button', 'aria-pressed': 'false', 'aria-controls': 'camera-panel', id: 'toggle-camera', class: 'camera-toggle', title: 'Camera expression: your camera drives your face (off until you turn it on)', text: 'Camera' });
  toggleButton.addEventListener('click', () => toggle());
  root.append(toggleButton);

  function toggle(open = panel.hidden) {
    panel.hidden = !open;
    toggleButton.setAttribute('aria-pressed', String(open));
    onToggle(open);
  }

  let placed = '';
  /**
   * Puts the panel's button at the bottom left of the self-view, or under the menu bar at the
   * right while the self-view is hidden.
   * @param {{x:number, y:number, width:number, height:number}|null} rect the self-view on the page (CSS px)
   */
  function placeToggle(rect) {
    const at = rect ? `left:${Math.round(rect.x + 6)}px;top:${Math.round(rect.y + rect.height - 32)}px` : 'right:12px;top:52px';
    if (at === placed) return;
    placed = at;
    toggleButton.style.cssText = at;
  }

  return {
    element: panel,
    toggleButton,
    toggle,
    placeToggle,
    isOpen: () => !panel.hidden,
    /**
     * Shows the controller's report (web/camera/camera-expression.js report()).
     * @param {ReturnType<import('../camera/camera-expression.js').CameraExpression['report']>} r
     */
    show(r) {
      switchButton.textContent = r.on ? 'Turn camera off' : 'Turn camera on';
      switchButton.setAttribute('aria-pressed', String(r.on));
      toggleButton.classList.toggle('camera-live', r.on);
      calibrateButton.disabled = !(r.state === 'running' || r.state === 'calibrating');
      status.textContent = r.error ? r.error.message
        : r.state === 'off' ? 'The camera is off.'
        : r.state === 'starting' ? 'Starting the camera and the face tracker…'
        : r.state === 'calibrating' ? `Look at the camera with a relaxed, neutral face… ${Math.round(r.calibrationProgress * 100)} %`
        : r.face ? 'Your face drives your avatar.' : 'No face in view: your avatar relaxes.';
      for (const [name, b] of bars) {
        const v = r.aus[name] ?? 0;
        b.fill.style.width = `${Math.round(v * 100)}%`;
        b.value.textContent = v.toFixed(2);
      }
      figures.textContent = r.on && r.head
        ? `Head yaw ${r.head.yawDeg.toFixed(0)}°, pitch ${r.head.pitchDeg.toFixed(0)}°, roll ${r.head.rollDeg.toFixed(0)}° · ${r.rateHz.toFixed(1)} frames/s, ${r.workerMs ?? '–'} ms each`
        : '';
    },
  };
}
