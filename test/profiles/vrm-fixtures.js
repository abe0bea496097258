// Small VRM files built in code for the tests (test/profiles/vrm-upload.test.js, e2e/vrm-export.test.js).
import { buildGlb, parseGlb } from '../../protocol/glb.js';
import { makePng } from './fixtures.js';

/**
 * A small VRM 1.0 file: one triangle mesh of `vertices` vertices (stored, or only claimed when
 * `claimVertices` is set: an accessor without data), the given embedded images.
 */
export function makeVrm({ vertices = 3, claimVertices = null, images = [makePng(64, 64)], vrm = true, imageUri = null, bufferUri = null } = {}) {
  const positions = new Float32Array(vertices * 3).map((_, i) => (i % 7) / 7);
  const parts = [new Uint8Array(positions.buffer)];
  const json = {
    asset: { version: '2.0' },
    buffers: [{ byteLength: 0, ...(bufferUri ? { uri: bufferUri } : {}) }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: positions.byteLength }],
    accessors: [claimVertices
      ? { componentType: 5126, type: 'VEC3', count: claimVertices }
      : { bufferView: 0, componentType: 5126, type: 'VEC3', count: vertices, min: [0, 0, 0], max: [1, 1, 1] }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }],
    nodes: [{ name: 'head', mesh: 0 }],
    scenes: [{ nodes: [0] }],
    images: [],
    ...(vrm ? { extensions: { VRMC_vrm: { specVersion: '1.0', meta: { name: 'Test avatar', authors: ['t'], licenseUrl: 'https://vrm.dev/licenses/1.0/' }, humanoid: { humanBones: { head: { node: 0 } } } } }, extensionsUsed: ['VRMC_vrm'] } : {}),
  };
  let offset = positions.byteLength;
  for (const img of images) {
    const pad = (4 - (offset % 4)) % 4;
    parts.push(new Uint8Array(pad));
    offset += pad;
    json.bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: img.byteLength });
    json.images.push({ mimeType: 'image/png', bufferView: json.bufferViews.length - 1 });
    parts.push(new Uint8Array(img));
    offset += img.byteLength;
  }
  if (imageUri) json.images.push({ uri: imageUri });
  const bin = new Uint8Array(offset);
  let at = 0;
  for (const p of parts) { bin.set(p, at); at += p.byteLength; }
  return buildGlb(json, bin);
}


/**
 * Our own export (the balloon) with spring bones added (VRMC_springBone 1.0), as a file from
 * another app would carry them for hair or clothes: the balloon's string hangs from a joint at
 * the knot (its tip 0.75 m below), and `chains` strands of `jointsPerChain` empty joints hang
 * down the balloon's back, kept out of it by a sphere collider on the head. Nothing else of the
 * file changes (the binary chunk is the same). For the render bench and the room's e2e.
 * @param {Uint8Array} glb an exported VRM (web/render/vrm/vrm-export.js, body balloon)
 * @param {{chains?: number, jointsPerChain?: number}} [o]
 * @returns {{glb: Uint8Array, joints: number, stringJoint: string}} joints: every joint node
 *   (tips included); stringJoint: the name of the string's joint node
 */
export function addSpringBones(glb, { chains = 8, jointsPerChain = 8 } = {}) {
  const { json, bin } = parseGlb(glb);
  const vrm = json.extensions?.VRMC_vrm;
  const head = vrm?.humanoid?.humanBones?.head?.node;
  const stringNode = json.nodes.findIndex((n) => n.name === 'string');
  if (head === undefined || stringNode < 0) throw new Error('addSpringBones: an exported balloon VRM (head bone, string node) is needed');
  // head-local: the head bone sits 0.03 m above the balloon's bottom, whose centre is 0.564 m up
  const centre = [0, 0.564, 0];
  const node = (n) => { json.nodes.push(n); return json.nodes.length - 1; };
  const headNode = json.nodes[head];
  headNode.children = headNode.children.filter((c) => c !== stringNode);
  const stringAt = [0, -0.105, 0];
  const stringTip = node({ name: 'string_tip', translation: [0, -0.75, 0] });
  const stringJoint = node({ name: 'string_joint', translation: stringAt, children: [stringNode, stringTip] });
  json.nodes[stringNode].translation = stringAt.map((v) => -v);
  headNode.children.push(stringJoint);
  const springs = [{
    name: 'string',
    joints: [stringJoint, stringTip].map((n) => ({ node: n, hitRadius: 0.01, stiffness: 0.3, gravityPower: 1, gravityDir: [0, -1, 0], dragForce: 0.3 })),
  }];
  let joints = 2;
  for (let k = 0; k < chains; k++) {
    const a = Math.PI * (k + 0.5) / chains; // round the back (the avatar looks along +z)
    const start = [centre[0] + 0.42 * Math.cos(a), centre[1] + 0.42, centre[2] - 0.42 * Math.sin(a)];
    const ids = [];
    let parent = headNode;
    for (let j = 0; j < jointsPerChain; j++) {
      const id = node({ name: `strand${k}_${j}`, translation: j === 0 ? start : [0, -0.07, -0.01] });
      (parent.children ??= []).push(id);
      parent = json.nodes[id];
      ids.push(id);
    }
    joints += ids.length;
    springs.push({
      name: `strand${k}`, colliderGroups: [0],
      joints: ids.map((n) => ({ node: n, hitRadius: 0.02, stiffness: 1, gravityPower: 0.5, gravityDir: [0, -1, 0], dragForce: 0.4 })),
    });
  }
  json.extensions.VRMC_springBone = {
    specVersion: '1.0',
    colliders: [{ node: head, shape: { sphere: { offset: centre, radius: 0.52 } } }],
    colliderGroups: [{ name: 'balloon', colliders: [0] }],
    springs,
  };
  json.extensionsUsed = [...new Set([...(json.extensionsUsed ?? []), 'VRMC_springBone'])];
  return { glb: buildGlb(json, bin), joints, stringJoint: 'string_joint' };
}
