/**
 * Text drawn into canvases for the 3D scene (name labels, chat bubbles, reactions) in any script:
 * the page's font stack (web/css/app.css loads Noto Sans JP and Noto Emoji per character
 * range where the system has no such fonts), and a sprite that draws itself again once the fonts
 * for its text have loaded, so a name in Japanese never stays a row of boxes.
 * @module web/render/canvas-text
 */
import * as THREE from 'three';

/** Families for canvas text, as in web/css/app.css. */
export const CANVAS_FONT_FAMILIES = "system-ui, sans-serif, 'Noto Sans JP', 'Noto Emoji'";

/**
 * A sprite showing what `draw` paints: `draw(canvas)` sizes the canvas, paints it and returns the
 * sprite's height in metres (the width follows the canvas's aspect). Drawn at once, and again when
 * `document.fonts` has loaded `font` for `text`.
 * @param {(canvas: HTMLCanvasElement) => number} draw
 * @param {string} font a CSS font shorthand using CANVAS_FONT_FAMILIES
 * @param {string} text
 * @param {string} name the sprite's name
 * @returns {THREE.Sprite}
 */
export function textSprite(draw, font, text, name) {
  const canvas = document.createElement('canvas');
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: texture, depthWrite: false, transparent: true }));
  sprite.name = name;
  const paint = () => {
    const heightM = draw(canvas);
    sprite.scale.set((canvas.width / canvas.height) * heightM, heightM, 1);
    texture.needsUpdate = true;
  };
  paint();
  // Fonts for characters the page has not shown yet load on demand: paint again once they are in.
  whenFontsLoad(font, text, () => {
    if (sprite.material.map !== texture) return;
    // A new size needs a new texture: the old one's GPU storage has the old size.
    const next = new THREE.CanvasTexture(canvas);
    next.colorSpace = THREE.SRGBColorSpace;
    sprite.material.map = next;
    texture.dispose();
    const heightM = draw(canvas);
    sprite.scale.set((canvas.width / canvas.height) * heightM, heightM, 1);
    sprite.material.needsUpdate = true;
  });
  return sprite;
}

/**
 * Calls `repaint` once `document.fonts` has loaded `font` for `text`, when the text needs more
 * than the Latin fonts every page has (a Japanese name, an emoji); never for Latin-only text.
 * @param {string} font a CSS font shorthand using CANVAS_FONT_FAMILIES
 * @param {string} text
 * @param {() => void} repaint
 */
export function whenFontsLoad(font, text, repaint) {
  if (typeof document === 'undefined' || !document.fonts?.load || !/[^\u0000-\u024f]/.test(text)) return;
  document.fonts.load(font, text).then((faces) => { if (faces.length) repaint(); }).catch(() => {});
}
