/**
 * The AU editor's 3D preview (web/editor/editor.js): the face on a small balloon under an orbit
 * camera, or the whole avatar as others see it, swelling, turning and tinting with the balloon
 * reaction. The page sets the expression on `avatar` and calls render() each frame.
 * @module web/render/face/editor-viewport
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { createFaceAvatar } from './face-avatar.js';
import { createFaceTexture } from './face-texture.js';
import { createFaceStage } from './face-preview.js';
import { placeFaceOnBalloon } from './balloon-face.js';

/** The editor's preview: renderer, orbit camera, balloon and face. */
export class EditorViewport {
  /** @param {HTMLElement} host element the canvas goes into; the canvas follows its size */
  constructor(host) {
    /** The three.js namespace, for callers that build textures (loadProfileFaceParts). */
    this.THREE = THREE;
    /** @type {import('./face-avatar.js').FaceAvatar|null} */
    this.avatar = null;
    this.host = host;
    this.renderer = new THREE.WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(Math.min(2, devicePixelRatio));
    host.appendChild(this.renderer.domElement);
    const { scene, camera } = createFaceStage({ aspect: 1 });
    camera.position.set(0, -0.06, 0.95);
    this.controls = new OrbitControls(camera, this.renderer.domElement);
    this.controls.target.set(0, -0.06, 0);
    this.controls.update();
    this.rig = new THREE.Group();
    scene.add(this.rig);
    this.balloonMat = new THREE.MeshLambertMaterial({ color: 0xf0f0f0 });
    this.balloon = new THREE.Mesh(new THREE.SphereGeometry(0.13, 32, 24), this.balloonMat);
    this.balloon.position.set(0, -0.2, -0.07);
    this.rig.add(this.balloon);
    Object.assign(this, { scene, camera });
    const resize = () => {
      const w = host.clientWidth; const h = host.clientHeight;
      this.renderer.setSize(w, h, false);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    };
    addEventListener('resize', resize);
    resize();
  }

  /**
   * Creates the face avatar: the standard face, or a profile's (loadProfileFaceParts result: its
   * texture, or its cartoon style, and for a photo its positions, uvs and fields).
   * @param {{model: object, mouth: object, fields: object}} face loadStandardFace() result
   * @param {object|null} [own] loadProfileFaceParts() result
   * @returns {import('./face-avatar.js').FaceAvatar}
   */
  showFace(face, own = null) {
    const { model, mouth } = face;
    this.model = model;
    this.texture = own?.texture ?? createFaceTexture(THREE, model, { style: own?.style ?? 'neutral' });
    const avatar = createFaceAvatar({
      model, fields: own?.fields ?? face.fields, mouth, texture: this.texture, shading: 'standard',
      positions: own?.positions ?? undefined, uvs: own?.uvs ?? undefined,
    });
    this.rig.add(avatar.object);
    this.faceHome = { position: avatar.object.position.clone(), scale: avatar.object.scale.clone(), rotation: avatar.object.rotation.clone() };
    this.avatar = avatar;
    return avatar;
  }

  /**
   * Two views: the face at life size over a small balloon, or the whole avatar as others see it.
   * @param {'face'|'avatar'} view
   */
  setView(view) {
    const { balloon, avatar, camera, controls } = this;
    if (view === 'avatar') {
      balloon.scale.set(0.55 / 0.13 * 0.92, 0.55 / 0.13 * 1.08, 0.55 / 0.13 * 0.92);
      balloon.position.set(0, 0, 0);
      placeFaceOnBalloon(avatar.object, { radiusM: 0.55, scale: [0.92, 1.08, 0.92], front: '+z' });
      camera.position.set(0, 0.1, 4.4);
      controls.target.set(0, 0, 0);
    } else {
      balloon.scale.setScalar(1);
      balloon.position.set(0, -0.2, -0.07);
      avatar.object.position.copy(this.faceHome.position);
      avatar.object.scale.copy(this.faceHome.scale);
      avatar.object.rotation.copy(this.faceHome.rotation);
      camera.position.set(0, -0.06, 0.95);
      controls.target.set(0, -0.06, 0);
    }
    controls.update();
  }

  /**
   * Paints the face in another style (the previous texture is disposed).
   * @param {string} style one of FACE_TEXTURE_STYLES
   */
  setStyle(style) {
    const old = this.texture;
    this.texture = createFaceTexture(THREE, this.model, { style });
    this.avatar.setTexture(this.texture);
    old.dispose();
  }

  /**
   * Draws a frame with the balloon reaction applied: the whole body swells, face included, as on
   * the room's avatars.
   * @param {{scale: number, offsetX: number, offsetY: number, pitchRad: number, yawRad: number,
   *   rollRad: number, tint: number[], tintAmount: number}} pose balloonPose() result
   */
  render(pose) {
    const { rig } = this;
    rig.scale.setScalar(pose.scale);
    rig.position.set(pose.offsetX, pose.offsetY, 0);
    rig.rotation.set(pose.pitchRad, pose.yawRad, pose.rollRad);
    this.balloonMat.color.setRGB(1, 1, 1).lerp(new THREE.Color().setRGB(...pose.tint), pose.tintAmount);
    this.avatar.setTint(pose.tint, pose.tintAmount * 0.6);
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }
}
