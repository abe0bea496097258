/**
 * A face avatar: the face model as one three.js mesh whose morph targets are the displacement
 * fields (one per Action Unit, one per mouth parameter, two for gaze). With `deform: 'gpu'` the GPU
 * does the per-frame deformation and the CPU only sets influences; with `deform: 'cpu'` the same
 * fields are summed on the CPU (sparse, only non-zero influences) into the position buffer, which is
 * ~4x faster on software WebGL (SwiftShader), where morph-target texture fetches dominate.
 * @module web/render/face/face-avatar
 */
import * as THREE from 'three';
import { createFaceTexture } from './face-texture.js';

const MATERIAL_ORDER = ['face', 'eye', 'teeth', 'mouth'];

/**
 * Linearised eyeball rotations (per degree) about each eyeball's centre: yaw (+ = toward the
 * subject's left) and pitch (+ = up). Small-angle morph targets, accurate to ~1 % up to 15 deg.
 */
function gazeFields(model) {
  const n = model.counts.vertices;
  const yaw = new Float32Array(n * 3);
  const pitch = new Float32Array(n * 3);
  const rad = Math.PI / 180;
  for (const eye of model.eyes) {
    const part = model.parts.find((p) => p.name === eye.part);
    const centre = eye.centre;
    for (let v = part.vertexStart; v < part.vertexStart + part.vertexCount; v++) {
      const dx = model.positions[v * 3] - centre[0];
      const dy = model.positions[v * 3 + 1] - centre[1];
      const dz = model.positions[v * 3 + 2] - centre[2];
      // yaw about +y: d = w x r with w = (0, rad, 0) -> (rad*dz, 0, -rad*dx)
      yaw.set([rad * dz, 0, -rad * dx], v * 3);
      // pitch up about -x: w = (-rad, 0, 0) -> (0, rad*dz, -rad*dy)
      pitch.set([0, rad * dz, -rad * dy], v * 3);
    }
  }
  return { yaw, pitch };
}

/**
 * Which deformation path suits a renderer: 'cpu' on software rasterisers, 'gpu' otherwise.
 * @param {THREE.WebGLRenderer} renderer
 * @returns {'cpu'|'gpu'}
 */
export function preferredDeform(renderer) {
  const gl = renderer.getContext();
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  return /swiftshader|llvmpipe|softpipe|software/i.test(name) ? 'cpu' : 'gpu';
}

/** Non-zero components of a field: flat indices and values. */
function sparse(field) {
  let n = 0;
  for (let i = 0; i < field.length; i++) if (field[i] !== 0) n++;
  const index = new Uint32Array(n);
  const value = new Float32Array(n);
  for (let i = 0, k = 0; i < field.length; i++) if (field[i] !== 0) { index[k] = i; value[k++] = field[i]; }
  return { index, value };
}

/**
 * Builds the face geometry (positions, uvs, colours, normals, material groups, morph targets).
 * @param {object} model static/models/face-model.json
 * @param {import('./face-fields.js').FaceFields} fields
 * @param {ArrayLike<number>} [positions=model.positions] a personal model's positions (mm)
 * @param {{morphs?: boolean, uvs?: ArrayLike<number>}} [o] `morphs: false` leaves the morph
 *   attributes out (CPU deformation); `uvs` replaces the model's texture coordinates (a photo texture
 *   of a personal model: each vertex's fitted position in the photo, v up)
 * @returns {{geometry: THREE.BufferGeometry, targetNames: string[], targets: Float32Array[]}}
 */
export function buildFaceGeometry(model, fields, positions = model.positions, { morphs = true, uvs = model.uvs } = {}) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(Float32Array.from(positions), 3));
  geometry.setAttribute('uv', new THREE.Float32BufferAttribute(Float32Array.from(uvs), 2));
  geometry.setAttribute('color', new THREE.Float32BufferAttribute(Float32Array.from(model.colors), 3));
  geometry.setIndex(model.triangles);
  // One draw group per run of parts sharing a material (both eyeballs, both rows of teeth, ...):
  // on software WebGL each draw call has a noticeable fixed cost.
  for (const part of model.parts) {
    const material = MATERIAL_ORDER.indexOf(part.material);
    const last = geometry.groups[geometry.groups.length - 1];
    if (last && last.materialIndex === material && last.start + last.count === part.triangleStart * 3) last.count += part.triangleCount * 3;
    else geometry.addGroup(part.triangleStart * 3, part.triangleCount * 3, material);
  }
  geometry.computeVertexNormals();
  const gaze = gazeFields(model);
  const targets = [
    ...fields.auNames.map((name, i) => [name, fields.au[i]]),
    ...fields.mouthNames.map((name, i) => [`mouth:${name}`, fields.mouth[i]]),
    ['gaze:yaw', gaze.yaw], ['gaze:pitch', gaze.pitch],
  ];
  if (morphs) {
    geometry.morphAttributes.position = targets.map(([name, f]) => {
      const a = new THREE.Float32BufferAttribute(f, 3);
      a.name = name;
      return a;
    });
    geometry.morphTargetsRelative = true;
  }
  geometry.computeBoundingSphere();
  // morphs move the lips and jaw up to ~2 cm: widen the bounds so culling never clips the chin
  geometry.boundingSphere.radius += 25;
  return { geometry, targetNames: targets.map(([n]) => n), targets: targets.map(([, f]) => f) };
}

/**
 * @typedef {object} FaceAvatar
 * @property {THREE.Group} object add this to the scene (or to a balloon body); the face looks along +z
 * @property {THREE.Mesh} mesh the morphing face mesh
 * @property {(e: {aus?: Record<string, number>, mouth?: ArrayLike<number>, gaze?: {yawDeg:number, pitchDeg:number}}) => void} setExpression
 *   sets AU intensities (0..1, keys like "AU12"; absent keys are 0), the 13 absolute mouth values (mm,
 *   mouth.json order; absent = closed) and the eye gaze
 * @property {() => {aus: Record<string, number>, mouth: number[]}} getExpression the values last set
 * @property {(texture: THREE.Texture) => void} setTexture swaps the face texture
 * @property {(rgb: [number, number, number], amount: number) => void} setTint blends every material's
 *   colour from white toward `rgb` (0..1) by `amount` (e.g. anger's red, at 0.6x the body's tint)
 * @property {() => void} dispose frees geometry, materials and the default texture
 */

/**
 * Creates a face avatar.
 * @param {object} o
 * @param {object} o.model static/models/face-model.json
 * @param {import('./face-fields.js').FaceFields} o.fields from computeFaceFields
 * @param {object} o.mouth static/models/mouth.json (rest values of the 13 parameters)
 * @param {THREE.Texture} [o.texture] face texture in the model's UV layout (default: painted 'neutral')
 * @param {ArrayLike<number>} [o.positions] personal model positions (mm); fields must come from the same positions
 * @param {ArrayLike<number>} [o.uvs] texture coordinates for `texture` (e.g. a fitted photo); default the model's
 * @param {number} [o.metresPerMm=0.001] scale of the returned object
 * @param {'lambert'|'standard'} [o.shading='lambert'] Lambert is cheaper per pixel (rooms of many
 *   avatars); 'standard' (PBR) looks better in close-ups such as the editor
 * @param {'gpu'|'cpu'} [o.deform='cpu'] where the fields are summed: GPU morph targets, or the CPU.
 *   Default 'cpu' because it is safe everywhere (~12 us per changed frame) and 2-3x faster to render
 *   on software WebGL; pass preferredDeform(renderer) to use morph targets on real GPUs
 * @returns {FaceAvatar}
 */
export function createFaceAvatar({ model, fields, mouth, texture, positions, uvs, metresPerMm = 0.001, shading = 'lambert', deform = 'cpu' }) {
  const cpu = deform === 'cpu';
  const { geometry, targetNames, targets } = buildFaceGeometry(model, fields, positions, { morphs: !cpu, uvs });
  const ownTexture = texture ? null : createFaceTexture(THREE, model, { style: 'neutral' });
  const Material = shading === 'standard' ? THREE.MeshStandardMaterial : THREE.MeshLambertMaterial;
  const pbr = (roughness) => (shading === 'standard' ? { roughness, metalness: 0 } : {});
  const faceMat = new Material({ map: texture ?? ownTexture, ...pbr(0.72) });
  const eyeMat = new Material({ vertexColors: true, ...pbr(0.25) });
  const teethMat = new Material({ vertexColors: true, side: THREE.DoubleSide, ...pbr(0.45) });
  const mouthMat = new Material({ vertexColors: true, side: THREE.DoubleSide, ...pbr(0.9) });
  const mesh = new THREE.Mesh(geometry, [faceMat, eyeMat, teethMat, mouthMat]);
  mesh.name = 'face';
  mesh.updateMorphTargets();
  if (cpu) mesh.morphTargetInfluences = new Array(targetNames.length).fill(0);
  mesh.scale.setScalar(metresPerMm);
  const object = new THREE.Group();
  object.name = 'face-avatar';
  object.add(mesh);

  const influences = mesh.morphTargetInfluences;
  const tintColour = new THREE.Color();
  const auIndex = new Map(fields.auNames.map((n, i) => [n, i]));
  const mouthStart = fields.auNames.length;
  const rest = mouth.parameters.map((p) => p.rest);
  const gazeStart = mouthStart + rest.length;
  const state = { aus: {}, mouth: rest.slice() };
  if (targetNames.length !== gazeStart + 2) throw new Error('morph target layout mismatch');

  // CPU path: rest positions plus the sparse fields of the non-zero influences
  const restPositions = cpu ? Float32Array.from(geometry.attributes.position.array) : null;
  const sparseTargets = cpu ? targets.map(sparse) : null;
  const applied = cpu ? new Float64Array(targetNames.length) : null;
  function applyCpu() {
    let changed = false;
    for (let t = 0; t < influences.length; t++) if (influences[t] !== applied[t]) { changed = true; break; }
    if (!changed) return;
    const attr = geometry.attributes.position;
    const out = attr.array;
    out.set(restPositions);
    for (let t = 0; t < influences.length; t++) {
      const w = influences[t];
      applied[t] = w;
      if (w === 0) continue;
      const { index, value } = sparseTargets[t];
      for (let k = 0; k < index.length; k++) out[index[k]] += w * value[k];
    }
    attr.needsUpdate = true;
  }

  function setExpression({ aus, mouth: m, gaze } = {}) {
    if (aus) {
      for (let i = 0; i < mouthStart; i++) influences[i] = 0;
      state.aus = {};
      for (const [name, w] of Object.entries(aus)) {
        const i = auIndex.get(name);
        if (i === undefined || !Number.isFinite(w)) continue;
        influences[i] = w;
        state.aus[name] = w;
      }
    }
    if (m) {
      for (let i = 0; i < rest.length; i++) {
        const v = Number.isFinite(m[i]) ? m[i] : rest[i];
        influences[mouthStart + i] = v - rest[i];
        state.mouth[i] = v;
      }
    }
    if (gaze) {
      influences[gazeStart] = gaze.yawDeg ?? 0;
      influences[gazeStart + 1] = gaze.pitchDeg ?? 0;
    }
    if (cpu) applyCpu();
  }

  return {
    object,
    mesh,
    setExpression,
    getExpression: () => ({ aus: { ...state.aus }, mouth: state.mouth.slice() }),
    setTexture(t) { faceMat.map = t; faceMat.needsUpdate = true; },
    setTint(rgb, amount) {
      for (const mat of mesh.material) mat.color.setRGB(1, 1, 1).lerp(tintColour.setRGB(rgb[0], rgb[1], rgb[2]), amount);
    },
    dispose() {
      geometry.dispose();
      for (const mat of mesh.material) mat.dispose();
      ownTexture?.dispose();
    },
  };
}
