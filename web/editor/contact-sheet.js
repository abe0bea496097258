/**
 * Contact sheet of the default face: the six basic emotions at their apex and the six mouth key
 * shapes, one labelled cell each, on one canvas. Used by e2e/face/contact-sheet.test.js (screenshot
 * against a committed reference) and handy for eyeballing the AU and mouth data.
 * Each cell is the face render (cell x cell pixels) with its label in a strip below it; compare()
 * looks at the face renders only, so the machine's fonts never change the result (issue 17 §1).
 * Query: ?style=neutral|cartoon|cartoon-blue|cartoon-clown  ?cell=256 (pixels)  ?drop=AU12
 *   ?cells=anger,/a/ (only these cells)  ?deform=gpu|cpu  ?labelFont=serif (CSS font family of the labels)
 * The face renders come from web/render/face/face-still.js.
 * Exposes window.contactSheet = {ready, cells, png(), compare(url, {threshold})}.
 */
import { loadStandardFace } from '../render/face/face-fields.js';
import { createFaceStill } from '../render/face/face-still.js';
import { VOWELS } from '../../protocol/voice-constants.js';

const EMOTIONS = ['anger', 'sadness', 'happiness', 'disgust', 'surprise', 'fear'];
const COLS = 4;
/** Height of the label strip under each face, CSS pixels; compare() skips it. */
const LABEL_STRIP_PX = 24;

const params = new URLSearchParams(location.search);
const style = params.get('style') ?? 'neutral';
const cell = Number(params.get('cell') ?? 256);
// ?drop=AU12 removes an AU from every emotion (used to prove the screenshot test can fail)
const drop = params.get('drop');
// ?labelFont=monospace draws the labels in another family (the test shows they do not count)
const labelFont = params.get('labelFont') ?? 'sans-serif';

async function main() {
  const face = await loadStandardFace();
  const cells = [
    ...EMOTIONS.map((e) => {
      const aus = { ...face.emotions.emotions[e].aus };
      if (drop) delete aus[drop];
      return { label: e, aus, mouth: face.mouth.keyShapes.closed };
    }),
    ...VOWELS.map((v) => ({ label: `/${v}/`, aus: {}, mouth: face.mouth.keyShapes[v] })),
  ];
  const only = params.get('cells')?.split(',');
  if (only) cells.splice(0, cells.length, ...cells.filter((c) => only.includes(c.label)));
  const rows = Math.ceil(cells.length / COLS);
  const still = createFaceStill({ face, size: cell, style, deform: params.get('deform') ?? 'gpu' });

  const sheet = document.getElementById('sheet');
  sheet.width = COLS * cell;
  sheet.height = rows * (cell + LABEL_STRIP_PX);
  const g = sheet.getContext('2d', { willReadFrequently: true });
  g.fillStyle = '#111';
  g.fillRect(0, 0, sheet.width, sheet.height);
  cells.forEach((c, i) => {
    still.render({ aus: c.aus, mouth: c.mouth });
    const x = (i % COLS) * cell;
    const y = Math.floor(i / COLS) * (cell + LABEL_STRIP_PX);
    g.drawImage(still.canvas, x, y);
    // The label goes below the face, outside what compare() counts: text is drawn with the
    // machine's own fonts.
    g.fillStyle = '#fff';
    g.font = `16px ${labelFont}`;
    g.textAlign = 'center';
    g.fillText(c.label, x + cell / 2, y + cell + LABEL_STRIP_PX - 7);
  });
  return { cells: cells.map((c) => c.label), setupMs: face.setupMs };
}

/**
 * Counts pixels whose largest channel difference from the image at `url` exceeds `threshold`, in
 * total and per cell (a wrong expression is local to one cell, so budgets apply per cell). Only the
 * face renders count; the label strips (system-font text) are skipped. `total` is the number of
 * face pixels compared.
 * @param {string} url reference PNG
 * @param {{threshold?: number}} [o]
 * @returns {Promise<{width:number, height:number, differing:number, total:number, sameSize:boolean,
 *   cells:number[], cellPixels:number}>}
 */
async function compare(url, { threshold = 40 } = {}) {
  const img = new Image();
  img.src = url;
  await img.decode();
  const sheet = document.getElementById('sheet');
  const pitch = cell + LABEL_STRIP_PX;
  const cols = sheet.width / cell;
  const cells = new Array(cols * (sheet.height / pitch)).fill(0);
  const total = cells.length * cell * cell;
  if (img.width !== sheet.width || img.height !== sheet.height) {
    return { width: img.width, height: img.height, differing: total, total, sameSize: false, cells, cellPixels: cell * cell };
  }
  const ref = new OffscreenCanvas(img.width, img.height).getContext('2d');
  ref.drawImage(img, 0, 0);
  const a = ref.getImageData(0, 0, img.width, img.height).data;
  const b = sheet.getContext('2d').getImageData(0, 0, sheet.width, sheet.height).data;
  let differing = 0;
  for (let row = 0; row < sheet.height; row++) {
    if (row % pitch >= cell) continue; // a label strip
    const cellRow = Math.floor(row / pitch) * cols;
    for (let col = 0; col < sheet.width; col++) {
      const i = (row * sheet.width + col) * 4;
      const d = Math.max(Math.abs(a[i] - b[i]), Math.abs(a[i + 1] - b[i + 1]), Math.abs(a[i + 2] - b[i + 2]));
      if (d > threshold) {
        differing++;
        cells[cellRow + Math.floor(col / cell)]++;
      }
    }
  }
  return { width: img.width, height: img.height, differing, total, sameSize: true, cells, cellPixels: cell * cell };
}

const ready = main();
window.contactSheet = {
  ready,
  png: () => document.getElementById('sheet').toDataURL('image/png'),
  compare,
};
ready.catch((e) => console.error('contact sheet failed:', e));
