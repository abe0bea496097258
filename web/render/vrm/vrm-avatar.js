/**
 * A VRM avatar in the room (issue 21, import): the loaded VRM's scene standing where the balloon
 * stands, turned to face the avatar's front (-z; VRM 1.0 avatars face +z, 0.x ones are turned by
 * vrm-load.js), driven every frame from what the built-in face would show
 * (web/render/vrm/vrm-face-driver.js). AvatarView (web/render/avatar-view.js) hides its balloon
 * and calls update() after its face's update, and gives it the balloon's reactions: the body's
 * pose (swelling, bouncing, sway, tilt and the head turn past the eyes' reach, about the balloon's
 * centre) with setPose(), and the emotion's tint with setTint(). Spring bones (VRMC_springBone)
 * run in `vrm.update`, from the pose they find once the avatar stands in the room.
 * @module web/render/vrm/vrm-avatar
 */
import * as THREE from 'three';
import { VRMUtils } from '@pixiv/three-vrm';
import { VrmFaceDriver } from './vrm-face-driver.js';

/**
 * glTF PBR materials (MeshStandardMaterial: our own exports, most non-VRoid files) become Lambert,
 * as the room's faces are: per pixel they cost a fraction on software WebGL, and a room draws many
 * avatars. MToon and unlit materials are left as the file has them.
 * @param {THREE.Object3D} root
 */
function cheapenMaterials(root) {
  const swap = (m) => {
    if (!m?.isMeshStandardMaterial) return m;
    const lambert = new THREE.MeshLambertMaterial({
      name: m.name, color: m.color, map: m.map, vertexColors: m.vertexColors, side: m.side,
      transparent: m.transparent, opacity: m.opacity, alphaTest: m.alphaTest,
      emissive: m.emissive, emissiveMap: m.emissiveMap, emissiveIntensity: m.emissiveIntensity,
    });
    m.dispose();
    return lambert;
  };
  root.traverse((o) => {
    if (!o.isMesh) return;
    o.material = Array.isArray(o.material) ? o.material.map(swap) : swap(o.material);
  });
}

/** The material name of the balloon body in our own exports (web/render/vrm/vrm-scene.js NODE.body). */
export const BALLOON_MATERIAL = 'body';

/**
 * Every material of a scene that has a colour (Lambert, MToon's lit colour, unlit), with that
 * colour as the file has it, once each.
 * @param {THREE.Object3D} root
 * @returns {{material: THREE.Material & {color: THREE.Color}, base: THREE.Color, balloon: boolean}[]}
 */
function tintable(root) {
  const seen = new Set();
  const out = [];
  root.traverse((o) => {
    if (!o.isMesh) return;
    for (const m of Array.isArray(o.material) ? o.material : [o.material]) {
      if (!m || seen.has(m) || !m.color?.isColor) continue;
      seen.add(m);
      out.push({ material: m, base: m.color.clone(), balloon: m.name === BALLOON_MATERIAL });
    }
  });
  return out;
}

/** One user's VRM body. */
export class VrmBody {
  /**
   * @param {{vrm: import('@pixiv/three-vrm').VRM, scene: THREE.Object3D}} loaded vrm-load.js loadVrm()
   * @param {{mouthJson: object, emotionSet: object}} o mouth.json and the wearer's emotion set
   */
  constructor(loaded, { mouthJson, emotionSet }) {
    this.vrm = loaded.vrm;
    /** Stands on the avatar's feet (AvatarView adds it to its root). */
    this.object = new THREE.Group();
    this.object.name = 'vrm-avatar';
    /** Takes the balloon body's pose (setPose): its origin is the balloon's centre. */
    this.pivot = new THREE.Group();
    this.pivot.name = 'vrm-pose';
    /** The VRM's scene, turned to the avatar's front and hung from the pivot at its feet. */
    this.turn = new THREE.Group();
    this.turn.rotation.y = Math.PI;
    this.turn.add(loaded.scene);
    this.pivot.add(this.turn);
    this.object.add(this.pivot);
    cheapenMaterials(loaded.scene);
    this.tints = tintable(loaded.scene);
    /** The tint last applied: r, g, b, amount. */
    this.tintShown = [1, 1, 1, 0];
    this.tmpTint = new THREE.Color();
    this.tmpColour = new THREE.Color();
    this.driver = new VrmFaceDriver(this.vrm, { mouthJson, emotionSet });
    this.lastS = null;
    /** Spring bone joints of the file (0: none). */
    this.springJoints = this.vrm.springBoneManager?.joints?.size ?? 0;
  }

  /**
   * Takes the balloon body's pose: its position (the balloon's centre above the feet plus the
   * reaction's offset), rotation and scale, as AvatarView sets them on its balloon.
   * @param {THREE.Object3D} body the balloon body (web/render/avatar-view.js) after this frame's pose
   * @param {number} centreY the balloon's centre above the feet at rest (m)
   */
  setPose(body, centreY) {
    this.pivot.position.copy(body.position);
    this.pivot.quaternion.copy(body.quaternion);
    this.pivot.scale.copy(body.scale);
    this.turn.position.y = -centreY;
  }

  /**
   * Blends the colours toward an emotion's tint as AvatarView tints the balloon (its colour toward
   * the tint by `amount`) and its face (the texture times white-toward-tint by 0.6 x `amount`): our
   * exports' balloon body as the balloon, every other material as the face.
   * @param {number[]} rgb 0..1
   * @param {number} amount 0..1
   */
  setTint(rgb, amount) {
    // unchanged (no reaction, or one that has risen): nothing to do, nothing allocated
    const last = this.tintShown;
    const a = amount > 0 ? amount : 0;
    if (a === last[3] && (a === 0 || (rgb[0] === last[0] && rgb[1] === last[1] && rgb[2] === last[2]))) return;
    last[0] = rgb[0]; last[1] = rgb[1]; last[2] = rgb[2]; last[3] = a;
    const tint = this.tmpColour.setRGB(rgb[0], rgb[1], rgb[2]);
    for (const t of this.tints) {
      const c = t.material.color.copy(t.base);
      if (a === 0) continue;
      if (t.balloon) c.lerp(tint, a); // as the balloon's colour
      else c.multiply(this.tmpTint.setRGB(1, 1, 1).lerp(tint, a * 0.6)); // as the face's
    }
  }

  /**
   * The balloon's speaking glow on our exports' balloon body (other VRMs show the speaking badge only).
   * @param {THREE.Color} colour emissive colour (black: none)
   */
  setGlow(colour) {
    for (const t of this.tints) if (t.balloon && t.material.emissive?.isColor) t.material.emissive.copy(colour);
  }

  /**
   * Shows one frame.
   * @param {{aus?: Record<string, number>, mouth?: ArrayLike<number>}|undefined} shown AvatarFace.update's result
   * @param {{gaze?: {yawDeg: number, pitchDeg: number}, nowS: number}} o
   */
  update(shown, { gaze, nowS }) {
    if (this.lastS === null && this.springJoints) {
      // The joints' tails were taken where the file was parsed (at the origin): take them again
      // where the avatar stands, or the first frames would swing every strand across the room.
      this.object.updateWorldMatrix(true, true);
      this.vrm.springBoneManager.reset();
    }
    const dtS = this.lastS === null ? 0 : Math.min(0.1, Math.max(0, nowS - this.lastS));
    this.lastS = nowS;
    this.driver.update(shown ?? {}, { gaze, dtS });
  }

  /** The expression weights set last frame (for window.cyberspace.state()). */
  weights() {
    return this.driver.weights;
  }

  /** Frees geometry, materials and textures. */
  dispose() {
    this.object.removeFromParent();
    VRMUtils.deepDispose(this.vrm.scene);
  }
}
