// The camera's AU estimator (web/camera/au-from-landmarks.js) on landmarks of the standard face
// deformed by the real face fields (the wasm deformation the room draws), seen through a camera
// that moves, rolls and scales the face, with landmark jitter.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { model, au, fields } from '../../face/standard-face.js';
import { AuEstimator, CAMERA_AUS, FEATURE_NAMES, MESH_RESPONSE, faceFeatures, faceFrame, fitAus, modelLandmarks, auBasis, responseKey } from '../../../web/camera/au-from-landmarks.js';
import { seededRandom } from '../../../protocol/seeded-random.js';

/**
 * The standard face deformed by `weights` through the face fields (every vertex, not only the
 * markers), rotated by yaw/pitch (degrees, about the eyes), then put on a 640x480 image: scaled to
 * `pxPerMm`, rolled by `rollDeg`, centred at (cx, cy), with ±jitterPx uniform noise.
 */
function camera(weights = {}, { pxPerMm = 3, rollDeg = 0, yawDeg = 0, pitchDeg = 0, cx = 320, cy = 240, jitterPx = 0, rand = Math.random } = {}) {
  const out = [];
  const y = (yawDeg * Math.PI) / 180;
  const p = (pitchDeg * Math.PI) / 180;
  const r = (rollDeg * Math.PI) / 180;
  const eyeZ = (model.positions[3 * 33 + 2] + model.positions[3 * 263 + 2]) / 2;
  for (let i = 0; i < 468; i++) {
    let x = model.positions[3 * i];
    let yy = model.positions[3 * i + 1];
    let z = model.positions[3 * i + 2] - eyeZ;
    for (const [name, w] of Object.entries(weights)) {
      const f = fields.au[fields.auNames.indexOf(name)];
      x += w * f[3 * i]; yy += w * f[3 * i + 1]; z += w * f[3 * i + 2];
    }
    // yaw: turn toward the subject's left (+x), pitch: nose up
    [x, z] = [x * Math.cos(y) + z * Math.sin(y), -x * Math.sin(y) + z * Math.cos(y)];
    [yy, z] = [yy * Math.cos(p) + z * Math.sin(p), -yy * Math.sin(p) + z * Math.cos(p)];
    const ix = x * pxPerMm;
    const iy = -yy * pxPerMm;
    out.push([
      cx + ix * Math.cos(r) - iy * Math.sin(r) + (rand() * 2 - 1) * jitterPx,
      cy + ix * Math.sin(r) + iy * Math.cos(r) + (rand() * 2 - 1) * jitterPx,
    ]);
  }
  return out;
}

/**
 * These landmarks follow the face exactly (the deformed model), unlike the face mesh, which
 * reports only part of each motion: the estimator reads them with the model's own geometry
 * (no mesh response) and no ridge, except where a test says otherwise.
 */
const EXACT = { meshResponse: null, ridge: 0 };

/** Runs a calibrated estimator over `frames` frames of one expression, 30 fps; returns the last output. */
function estimate(est, weights, opts, { startS = 2, frames = 15 } = {}) {
  let out;
  for (let k = 0; k < frames; k++) out = est.update(camera(weights, opts), startS + k / 30);
  return out;
}

function calibrated(o = {}) {
  const est = new AuEstimator({ model, au, ...EXACT, ...o });
  est.calibrate(0);
  for (let k = 0; k <= 31; k++) est.update(camera({}, o.camera), k / 30);
  assert.equal(est.calibrated, true);
  return est;
}

test('the feature vector does not change when the face moves, scales or rolls on the image', () => {
  const a = faceFeatures(camera({ AU12: 0.6 })).features;
  const b = faceFeatures(camera({ AU12: 0.6 }, { pxPerMm: 1.7, rollDeg: 25, cx: 100, cy: 400 }));
  for (let i = 0; i < a.length; i++) assert.ok(Math.abs(a[i] - b.features[i]) < 1e-9, `feature ${i}: ${a[i]} vs ${b.features[i]}`);
  // the roll is read off the eye line (image y down: positive = the subject's left eye lower)
  assert.ok(Math.abs(b.rollDeg - 25) < 1e-9, `roll ${b.rollDeg}`);
  assert.equal(faceFeatures(camera().slice(0, 400)), null);
  assert.equal(faceFrame(Array.from({ length: 468 }, () => [5, 5])), null);
});

test('each AU alone, and the test clip\'s mixtures, are recovered from the deformed standard face', () => {
  const { basis } = auBasis(model, au, CAMERA_AUS, null);
  const n0 = faceFeatures(modelLandmarks(model, au)).features;
  const cases = [
    ...CAMERA_AUS.map((name) => ({ [name]: 0.8 })),
    { AU6: 1, AU12: 1 }, { AU1: 1, AU2: 1 }, { AU26: 1 }, { AU25: 0.5, AU26: 0.5 }, { AU1: 0.5, AU4: 0.6, AU15: 0.7 },
  ];
  for (const weights of cases) {
    const f = faceFeatures(camera(weights, { pxPerMm: 1 })).features;
    const w = fitAus(basis, f.map((v, i) => v - n0[i]));
    CAMERA_AUS.forEach((name, a) => {
      // exact up to the solver's convergence: the fields move marker vertices exactly with their markers
      assert.ok(Math.abs(w[a] - (weights[name] ?? 0)) < 0.02, `${JSON.stringify(weights)}: ${name} = ${w[a].toFixed(3)}`);
    });
  }
});

test('calibrated on a neutral face, the estimator follows smiles, raised brows and an open jaw through jitter', () => {
  const rand = seededRandom(19);
  const opts = { pxPerMm: 2, jitterPx: 0.5, rand };
  const est = calibrated({ camera: opts });
  const neutral = estimate(est, {}, opts);
  const smile = estimate(est, { AU12: 1, AU6: 1 }, opts, { startS: 3 });
  const brows = estimate(est, { AU1: 1, AU2: 1 }, opts, { startS: 4 });
  const jaw = estimate(est, { AU26: 1 }, opts, { startS: 5 });
  for (const name of CAMERA_AUS) assert.ok(neutral.aus[name] < 0.2, `neutral ${name} = ${neutral.aus[name]}`);
  assert.ok(smile.aus.AU12 > 0.8 && smile.aus.AU6 > 0.6, `smile ${JSON.stringify(smile.aus)}`);
  assert.ok(smile.aus.AU1 < 0.2 && smile.aus.AU26 < 0.2, `smile ${JSON.stringify(smile.aus)}`);
  assert.ok(brows.aus.AU1 > 0.8 && brows.aus.AU2 > 0.8 && brows.aus.AU12 < 0.2, `brows ${JSON.stringify(brows.aus)}`);
  assert.ok(jaw.aus.AU26 > 0.8 && jaw.aus.AU12 < 0.2 && jaw.aus.AU1 < 0.2, `jaw ${JSON.stringify(jaw.aus)}`);
});

test('the user\'s own neutral face is the zero: a face that differs from the standard one reads neutral after calibration', () => {
  // someone whose resting mouth is wider and brows higher than the standard face's
  const own = { AU12: 0.3, AU2: 0.4 };
  const est = new AuEstimator({ model, au, ...EXACT });
  est.calibrate(0);
  let out;
  for (let k = 0; k <= 31; k++) out = est.update(camera(own), k / 30);
  assert.equal(out.calibrated, true);
  const still = estimate(est, own, {});
  for (const name of CAMERA_AUS) assert.equal(still.aus[name], 0, `${name} = ${still.aus[name]}`);
  // an uncalibrated estimator says so and estimates nothing
  const fresh = new AuEstimator({ model, au }).update(camera({ AU12: 1 }), 0);
  assert.equal(fresh.calibrated, false);
  assert.equal(fresh.aus.AU12, 0);
});

test('calibration takes calibrationS of frames, and reports its progress', () => {
  const est = new AuEstimator({ model, au, calibrationS: 1 });
  est.calibrate(10);
  // a smiling frame taken before the step began (still in flight) does not enter the neutral face
  est.update(camera({ AU12: 1 }), 9.9);
  const half = est.update(camera(), 10.5);
  assert.equal(half.calibrating, true);
  assert.equal(half.calibrationProgress, 0.5);
  const done = est.update(camera(), 11);
  assert.equal(done.calibrating, false);
  assert.equal(done.calibrated, true);
  assert.equal(done.calibrationProgress, 1);
  const neutral = faceFeatures(camera()).features;
  est.neutral.features.forEach((v, i) => assert.ok(Math.abs(v - neutral[i]) < 1e-9, `neutral feature ${i}: ${v} vs ${neutral[i]}`));
});

test('head yaw, pitch and roll relative to the neutral pose', () => {
  const est = calibrated({ smoothingS: 0 });
  const turned = est.update(camera({}, { yawDeg: 20 }), 3);
  assert.ok(Math.abs(turned.head.yawDeg - 20) < 3, `yaw ${turned.head.yawDeg}`);
  assert.ok(Math.abs(turned.head.pitchDeg) < 3, `pitch ${turned.head.pitchDeg}`);
  const up = est.update(camera({}, { pitchDeg: 15 }), 4);
  assert.ok(Math.abs(up.head.pitchDeg - 15) < 3, `pitch ${up.head.pitchDeg}`);
  const rolled = est.update(camera({}, { rollDeg: -12 }), 5);
  assert.ok(Math.abs(rolled.head.rollDeg + 12) < 1e-6, `roll ${rolled.head.rollDeg}`);
  // a turned head is not read as an expression
  for (const name of CAMERA_AUS) assert.ok(turned.aus[name] < 0.25, `turned: ${name} = ${turned.aus[name]}`);
});

test('smoothing: a step reaches 1 - e^-1 of its height after one time constant; a lost face relaxes to neutral', () => {
  const est = calibrated({ smoothingS: 0.1, deadZone: 0 });
  est.update(camera(), 2);
  const after = est.update(camera({ AU12: 1 }), 2.1);
  assert.ok(Math.abs(after.aus.AU12 - (1 - Math.exp(-1))) < 0.02, `AU12 ${after.aus.AU12}`);
  const held = est.update(camera({ AU12: 1 }), 3);
  assert.ok(held.aus.AU12 > 0.97, `AU12 ${held.aus.AU12}`);
  const lost = est.update(null, 4);
  assert.equal(lost.face, false);
  assert.ok(lost.aus.AU12 < 0.01, `AU12 ${lost.aus.AU12}`);
});

test('the face mesh reports only part of each motion (MESH_RESPONSE): the default estimator reads the clip\'s expressions at full weight', () => {
  // landmarks that move by MESH_RESPONSE's share of the model's motion, landmark by landmark (the
  // eye corners, the frame's reference, held still)
  const share = new Map();
  const set = (indices, key, axis = 'xy') => { for (const i of indices) share.set(i, { ...(share.get(i) ?? { x: 0, y: 0 }), ...(axis.includes('x') ? { x: MESH_RESPONSE[key] } : {}), ...(axis.includes('y') ? { y: MESH_RESPONSE[key] } : {}) }); };
  set([107, 55, 336, 285], 'browInner', 'y'); set([107, 336], 'browGap', 'x');
  set([105, 334], 'browMid'); set([70, 46, 300, 276], 'browOuter');
  set([159, 386], 'lidUpper'); set([145, 374], 'lidLower'); set([119, 348, 50, 280], 'cheek');
  set([61, 291], 'corner', 'y'); set([61, 291], 'mouthWidth', 'x');
  set([13, 14], 'lipGap'); set([17], 'lipLower'); set([152], 'chin');
  const mesh = (weights) => {
    const n = camera({}, { pxPerMm: 2 });
    return camera(weights, { pxPerMm: 2 }).map((p, i) => { const s = share.get(i) ?? { x: 0, y: 0 }; return [n[i][0] + s.x * (p[0] - n[i][0]), n[i][1] + s.y * (p[1] - n[i][1])]; });
  };
  for (const key of new Set(FEATURE_NAMES.map(responseKey))) assert.ok(key in MESH_RESPONSE, `${key} has a response`);
  const read = (o) => {
    const est = new AuEstimator({ model, au, smoothingS: 0, ...o });
    est.calibrate(0);
    for (let k = 0; k <= 11; k++) est.update(mesh({}), k / 10);
    return (weights) => est.update(mesh(weights), 2).aus;
  };
  const byDefault = read({});
  const exact = read(EXACT);
  for (const name of CAMERA_AUS) assert.ok(byDefault({})[name] < 0.1, `neutral ${name}`);
  const smile = byDefault({ AU12: 1, AU6: 1 });
  const brows = byDefault({ AU1: 1, AU2: 1 });
  const jaw = byDefault({ AU26: 1 });
  assert.ok(smile.AU12 > 0.8 && smile.AU1 < 0.2 && smile.AU26 < 0.2, `smile ${JSON.stringify(smile)}`);
  assert.ok(brows.AU1 > 0.8 && brows.AU2 > 0.8 && brows.AU12 < 0.2, `brows ${JSON.stringify(brows)}`);
  assert.ok(jaw.AU26 > 0.8 && jaw.AU12 < 0.2 && jaw.AU1 < 0.2, `jaw ${JSON.stringify(jaw)}`);
  // read with the model's own geometry, the same landmarks come out at about the mesh's share
  const weak = exact({ AU1: 1, AU2: 1 });
  assert.ok(weak.AU1 < 0.7 && weak.AU2 < 0.7, `brows read as exact landmarks ${JSON.stringify(weak)}`);
});

test('with the mesh response, a turned or nodding head is still not read as an expression', () => {
  const est = new AuEstimator({ model, au, smoothingS: 0 });
  est.calibrate(0);
  for (let k = 0; k <= 11; k++) est.update(camera({}, { pxPerMm: 2 }), k / 10);
  for (const pose of [{ yawDeg: 20 }, { pitchDeg: 15 }, { pitchDeg: -15 }, { rollDeg: 20 }]) {
    const out = est.update(camera({}, { pxPerMm: 2, ...pose }), 3);
    for (const name of CAMERA_AUS) assert.ok(out.aus[name] < 0.3, `${JSON.stringify(pose)}: ${name} = ${out.aus[name]}`);
  }
});
