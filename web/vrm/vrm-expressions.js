/**
 * Which VRM 1.0 expressions an exported avatar carries and what each is made of, in the face
 * model's own terms (AU intensities and mouth key shapes), and the morph target each bakes into.
 *
 * - The five vowel presets come from the mouth key shapes of static/models/mouth.json
 *   (aa = /a/, ih = /i/, ou = /u/, ee = /e/, oh = /o/): the mouth parameters' offsets from the
 *   closed mouth, in mm, times each parameter's field.
 * - blink is AU43 at 1 (eyes closed: the channel the room's blinks drive, web/render/face/
 *   expression.js createBlinker; FACS codes the blink itself AU45, a fast AU43), blinkLeft and
 *   blinkRight its halves (the subject's left is +x).
 * - happy, angry, sad, surprised are the user's happiness, anger, sadness, surprise (their emotion
 *   set: the AU editor's, else static/models/emotions.json); relaxed is not one of the project's
 *   emotions: it is a calm, contented version of happiness (its AUs at 0.45, lips not parted);
 *   neutral has no morph target (the rest face).
 * - Every other emotion of the set (disgust, fear and the user's own) is a custom expression
 *   under its own name.
 *
 * Plain data, no DOM and no three.js.
 * @module web/vrm/vrm-expressions
 */

/** VRM vowel presets and the mouth.json key shape each is made from. */
export const VOWEL_PRESETS = Object.freeze({ aa: 'a', ih: 'i', ou: 'u', ee: 'e', oh: 'o' });
/** VRM emotion presets and the project's emotion each is made from. */
export const EMOTION_PRESETS = Object.freeze({ happy: 'happiness', angry: 'anger', sad: 'sadness', surprised: 'surprise' });
/** The AU a blink closes the eyes with. */
export const BLINK_AU = 'AU43';
/** relaxed = happiness at this share, without the parted lips (AU25, AU26). */
export const RELAXED_SHARE = 0.45;
/** blinkLeft and blinkRight blend across this far either side of the midline (mm). */
export const SIDE_BLEND_MM = 2;
/** Every preset name of VRM 1.0 (a custom expression must not take one). */
export const VRM_PRESET_NAMES = Object.freeze([
  'happy', 'angry', 'sad', 'relaxed', 'surprised', 'aa', 'ih', 'ou', 'ee', 'oh',
  'blink', 'blinkLeft', 'blinkRight', 'lookUp', 'lookDown', 'lookLeft', 'lookRight', 'neutral',
]);

/**
 * @typedef {object} VrmExpressionDef
 * @property {string} name the expression's name in the file (a preset's name, or the custom name)
 * @property {boolean} preset a VRM preset (else custom)
 * @property {Record<string, number>} aus AU intensities (0..1)
 * @property {number[]|null} mouthDeltaMm offsets of the 13 mouth parameters from the closed mouth (mm), or null
 * @property {'both'|'left'|'right'} side which half of the face moves
 * @property {string} source where it comes from, in words (shown in docs and tests)
 * @property {boolean} [empty] no morph target (neutral)
 */

/**
 * The expressions of an exported avatar, presets first.
 * @param {object} o
 * @param {{emotions: Record<string, {aus: Record<string, number>}>}} o.emotionSet the user's
 *   emotion set (web/world/emotion-set.js loadEmotionSet) or emotions.json's `emotions` wrapped alike
 * @param {object} o.mouth static/models/mouth.json
 * @returns {VrmExpressionDef[]}
 */
export function vrmExpressionDefs({ emotionSet, mouth }) {
  const closed = mouth.keyShapes.closed;
  const defs = [];
  for (const [name, key] of Object.entries(VOWEL_PRESETS)) {
    const shape = mouth.keyShapes[key];
    defs.push({ name, preset: true, aus: {}, mouthDeltaMm: shape.map((v, i) => v - closed[i]), side: 'both', source: `mouth key shape /${key}/` });
  }
  defs.push({ name: 'blink', preset: true, aus: { [BLINK_AU]: 1 }, mouthDeltaMm: null, side: 'both', source: `${BLINK_AU} at 1` });
  defs.push({ name: 'blinkLeft', preset: true, aus: { [BLINK_AU]: 1 }, mouthDeltaMm: null, side: 'left', source: `${BLINK_AU} at 1, the subject's left eye` });
  defs.push({ name: 'blinkRight', preset: true, aus: { [BLINK_AU]: 1 }, mouthDeltaMm: null, side: 'right', source: `${BLINK_AU} at 1, the subject's right eye` });
  const emotions = emotionSet.emotions;
  const ausOf = (name) => ({ ...(emotions[name]?.aus ?? {}) });
  for (const [preset, emotion] of Object.entries(EMOTION_PRESETS)) {
    defs.push({ name: preset, preset: true, aus: ausOf(emotion), mouthDeltaMm: null, side: 'both', source: `emotion ${emotion}` });
  }
  const relaxed = {};
  for (const [au, w] of Object.entries(ausOf('happiness'))) if (au !== 'AU25' && au !== 'AU26') relaxed[au] = w * RELAXED_SHARE;
  defs.splice(defs.length - 1, 0, { name: 'relaxed', preset: true, aus: relaxed, mouthDeltaMm: null, side: 'both', source: `emotion happiness x ${RELAXED_SHARE}, lips closed` });
  defs.push({ name: 'neutral', preset: true, aus: {}, mouthDeltaMm: null, side: 'both', source: 'the rest face', empty: true });
  const mapped = new Set(Object.values(EMOTION_PRESETS));
  const taken = new Set(defs.map((d) => d.name));
  for (const name of Object.keys(emotions)) {
    if (mapped.has(name) || name === 'neutral') continue;
    let custom = name;
    while (taken.has(custom)) custom = `${custom} (custom)`;
    taken.add(custom);
    defs.push({ name: custom, preset: false, aus: ausOf(name), mouthDeltaMm: null, side: 'both', source: `emotion ${name}` });
  }
  return defs;
}

/**
 * The displacement (mm) an expression makes at each exported vertex: the AU fields at their
 * intensities plus the mouth fields at the key shape's offsets, on the chosen half of the face.
 * The same sum the room's avatar makes every frame (web/render/face/face-avatar.js), done once.
 * @param {VrmExpressionDef} def
 * @param {object} o
 * @param {{auNames: string[], au: Float32Array[], mouthNames: string[], mouth: Float32Array[]}} o.fields
 *   computeFaceFields() of the exported face (per model vertex, xyz mm)
 * @param {ArrayLike<number>} o.vertices model vertex index of each exported vertex
 * @param {ArrayLike<number>} o.positions the face's rest positions (mm, per model vertex), for `side`
 * @returns {Float32Array} xyz mm per exported vertex
 * @throws {Error} an AU the fields do not have
 */
export function bakeExpression(def, { fields, vertices, positions }) {
  const out = new Float32Array(vertices.length * 3);
  const terms = [];
  for (const [au, w] of Object.entries(def.aus)) {
    const i = fields.auNames.indexOf(au);
    if (i < 0) throw new Error(`expression ${def.name}: no field for ${au}`);
    if (w) terms.push([fields.au[i], w]);
  }
  if (def.mouthDeltaMm) {
    if (def.mouthDeltaMm.length !== fields.mouth.length) throw new Error(`expression ${def.name}: ${def.mouthDeltaMm.length} mouth values for ${fields.mouth.length} fields`);
    def.mouthDeltaMm.forEach((d, i) => { if (d) terms.push([fields.mouth[i], d]); });
  }
  for (let k = 0; k < vertices.length; k++) {
    const v = vertices[k];
    // one side: full weight beyond SIDE_BLEND_MM of the midline, blended across it, so that
    // left + right is exactly both (the eyelids' fall-off reaches the bridge of the nose)
    let s = 1;
    if (def.side !== 'both') {
      const toLeft = Math.min(1, Math.max(0, 0.5 + positions[v * 3] / (2 * SIDE_BLEND_MM)));
      s = def.side === 'left' ? toLeft : 1 - toLeft;
      if (s === 0) continue;
    }
    for (const [field, w] of terms) {
      out[k * 3] += s * w * field[v * 3];
      out[k * 3 + 1] += s * w * field[v * 3 + 1];
      out[k * 3 + 2] += s * w * field[v * 3 + 2];
    }
  }
  return out;
}
