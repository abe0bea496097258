/**
 * A VRM avatar in the room (issue 21, import): the loaded VRM's scene standing where the balloon
 * stands, turned to face the avatar's front (-z; VRM 1.0 avatars face +z, 0.x ones are turned by
 * vrm-load.js), driven every frame from what the built-in face would show
 * (web/render/vrm/vrm-face-driver.js). AvatarView (web/render/avatar-view.js) hides its balloon
 * and calls update() after its face's update.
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

/** One user's VRM body. */
export class VrmBody {
  /**
   * @param {{vrm: import('@pixiv/three-vrm').VRM, scene: THREE.Object3D}} loaded vrm-load.js loadVrm()
   * @param {{mouthJson: object, emotionSet: object}} o mouth.json and the wearer's emotion set
   */
  constructor(loaded, { mouthJson, emotionSet }) {
    this.vrm = loaded.vrm;
    this.object = new THREE.Group();
    this.object.name = 'vrm-avatar';
    this.object.rotation.y = Math.PI;
    this.object.add(loaded.scene);
    cheapenMaterials(loaded.scene);
    this.driver = new VrmFaceDriver(this.vrm, { mouthJson, emotionSet });
    this.lastS = null;
  }

  /**
   * Shows one frame.
   * @param {{aus?: Record<string, number>, mouth?: ArrayLike<number>}|undefined} shown AvatarFace.update's result
   * @param {{gaze?: {yawDeg: number, pitchDeg: number}, nowS: number}} o
   */
  update(shown, { gaze, nowS }) {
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
