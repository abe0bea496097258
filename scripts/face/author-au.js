#!/usr/bin/env node
/**
 * Authors static/models/au.json (FACS Action Units as expression-marker displacements) and
 * static/models/emotions.json (the six basic emotions as AU combinations, plus balloon reactions).
 * Displacements are written for the subject's right side (_r, x < 0) and mirrored to the left.
 * Values are mm at AU intensity 1 (the FACS "E", maximum) on the standard face, from the FACS
 * Manual's appearance changes (Ekman, Friesen & Hager 2002); magnitudes are at the top of typical
 * facial-tissue motion (about 1.3-2x a relaxed adult's; brows and lip corners most), so that expressions read on a small,
 * distant avatar, as the paper's cartoon comparison suggests.
 * Usage: node scripts/face/author-au.js
 * @module scripts/face/author-au
 */
import { writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { formatJson } from './json-format.js';
import { EXPRESSION_MARKERS } from './markers.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');

/**
 * Expands a half-face spec: keys ending in _r are mirrored to _l with dx negated; "lateral" motion
 * of the right side is -x. Keys without a side are midline markers (dx should be 0).
 */
function sym(spec) {
  const out = {};
  // the inner mouth corner (78/308) follows the outer one (61/291): the corner region between them
  // is a few thin triangles that fold over if the two corners move apart
  if (spec.mouth_corner_r && !spec.mouth_corner_inner_r) spec = { ...spec, mouth_corner_inner_r: spec.mouth_corner_r.map((d) => Math.round(d * 9.5) / 10) };
  // the modiolus (skin just lateral to the corner, where the lip muscles meet) goes along with it
  if (spec.mouth_corner_r && !spec.modiolus_r) spec = { ...spec, modiolus_r: spec.mouth_corner_r.map((d) => Math.round(d * 6.5) / 10) };
  for (const [k, d] of Object.entries(spec)) {
    out[k] = d;
    if (k.endsWith('_r')) out[k.slice(0, -2) + '_l'] = [-d[0] + 0, d[1], d[2]]; // + 0 turns -0 into 0
  }
  return out;
}

/**
 * The Action Units: FACS name, muscle, appearance, and marker displacements [dx, dy, dz] in mm at
 * intensity 1; for _r markers +dx is toward the midline (medial), -dx lateral.
 */
export const ACTION_UNITS = {
  AU1: { name: 'Inner Brow Raiser', muscle: 'frontalis, pars medialis', description: 'raises the inner brows; horizontal wrinkles in the centre of the forehead; brows become oblique',
    markers: sym({ brow_inner_upper_r: [0.5, 9.2, 0.4], brow_inner_lower_r: [0.5, 9.2, 0.4], brow_mid_upper_r: [0.0, 4.1, 0.0], brow_outer_upper_r: [0.0, 0.5, 0.0], brow_outer_lower_r: [0.0, 0.5, 0.0], glabella: [0.0, 4.1, 0.0], lid_upper_r: [0.0, 1.2, 0.0], lid_upper_inner_r: [0.0, 1.1, 0.0], lid_upper_outer_r: [0.0, 1.0, 0.0] }) },
  AU2: { name: 'Outer Brow Raiser', muscle: 'frontalis, pars lateralis', description: 'raises the lateral brows into an arch; wrinkles over the lateral forehead',
    markers: sym({ brow_outer_upper_r: [-0.5, 8.2, 0.5], brow_outer_lower_r: [-0.5, 8.2, 0.5], brow_mid_upper_r: [0.0, 5.5, 0.4], brow_inner_upper_r: [0.0, 1.0, 0.0], brow_inner_lower_r: [0.0, 1.0, 0.0], lid_upper_r: [0.0, 0.9, 0.0], lid_upper_inner_r: [0.0, 0.8, 0.0], lid_upper_outer_r: [0.0, 0.8, 0.0] }) },
  AU4: { name: 'Brow Lowerer', muscle: 'corrugator supercilii, depressor supercilii, procerus', description: 'lowers the brows and pulls them together; vertical wrinkles between the brows',
    markers: sym({ brow_inner_upper_r: [5.5, -7.6, 1.3], brow_inner_lower_r: [5.5, -7.6, 1.3], brow_mid_upper_r: [2.5, -5.5, 0.6], brow_outer_upper_r: [0.6, -2.1, 0.0], brow_outer_lower_r: [0.6, -2.1, 0.0], glabella: [0.0, -5.5, 1.3], lid_upper_r: [0.0, -2.5, 0.0], lid_upper_inner_r: [0.0, -2.3, 0.0], lid_upper_outer_r: [0.0, -2.1, 0.0] }) },
  AU5: { name: 'Upper Lid Raiser', muscle: 'levator palpebrae superioris', description: 'widens the eye opening; more of the upper eyeball shows',
    markers: sym({ lid_upper_r: [0.0, 3.6, 0.5], lid_upper_inner_r: [0.0, 3.3, 0.5], lid_upper_outer_r: [0.0, 3.1, 0.4], brow_inner_lower_r: [0.0, 0.4, 0.0], brow_outer_lower_r: [0.0, 0.4, 0.0] }) },
  AU6: { name: 'Cheek Raiser', muscle: 'orbicularis oculi, pars orbitalis', description: 'raises the cheeks, bags below the eyes, crow\'s-feet at the outer corners, narrows the eye from below',
    markers: sym({ infraorbital_r: [0.0, 4.3, 1.7], malar_r: [-0.5, 4.3, 2.0], lid_lower_r: [0.0, 2.6, 0.5], eye_outer_r: [1.0, 1.3, 0.0], brow_outer_lower_r: [0.0, -1.7, 0.0], nasolabial_r: [0.0, 1.7, 0.8] }) },
  AU7: { name: 'Lid Tightener', muscle: 'orbicularis oculi, pars palpebralis', description: 'tightens the eyelids; the lower lid rises and straightens, the eye narrows',
    markers: sym({ lid_lower_r: [0.0, 2.8, 0.5], lid_upper_r: [0.0, -1.7, 0.0], lid_upper_inner_r: [0.0, -1.6, 0.0], lid_upper_outer_r: [0.0, -1.4, 0.0], eye_inner_r: [-0.4, 0.4, 0.0], eye_outer_r: [0.6, 0.4, 0.0], infraorbital_r: [0.0, 0.8, 0.4] }) },
  AU9: { name: 'Nose Wrinkler', muscle: 'levator labii superioris alaeque nasi', description: 'wrinkles the skin on the sides of the nose, raises the nostril wings and the upper lip, lowers the inner brows',
    markers: sym({ ala_r: [-0.7, 5.0, 0.5], glabella: [0.0, -4.0, 0.5], brow_inner_upper_r: [1.1, -3.6, 0.0], brow_inner_lower_r: [1.1, -3.6, 0.0], infraorbital_r: [0.0, 2.9, 0.7], lid_lower_r: [0.0, 1.8, 0.0], nasolabial_r: [-0.7, 4.7, 1.1], lip_upper: [0.0, 3.6, 0.5], lip_upper_inner: [0.0, 3.2, 0.0], lip_upper_side_r: [0.0, 3.6, 0.0], mouth_corner_r: [0.0, 1.1, 0.0] }) },
  AU10: { name: 'Upper Lip Raiser', muscle: 'levator labii superioris', description: 'raises the upper lip, exposes the upper teeth, deepens the nasolabial furrow',
    markers: sym({ lip_upper: [0.0, 4.8, 1.5], lip_upper_inner: [0.0, 5.4, 0.9], lip_upper_side_r: [-0.4, 5.7, 0.9], nasolabial_r: [-1.2, 3.9, 0.9], ala_r: [0.0, 1.5, 0.0], mouth_corner_r: [-0.4, 1.5, 0.0] }) },
  AU12: { name: 'Lip Corner Puller', muscle: 'zygomaticus major', description: 'pulls the lip corners up and back along the cheekbone; the smile',
    markers: sym({ mouth_corner_r: [-9.6, 8.0, -2.9], lip_upper_side_r: [-4.2, 2.6, -0.6], lip_lower_side_r: [-4.2, 2.9, -0.6], lip_upper: [0.0, 0.6, 0.0], lip_lower: [0.0, 1.0, 0.0], nasolabial_r: [-3.2, 4.2, 1.6], malar_r: [-0.6, 2.2, 1.3], infraorbital_r: [0.0, 1.3, 0.5], lid_lower_r: [0.0, 0.8, 0.0] }) },
  AU15: { name: 'Lip Corner Depressor', muscle: 'depressor anguli oris (triangularis)', description: 'pulls the lip corners down; the lower lip stretches laterally',
    markers: sym({ mouth_corner_r: [-2.3, -9.2, -0.9], lip_lower_side_r: [-1.4, -4.2, 0.0], lip_upper_side_r: [0.0, -2.3, 0.0], lip_lower: [0.0, -0.9, 0.0], nasolabial_r: [0.0, -1.9, 0.0] }) },
  AU16: { name: 'Lower Lip Depressor', muscle: 'depressor labii inferioris', description: 'pulls the lower lip down and slightly out, exposing the lower teeth',
    markers: sym({ lip_lower: [0.0, -6.0, 1.5], lip_lower_inner: [0.0, -6.3, 0.9], lip_lower_side_r: [-0.9, -5.4, 0.9], chin_boss: [0.0, -1.5, 0.0], mouth_corner_r: [0.0, -0.9, 0.0] }) },
  AU17: { name: 'Chin Raiser', muscle: 'mentalis', description: 'pushes the chin boss and lower lip up; the lower lip pouts, the mouth line curves down',
    markers: sym({ chin_boss: [0.0, 5.4, 2.9], lip_lower: [0.0, 4.3, 3.6], lip_lower_inner: [0.0, 2.2, 2.2], lip_lower_side_r: [0.0, 2.9, 1.8], mouth_corner_r: [0.0, -1.4, 0.0], chin: [0.0, 1.4, 0.7] }) },
  AU18: { name: 'Lip Pucker', muscle: 'incisivii labii superioris and inferioris', description: 'pulls the lip corners toward the midline and pushes the lips forward',
    markers: sym({ mouth_corner_r: [6.0, 0.0, 2.9], lip_upper_side_r: [2.9, -0.5, 3.4], lip_lower_side_r: [2.9, 0.5, 3.4], lip_upper: [0.0, -0.5, 4.3], lip_lower: [0.0, 0.7, 4.3], lip_upper_inner: [0.0, -0.2, 3.6], lip_lower_inner: [0.0, 0.2, 3.6], nasolabial_r: [1.2, 0.0, 0.5] }) },
  AU20: { name: 'Lip Stretcher', muscle: 'risorius, platysma', description: 'pulls the lip corners laterally; the mouth elongates and flattens',
    markers: sym({ mouth_corner_r: [-7.4, -1.6, -2.6], lip_upper_side_r: [-3.2, -0.5, -0.6], lip_lower_side_r: [-3.2, -1.0, -0.6], lip_lower: [0.0, -0.6, -0.5], lip_upper: [0.0, -0.3, -0.5], nasolabial_r: [-1.6, -0.5, 0.0] }) },
  AU23: { name: 'Lip Tightener', muscle: 'orbicularis oris', description: 'tightens and narrows the lips; the red parts thin and the corners move in slightly',
    markers: sym({ mouth_corner_r: [2.7, 0.0, 0.8], lip_upper: [0.0, -1.8, -1.8], lip_lower: [0.0, 1.8, -1.8], lip_upper_side_r: [1.0, -1.2, -1.2], lip_lower_side_r: [1.0, 1.3, -1.2] }) },
  AU24: { name: 'Lip Pressor', muscle: 'orbicularis oris', description: 'presses the lips together; they bulge above and below the contact line',
    markers: sym({ lip_upper: [0.0, -2.0, -1.0], lip_lower: [0.0, 2.4, -0.7], lip_upper_side_r: [0.5, -1.6, -0.7], lip_lower_side_r: [0.5, 1.7, -0.7], mouth_corner_r: [1.0, 0.0, 0.0], chin_boss: [0.0, 1.0, 0.5] }) },
  AU25: { name: 'Lips Part', muscle: 'depressor labii, relaxed mentalis/orbicularis', description: 'the lips part; the lower lip drops away from the upper',
    markers: sym({ lip_upper_inner: [0.0, 1.8, 0.0], lip_lower_inner: [0.0, -4.4, 0.0], lip_lower: [0.0, -3.1, 0.0], lip_lower_side_r: [0.0, -2.5, 0.0], lip_upper: [0.0, 0.4, 0.0] }) },
  AU26: { name: 'Jaw Drop', muscle: 'masseter relaxed, temporalis/internal pterygoid relaxed', description: 'the jaw drops; the lips part',
    markers: sym({ chin: [0.0, -11.7, -4.9], chin_boss: [0.0, -10.9, -3.9], lip_lower: [0.0, -9.4, -2.6], lip_lower_inner: [0.0, -10.1, -2.6], lip_lower_side_r: [0.4, -8.1, -2.0], mouth_corner_r: [0.7, -3.4, -0.7], lip_upper_inner: [0.0, 0.8, 0.0] }) },
  AU27: { name: 'Mouth Stretch', muscle: 'pterygoids, digastric', description: 'the mouth is stretched wide open by pulling the jaw far down',
    markers: sym({ chin: [0.0, -16.0, -6.0], chin_boss: [0.0, -15.0, -5.0], lip_lower: [0.0, -13.0, -3.5], lip_lower_inner: [0.0, -14.0, -3.5], lip_lower_side_r: [0.8, -11.0, -2.5], mouth_corner_r: [2.4, -5.0, -1.0], lip_upper_inner: [0.0, 1.6, 0.0], lip_upper: [0.0, 0.8, 0.0], lip_upper_side_r: [0.0, 0.8, 0.0], nasolabial_r: [0.0, -1.4, 0.0], malar_r: [0.0, -0.8, 0.0] }) },
  AU43: { name: 'Eyes Closed', muscle: 'orbicularis oculi relaxation of levator', description: 'the upper lid drops until the eye is closed (also used for blinks, AU45)',
    markers: sym({ lid_upper_r: [0.0, -6.4, 0.6], lid_upper_inner_r: [0.0, -6.2, 0.6], lid_upper_outer_r: [0.0, -5.6, 0.5], lid_lower_r: [0.0, 0.5, 0.0], brow_inner_lower_r: [0.0, -0.3, 0.0] }) },
};

/**
 * The six emotions: Ekman & Friesen prototype AU combinations (EMFACS / FACS Investigator's Guide)
 * with intensities 0..1, the function key, and the balloon reaction parameters.
 */
export const EMOTIONS = {
  happiness: { key: 'F3', aus: { AU6: 0.8, AU12: 1.0, AU25: 0.35 },
    balloon: { scale: 1.05, scaleTimeS: 0.6, tint: '#ffd24a', tintAmount: 0.2, bounceAmplitudeM: 0.04, bounceHz: 1.6, swayPitchDeg: 10, swayRollDeg: 12, swayHz: 0.8, tiltForwardDeg: 0, shiverAmplitudeM: 0, shiverHz: 0, sinkM: 0 } },
  sadness: { key: 'F2', aus: { AU1: 0.9, AU4: 0.45, AU15: 0.85, AU17: 0.45, AU43: 0.2 },
    balloon: { scale: 0.86, scaleTimeS: 4.0, tint: '#4a64c8', tintAmount: 0.4, bounceAmplitudeM: 0, bounceHz: 0, swayPitchDeg: 0, swayRollDeg: 3, swayHz: 0.2, tiltForwardDeg: 16, shiverAmplitudeM: 0, shiverHz: 0, sinkM: 0.15 } },
  anger: { key: 'F1', aus: { AU4: 1.0, AU5: 0.8, AU7: 0.8, AU23: 1.0, AU24: 0.8, AU17: 0.4 },
    balloon: { scale: 1.4, scaleTimeS: 3.0, tint: '#e01e1e', tintAmount: 0.85, bounceAmplitudeM: 0, bounceHz: 0, swayPitchDeg: 0, swayRollDeg: 0, swayHz: 0, tiltForwardDeg: 6, shiverAmplitudeM: 0.006, shiverHz: 9, sinkM: 0 } },
  disgust: { key: 'F4', aus: { AU9: 1.0, AU10: 0.9, AU4: 0.3, AU6: 0.5, AU7: 0.4, AU15: 0.8, AU17: 0.6, AU25: 0.3 },
    balloon: { scale: 0.94, scaleTimeS: 0.8, tint: '#7aa83a', tintAmount: 0.45, bounceAmplitudeM: 0, bounceHz: 0, swayPitchDeg: 0, swayRollDeg: 0, swayHz: 0, tiltForwardDeg: -12, yawAwayDeg: 25, shiverAmplitudeM: 0, shiverHz: 0, sinkM: 0 } },
  surprise: { key: 'F5', aus: { AU1: 1.0, AU2: 1.0, AU5: 0.9, AU25: 0.6, AU26: 0.8 },
    balloon: { scale: 1.06, scaleTimeS: 0.15, tint: '#ffffff', tintAmount: 0.15, bounceAmplitudeM: 0.35, bounceHz: 2.6, swayPitchDeg: 0, swayRollDeg: 0, swayHz: 0, tiltForwardDeg: -5, shiverAmplitudeM: 0, shiverHz: 0, sinkM: 0 } },
  fear: { key: 'F6', aus: { AU1: 1.0, AU2: 0.5, AU4: 0.8, AU5: 1.0, AU7: 0.3, AU20: 1.0, AU25: 0.7, AU26: 0.2 },
    balloon: { scale: 0.8, scaleTimeS: 0.4, tint: '#b8d0ea', tintAmount: 0.45, bounceAmplitudeM: 0, bounceHz: 0, swayPitchDeg: 0, swayRollDeg: 0, swayHz: 0, tiltForwardDeg: -8, shiverAmplitudeM: 0.02, shiverHz: 13, sinkM: 0.05 } },
};

/** Builds both documents. @returns {{au: object, emotions: object}} */
export function buildAuAndEmotions() {
  const names = new Set(EXPRESSION_MARKERS.map(([n]) => n));
  for (const [au, def] of Object.entries(ACTION_UNITS)) {
    for (const m of Object.keys(def.markers)) if (!names.has(m)) throw new Error(`${au}: unknown marker ${m}`);
  }
  const au = {
    version: 1,
    units: 'mm of marker displacement at AU intensity 1 (FACS maximum, E) on the standard face',
    frame: 'x right (subject\'s left), y up, z toward the viewer; markers: static/models/face-model.json markers.expression',
    source: 'authored from the FACS Manual appearance changes (Ekman, Friesen & Hager 2002) by scripts/face/author-au.js',
    actionUnits: Object.fromEntries(Object.entries(ACTION_UNITS).map(([k, v]) => [k, { name: v.name, muscle: v.muscle, description: v.description, markers: v.markers }])),
  };
  for (const [e, def] of Object.entries(EMOTIONS)) {
    for (const k of Object.keys(def.aus)) if (!ACTION_UNITS[k]) throw new Error(`${e}: unknown AU ${k}`);
  }
  const emotions = {
    version: 1,
    source: 'Ekman & Friesen prototypes (EMFACS) as AU intensities 0..1; balloon reactions authored by scripts/face/author-au.js',
    timing: { onsetS: 0.35, apexS: 2.0, offsetS: 0.6 },
    balloonParameters: {
      scale: 'target body scale factor (1 = rest)', scaleTimeS: 'time constant of the swell/shrink (s)', tint: 'body colour the avatar blends toward',
      tintAmount: '0..1 blend toward tint', bounceAmplitudeM: 'vertical bounce amplitude (m)', bounceHz: 'bounce frequency (Hz)',
      swayPitchDeg: 'back/forth sway amplitude (deg)', swayRollDeg: 'left/right sway amplitude (deg)', swayHz: 'sway frequency (Hz)',
      tiltForwardDeg: 'static forward lean (deg, negative leans back)', yawAwayDeg: 'turn away from the others (deg)',
      shiverAmplitudeM: 'fast horizontal tremble amplitude (m)', shiverHz: 'tremble frequency (Hz)', sinkM: 'how far the body sinks (m)',
    },
    emotions: EMOTIONS,
  };
  return { au, emotions };
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const { au, emotions } = buildAuAndEmotions();
  writeFileSync(join(ROOT, 'static/models/au.json'), formatJson(au) + '\n');
  writeFileSync(join(ROOT, 'static/models/emotions.json'), formatJson(emotions) + '\n');
  console.log(`[face] wrote static/models/au.json (${Object.keys(au.actionUnits).length} AUs) and static/models/emotions.json`);
}
