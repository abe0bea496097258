/**
 * The three.js scene of an exported avatar (issue 21): the user's face mesh with its photo or
 * painted texture, teeth, tongue and mouth cavity, one morph target per expression
 * (web/vrm/vrm-expressions.js), the two eyeballs on eye bones, on the balloon body or a plain head,
 * and the bones of a VRM humanoid (hips to head, arms and legs as empty nodes). Everything is in
 * metres in VRM 1.0's frame: y up, the avatar looking along +z, its left at +x (the face model's
 * own frame, so the face is only scaled and moved). No node is rotated or scaled: positions are
 * baked, nodes only translate (VRM's rest pose).
 * @module web/render/vrm/vrm-scene
 */
import * as THREE from 'three';
import { placeFaceOnBalloon } from '../face/balloon-face.js';
import { bakeExpression } from '../../vrm/vrm-expressions.js';

/** The balloon body as on the room's avatars (web/render/avatar-view.js): radius, axis scales, centre height (m). */
export const BALLOON = Object.freeze({ radiusM: 0.55, scale: [0.92, 1.08, 0.92], centreY: 1.35 });
/** The plain head: an ellipsoid sized so that the face is life size (model mm = 1 mm). */
export const PLAIN_HEAD = Object.freeze({ radiusM: 0.1295, scale: [0.8, 1.1, 0.85], heightShare: 0.62, centreY: 1.62 });
/** Eye bones turn at most this far (the room's gaze limits, web/render/face/expression.js gazeAt). */
export const EYE_MAX_YAW_DEG = 30;
export const EYE_MAX_PITCH_DEG = 20;
/** Default balloon colour ('#rrggbb') when the user's look is unknown. */
export const DEFAULT_BALLOON_COLOUR = '#e0584a';

/** Node names, for web/vrm/vrm-meta.js buildVrmExtension. */
export const NODE = Object.freeze({ face: 'face', eyeL: 'eyeball_l', eyeR: 'eyeball_r', body: 'body', knot: 'knot', string: 'string' });

const MATERIAL_OF_PART = { face: 0, teeth: 1, mouth: 2 };

/**
 * World positions (m) of the humanoid bones for a body whose head bone sits at `headY`.
 * The balloon's head bone is at the balloon's bottom (where a neck would be), so tilting the head
 * tilts the balloon about its knot.
 */
function skeleton(body) {
  const h = body === 'balloon' ? BALLOON.centreY - BALLOON.radiusM * BALLOON.scale[1] + 0.03 : 1.5;
  const s = h / 1.5; // a shorter body under the balloon
  return {
    hips: [0, 0.95 * s, 0], spine: [0, 1.08 * s, 0], chest: [0, 1.24 * s, 0], neck: [0, 1.42 * s, 0], head: [0, h, 0],
    leftUpperLeg: [0.09, 0.9 * s, 0], leftLowerLeg: [0.09, 0.5 * s, 0], leftFoot: [0.09, 0.08 * s, 0],
    rightUpperLeg: [-0.09, 0.9 * s, 0], rightLowerLeg: [-0.09, 0.5 * s, 0], rightFoot: [-0.09, 0.08 * s, 0],
    leftUpperArm: [0.18, 1.36 * s, 0], leftLowerArm: [0.45, 1.36 * s, 0], leftHand: [0.7, 1.36 * s, 0],
    rightUpperArm: [-0.18, 1.36 * s, 0], rightLowerArm: [-0.45, 1.36 * s, 0], rightHand: [-0.7, 1.36 * s, 0],
  };
}
const PARENT = {
  hips: null, spine: 'hips', chest: 'spine', neck: 'chest', head: 'neck',
  leftUpperLeg: 'hips', leftLowerLeg: 'leftUpperLeg', leftFoot: 'leftLowerLeg',
  rightUpperLeg: 'hips', rightLowerLeg: 'rightUpperLeg', rightFoot: 'rightLowerLeg',
  leftUpperArm: 'chest', leftLowerArm: 'leftUpperArm', leftHand: 'leftLowerArm',
  rightUpperArm: 'chest', rightLowerArm: 'rightUpperArm', rightHand: 'rightLowerArm',
};

/** Mean of a part's vertices (mm). */
function partMean(positions, part) {
  const m = [0, 0, 0];
  for (let v = part.vertexStart; v < part.vertexStart + part.vertexCount; v++) for (let k = 0; k < 3; k++) m[k] += positions[v * 3 + k] / part.vertexCount;
  return m;
}

/**
 * The average colour of a texture around some uv points (v up), for the plain head's skin.
 * @param {CanvasImageSource & {width: number, height: number}} image
 * @param {number[][]} uvPoints
 * @returns {THREE.Color}
 */
function sampleColour(image, uvPoints) {
  const c = document.createElement('canvas');
  c.width = 8; c.height = 8;
  const g = c.getContext('2d', { willReadFrequently: true });
  const sum = [0, 0, 0];
  for (const [u, v] of uvPoints) {
    g.drawImage(image, Math.max(0, u * image.width - 4), Math.max(0, (1 - v) * image.height - 4), 8, 8, 0, 0, 8, 8);
    const d = g.getImageData(0, 0, 8, 8).data;
    for (let i = 0; i < d.length; i += 4) for (let k = 0; k < 3; k++) sum[k] += d[i + k] / (255 * 64 * uvPoints.length);
  }
  return new THREE.Color().setRGB(sum[0], sum[1], sum[2], THREE.SRGBColorSpace);
}

/**
 * @typedef {object} VrmSceneParts
 * @property {object} model static/models/face-model.json
 * @property {object} fields computeFaceFields() for `positions`
 * @property {ArrayLike<number>} positions the face's rest positions (mm, every model vertex)
 * @property {ArrayLike<number>} uvs texture coordinates (v up, three.js)
 * @property {CanvasImageSource & {width: number, height: number}} image the face texture (photo or painted)
 */

/**
 * Builds the scene to export.
 * @param {VrmSceneParts & {
 *   expressions: import('../../vrm/vrm-expressions.js').VrmExpressionDef[],
 *   body?: 'balloon'|'head', balloonColour?: string,
 * }} o
 * @returns {{scene: THREE.Scene, bones: Record<string, string>, headMeshNodes: string[],
 *   lookAtOffset: number[], faceVertexCount: number, eyeVertexCount: number, targetNames: string[],
 *   dispose: () => void}}
 *   bones: humanoid bone -> node name; lookAtOffset: between the eyes, from the head bone (m)
 */
export function buildVrmScene({ model, fields, positions, uvs, image, expressions, body = 'balloon', balloonColour = DEFAULT_BALLOON_COLOUR }) {
  const disposables = [];
  const own = (x) => { disposables.push(x); return x; };
  // Where the face goes: the same placement as on the room's balloons, front +z.
  const place = new THREE.Object3D();
  const shape = body === 'balloon' ? BALLOON : PLAIN_HEAD;
  const { metresPerMm } = placeFaceOnBalloon(place, { radiusM: shape.radiusM, scale: shape.scale, heightShare: shape.heightShare ?? 0.5, front: '+z', standardHeightMm: model.rig.standardSize.heightMm });
  const bonesAt = skeleton(body);
  const head = bonesAt.head;
  const centre = [0, shape.centreY - head[1], 0]; // the balloon's (head's) centre, head-local
  const faceOrigin = [centre[0] + place.position.x, centre[1] + place.position.y, centre[2] + place.position.z];
  const toHead = (v, out, k) => { for (let a = 0; a < 3; a++) out[k * 3 + a] = faceOrigin[a] + positions[v * 3 + a] * metresPerMm; };

  // Bones: nodes named after the bone, translated from their parent.
  const nodes = {};
  for (const [bone, at] of Object.entries(bonesAt)) {
    const n = new THREE.Object3D();
    n.name = bone;
    const p = PARENT[bone] ? bonesAt[PARENT[bone]] : [0, 0, 0];
    n.position.set(at[0] - p[0], at[1] - p[1], at[2] - p[2]);
    nodes[bone] = n;
  }
  for (const [bone, parent] of Object.entries(PARENT)) if (parent) nodes[parent].add(nodes[bone]);

  // The face mesh: every part but the eyeballs, in the model's triangle order.
  const parts = model.parts.filter((p) => p.material !== 'eye');
  const vertices = [];
  for (const p of parts) for (let v = p.vertexStart; v < p.vertexStart + p.vertexCount; v++) vertices.push(v);
  const remap = new Map(vertices.map((v, k) => [v, k]));
  const pos = new Float32Array(vertices.length * 3);
  const uv = new Float32Array(vertices.length * 2);
  const col = new Float32Array(vertices.length * 3);
  vertices.forEach((v, k) => {
    toHead(v, pos, k);
    // glTF's v runs down the image: flip, and store the image upright (flipY false)
    uv[k * 2] = uvs[v * 2];
    uv[k * 2 + 1] = 1 - uvs[v * 2 + 1];
    for (let a = 0; a < 3; a++) col[k * 3 + a] = model.colors[v * 3 + a];
  });
  const index = [];
  const geometry = own(new THREE.BufferGeometry());
  for (const p of parts) {
    const start = index.length;
    for (let t = p.triangleStart * 3; t < (p.triangleStart + p.triangleCount) * 3; t++) index.push(remap.get(model.triangles[t]));
    const material = MATERIAL_OF_PART[p.material];
    const last = geometry.groups[geometry.groups.length - 1];
    if (last && last.materialIndex === material && last.start + last.count === start) last.count += index.length - start;
    else geometry.addGroup(start, index.length - start, material);
  }
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  geometry.setAttribute('uv', new THREE.Float32BufferAttribute(uv, 2));
  geometry.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
  geometry.setIndex(index);
  geometry.computeVertexNormals();
  const targetNames = [];
  geometry.morphAttributes.position = [];
  for (const def of expressions) {
    if (def.empty) continue;
    const mm = bakeExpression(def, { fields, vertices, positions });
    for (let i = 0; i < mm.length; i++) mm[i] *= metresPerMm;
    const a = new THREE.Float32BufferAttribute(mm, 3);
    a.name = def.name;
    geometry.morphAttributes.position.push(a);
    targetNames.push(def.name);
  }
  geometry.morphTargetsRelative = true;

  const texture = own(new THREE.CanvasTexture(image));
  texture.flipY = false;
  texture.colorSpace = THREE.SRGBColorSpace;
  texture.userData.mimeType = 'image/jpeg';
  const faceMat = own(new THREE.MeshStandardMaterial({ name: 'face', map: texture, roughness: 0.72, metalness: 0 }));
  const teethMat = own(new THREE.MeshStandardMaterial({ name: 'teeth', vertexColors: true, side: THREE.DoubleSide, roughness: 0.45, metalness: 0 }));
  const mouthMat = own(new THREE.MeshStandardMaterial({ name: 'mouth', vertexColors: true, side: THREE.DoubleSide, roughness: 0.9, metalness: 0 }));
  const face = new THREE.Mesh(geometry, [faceMat, teethMat, mouthMat]);
  face.name = NODE.face;
  face.updateMorphTargets();
  nodes.head.add(face);

  // The eyeballs: one mesh each under its eye bone, at the eyeball's centre.
  const eyeMat = own(new THREE.MeshStandardMaterial({ name: 'eye', vertexColors: true, roughness: 0.25, metalness: 0 }));
  const eyeCentres = {};
  let eyeVertexCount = 0;
  for (const eye of model.eyes) {
    const part = model.parts.find((p) => p.name === eye.part);
    const std = partMean(model.positions, part);
    const mine = partMean(positions, part);
    const c = eye.centre.map((x, a) => faceOrigin[a] + (x + mine[a] - std[a]) * metresPerMm);
    const bone = eye.centre[0] > 0 ? 'leftEye' : 'rightEye';
    eyeCentres[bone] = c;
    const g = own(new THREE.BufferGeometry());
    const p3 = new Float32Array(part.vertexCount * 3);
    const c3 = new Float32Array(part.vertexCount * 3);
    for (let k = 0; k < part.vertexCount; k++) {
      const v = part.vertexStart + k;
      for (let a = 0; a < 3; a++) {
        p3[k * 3 + a] = faceOrigin[a] + positions[v * 3 + a] * metresPerMm - c[a];
        c3[k * 3 + a] = model.colors[v * 3 + a];
      }
    }
    const idx = [];
    for (let t = part.triangleStart * 3; t < (part.triangleStart + part.triangleCount) * 3; t++) idx.push(model.triangles[t] - part.vertexStart);
    g.setAttribute('position', new THREE.Float32BufferAttribute(p3, 3));
    g.setAttribute('color', new THREE.Float32BufferAttribute(c3, 3));
    g.setIndex(idx);
    g.computeVertexNormals();
    const eyeBone = new THREE.Object3D();
    eyeBone.name = bone;
    eyeBone.position.set(...c);
    const mesh = new THREE.Mesh(g, eyeMat);
    mesh.name = bone === 'leftEye' ? NODE.eyeL : NODE.eyeR;
    eyeBone.add(mesh);
    nodes.head.add(eyeBone);
    nodes[bone] = eyeBone;
    eyeVertexCount = part.vertexCount;
  }

  // The body: the balloon with its knot and string, or a skin-coloured head behind the face.
  const bodyColour = body === 'balloon'
    ? new THREE.Color(balloonColour)
    : sampleColour(image, [151, 9, 199].map((v) => [uvs[v * 2], uvs[v * 2 + 1]])); // forehead, between the brows, chin (no blush there)
  const bodyMat = own(new THREE.MeshStandardMaterial({ name: NODE.body, color: bodyColour, roughness: body === 'balloon' ? 0.35 : 0.8, metalness: 0 }));
  const sphere = own(new THREE.SphereGeometry(shape.radiusM, 40, 28).scale(...shape.scale).translate(...centre));
  const bodyMesh = new THREE.Mesh(sphere, bodyMat);
  bodyMesh.name = NODE.body;
  nodes.head.add(bodyMesh);
  const headMeshNodes = [NODE.face, NODE.eyeL, NODE.eyeR, NODE.body];
  if (body === 'balloon') {
    const bottom = centre[1] - BALLOON.radiusM * BALLOON.scale[1];
    const knot = new THREE.Mesh(own(new THREE.ConeGeometry(0.07, 0.12, 12).translate(0, bottom - 0.03, 0)), bodyMat);
    knot.name = NODE.knot;
    const string = new THREE.Mesh(own(new THREE.CylinderGeometry(0.008, 0.008, 0.75, 4).translate(0, bottom - 0.45, 0)), bodyMat);
    string.name = NODE.string;
    nodes.head.add(knot, string);
  }

  const scene = new THREE.Scene();
  scene.name = 'avatar';
  scene.add(nodes.hips);
  const bones = Object.fromEntries([...Object.keys(PARENT), 'leftEye', 'rightEye'].map((b) => [b, b]));
  const mid = [0, 1, 2].map((a) => (eyeCentres.leftEye[a] + eyeCentres.rightEye[a]) / 2);
  return {
    scene, bones, headMeshNodes, lookAtOffset: mid, faceVertexCount: vertices.length, eyeVertexCount, targetNames, metresPerMm,
    dispose() { for (const d of disposables) d.dispose(); },
  };
}
