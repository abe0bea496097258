/**
 * Name labels that do not pile up: people standing side by side, or a crowd seen from above,
 * would draw their names over each other. Nearest first, each label takes the lowest free place
 * of a few above its own (the place it had last frame, while still free, so a label does not hop
 * a label with no free place is not drawn. A label drawn last frame counts as STICKY_M nearer than
 * it is, so that two people at nearly the same distance do not swap places from frame to frame.
 * @module web/render/label-declutter
 */

/** Places a label may take above its own: 0 = its own, 1 = one label height higher, ... */
export const LABEL_PLACES = 3;
/** How much nearer a label drawn last frame counts when the order is decided (m). */
export const STICKY_M = 0.5;
/** Share of a label's height at its top and at its bottom that may overlap another label. */
const MARGIN = 0.1;
/** Screen cells of the overlap grid (CSS px): a label is checked only against its cells' labels. */
const CELL_PX = 96;

/**
 * @typedef {object} LabelBox
 * @property {number} key the avatar's id
 * @property {number} distance from the camera (m): nearer labels are placed first
 * @property {number} x0 left (CSS px)
 * @property {number} y0 top (CSS px; the label's own place)
 * @property {number} x1 right
 * @property {number} y1 bottom
 * @property {boolean} [drawn] it was drawn last frame
 */

/**
 * @param {LabelBox[]} boxes the labels in view (not changed)
 * @param {number} [places=LABEL_PLACES]
 * @returns {Map<number, number>} place by key: 0..places-1, or -1 for a label not drawn
 */
export function placeLabels(boxes, places = LABEL_PLACES) {
  const rank = (b) => b.distance - (b.drawn ? STICKY_M : 0);
  const order = boxes.map((b, i) => i).sort((a, b) => rank(boxes[a]) - rank(boxes[b]) || boxes[a].key - boxes[b].key);
  /** @type {Map<number, Array<number[]>>} kept rectangles by grid cell (cx * 65536 + cy) */
  const grid = new Map();
  const result = new Map();
  const cells = (x0, y0, x1, y1, fn) => {
    for (let cx = Math.floor(x0 / CELL_PX); cx <= Math.floor(x1 / CELL_PX); cx++) {
      for (let cy = Math.floor(y0 / CELL_PX); cy <= Math.floor(y1 / CELL_PX); cy++) {
        if (fn(cx * 65536 + cy)) return true; // a number, not a string: no garbage per label per frame
      }
    }
    return false;
  };
  const free = (x0, y0, x1, y1) => !cells(x0, y0, x1, y1, (cell) => {
    const kept = grid.get(cell);
    return kept?.some((r) => r[0] < x1 && r[2] > x0 && r[1] < y1 && r[3] > y0) ?? false;
  });
  for (const i of order) {
    const b = boxes[i];
    const h = b.y1 - b.y0;
    // A label's picture has a transparent margin above and below its plate: boxes that touch
    // within it do not count as overlapping.
    const m = MARGIN * h;
    let place = -1;
    for (let p = 0; place < 0 && p < places; p++) if (free(b.x0, b.y0 - p * h + m, b.x1, b.y1 - p * h - m)) place = p;
    result.set(b.key, place);
    if (place < 0) continue;
    const rect = [b.x0, b.y0 - place * h + m, b.x1, b.y1 - place * h - m];
    cells(rect[0], rect[1], rect[2], rect[3], (cell) => {
      if (!grid.has(cell)) grid.set(cell, []);
      grid.get(cell).push(rect);
      return false;
    });
  }
  return result;
}
