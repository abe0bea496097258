/**
 * The face mesh on consecutive camera frames (issue 19): @vladmandic/human configured with
 * humanConfig({video: true}) (web/fit/landmarks.js), where the face box follows the last frame's
 * mesh and the detector runs only when asked. This decides when: on the first frame, after a frame
 * without a face, and every REDETECT_S (the tracked box keeps the size the detector gave it, so a
 * face that comes nearer or goes away needs a new one now and then; REDETECT_FRAMES too).
 *
 * The mesh depends on where its box sits: the detector's box is not centred where the tracked one
 * settles, and from it the mesh takes about four frames to come back to the same landmarks (on a
 * still face: brow heights off by 0.013 inter-ocular distances, read as AU4 0.26, AU6 0.17 and
 * AU43 0.12). So on a frame where the detector ran, the mesh is run again on the same frame
 * SETTLE_PASSES times, each on the box of the pass before, and that frame reports the last one:
 * every frame the estimator sees comes from a settled box.
 * @module web/camera/face-tracker
 */

/**
 * While the face is tracked, the detector runs again once both this many seconds and this many
 * frames have passed since it last ran (at 1-2 frames a second, as the room's software rendering
 * allows on a loaded two-core machine, 5 s alone would make every third frame a detector frame).
 */
export const REDETECT_S = 5;
export const REDETECT_FRAMES = 30;
/** Extra mesh passes on a frame where the detector ran. */
export const SETTLE_PASSES = 3;

/**
 * @param {object} human a loaded Human, configured with humanConfig({video: true})
 * @param {{redetectS?: number, redetectFrames?: number, settlePasses?: number, now?: () => number}} [o] now: seconds
 * @returns {{mesh: (input: object) => Promise<{points: number[][]|null, detected: boolean}>, detections: () => number}}
 *   mesh: the frame's 468 landmarks (image pixels), or null without a face; detected: the detector ran
 */
export function createFaceTracker(human, { redetectS = REDETECT_S, redetectFrames = REDETECT_FRAMES, settlePasses = SETTLE_PASSES, now = () => performance.now() / 1000 } = {}) {
  let hadFace = false;
  let lastDetectS = -Infinity;
  let framesSince = 0;
  let detections = 0;
  const pointsOf = (result) => {
    const m = result.face?.[0]?.mesh;
    return m && m.length >= 468 ? m : null;
  };
  return {
    async mesh(input) {
      const t = now();
      const detect = !hadFace || (t - lastDetectS >= redetectS && framesSince >= redetectFrames);
      framesSince++;
      let points;
      if (detect) {
        // skipTime 0 makes Human's face module run the detector on this call (humanConfig's
        // Infinity lets it keep the box otherwise)
        const detector = human.config.face.detector;
        const keep = detector.skipTime;
        detector.skipTime = 0;
        try {
          points = pointsOf(await human.detect(input));
        } finally {
          detector.skipTime = keep;
        }
        lastDetectS = t;
        framesSince = 0;
        detections++;
        for (let i = 0; i < settlePasses && points; i++) points = pointsOf(await human.detect(input));
      } else {
        points = pointsOf(await human.detect(input));
      }
      hadFace = Boolean(points);
      return { points, detected: detect };
    },
    detections: () => detections,
  };
}
