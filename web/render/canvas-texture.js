/**
 * Textures painted on a 2D canvas: the scenery's ground and stone, the soft ground shadows, the
 * mic-off badge and the default faces all start as one square canvas handed to a paint function.
 * @module web/render/canvas-texture
 */
import * as THREE from 'three';

/**
 * @param {number|{width:number, height:number}} size the canvas's size (px): a number for a square
 * @param {(g: CanvasRenderingContext2D, width: number, height: number) => void} paint draws the picture
 * @param {object} [o]
 * @param {number} [o.repeat] tiles the texture this many times over its surface (RepeatWrapping)
 * @param {number} [o.anisotropy]
 * @param {THREE.MinificationTextureFilter} [o.minFilter] default three.js's (trilinear)
 * @param {boolean} [o.srgb=true] the pixels are colours (sRGB); false for a plain alpha mask
 * @returns {THREE.CanvasTexture}
 */
export function paintedTexture(size, paint, { repeat, anisotropy, minFilter, srgb = true } = {}) {
  const canvas = document.createElement('canvas');
  const { width, height } = typeof size === 'number' ? { width: size, height: size } : size;
  canvas.width = width;
  canvas.height = height;
  paint(canvas.getContext('2d'), width, height);
  const texture = new THREE.CanvasTexture(canvas);
  if (repeat !== undefined) {
    texture.wrapS = texture.wrapT = THREE.RepeatWrapping;
    texture.repeat.set(repeat, repeat);
  }
  if (anisotropy !== undefined) texture.anisotropy = anisotropy;
  if (minFilter !== undefined) texture.minFilter = minFilter;
  if (srgb) texture.colorSpace = THREE.SRGBColorSpace;
  return texture;
}

/**
 * A soft round shadow: a radial gradient from the centre to the edge of a 64 px square.
 * @param {Array<[number, string]>} stops [offset 0..1, CSS colour] pairs, centre first
 * @param {number} [innerRadius=0] px where the gradient starts
 */
export function softShadowTexture(stops, innerRadius = 0) {
  return paintedTexture(64, (g, size) => {
    const c = size / 2;
    const grad = g.createRadialGradient(c, c, innerRadius, c, c, c);
    for (const [offset, colour] of stops) grad.addColorStop(offset, colour);
    g.fillStyle = grad;
    g.fillRect(0, 0, size, size);
  }, { srgb: false });
}
