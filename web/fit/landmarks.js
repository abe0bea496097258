/**
 * Automatic first fit: @vladmandic/human facemesh (468 points with the canonical mesh's indices),
 * run in the browser on the tfjs wasm backend. Everything is served by our server (no CDN):
 * the library from /vendor/human/, its models from /vendor/human-models/, the tfjs wasm binaries
 * from /vendor/tfjs-wasm/.
 * @module web/fit/landmarks
 */

/** Where the server mounts the library, its models and the wasm binaries. */
export const HUMAN_URLS = {
  library: '/vendor/human/human.esm.js',
  models: '/vendor/human-models/',
  wasm: '/vendor/tfjs-wasm/',
};

const CONFIG = {
  backend: 'wasm',
  wasmPath: HUMAN_URLS.wasm,
  wasmPlatformFetch: false,
  modelBasePath: HUMAN_URLS.models,
  cacheModels: false,
  debug: false,
  warmup: 'none',
  async: true,
  filter: { enabled: false },
  face: {
    enabled: true,
    detector: { enabled: true, rotation: true, maxDetected: 1, minConfidence: 0.3, return: false },
    mesh: { enabled: true },
    iris: { enabled: false },
    emotion: { enabled: false },
    description: { enabled: false },
    antispoof: { enabled: false },
    liveness: { enabled: false },
    attention: { enabled: false },
  },
  body: { enabled: false },
  hand: { enabled: false },
  object: { enabled: false },
  gesture: { enabled: false },
  segmentation: { enabled: false },
};

/**
 * The configuration for a Human instance, for the fitting tool's photos or for camera frames.
 * @param {{video?: boolean}} [o] video=false: a photo (the detector also looks for rotated faces);
 *   video: consecutive camera frames (web/camera/camera-worker.js): the detector runs only when
 *   asked (web/camera/face-tracker.js) or when the face is lost; the mesh follows the face between
 * @returns {object} a fresh copy
 */
export function humanConfig({ video = false } = {}) {
  const c = structuredClone(CONFIG);
  if (video) {
    // The face box follows the face: each frame's mesh runs on a box centred on the last frame's
    // mesh, and the detector (blazeface at 256x256, three quarters of a frame's time when it runs
    // on every frame: docs/camera.md) runs only when the caller asks for it (see
    // web/camera/face-tracker.js, which re-runs it every few seconds and when the face is lost) or
    // when the mesh loses the face (its confidence under minConfidence). Human lets a frame reuse
    // the box only when its input cache calls the frame "unchanged" (mean squared difference from
    // the last one <= cacheSensitivity): a sensitivity no difference exceeds makes every frame one
    // that may reuse it. The mesh still runs on every frame (the cache only gates the detector
    // here: emotion, description and the like are off), so a smile is read from its own frame.
    // (With the cache off, at 0, the detector ran on every frame.)
    Object.assign(c.face.detector, { skipFrames: Number.MAX_SAFE_INTEGER, skipTime: Infinity });
    c.cacheSensitivity = Number.MAX_VALUE;
  }
  return c;
}

let humanPromise = null;

/**
 * Loads the landmark model once (library, backend, blazeface + facemesh weights).
 * @returns {Promise<{human: object, loadMs: number}>}
 */
export function loadLandmarker() {
  humanPromise ??= (async () => {
    const t0 = performance.now();
    const { Human } = await import(HUMAN_URLS.library);
    const human = new Human(CONFIG);
    await human.load();
    await human.tf.ready();
    return { human, loadMs: performance.now() - t0 };
  })();
  return humanPromise;
}

/**
 * Finds the face in an image and returns its 468 mesh points in image pixels.
 * @param {HTMLCanvasElement|HTMLImageElement|ImageBitmap} image
 * @returns {Promise<{points: number[][]|null, score: number, detectMs: number, backend: string}>}
 *   points is null when no face is found
 */
export async function detectFace(image) {
  const { human } = await loadLandmarker();
  const t0 = performance.now();
  const result = await human.detect(image);
  const detectMs = performance.now() - t0;
  const face = result.face?.[0];
  const backend = human.tf.getBackend();
  if (!face || !face.mesh || face.mesh.length < 468) return { points: null, score: face?.score ?? 0, detectMs, backend };
  return { points: face.mesh.slice(0, 468).map((p) => [p[0], p[1]]), score: face.faceScore ?? face.score ?? 0, detectMs, backend };
}
