/**
 * A small flat drawing of a mouth from one mouth frame (the MOUTH_LEN lip values of
 * protocol/mouth-layout.js, mm, y up): the lips as one smooth outline through the corners and the
 * midline and half-way points, and the opening between the inner lip edges. The voice setup's
 * preview shows the five vowels' mouths with it. SVG, no three.js.
 * @module web/ui/mouth-sketch
 */
import { MOUTH_INDEX } from '../../protocol/mouth-layout.js';

const SVG = 'http://www.w3.org/2000/svg';

/** A closed curve through the midpoints of `pts`, each vertex a control point. */
function smoothClosed(pts) {
  const mid = (a, b) => [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
  const n = pts.length;
  const f = (p) => `${p[0].toFixed(2)} ${p[1].toFixed(2)}`;
  let d = `M${f(mid(pts[n - 1], pts[0]))}`;
  for (let i = 0; i < n; i++) d += ` Q${f(pts[i])} ${f(mid(pts[i], pts[(i + 1) % n]))}`;
  return `${d}Z`;
}

/**
 * The outline and opening of `mouth` as SVG path data, in mm with y down (screen).
 * @param {ArrayLike<number>} mouth
 * @returns {{lips:string, opening:string}}
 */
export function mouthPaths(mouth) {
  const m = (name) => mouth[MOUTH_INDEX[name]];
  const cr = [m('corner_r_x'), -m('corner_r_y')];
  const cl = [m('corner_l_x'), -m('corner_l_y')];
  const lips = smoothClosed([
    cr, [cr[0] / 2, -m('upper_side_y')], [0, -m('upper_outer_y')], [cl[0] / 2, -m('upper_side_y')],
    cl, [cl[0] / 2, -m('lower_side_y')], [0, -m('lower_outer_y')], [cr[0] / 2, -m('lower_side_y')],
  ]);
  const top = -m('upper_inner_y');
  const bottom = Math.max(top, -m('lower_inner_y'));
  const opening = `M${cr[0].toFixed(2)} ${cr[1].toFixed(2)} Q0 ${(2 * top - cr[1]).toFixed(2)} ${cl[0].toFixed(2)} ${cl[1].toFixed(2)} Q0 ${(2 * bottom - cl[1]).toFixed(2)} ${cr[0].toFixed(2)} ${cr[1].toFixed(2)}Z`;
  return { lips, opening };
}

/**
 * @param {Document} doc
 * @param {{size?: number, label?: string}} [o] size in CSS pixels (width)
 * @returns {{svg: SVGSVGElement, set: (mouth: ArrayLike<number>) => void}}
 */
export function createMouthSketch(doc, { size = 56, label = 'mouth' } = {}) {
  const svg = doc.createElementNS(SVG, 'svg');
  // x -32..32 mm, y 26..72 mm below the face origin: room for the widest and the most open vowel.
  svg.setAttribute('viewBox', '-32 26 64 46');
  svg.setAttribute('width', String(size));
  svg.setAttribute('height', String(Math.round((size * 46) / 64)));
  svg.setAttribute('role', 'img');
  svg.setAttribute('aria-label', label);
  svg.classList.add('mouth-sketch');
  const lips = doc.createElementNS(SVG, 'path');
  lips.setAttribute('class', 'mouth-lips');
  const opening = doc.createElementNS(SVG, 'path');
  opening.setAttribute('class', 'mouth-opening');
  svg.append(lips, opening);
  return {
    svg,
    set(mouth) {
      const p = mouthPaths(mouth);
      lips.setAttribute('d', p.lips);
      opening.setAttribute('d', p.opening);
    },
  };
}
