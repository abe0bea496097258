/**
 * The layout of a mouth frame: the 13 mouth parameters (the paper's lip control points) by name, in
 * the order in which every mouth frame carries them — the voice core's output (Rust `MOUTH_LEN`),
 * the MOUTH message (protocol/wire.js), static/models/mouth.json `parameters` and the face rig.
 * Code that needs one parameter takes its index from MOUTH_INDEX, never a number of its own.
 *
 * The rest values (mm) are data of the face, not of the layout: read them from the loaded mouth
 * model (static/models/mouth.json `parameters[i].rest`). test/protocol/mouth-layout.test.js
 * checks this list against mouth.json, scripts/face/mouth-params.js and the Rust constant.
 * @module protocol/mouth-layout
 */
/**
 * Parameter names in frame order (MOUTH_LEN of them, protocol/voice-constants.js). `_y` heights, `_x` horizontal, `_z` protrusion, in mm in the head
 * frame of the face model; `_r`/`_l` are the subject's right and left.
 */
export const MOUTH_PARAM_NAMES = Object.freeze([
  'upper_outer_y', // upper lip, outer edge at the midline
  'upper_outer_z',
  'upper_inner_y', // upper lip, inner edge (contact line) at the midline
  'lower_inner_y', // lower lip, inner edge at the midline
  'lower_outer_y', // lower lip, outer edge at the midline
  'lower_outer_z',
  'corner_r_x', // mouth corner, subject's right (negative x)
  'corner_r_y',
  'corner_l_x', // mouth corner, subject's left (positive x)
  'corner_l_y',
  'upper_side_y', // upper lip outer edge half-way to the corners (mirrored pair)
  'lower_side_y', // lower lip outer edge half-way to the corners (mirrored pair)
  'jaw_y', // chin height: the jaw opening
]);

/** Index of each parameter in a mouth frame, by name (e.g. `MOUTH_INDEX.jaw_y` = 12). */
export const MOUTH_INDEX = Object.freeze(Object.fromEntries(MOUTH_PARAM_NAMES.map((name, i) => [name, i])));

/**
 * Mouth width (corner to corner, mm) of a frame or of the rest values.
 * @param {ArrayLike<number>} mouth MOUTH_LEN values in MOUTH_PARAM_NAMES order
 * @returns {number}
 */
export function mouthWidthMm(mouth) {
  return mouth[MOUTH_INDEX.corner_l_x] - mouth[MOUTH_INDEX.corner_r_x];
}

/**
 * Lip opening at the midline (upper inner edge above the lower one, mm; 0 or less when closed).
 * @param {ArrayLike<number>} mouth MOUTH_LEN values in MOUTH_PARAM_NAMES order
 * @returns {number}
 */
export function mouthOpeningMm(mouth) {
  return mouth[MOUTH_INDEX.upper_inner_y] - mouth[MOUTH_INDEX.lower_inner_y];
}
