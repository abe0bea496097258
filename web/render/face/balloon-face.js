/**
 * Puts a face avatar on the front of a balloon body: scales the face to a share of the balloon's
 * height and sinks it into the surface so its edges disappear inside the balloon (the face reads as
 * a mask on the balloon, as in the paper's avatars). No three.js import: it sets object fields.
 * @module web/render/face/balloon-face
 */

/**
 * @param {import('three').Object3D} faceObject `createFaceAvatar(...).object`
 * @param {object} o
 * @param {number} o.radiusM balloon sphere radius (m)
 * @param {[number, number, number]} [o.scale=[1, 1, 1]] the balloon mesh's scale (ellipsoid)
 * @param {number} [o.heightShare=0.5] face height (forehead to chin) as a share of the balloon height
 * @param {'-z'|'+z'} [o.front='-z'] which way the body faces
 * @param {number} [o.standardHeightMm=176.65] face height of the model (model.rig.standardSize.heightMm)
 * @param {number} [o.surfaceDepthMm=12] model z (mm) that lands on the balloon's front point: the
 *   face (eyes z 38, lips 60, nose 76) stands out, its rim (temples and jaw, z < 10) sinks in
 * @returns {{metresPerMm: number}}
 */
export function placeFaceOnBalloon(faceObject, { radiusM, scale = [1, 1, 1], heightShare = 0.5, front = '-z', standardHeightMm = 176.65, surfaceDepthMm = 12 }) {
  const heightM = 2 * radiusM * scale[1] * heightShare;
  const metresPerMm = heightM / standardHeightMm;
  // the avatar's mesh is already scaled mm -> m by 0.001; scale the wrapper by the rest
  faceObject.scale.setScalar(metresPerMm / 0.001);
  const frontZ = radiusM * scale[2];
  // the face's centre height (mm, the middle of forehead..chin) goes to the balloon's centre height
  const centreYmm = -5.7;
  faceObject.position.set(0, -centreYmm * metresPerMm, 0);
  if (front === '-z') {
    faceObject.rotation.set(0, Math.PI, 0);
    faceObject.position.z = -(frontZ - surfaceDepthMm * metresPerMm);
  } else {
    faceObject.rotation.set(0, 0, 0);
    faceObject.position.z = frontZ - surfaceDepthMm * metresPerMm;
  }
  return { metresPerMm };
}
