/**
 * A face on a balloon body under the room's sky colours, seen from in front: the three.js side of
 * the profile viewer (web/fit/view-main.js), which draws a profile the way a peer does.
 * @module web/render/face/balloon-stage
 */
import * as THREE from 'three';
import { preferredDeform } from './face-avatar.js';
import { placeFaceOnBalloon } from './balloon-face.js';

/** The balloon body's radius (m) and its axis scales, as on the room's avatars. */
const BODY = { radiusM: 0.55, scale: [0.92, 1.08, 0.92] };

/** Renderer, lights, camera and the balloon body; the face is added with show(). */
export class BalloonStage {
  /** @param {HTMLElement} host element the canvas goes into (its size, else 640 x 640) */
  constructor(host) {
    /** The three.js namespace, for callers that build textures (createProfileFaceAvatar). */
    this.THREE = THREE;
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setSize(host.clientWidth || 640, host.clientHeight || 640);
    host.appendChild(renderer.domElement);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x9cc7ee);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, 2, 3);
    scene.add(sun);
    const camera = new THREE.PerspectiveCamera(35, renderer.domElement.width / renderer.domElement.height, 0.1, 50);
    camera.position.set(0, 0.05, 2.6);
    const body = new THREE.Mesh(new THREE.SphereGeometry(BODY.radiusM, 40, 28), new THREE.MeshLambertMaterial({ color: 0xf0b070 }));
    body.scale.set(...BODY.scale);
    scene.add(body);
    Object.assign(this, { renderer, scene, camera, body });
    /** The deformation path for faces drawn here (preferredDeform of this renderer). */
    this.deform = preferredDeform(renderer);
  }

  /** @param {string} colour the balloon body's colour, '#rrggbb' */
  setBodyColour(colour) {
    this.body.material.color.set(colour);
  }

  /**
   * Puts a face avatar on the balloon's front.
   * @param {import('./face-avatar.js').FaceAvatar} avatar
   */
  show(avatar) {
    placeFaceOnBalloon(avatar.object, { radiusM: BODY.radiusM, scale: BODY.scale, front: '+z' });
    this.scene.add(avatar.object);
  }

  /**
   * Renders every animation frame, after `onFrame` (where the caller sets the expression).
   * @param {() => void} onFrame
   */
  start(onFrame) {
    this.renderer.setAnimationLoop(() => {
      onFrame();
      this.renderer.render(this.scene, this.camera);
    });
  }
}
