/**
 * The 13 mouth parameters (the paper's lip control points) and the six key shapes.
 * This list is a contract shared with the voice network (static/models/mouth.json): the order and
 * the names must never change.
 *
 * Key shapes are authored as offsets in mm from the rest (closed) mouth of the standard face, from
 * articulatory phonetics of the five Japanese vowels:
 *  /a/ jaw wide open (~13 mm drop), lips apart, corners slightly lowered and drawn in;
 *  /i/ lips spread (corners out ~3.5 mm), small 4 mm opening, slight lip retraction;
 *  /u/ lips rounded and protruded (~5 mm forward), corners drawn in ~6.5 mm, small opening;
 *  /e/ mid opening (~7.5 mm jaw drop), lips spread;
 *  /o/ rounded and open (~10 mm jaw drop), corners in, moderate protrusion.
 * @module scripts/face/mouth-params
 */
import { VOWELS } from '../../protocol/voice-constants.js';

/** @type {{name:string, vertex:number|number[], axis:'x'|'y'|'z', description:string}[]} */
export const MOUTH_PARAMETERS = [
  { name: 'upper_outer_y', vertex: 0, axis: 'y', description: 'upper lip, outer edge at the midline (philtrum end), height' },
  { name: 'upper_outer_z', vertex: 0, axis: 'z', description: 'upper lip, outer edge at the midline, protrusion' },
  { name: 'upper_inner_y', vertex: 13, axis: 'y', description: 'upper lip, inner edge (contact line) at the midline, height' },
  { name: 'lower_inner_y', vertex: 14, axis: 'y', description: 'lower lip, inner edge (contact line) at the midline, height' },
  { name: 'lower_outer_y', vertex: 17, axis: 'y', description: 'lower lip, outer edge at the midline, height' },
  { name: 'lower_outer_z', vertex: 17, axis: 'z', description: 'lower lip, outer edge at the midline, protrusion' },
  { name: 'corner_r_x', vertex: 61, axis: 'x', description: "mouth corner on the subject's right (image left), horizontal" },
  { name: 'corner_r_y', vertex: 61, axis: 'y', description: "mouth corner on the subject's right, height" },
  { name: 'corner_l_x', vertex: 291, axis: 'x', description: "mouth corner on the subject's left (image right), horizontal" },
  { name: 'corner_l_y', vertex: 291, axis: 'y', description: "mouth corner on the subject's left, height" },
  { name: 'upper_side_y', vertex: [39, 269], axis: 'y', description: 'upper lip outer edge half-way to the corners (mirrored pair), height' },
  { name: 'lower_side_y', vertex: [181, 405], axis: 'y', description: 'lower lip outer edge half-way to the corners (mirrored pair), height' },
  { name: 'jaw_y', vertex: 152, axis: 'y', description: 'chin (menton), height: the jaw opening' },
];

// Offsets in mm from rest, in MOUTH_PARAMETERS order. corner_l_x offsets mirror corner_r_x.
//            uo_y  uo_z  ui_y   li_y   lo_y   lo_z  cr_x  cr_y  cl_x  cl_y  us_y  ls_y  jaw
const OFFSETS_MM = {
  a:      [ 1.6,  0.0,  3.2, -12.3, -11.5, -2.0,  1.0, -3.0, -1.0, -3.0,  1.2, -10.4, -13.0],
  i:      [ 0.1, -1.0,  1.2,  -2.8,  -1.9, -1.0, -3.5,  0.6,  3.5,  0.6, -0.3,  -0.9,  -2.5],
  u:      [-0.9,  5.2,  1.5,  -2.5,   1.1,  5.2,  6.5, -0.4, -6.5, -0.4, -1.5,   1.6,  -3.0],
  e:      [ 0.3, -0.3,  1.9,  -7.3,  -6.3, -0.8, -2.5, -0.8,  2.5, -0.8,  0.4,  -5.9,  -7.5],
  o:      [ 1.1,  3.2,  2.7,  -9.8,  -9.3,  2.2,  4.5, -2.1, -4.5, -2.1,  0.5,  -8.4, -10.0],
  closed: [ 0.0,  0.0,  0.0,   0.0,   0.0,  0.0,  0.0,  0.0,  0.0,  0.0,  0.0,   0.0,   0.0],
};

/** Key shape names in file order. */
export const KEY_SHAPES = VOWELS;

const AXIS = { x: 0, y: 1, z: 2 };

/**
 * Rest values of the 13 parameters, read from standard-face positions.
 * @param {ArrayLike<number>} positionsMm standard face positions, mm, xyz interleaved
 * @returns {number[]} 13 values, mm (a mirrored pair gives the mean of |x| for x, mean for y/z)
 */
export function restValues(positionsMm) {
  return MOUTH_PARAMETERS.map((p) => {
    const verts = Array.isArray(p.vertex) ? p.vertex : [p.vertex];
    const k = AXIS[p.axis];
    const vals = verts.map((v) => positionsMm[v * 3 + k]);
    return vals.reduce((s, v) => s + v, 0) / vals.length;
  });
}

/**
 * Builds the mouth.json document.
 * @param {ArrayLike<number>} positionsMm standard face positions, mm
 * @returns {object} the JSON-ready document (version 1)
 */
export function buildMouthJson(positionsMm) {
  const rest = restValues(positionsMm);
  const round = (v) => Math.round(v * 100) / 100;
  const keyShapes = {};
  for (const k of KEY_SHAPES) keyShapes[k] = rest.map((r, i) => round(r + OFFSETS_MM[k][i]));
  return {
    version: 1,
    units: 'mm',
    frame: 'head: x right, y up, z toward viewer; origin as in the face model (MediaPipe canonical face origin, scaled cm to mm)',
    source: 'scripts/face/build-face-model.js (rest from static/models/face-model.json; key shapes authored in scripts/face/mouth-params.js)',
    parameters: MOUTH_PARAMETERS.map((p, i) => ({
      name: p.name, vertex: p.vertex, axis: p.axis, rest: round(rest[i]), description: p.description,
    })),
    keyShapes,
  };
}
