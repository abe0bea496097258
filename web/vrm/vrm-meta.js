/**
 * The VRMC_vrm 1.0 extension of an exported avatar (https://github.com/vrm-c/vrm-specification,
 * specification/VRMC_vrm-1.0): meta (name, authors, the licence the user picked, thumbnail),
 * humanoid bones, lookAt, first-person annotations and expressions, written against the glTF JSON
 * that three.js's GLTFExporter produced (nodes found by name). Plain data, no DOM.
 * @module web/vrm/vrm-meta
 */

/** VRM 1.0's licence document, the only value meta.licenseUrl takes. */
export const VRM_LICENSE_URL = 'https://vrm.dev/licenses/1.0/';

/**
 * The licences the user can pick. The face is a real person's photo, so every choice refuses
 * violent, sexual, political or religious, and antisocial or hateful use.
 */
export const LICENCES = Object.freeze({
  personal: {
    label: 'Personal use only (only I wear it; no changes, no sharing)',
    meta: { avatarPermission: 'onlyAuthor', commercialUsage: 'personalNonProfit', creditNotation: 'required', allowRedistribution: false, modification: 'prohibited' },
  },
  'others-noncommercial': {
    label: 'Anyone may wear it, not for profit (no changes, no sharing)',
    meta: { avatarPermission: 'everyone', commercialUsage: 'personalNonProfit', creditNotation: 'required', allowRedistribution: false, modification: 'prohibited' },
  },
  'others-commercial': {
    label: 'Anyone may wear, change and share it, also for profit (credit me)',
    meta: { avatarPermission: 'everyone', commercialUsage: 'corporation', creditNotation: 'required', allowRedistribution: true, modification: 'allowModificationRedistribution' },
  },
});
/** What the download offers first. */
export const DEFAULT_LICENCE = 'personal';

/** The humanoid bones an export names (VRM 1.0's 15 required bones, plus chest, neck and the eyes). */
export const HUMAN_BONES = Object.freeze([
  'hips', 'spine', 'chest', 'neck', 'head', 'leftEye', 'rightEye',
  'leftUpperLeg', 'leftLowerLeg', 'leftFoot', 'rightUpperLeg', 'rightLowerLeg', 'rightFoot',
  'leftUpperArm', 'leftLowerArm', 'leftHand', 'rightUpperArm', 'rightLowerArm', 'rightHand',
]);

/** An export that cannot be made, with a stable code. */
export class VrmExportError extends Error {
  /** @param {string} code e.g. ERR_VRM_NODE, ERR_VRM_LICENCE, ERR_VRM_NAME @param {string} message */
  constructor(code, message) {
    super(message);
    this.code = code;
  }
}

/**
 * VRM meta for a user's avatar.
 * @param {object} o
 * @param {string} o.name the avatar's (the profile's) name
 * @param {string} [o.licence=DEFAULT_LICENCE] a key of LICENCES
 * @param {number} [o.thumbnailImage] image index of the thumbnail
 * @param {string} [o.version='1']
 * @returns {object}
 * @throws {VrmExportError} ERR_VRM_NAME, ERR_VRM_LICENCE
 */
export function vrmMeta({ name, licence = DEFAULT_LICENCE, thumbnailImage, version = '1' }) {
  const clean = String(name ?? '').trim();
  if (!clean) throw new VrmExportError('ERR_VRM_NAME', 'give the avatar a name first');
  const chosen = LICENCES[licence];
  if (!chosen) throw new VrmExportError('ERR_VRM_LICENCE', `unknown licence "${licence}": one of ${Object.keys(LICENCES).join(', ')}`);
  return {
    name: clean,
    version,
    authors: [clean],
    copyrightInformation: `Face and photo: ${clean}. Face mesh topology: MediaPipe canonical face model (Apache-2.0).`,
    licenseUrl: VRM_LICENSE_URL,
    ...chosen.meta,
    allowExcessivelyViolentUsage: false,
    allowExcessivelySexualUsage: false,
    allowPoliticalOrReligiousUsage: false,
    allowAntisocialOrHateUsage: false,
    thirdPartyLicenses: 'The face mesh follows the MediaPipe canonical face model (Google LLC, Apache License 2.0).',
    ...(Number.isInteger(thumbnailImage) ? { thumbnailImage } : {}),
  };
}

/**
 * The index of the node with this name.
 * @param {object} json glTF JSON
 * @param {string} name
 * @returns {number}
 * @throws {VrmExportError} ERR_VRM_NODE
 */
export function nodeIndex(json, name) {
  const i = (json.nodes ?? []).findIndex((n) => n.name === name);
  if (i < 0) throw new VrmExportError('ERR_VRM_NODE', `the exported file has no node "${name}"`);
  return i;
}

/**
 * Builds the VRMC_vrm extension.
 * @param {object} o
 * @param {object} o.json the glTF JSON (nodes and meshes are read, not changed)
 * @param {object} o.meta vrmMeta()
 * @param {Record<string, string>} o.bones humanoid bone name -> node name (every HUMAN_BONES entry)
 * @param {string} o.faceNode name of the node whose mesh holds the expression morph targets
 * @param {string[]} o.headMeshNodes nodes drawn only for others (the head's meshes: firstPerson thirdPersonOnly)
 * @param {{name: string, preset: boolean, empty?: boolean}[]} o.expressions in order; each
 *   non-empty one binds the face mesh's morph target of the same name at weight 1
 * @param {{offsetFromHeadBone: number[], maxYawDeg: number, maxPitchDeg: number}} o.lookAt
 *   eye bones turn at most this far (reached when the target is 90 degrees off)
 * @returns {object} the VRMC_vrm object
 * @throws {VrmExportError} ERR_VRM_NODE, ERR_VRM_EXPRESSION
 */
export function buildVrmExtension({ json, meta, bones, faceNode, headMeshNodes, expressions, lookAt }) {
  const humanBones = {};
  for (const bone of HUMAN_BONES) {
    if (!bones[bone]) throw new VrmExportError('ERR_VRM_NODE', `no node for the humanoid bone ${bone}`);
    humanBones[bone] = { node: nodeIndex(json, bones[bone]) };
  }
  const face = nodeIndex(json, faceNode);
  const targetNames = json.meshes?.[json.nodes[face].mesh]?.extras?.targetNames ?? [];
  const preset = {};
  const custom = {};
  for (const e of expressions) {
    const def = { isBinary: false, overrideBlink: 'none', overrideLookAt: 'none', overrideMouth: 'none' };
    if (!e.empty) {
      const index = targetNames.indexOf(e.name);
      if (index < 0) throw new VrmExportError('ERR_VRM_EXPRESSION', `the face mesh has no morph target "${e.name}"`);
      def.morphTargetBinds = [{ node: face, index, weight: 1 }];
    }
    // The emotions' mouths move with speech on top (as in the room), the blinks close the eyes on
    // top of any emotion: no override anywhere.
    (e.preset ? preset : custom)[e.name] = def;
  }
  const range = (outputScale) => ({ inputMaxValue: 90, outputScale });
  return {
    specVersion: '1.0',
    meta,
    humanoid: { humanBones },
    firstPerson: { meshAnnotations: headMeshNodes.map((n) => ({ node: nodeIndex(json, n), type: 'thirdPersonOnly' })) },
    lookAt: {
      type: 'bone',
      offsetFromHeadBone: lookAt.offsetFromHeadBone,
      rangeMapHorizontalInner: range(lookAt.maxYawDeg),
      rangeMapHorizontalOuter: range(lookAt.maxYawDeg),
      rangeMapVerticalDown: range(lookAt.maxPitchDeg),
      rangeMapVerticalUp: range(lookAt.maxPitchDeg),
    },
    expressions: { preset, custom },
  };
}
