/**
 * Builds the binary rig blob read by the `face` wasm module (layout: wasm-dsp/face/src/blob.rs and
 * docs/face-model.md). Plain data in, ArrayBuffer out: no three.js, usable in Node and the browser.
 * @module protocol/rig-blob
 */

/** `FRIG` as a little-endian u32. */
export const RIG_MAGIC = 0x47495246;
/** Blob layout version. */
export const RIG_VERSION = 1;
/** Fixed header size in bytes. */
export const RIG_HEADER_BYTES = 88;

/**
 * Encodes a rig.
 * @param {object} o
 * @param {object} o.model the face model (static/models/face-model.json)
 * @param {ArrayLike<number>} [o.positions=o.model.positions] positions of the face being rigged (mm),
 *   e.g. a personal model fitted to a photo; the standard face when omitted
 * @param {number[]} o.markerVertices marker vertex indices
 * @param {ArrayLike<number>} o.displacements channel-major marker displacements on the standard
 *   face, `channels x markers x 3` (mm)
 * @returns {ArrayBuffer}
 */
export function buildRigBlob({ model, positions = model.positions, markerVertices, displacements }) {
  const n = model.counts.vertices;
  const m = markerVertices.length;
  if (positions.length !== n * 3) throw new RangeError(`positions must hold ${n * 3} numbers, got ${positions.length}`);
  if (displacements.length % (m * 3) !== 0) throw new RangeError(`displacements length ${displacements.length} is not a multiple of ${m * 3}`);
  const c = displacements.length / (m * 3);
  const bytes = RIG_HEADER_BYTES + 4 * (3 * n + n + n + m + 3 * m * c);
  const buf = new ArrayBuffer(bytes);
  const u = new Uint32Array(buf);
  const f = new Float32Array(buf);
  const rig = model.rig;
  u.set([RIG_MAGIC, RIG_VERSION, n, m, c, rig.chinVertex], 0);
  const s = rig.sizeLandmarks;
  u.set([s.right, s.left, s.top, s.bottom], 6);
  f.set([
    rig.cylinder.cx, rig.cylinder.cz, rig.cylinder.radius, rig.mouthGapMm, rig.cornerHalfWidthMm,
    rig.gapTaperMm, rig.falloffMm, rig.jawHinge.y, rig.jawHinge.z, rig.standardSize.widthMm,
    rig.standardSize.heightMm, 0,
  ], 10);
  let o = RIG_HEADER_BYTES / 4;
  f.set(positions, o); o += 3 * n;
  u.set(model.layer, o); o += n;
  f.set(model.jawWeight, o); o += n;
  u.set(markerVertices, o); o += m;
  f.set(displacements, o);
  return buf;
}

/**
 * Marker displacements of the 13 mouth parameters (per +1 mm of each) from the model's mouth rules.
 * @param {object} model
 * @returns {{names: string[], markerVertices: number[], displacements: Float32Array}}
 */
export function mouthChannels(model) {
  const rules = model.mouthRules.displacements;
  return {
    names: model.mouthControlPoints.map((p) => p.name),
    markerVertices: model.markers.mouth.map((mk) => mk.vertex),
    displacements: Float32Array.from(rules.flat(2)),
  };
}

/**
 * Marker displacements of each Action Unit (at intensity 1) from au.json.
 * @param {object} model
 * @param {object} auJson static/models/au.json
 * @returns {{names: string[], markerVertices: number[], displacements: Float32Array}}
 * @throws {Error} when an AU names a marker the model does not have
 */
export function auChannels(model, auJson) {
  const markers = model.markers.expression;
  const index = new Map(markers.map((mk, i) => [mk.name, i]));
  const names = Object.keys(auJson.actionUnits);
  const displacements = new Float32Array(names.length * markers.length * 3);
  names.forEach((au, c) => {
    for (const [marker, d] of Object.entries(auJson.actionUnits[au].markers)) {
      const i = index.get(marker);
      if (i === undefined) throw new Error(`${au}: unknown expression marker "${marker}"`);
      displacements.set(d, (c * markers.length + i) * 3);
    }
  });
  return { names, markerVertices: markers.map((mk) => mk.vertex), displacements };
}
