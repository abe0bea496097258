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
 *   video: consecutive camera frames (web/camera/camera-worker.js): an upright face, the detector
 *   re-run only every few frames (the mesh follows the face between)
 * @returns {object} a fresh copy
 */
export function humanConfig({ video = false } = {}) {
  const c = structuredClone(CONFIG);
  if (video) {
    Object.assign(c.face.detector, { skipFrames: 10, skipTime: 1000 });
    // Human's input cache is off: at its default it took a smile (a change round the mouth only)
    // for the same picture as the neutral face before it and returned the neutral mesh again.
    c.cacheSensitivity = 0;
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
