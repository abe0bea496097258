/**
 * One face rendered to its own square canvas on demand, expression by expression: the three.js side
 * of the contact-sheet page (web/editor/contact-sheet.js), which copies each render into its sheet.
 * @module web/render/face/face-still
 */
import * as THREE from 'three';
import { createFaceAvatar } from './face-avatar.js';
import { createFaceTexture } from './face-texture.js';
import { createFaceStage } from './face-preview.js';

/**
 * Creates the renderer (its drawing buffer kept, so the canvas can be copied after each render),
 * the close-up stage and the standard face with a painted style.
 * @param {object} o
 * @param {object} o.face loadStandardFace() result
 * @param {number} o.size canvas width and height, pixels (pixel ratio 1)
 * @param {string} [o.style='neutral'] face texture style
 * @param {'cpu'|'gpu'} [o.deform='gpu'] deformation path
 * @returns {{canvas: HTMLCanvasElement, render: (expression: {aus: Record<string, number>, mouth: object}) => void}}
 *   render() sets the expression and draws it into `canvas`
 */
export function createFaceStill({ face, size, style = 'neutral', deform = 'gpu' }) {
  const canvas = document.createElement('canvas');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(size, size, false);
  const { scene, camera } = createFaceStage({ aspect: 1 });
  const texture = createFaceTexture(THREE, face.model, { style });
  const avatar = createFaceAvatar({ model: face.model, fields: face.fields, mouth: face.mouth, texture, shading: 'standard', deform });
  scene.add(avatar.object);
  return {
    canvas,
    render({ aus, mouth }) {
      avatar.setExpression({ aus, mouth });
      renderer.render(scene, camera);
    },
  };
}
