// CPU cost of turning the built-in face's inputs (13 mouth values, the AUs shown) into VRM
// expression weights (web/vrm/vrm-drive.js), per avatar per frame. Run: node bench/vrm/vrm-drive.bench.js
import { readFileSync } from 'node:fs';
import { vrmExpressionWeights } from '../../web/vrm/vrm-drive.js';
import { standardSet } from '../../web/world/emotion-set.js';
import { mouthFromKeyShapes } from '../../web/render/face/expression.js';

const load = (f) => JSON.parse(readFileSync(new URL(`../../static/models/${f}`, import.meta.url), 'utf8'));
const mouth = load('mouth.json');
const emotions = load('emotions.json');
const o = { mouthJson: mouth, emotionSet: standardSet(emotions) };
const frames = ['fear', 'happiness', 'anger', 'sadness'].map((e, i) => ({ aus: emotions.emotions[e].aus, mouth: mouthFromKeyShapes({ a: 0.2 * i, o: 0.1 }, mouth) }));
for (let i = 0; i < 5000; i++) vrmExpressionWeights(frames[i % 4], o);
const N = 20000;
const c0 = process.cpuUsage();
const t0 = performance.now();
for (let i = 0; i < N; i++) vrmExpressionWeights(frames[i % 4], o);
const cpu = process.cpuUsage(c0);
const wall = performance.now() - t0;
console.log(`vrmExpressionWeights: ${((cpu.user + cpu.system) / N).toFixed(1)} us CPU, ${((wall / N) * 1000).toFixed(1)} us wall per avatar-frame (N=${N})`);

// Spring bones (three-vrm's VRMSpringBoneManager.update), per avatar per frame, for the joints
// test/profiles/vrm-fixtures.js addSpringBones gives an export (the string and eight strands: the
// render bench's and the room e2e's VRM): its VRMC_springBone data on a stand-in of the export's
// head and string nodes, built into three.js nodes as three-vrm's loader builds them.
const THREE = await import('three');
const { VRMSpringBoneJoint, VRMSpringBoneManager, VRMSpringBoneCollider, VRMSpringBoneColliderShapeSphere } = await import('@pixiv/three-vrm');
const { buildGlb, parseGlb } = await import('../../protocol/glb.js');
const { addSpringBones } = await import('../../test/profiles/vrm-fixtures.js');
const stand = buildGlb({
  asset: { version: '2.0' }, scenes: [{ nodes: [0] }],
  nodes: [{ name: 'head', translation: [0, 0.786, 0], children: [1] }, { name: 'string' }],
  extensions: { VRMC_vrm: { specVersion: '1.0', humanoid: { humanBones: { head: { node: 0 } } } } }, extensionsUsed: ['VRMC_vrm'],
});
const { json } = parseGlb(addSpringBones(stand).glb);
const nodes = json.nodes.map((n) => { const o = new THREE.Object3D(); o.name = n.name; if (n.translation) o.position.fromArray(n.translation); return o; });
json.nodes.forEach((n, i) => (n.children ?? []).forEach((c) => nodes[i].add(nodes[c])));
const root = new THREE.Group();
root.add(nodes[0]);
root.updateWorldMatrix(true, true);
const sb = json.extensions.VRMC_springBone;
const colliders = sb.colliders.map((c) => {
  const collider = new VRMSpringBoneCollider(new VRMSpringBoneColliderShapeSphere({ offset: new THREE.Vector3().fromArray(c.shape.sphere.offset), radius: c.shape.sphere.radius }));
  nodes[c.node].add(collider);
  return collider;
});
const groups = sb.colliderGroups.map((g) => ({ colliders: g.colliders.map((i) => colliders[i]) }));
const manager = new VRMSpringBoneManager();
for (const spring of sb.springs) {
  const cg = (spring.colliderGroups ?? []).map((i) => groups[i]);
  for (let k = 0; k + 1 < spring.joints.length; k++) {
    const j = spring.joints[k];
    manager.addJoint(new VRMSpringBoneJoint(nodes[j.node], nodes[spring.joints[k + 1].node], { hitRadius: j.hitRadius, stiffness: j.stiffness, gravityPower: j.gravityPower, gravityDir: new THREE.Vector3().fromArray(j.gravityDir), dragForce: j.dragForce }, cg));
  }
}
root.updateWorldMatrix(true, true);
manager.setInitState();
// the avatar walks to and fro, so the strands move
const step = (i) => { root.position.x = 0.5 * Math.sin(i / 30); manager.update(1 / 60); };
for (let i = 0; i < 2000; i++) step(i);
const M = 5000;
const s0 = process.cpuUsage();
const w0 = performance.now();
for (let i = 0; i < M; i++) step(i);
const sCpu = process.cpuUsage(s0);
const sWall = performance.now() - w0;
console.log(`spring bones (${manager.joints.size} joints, ${colliders.length} sphere collider): ${((sCpu.user + sCpu.system) / M).toFixed(1)} us CPU, ${((sWall / M) * 1000).toFixed(1)} us wall per avatar-frame (N=${M})`);
