/**
 * An avatar's gaze as drawn (issue 19): from where it looks (a point in the world, or a direction
 * relative to its heading, web/world/gaze.js) to the eyeballs' rotation in the face, plus natural
 * saccades; past the eyes' limit (EYE_LIMIT_DEG) the head, the whole balloon, turns by the rest.
 * Eyes move fast (a saccade takes tens of milliseconds), the head slowly.
 * @module web/render/avatar-gaze
 */
import * as THREE from 'three';
import { EYE_LIMIT_DEG } from './face/expression.js';
import { createSaccades } from '../world/gaze.js';

/** Time constants of the eyes' and the head's easing, seconds. */
export const GAZE_EASE_S = Object.freeze({ eyes: 0.03, head: 0.25 });
/** The head turns at most this far (degrees) beyond where the eyes reach. */
export const HEAD_TURN_LIMIT_DEG = Object.freeze({ yaw: 60, pitch: 25 });

const DEG = 180 / Math.PI;
const RAD = Math.PI / 180;

/**
 * Where an avatar looks, for one frame.
 * @typedef {object} AvatarGazeFrame
 * @property {number[]|null} at a point to look at (world, metres): the eyes of the person looked at
 * @property {number} yaw direction relative to the heading when `at` is null, degrees (+ left)
 * @property {number} pitch degrees (+ up)
 */

/** The gaze of one avatar's face: eye rotation and head turn. */
export class AvatarGaze {
  /** @param {number} seed saccade pattern (the user id) */
  constructor(seed) {
    this.saccades = createSaccades({ seed });
    /** Eye rotation, relative to the face, degrees (yawDeg + toward the subject's left), eased. */
    this.eyes = { yawDeg: 0, pitchDeg: 0 };
    /** The same in EYE_STEP_DEG steps: what the face draws. */
    this.drawn = { yawDeg: 0, pitchDeg: 0 };
    /** Head (balloon) turn added to the body's pose, degrees. */
    this.head = { yaw: 0, pitch: 0 };
    /** Eye midpoint and each eye's centre in the body's frame (m), once a face model is attached. */
    this.eyeMid = null;
    this.eyeCentres = null;
    this.lastS = null;
    this.tmp = new THREE.Vector3();
    this.tmpEuler = new THREE.Euler();
    this.tmpQuat = new THREE.Quaternion();
  }

  /**
   * Takes the eye positions of a face placed on the body.
   * @param {THREE.Object3D} faceObject the face's wrapper (child of the body)
   * @param {THREE.Object3D} mesh the face mesh inside it (model millimetres)
   * @param {{centre:number[]}[]} eyes the face model's eyes (face-model.json `eyes`)
   */
  attach(faceObject, mesh, eyes) {
    faceObject.updateMatrix();
    mesh.updateMatrix();
    const toBody = (c) => new THREE.Vector3(c[0], c[1], c[2]).applyMatrix4(mesh.matrix).applyMatrix4(faceObject.matrix);
    this.eyeCentres = eyes.map((e) => toBody(e.centre));
    this.eyeMid = this.eyeCentres.reduce((a, v) => a.add(v), new THREE.Vector3()).multiplyScalar(1 / eyes.length);
  }

  /**
   * Eases the eyes and the head toward the gaze of this frame. Call after the body's pose is set
   * (without the head turn); it adds the head turn to body.rotation.
   * @param {THREE.Object3D} root the avatar (position, heading as rotation.y)
   * @param {THREE.Object3D} body the balloon (pose offset, scale, rotation 'YXZ')
   * @param {AvatarGazeFrame|null|undefined} gaze null: ahead
   * @param {number} nowS
   * @returns {{yawDeg:number, pitchDeg:number}} the eye rotation to draw (face frame)
   */
  update(root, body, gaze, nowS) {
    const dtS = this.lastS === null ? 1 : Math.max(0, Math.min(1, nowS - this.lastS));
    this.lastS = nowS;
    // Body rotation with the current head turn: the face's frame this frame.
    body.rotation.x += this.head.pitch * RAD;
    body.rotation.y += this.head.yaw * RAD;
    const want = this.eyeMid ? this.wanted(root, body, gaze) : { yaw: 0, pitch: 0 };
    // Past the eyes' reach the head turns by the rest (eased), in the face's frame before the turn.
    const root0 = { yaw: want.yaw + this.head.yaw, pitch: want.pitch + this.head.pitch };
    const over = (v, eye, head) => Math.max(-head, Math.min(head, v - Math.max(-eye, Math.min(eye, v))));
    const headTarget = { yaw: over(root0.yaw, EYE_LIMIT_DEG.yaw, HEAD_TURN_LIMIT_DEG.yaw), pitch: over(root0.pitch, EYE_LIMIT_DEG.pitch, HEAD_TURN_LIMIT_DEG.pitch) };
    const kh = 1 - Math.exp(-dtS / GAZE_EASE_S.head);
    const headBefore = { ...this.head };
    this.head.yaw += (headTarget.yaw - this.head.yaw) * kh;
    this.head.pitch += (headTarget.pitch - this.head.pitch) * kh;
    body.rotation.x += (this.head.pitch - headBefore.pitch) * RAD;
    body.rotation.y += (this.head.yaw - headBefore.yaw) * RAD;
    const onFace = Boolean(gaze?.at);
    const s = this.saccades(nowS, onFace);
    const eyeTarget = {
      yawDeg: clamp(want.yaw - (this.head.yaw - headBefore.yaw) + s.yaw, EYE_LIMIT_DEG.yaw),
      pitchDeg: clamp(want.pitch - (this.head.pitch - headBefore.pitch) + s.pitch, EYE_LIMIT_DEG.pitch),
    };
    const ke = 1 - Math.exp(-dtS / GAZE_EASE_S.eyes);
    this.eyes.yawDeg = ease(this.eyes.yawDeg, eyeTarget.yawDeg, ke);
    this.eyes.pitchDeg = ease(this.eyes.pitchDeg, eyeTarget.pitchDeg, ke);
    // Drawn in steps of EYE_STEP_DEG: a still gaze leaves the face's deformation untouched (the CPU
    // path re-sums the fields only when an influence changes, ~12 us per avatar).
    this.drawn.yawDeg = Math.round(this.eyes.yawDeg / EYE_STEP_DEG) * EYE_STEP_DEG;
    this.drawn.pitchDeg = Math.round(this.eyes.pitchDeg / EYE_STEP_DEG) * EYE_STEP_DEG;
    return this.drawn;
  }

  /**
   * The gaze direction in the face's frame (degrees: yaw + toward the subject's left, pitch + up),
   * unclamped.
   */
  wanted(root, body, gaze) {
    const d = this.tmp;
    if (gaze?.at) {
      this.eyeWorld(root, body, d);
      d.set(gaze.at[0] - d.x, gaze.at[1] - d.y, gaze.at[2] - d.z);
      // world -> root (heading) frame
      d.applyAxisAngle(Y_AXIS, -root.rotation.y);
    } else {
      const y = (gaze?.yaw ?? 0) * RAD;
      const p = (gaze?.pitch ?? 0) * RAD;
      d.set(-Math.sin(y) * Math.cos(p), Math.sin(p), -Math.cos(y) * Math.cos(p));
    }
    // root -> body frame (the balloon's pose and head turn)
    d.applyQuaternion(this.tmpQuat.setFromEuler(body.rotation).invert());
    // body -> face: the face looks along -z of the body, its x toward the subject's left is the body's -x
    const fx = -d.x;
    const fz = -d.z;
    return { yaw: Math.atan2(fx, fz) * DEG, pitch: Math.atan2(d.y, Math.hypot(fx, fz)) * DEG };
  }

  /**
   * The eye midpoint in the world (m), from the avatar's transforms as set this frame.
   * @param {THREE.Object3D} root @param {THREE.Object3D} body @param {THREE.Vector3} out
   * @param {THREE.Vector3} [local=this.eyeMid] a point in the body's frame
   */
  eyeWorld(root, body, out, local = this.eyeMid) {
    return out.copy(local).multiply(body.scale).applyEuler(body.rotation).add(body.position)
      .multiply(root.scale).applyEuler(root.rotation).add(root.position);
  }

  /**
   * Where the drawn eyes point, as a world direction (unit vector).
   * @param {THREE.Object3D} root @param {THREE.Object3D} body @param {THREE.Vector3} out
   */
  eyeDirectionWorld(root, body, out) {
    const y = this.drawn.yawDeg * RAD;
    const p = this.drawn.pitchDeg * RAD;
    // face frame -> body frame (x and z flip), then the body's and the root's rotation
    out.set(-Math.sin(y) * Math.cos(p), Math.sin(p), -Math.cos(y) * Math.cos(p));
    return out.applyEuler(body.rotation).applyEuler(root.rotation);
  }
}

const Y_AXIS = new THREE.Vector3(0, 1, 0);

/** Eye rotation is drawn in steps this fine (degrees; a 12 mm eyeball's pupil moves 0.02 mm). */
export const EYE_STEP_DEG = 0.1;

/** One easing step from `v` toward `to` by the share `k`, landing on `to` once within 0.01. */
function ease(v, to, k) {
  const next = v + (to - v) * k;
  return Math.abs(to - next) < 0.01 ? to : next;
}

function clamp(v, m) {
  return Math.max(-m, Math.min(m, v));
}
