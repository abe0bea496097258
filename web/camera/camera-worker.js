/**
 * The camera worker (a module worker): runs @vladmandic/human's face mesh on the frames the page
 * transfers (ImageBitmap) and turns the landmarks into AU weights and head angles
 * (web/camera/au-from-landmarks.js), off the main thread. One frame is processed at a time; the
 * page sends the next one when the estimate of the last comes back, so the rate is what this
 * machine allows. Messages: protocol/thread-messages.js CAMERA_MSG.
 * @module web/camera/camera-worker
 */
import { CAMERA_MSG as CameraMsg } from '../../protocol/thread-messages.js';
import { AuEstimator } from './au-from-landmarks.js';
import { HUMAN_URLS, humanConfig } from '../fit/landmarks.js';

let human = null;
let estimator = null;

async function start() {
  const t0 = performance.now();
  try {
    const get = async (name) => {
      const r = await fetch(`/static/models/${name}`);
      if (!r.ok) throw new Error(`fetching ${name}: HTTP ${r.status}`);
      return r.json();
    };
    const [model, au, lib] = await Promise.all([get('face-model.json'), get('au.json'), import(HUMAN_URLS.library)]);
    estimator = new AuEstimator({ model, au });
    human = new lib.Human(humanConfig({ video: true }));
    await human.load();
    await human.tf.ready();
    self.postMessage({ type: CameraMsg.READY, loadMs: performance.now() - t0, backend: human.tf.getBackend() });
  } catch (err) {
    self.postMessage({ type: CameraMsg.ERROR, code: 'ERR_CAMERA_MODEL', message: String(err?.message ?? err) });
  }
}

const started = start();

/** One frame: face mesh, then the estimate; always answers, so the page sends the next one. */
async function onFrame({ bitmap, timeS }) {
  await started;
  if (!human || !estimator) { bitmap.close?.(); return; }
  const t0 = performance.now();
  let points = null;
  try {
    const result = await human.detect(bitmap);
    const face = result.face?.[0];
    if (face?.mesh?.length >= 468) points = face.mesh;
  } finally {
    bitmap.close?.();
  }
  const t1 = performance.now();
  const e = estimator.update(points, timeS);
  self.postMessage({ type: CameraMsg.ESTIMATE, timeS, ...e, detectMs: t1 - t0, estimateMs: performance.now() - t1 });
}

self.onmessage = (ev) => {
  const m = ev.data;
  if (m?.type === CameraMsg.FRAME) {
    onFrame(m).catch((err) => self.postMessage({ type: CameraMsg.ERROR, code: 'ERR_CAMERA_MODEL', message: String(err?.message ?? err) }));
  } else if (m?.type === CameraMsg.CALIBRATE) {
    started.then(() => estimator?.calibrate(m.timeS));
  }
};
