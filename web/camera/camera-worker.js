/**
 * The camera worker (a module worker): runs @vladmandic/human's face mesh on the camera's frames
 * and turns the landmarks into AU weights and head angles (web/camera/au-from-landmarks.js), off
 * the main thread. Frames arrive one of two ways:
 * - STREAM (Chromium): the camera track's frames as a transferred ReadableStream of VideoFrames
 *   (MediaStreamTrackProcessor on the page, buffer of one). The worker reads the newest frame
 *   whenever it is free, so no frame waits for the page's main thread, which the room's rendering
 *   keeps busy.
 * - FRAME (other browsers): one ImageBitmap at a time from the page, which sends the next one when
 *   the estimate of the last comes back.
 * Either way one frame is processed at a time, so the rate is what this machine allows.
 * Messages: protocol/thread-messages.js CAMERA_MSG.
 * @module web/camera/camera-worker
 */
import { CAMERA_MSG as CameraMsg } from '../../protocol/thread-messages.js';
import { AuEstimator } from './au-from-landmarks.js';
import { HUMAN_URLS, humanConfig } from '../fit/landmarks.js';
import { createFaceTracker } from './face-tracker.js';

let human = null;
let tracker = null;
let estimator = null;
/** The frame scaled to the face mesh's input width, as RGBA pixels (one canvas, reused). */
let canvas = null;
let context = null;
/** A test's probe rectangle (CameraMsg.PROBE), fractions of the frame, or null. */
let probeRect = null;

/** The mean green level of the probe rectangle in RGBA pixels w x h, or null without a probe. */
function probeLevel(pixels, w, h) {
  if (!probeRect) return null;
  const x0 = Math.floor(probeRect.x * w);
  const y0 = Math.floor(probeRect.y * h);
  const x1 = Math.max(x0 + 1, Math.floor((probeRect.x + probeRect.w) * w));
  const y1 = Math.max(y0 + 1, Math.floor((probeRect.y + probeRect.h) * h));
  let sum = 0;
  for (let y = y0; y < y1; y++) for (let x = x0; x < x1; x++) sum += pixels[4 * (y * w + x) + 1];
  return sum / ((x1 - x0) * (y1 - y0));
}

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
    warmUp(human);
    tracker = createFaceTracker(human);
    self.postMessage({ type: CameraMsg.READY, loadMs: performance.now() - t0, backend: human.tf.getBackend() });
  } catch (err) {
    self.postMessage({ type: CameraMsg.ERROR, code: 'ERR_CAMERA_MODEL', message: String(err?.message ?? err) });
  }
}

/**
 * Runs the detector and the mesh once each on a blank input before the first frame: their first
 * run builds the wasm kernels and memory (two frames of 0.5-3 s here), which would otherwise fall
 * in the "look neutral" second and leave it with one or two frames.
 */
function warmUp(h) {
  const { tf } = h;
  for (const model of [h.models?.models?.blazeface, h.models?.models?.facemesh]) {
    const shape = model?.inputs?.[0]?.shape;
    if (!shape) continue;
    tf.tidy(() => {
      const out = model.execute(tf.zeros([1, shape[1] > 0 ? shape[1] : 192, shape[2] > 0 ? shape[2] : 192, 3]));
      for (const t of Array.isArray(out) ? out : [out]) t.dataSync();
    });
  }
}

const started = start();

/**
 * One frame (VideoFrame or ImageBitmap, closed by the caller): scaled to `width` on one canvas,
 * its pixels handed to Human as a tensor (Human's own input path copies a picture through three
 * canvases), the face mesh (web/camera/face-tracker.js: the detector only now and then), then
 * the estimate; always posts an ESTIMATE.
 * @param {VideoFrame|ImageBitmap} source
 * @param {number} timeS when the frame was taken from the camera, on the page's clock (s)
 * @param {number} width
 */
async function estimateFrame(source, timeS, width) {
  const t0 = performance.now();
  const sw = source.displayWidth ?? source.width;
  const sh = source.displayHeight ?? source.height;
  const w = Math.min(width, sw);
  const h = Math.round((sh * w) / sw);
  if (!canvas || canvas.width !== w || canvas.height !== h) {
    canvas = new OffscreenCanvas(w, h);
    context = canvas.getContext('2d', { willReadFrequently: true });
  }
  context.drawImage(source, 0, 0, w, h);
  const pixels = context.getImageData(0, 0, w, h).data;
  const probe = probeLevel(pixels, w, h);
  const input = human.tf.tensor(pixels, [1, h, w, 4], 'int32');
  let points = null;
  let detected = false;
  try {
    ({ points, detected } = await tracker.mesh(input));
  } finally {
    input.dispose();
  }
  const t1 = performance.now();
  const e = estimator.update(points, timeS);
  self.postMessage({ type: CameraMsg.ESTIMATE, timeS, ...e, detectMs: t1 - t0, estimateMs: performance.now() - t1, detected, probe });
}

/** FRAME: one bitmap from the page. */
async function onFrame({ bitmap, timeS, frameWidth = 320 }) {
  await started;
  try {
    if (human && estimator) await estimateFrame(bitmap, timeS, frameWidth);
  } finally {
    bitmap.close?.();
  }
}

/**
 * STREAM: reads the camera's frames until the stream ends (the page stops the track), each as it
 * comes free; frames that arrived meanwhile were dropped by the processor (buffer of one).
 * @param {{readable: ReadableStream<VideoFrame>, frameWidth: number, timeOrigin: number}} m
 *   timeOrigin: the page's performance.timeOrigin (frame times are sent on the page's clock)
 */
async function onStream({ readable, frameWidth = 320, timeOrigin }) {
  await started;
  const reader = readable.getReader();
  const pageNowS = () => (performance.timeOrigin + performance.now() - timeOrigin) / 1000;
  for (;;) {
    const { value: frame, done } = await reader.read();
    if (done) return;
    const timeS = pageNowS();
    try {
      if (human && estimator) await estimateFrame(frame, timeS, frameWidth);
    } finally {
      frame.close();
    }
  }
}

const fail = (err) => self.postMessage({ type: CameraMsg.ERROR, code: 'ERR_CAMERA_MODEL', message: String(err?.message ?? err) });

self.onmessage = (ev) => {
  const m = ev.data;
  if (m?.type === CameraMsg.FRAME) {
    onFrame(m).catch(fail);
  } else if (m?.type === CameraMsg.STREAM) {
    onStream(m).catch(fail);
  } else if (m?.type === CameraMsg.PROBE) {
    probeRect = m.rect ?? null;
  } else if (m?.type === CameraMsg.CALIBRATE) {
    started.then(() => estimator?.calibrate(m.timeS));
  }
};
