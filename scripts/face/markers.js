/**
 * The paper's motion-capture markers, placed on canonical-mesh vertices of the standard face:
 * 48 expression markers (driven by FACS Action Units, static/models/au.json) and 40 mouth markers
 * (three on each upper eyelid, so a blink closes the whole lid, not only its middle; inner and outer
 * mouth corners, so the thin corner triangles move together and do not fold over)
 * (driven by the 13 mouth parameters through the rules below). Names use _r/_l for the subject's
 * right (x < 0) and left (x > 0).
 * @module scripts/face/markers
 */
import { MOUTH_PARAMETERS } from './mouth-params.js';

/** 48 expression markers: [name, vertex]. */
export const EXPRESSION_MARKERS = [
  ['brow_inner_upper_r', 107], ['brow_inner_upper_l', 336],
  ['brow_mid_upper_r', 105], ['brow_mid_upper_l', 334],
  ['brow_outer_upper_r', 70], ['brow_outer_upper_l', 300],
  ['brow_inner_lower_r', 55], ['brow_inner_lower_l', 285],
  ['brow_outer_lower_r', 46], ['brow_outer_lower_l', 276],
  ['glabella', 9],
  ['lid_upper_r', 159], ['lid_upper_l', 386],
  ['lid_upper_inner_r', 158], ['lid_upper_inner_l', 385],
  ['lid_upper_outer_r', 160], ['lid_upper_outer_l', 387],
  ['lid_lower_r', 145], ['lid_lower_l', 374],
  ['eye_outer_r', 33], ['eye_outer_l', 263],
  ['eye_inner_r', 133], ['eye_inner_l', 362],
  ['infraorbital_r', 119], ['infraorbital_l', 348],
  ['malar_r', 50], ['malar_l', 280],
  ['nose_tip', 4],
  ['ala_r', 64], ['ala_l', 294],
  ['nasolabial_r', 206], ['nasolabial_l', 426],
  ['lip_upper', 0], ['lip_lower', 17],
  ['lip_upper_inner', 13], ['lip_lower_inner', 14],
  ['lip_upper_side_r', 39], ['lip_upper_side_l', 269],
  ['lip_lower_side_r', 181], ['lip_lower_side_l', 405],
  ['mouth_corner_r', 61], ['mouth_corner_l', 291],
  ['modiolus_r', 57], ['modiolus_l', 287],
  ['chin_boss', 199], ['chin', 152],
  ['mouth_corner_inner_r', 78], ['mouth_corner_inner_l', 308],
];

const OUTER_UPPER = [61, 185, 40, 39, 37, 0, 267, 269, 270, 409, 291];
const OUTER_LOWER = [146, 91, 181, 84, 17, 314, 405, 321, 375];
const INNER = [78, 308, 80, 82, 13, 312, 310, 88, 87, 14, 317, 318];
const SURROUND = [2, 206, 426, 18, 199, 152, 172, 397];

/** 40 mouth markers: [name, vertex]. */
export const MOUTH_MARKERS = [
  ...OUTER_UPPER.map((v) => [`outer_upper_${v}`, v]),
  ...OUTER_LOWER.map((v) => [`outer_lower_${v}`, v]),
  ...INNER.map((v) => [`inner_${v}`, v]),
  ...SURROUND.map((v) => [`surround_${v}`, v]),
];

const UPPER_INNER_RING = new Set([80, 82, 13, 312, 310]);
/** mm forward per mm the mouth corner moves toward the midline (the arch's slope near the corners). */
const ARCH_SLIDE = 1.0;
const LOWER_INNER_RING = new Set([88, 87, 14, 317, 318]);

function hat(x, x0, x1) {
  // 1 at x0, 0 at x1, linear, clamped
  const t = (x - x0) / (x1 - x0);
  return Math.max(0, Math.min(1, 1 - t));
}

/**
 * The mouth rules: how each of the 40 mouth markers moves per +1 mm of each of the 13 mouth
 * parameters. Ring markers interpolate linearly in x between the control points of their ring;
 * protrusion (z) falls off as a cosine toward the corners; the chin and jaw markers follow a
 * linearised jaw rotation; the cheeks beside the corners follow them by 35 %; the corners slide
 * forward along the dental arch as they move in (and back as they spread).
 * @param {(v:number)=>number[]} pos standard-face position of a vertex, mm
 * @param {(p:number[])=>number[]} jawOpenField displacement of a point for 1 mm of chin drop
 * @returns {number[][][]} [13][40][3] mm per mm
 */
export function mouthRules(pos, jawOpenField) {
  const param = Object.fromEntries(MOUTH_PARAMETERS.map((p, i) => [p.name, i]));
  const cornerX = Math.abs(pos(291)[0]);
  const innerCornerX = Math.abs(pos(308)[0]);
  const sideUpX = Math.abs(pos(269)[0]);
  const sideLoX = Math.abs(pos(405)[0]);
  const rules = MOUTH_PARAMETERS.map(() => MOUTH_MARKERS.map(() => [0, 0, 0]));
  const add = (p, m, axis, w) => { rules[param[p]][m][axis] += w; };
  MOUTH_MARKERS.forEach(([, v], m) => {
    const [x] = pos(v);
    const ax = Math.abs(x);
    const side = x < 0 ? 'r' : 'l';
    const isCorner = v === 61 || v === 291 || v === 78 || v === 308;
    const upperOuter = OUTER_UPPER.includes(v) && !isCorner;
    const lowerOuter = OUTER_LOWER.includes(v);
    if (isCorner) {
      add(`corner_${side}_x`, m, 0, 1);
      // corners slide along the dental arch: forward when drawn in (rounding), back when spread,
      // so the lips stay in front of the teeth
      add(`corner_${side}_x`, m, 2, -Math.sign(x) * ARCH_SLIDE);
      add(`corner_${side}_y`, m, 1, 1);
      return;
    }
    if (upperOuter || lowerOuter) {
      const sideX = upperOuter ? sideUpX : sideLoX;
      const centreP = upperOuter ? 'upper_outer_y' : 'lower_outer_y';
      const sideP = upperOuter ? 'upper_side_y' : 'lower_side_y';
      const zP = upperOuter ? 'upper_outer_z' : 'lower_outer_z';
      if (ax <= sideX) {
        add(centreP, m, 1, hat(ax, 0, sideX));
        add(sideP, m, 1, 1 - hat(ax, 0, sideX));
      } else {
        add(sideP, m, 1, hat(ax, sideX, cornerX));
        if (x !== 0) add(`corner_${side}_y`, m, 1, 1 - hat(ax, sideX, cornerX));
      }
      if (x !== 0) {
        add(`corner_${side}_x`, m, 0, ax / cornerX);
        add(`corner_${side}_x`, m, 2, -Math.sign(x) * ARCH_SLIDE * (ax / cornerX) ** 2);
      }
      add(zP, m, 2, Math.cos((Math.PI / 2) * Math.min(1, ax / cornerX)));
      return;
    }
    if (UPPER_INNER_RING.has(v) || LOWER_INNER_RING.has(v)) {
      const upper = UPPER_INNER_RING.has(v);
      add(upper ? 'upper_inner_y' : 'lower_inner_y', m, 1, hat(ax, 0, innerCornerX));
      if (x !== 0) {
        add(`corner_${side}_y`, m, 1, 1 - hat(ax, 0, innerCornerX));
        add(`corner_${side}_x`, m, 0, ax / innerCornerX);
        add(`corner_${side}_x`, m, 2, -Math.sign(x) * ARCH_SLIDE * (ax / innerCornerX) ** 2);
      }
      add(upper ? 'upper_outer_z' : 'lower_outer_z', m, 2, 0.8 * Math.cos((Math.PI / 2) * Math.min(1, ax / innerCornerX)));
      return;
    }
    // surrounding skin
    if (v === 2) {
      add('upper_outer_y', m, 1, 0.2);
      add('upper_outer_z', m, 2, 0.25);
    } else if (v === 206 || v === 426) {
      add(`corner_${side}_x`, m, 0, 0.35);
      add(`corner_${side}_y`, m, 1, 0.35);
    } else if (v === 18) {
      add('lower_outer_y', m, 1, 0.6);
      add('lower_outer_z', m, 2, 0.5);
    }
    const jawShare = { 18: 0.4, 199: 1, 152: 1, 172: 0.8, 397: 0.8 }[v];
    if (jawShare) {
      // jaw_y is the chin height: +1 mm closes, so the field is minus the opening field
      const f = jawOpenField(pos(v));
      for (let k = 0; k < 3; k++) add('jaw_y', m, k, -jawShare * f[k]);
    }
  });
  return rules.map((r) => r.map((d) => d.map((x) => Math.round(x * 1e4) / 1e4)));
}
