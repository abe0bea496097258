/**
 * Writes an avatar as a VRM 1.0 file or a plain binary glTF (.glb) (issue 21): the scene of
 * vrm-scene.js written by three.js's GLTFExporter (served from /vendor/three/examples/jsm/), then,
 * for VRM, the thumbnail and the VRMC_vrm extension (web/vrm/vrm-meta.js) added to the GLB it
 * wrote (protocol/glb.js). The .glb is the same file without VRMC_vrm and thumbnail: the
 * expressions are its morph targets, by name (mesh extras.targetNames), for any glTF tool.
 * @module web/render/vrm/vrm-export
 */
import * as THREE from 'three';
import { GLTFExporter } from 'three/addons/exporters/GLTFExporter.js';
import { buildVrmScene, EYE_MAX_YAW_DEG, EYE_MAX_PITCH_DEG, BALLOON, PLAIN_HEAD } from './vrm-scene.js';
import { vrmExpressionDefs } from '../../vrm/vrm-expressions.js';
import { buildVrmExtension, vrmMeta, VrmExportError } from '../../vrm/vrm-meta.js';
import { parseGlb, buildGlb, appendImage } from '../../../protocol/glb.js';

/** The three.js namespace, for callers that build textures without importing three.js (web/fit/). */
export { THREE as three };

/** Side of the thumbnail (px); VRM asks for a square image. */
export const THUMBNAIL_SIDE = 512;
/** Largest side of the face texture written (px). */
export const MAX_TEXTURE_SIDE = 1024;

/**
 * Draws the avatar from the front for the thumbnail.
 * @param {THREE.Scene} avatar
 * @param {'balloon'|'head'} body
 * @returns {Promise<Uint8Array>} JPEG bytes
 */
async function renderThumbnail(avatar, body) {
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = THUMBNAIL_SIDE;
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  const stage = new THREE.Scene();
  try {
    renderer.setSize(THUMBNAIL_SIDE, THUMBNAIL_SIDE, false);
    stage.background = new THREE.Color(0x9cc7ee);
    stage.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, 2, 3);
    stage.add(sun);
    stage.add(avatar);
    avatar.updateMatrixWorld(true);
    const head = new THREE.Vector3();
    avatar.getObjectByName('head').getWorldPosition(head);
    const shape = body === 'balloon' ? BALLOON : PLAIN_HEAD;
    const centre = new THREE.Vector3(0, shape.centreY, 0);
    const halfHeight = shape.radiusM * shape.scale[1] * 1.15;
    const camera = new THREE.PerspectiveCamera(30, 1, 0.05, 20);
    camera.position.set(0, centre.y, halfHeight / Math.tan((15 * Math.PI) / 180) + shape.radiusM);
    camera.lookAt(centre);
    renderer.render(stage, camera);
    const blob = await new Promise((resolve) => canvas.toBlob(resolve, 'image/jpeg', 0.9));
    if (!blob) throw new Error('the thumbnail could not be encoded');
    return new Uint8Array(await blob.arrayBuffer());
  } finally {
    stage.remove(avatar);
    renderer.dispose();
    renderer.forceContextLoss();
  }
}

/**
 * @typedef {object} ExportResult
 * @property {Blob} blob the file
 * @property {Uint8Array} bytes the same bytes
 * @property {string} fileName e.g. "Aiko.vrm"
 * @property {{expressions: string[], faceVertices: number, eyeVertices: number, bytes: number,
 *   ms: number, thumbnail: boolean, warnings: string[]}} summary
 */

/**
 * Exports an avatar.
 * @param {object} o
 * @param {import('./vrm-scene.js').VrmSceneParts} o.parts the face (photo or painted)
 * @param {{emotions: object}} o.emotionSet the user's emotion set (web/world/emotion-set.js)
 * @param {object} o.mouth static/models/mouth.json
 * @param {string} o.name the avatar's name (meta.name, the file name)
 * @param {'vrm'|'glb'} [o.format='vrm']
 * @param {string} [o.licence] a key of web/vrm/vrm-meta.js LICENCES (VRM only)
 * @param {'balloon'|'head'} [o.body='balloon']
 * @param {string} [o.balloonColour] '#rrggbb'
 * @param {(step: string, fraction: number) => void} [o.onProgress] called at each step, 0..1
 * @returns {Promise<ExportResult>}
 * @throws {VrmExportError} ERR_VRM_NAME, ERR_VRM_LICENCE, ERR_VRM_WRITE, ERR_VRM_NODE, ERR_VRM_EXPRESSION
 */
export async function exportAvatar({ parts, emotionSet, mouth, name, format = 'vrm', licence, body = 'balloon', balloonColour, onProgress = () => {} }) {
  const t0 = performance.now();
  const vrm = format === 'vrm';
  const meta = vrm ? vrmMeta({ name, licence }) : null; // refuses a missing name or licence before any work
  const warnings = [];
  onProgress('Building the model…', 0.05);
  const expressions = vrmExpressionDefs({ emotionSet, mouth });
  const built = buildVrmScene({ ...parts, expressions, body, balloonColour });
  try {
    let thumbnail = null;
    if (vrm) {
      onProgress('Drawing the thumbnail…', 0.25);
      try {
        thumbnail = await renderThumbnail(built.scene, body);
      } catch (e) {
        warnings.push(`no thumbnail: ${e.message}`);
      }
    }
    onProgress('Writing the meshes and textures…', 0.45);
    let glb;
    try {
      glb = await new GLTFExporter().parseAsync(built.scene, { binary: true, trs: true, onlyVisible: false, maxTextureSize: MAX_TEXTURE_SIDE });
    } catch (e) {
      throw new VrmExportError('ERR_VRM_WRITE', `the file could not be written (${e.message})`);
    }
    onProgress(vrm ? 'Adding the VRM data…' : 'Finishing…', 0.85);
    let { json, bin } = parseGlb(glb);
    json.asset.copyright = `${String(name ?? '').trim() || 'avatar'} (exported from Cyberspace)`;
    if (vrm) {
      if (thumbnail) ({ image: meta.thumbnailImage, bin } = appendImage(json, bin, thumbnail, 'image/jpeg', 'thumbnail'));
      json.extensions = { ...(json.extensions ?? {}), VRMC_vrm: buildVrmExtension({
        json, meta, bones: built.bones, faceNode: 'face', headMeshNodes: built.headMeshNodes, expressions,
        lookAt: { offsetFromHeadBone: built.lookAtOffset, maxYawDeg: EYE_MAX_YAW_DEG, maxPitchDeg: EYE_MAX_PITCH_DEG },
      }) };
      json.extensionsUsed = [...new Set([...(json.extensionsUsed ?? []), 'VRMC_vrm'])];
    }
    const bytes = buildGlb(json, bin);
    const safe = (String(name ?? '').trim() || 'avatar').replace(/[^\p{L}\p{N} _-]+/gu, '_');
    onProgress('Done.', 1);
    return {
      blob: new Blob([bytes], { type: vrm ? 'model/vrm' : 'model/gltf-binary' }),
      bytes,
      fileName: `${safe}.${vrm ? 'vrm' : 'glb'}`,
      summary: {
        expressions: expressions.map((e) => e.name), faceVertices: built.faceVertexCount, eyeVertices: built.eyeVertexCount,
        bytes: bytes.byteLength, ms: Math.round(performance.now() - t0), thumbnail: Boolean(thumbnail), warnings,
      },
    };
  } finally {
    built.dispose();
  }
}
