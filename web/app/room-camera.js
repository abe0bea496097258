/**
 * Camera-driven expression in the room (issue 19): the camera panel (its button "Camera" on the self-view), the camera
 * controller, and the rule that puts its estimate on this user's avatar and on the wire. Off by
 * default and until the user turns it on; nothing here runs before that but the panel's DOM.
 * While an emotion key or button holds an emotion, the camera stays quiet (the key wins); once the
 * emotion is back to neutral, the camera drives the face again. Voice keeps the mouth: receivers
 * fade lip-opening AUs as speech opens the mouth (web/render/face/expression.js blendWithSpeech).
 * @module web/app/room-camera
 */
import { CameraExpression } from '../camera/camera-expression.js';
import { CAMERA_AUS } from '../camera/au-from-landmarks.js';
import { CameraSendPolicy, CAMERA_EMOTION_ID, CAMERA_LABEL } from '../camera/camera-send-policy.js';
import { createCameraPanel } from '../ui/camera-panel.js';

/** The self avatar's emotion name while the camera drives it (the custom-emotion name on the wire). */
const CAMERA_EMOTION_NAME = `custom${CAMERA_EMOTION_ID}`;

/**
 * @param {import('./room-app.js').RoomContext} ctx reads renderer, world, conn, emotionBar, layoutHud
 * @returns {{report: () => object, stop: () => void, probe: (rect: object|null) => void, trace: () => object[]}}
 *   report: window.cyberspace.state().camera; probe and trace: for tests
 */
export function startRoomCamera(ctx) {
  const policy = new CameraSendPolicy();
  let drives = false; // the camera's weights are what this user's avatar shows now
  let sent = 0;
  let lastSentAus = null;
  const camera = new CameraExpression({
    onEstimate: (e) => {
      const held = (ctx.emotionBar?.current ?? 'neutral') !== 'neutral';
      if (held) drives = false;
      const aus = e.calibrated && !e.calibrating ? policy.decide(e.aus, performance.now() / 1000, { emotionHeld: held }) : null;
      if (aus) {
        ctx.world.setSelfEmotion(CAMERA_EMOTION_NAME, performance.now(), 1, aus, null);
        if (ctx.conn?.sendExpression({ emotion: CAMERA_EMOTION_ID, intensity: 1, aus, balloon: null, label: CAMERA_LABEL })) {
          sent++;
          lastSentAus = aus;
        }
        drives = true;
      }
      if (panel.isOpen()) panel.show(camera.report());
    },
    onState: () => panel.show(camera.report()),
  });
  const panel = createCameraPanel({
    root: document.getElementById('hud'),
    video: camera.video,
    aus: CAMERA_AUS,
    onSwitch: () => (camera.state === 'off' || camera.state === 'error' ? camera.start() : switchOff()),
    onCalibrate: () => camera.calibrate(),
    onToggle: (open) => { if (open) panel.show(camera.report()); ctx.layoutHud?.(); },
  });
  // the button follows the self-view (its size and place change with the window and the C key)
  const follow = () => {
    panel.placeToggle(ctx.renderer.selfViewRect());
    requestAnimationFrame(follow);
  };
  requestAnimationFrame(follow);

  /** Camera off: the face it drove goes back to neutral, here and for the others. */
  function switchOff() {
    camera.stop();
    policy.reset();
    if (drives && (ctx.emotionBar?.current ?? 'neutral') === 'neutral') {
      ctx.world.setSelfEmotion('neutral', performance.now());
      ctx.conn?.sendExpression({ emotion: 0, intensity: 1, aus: {}, balloon: null, label: '' });
    }
    drives = false;
  }

  return {
    report: () => ({ ...camera.report(), panelOpen: panel.isOpen(), drives, sent, lastSent: lastSentAus }),
    stop: switchOff,
    /** for tests (window.cyberspace.debug.camera()): see CameraExpression.setProbe */
    probe: (rect) => camera.setProbe(rect),
    trace: () => camera.trace,
  };
}
