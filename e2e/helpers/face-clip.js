/**
 * A camera clip made from the project's own renders (issue 19, camera-driven expression): the
 * standard face drawn by web/render/face/face-still.js with given AU weights, laid out in segments,
 * written as a Y4M file that Chromium's fake camera plays in a loop
 * (`--use-file-for-fake-video-capture=<file.y4m>`). Each frame carries its segment's number as a
 * grey block in the top-left corner, so a test can read which expression the camera shows now from
 * the page's own video (readClipSegment) and compare the estimate with the truth.
 * @module e2e/helpers/face-clip
 */
import { open } from 'node:fs/promises';

/** Frame size and rate of the clip. */
export const CLIP = Object.freeze({ width: 320, height: 240, fps: 10, markerPx: 24 });

/** The grey level of segment `i`'s marker block (8 bit). */
export const markerGrey = (i) => 40 + 30 * i;

/**
 * The clip of the camera tests: neutral twice (6 s in all, for the "look neutral" step), then a
 * smile, raised brows and an open jaw with neutral between them.
 */
export const CAMERA_CLIP_SEGMENTS = Object.freeze([
  { name: 'neutral-calibrate', aus: {}, seconds: 4 },
  { name: 'neutral', aus: {}, seconds: 2 },
  { name: 'smile', aus: { AU12: 1, AU6: 1 }, seconds: 3 },
  { name: 'neutral', aus: {}, seconds: 3 },
  { name: 'brows', aus: { AU1: 1, AU2: 1 }, seconds: 3 },
  { name: 'neutral', aus: {}, seconds: 3 },
  { name: 'jaw', aus: { AU26: 1 }, seconds: 3 },
]);

/**
 * Renders one picture per segment in a page of the test server (any page with the three import
 * map, e.g. /editor/contact-sheet.html): the default face, painted neutral style, on a grey
 * background with the segment's marker block. Returns RGBA pixels.
 * @param {import('playwright-core').Page} page
 * @param {{aus: Record<string, number>}[]} segments
 * @returns {Promise<Buffer[]>} one RGBA frame (CLIP.width x CLIP.height) per segment
 */
export async function renderSegmentFrames(page, segments) {
  const b64 = await page.evaluate(async ({ segments, clip }) => {
    const { loadStandardFace } = await import('/render/face/face-fields.js');
    const { createFaceStill } = await import('/render/face/face-still.js');
    const face = await loadStandardFace();
    const still = createFaceStill({ face, size: clip.height, style: 'neutral', deform: 'cpu' });
    const canvas = new OffscreenCanvas(clip.width, clip.height);
    const g = canvas.getContext('2d', { willReadFrequently: true });
    return segments.map((s, i) => {
      still.render({ aus: s.aus, mouth: face.mouth.keyShapes.closed });
      g.fillStyle = '#20242c';
      g.fillRect(0, 0, clip.width, clip.height);
      g.drawImage(still.canvas, (clip.width - clip.height) / 2, 0);
      const grey = 40 + 30 * i;
      g.fillStyle = `rgb(${grey},${grey},${grey})`;
      g.fillRect(0, 0, clip.markerPx, clip.markerPx);
      const { data } = g.getImageData(0, 0, clip.width, clip.height);
      let s2 = '';
      for (let k = 0; k < data.length; k += 0x8000) s2 += String.fromCharCode(...data.subarray(k, k + 0x8000));
      return btoa(s2);
    });
  }, { segments, clip: CLIP });
  return b64.map((s) => Buffer.from(s, 'base64'));
}

/**
 * RGBA -> Y4M 4:2:0 (BT.601 full range, "C420jpeg").
 * @param {Buffer} rgba
 * @param {number} width
 * @param {number} height
 * @returns {Buffer} the planes Y, U, V
 */
export function rgbaToI420(rgba, width, height) {
  const y = Buffer.alloc(width * height);
  const u = Buffer.alloc((width / 2) * (height / 2));
  const v = Buffer.alloc((width / 2) * (height / 2));
  const clamp = (x) => Math.max(0, Math.min(255, Math.round(x)));
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      const k = 4 * (j * width + i);
      y[j * width + i] = clamp(0.299 * rgba[k] + 0.587 * rgba[k + 1] + 0.114 * rgba[k + 2]);
    }
  }
  for (let j = 0; j < height / 2; j++) {
    for (let i = 0; i < width / 2; i++) {
      let r = 0; let g = 0; let b = 0;
      for (const [di, dj] of [[0, 0], [1, 0], [0, 1], [1, 1]]) {
        const k = 4 * ((2 * j + dj) * width + 2 * i + di);
        r += rgba[k]; g += rgba[k + 1]; b += rgba[k + 2];
      }
      r /= 4; g /= 4; b /= 4;
      u[j * (width / 2) + i] = clamp(128 - 0.168736 * r - 0.331264 * g + 0.5 * b);
      v[j * (width / 2) + i] = clamp(128 + 0.5 * r - 0.418688 * g - 0.081312 * b);
    }
  }
  return Buffer.concat([y, u, v]);
}

/**
 * Writes the clip: each segment's frame repeated for its seconds at CLIP.fps.
 * @param {string} file .y4m path
 * @param {Buffer[]} frames RGBA, one per segment
 * @param {{seconds: number}[]} segments
 * @param {{fps?: number}} [o] frame rate (default CLIP.fps; the benchmark uses 30, so that the
 *   camera does not cap the rate it measures)
 * @returns {Promise<{frames: number, seconds: number, bytes: number}>}
 */
export async function writeY4m(file, frames, segments, { fps = CLIP.fps } = {}) {
  const { width, height } = CLIP;
  const fh = await open(file, 'w');
  let count = 0;
  let bytes = 0;
  try {
    const header = Buffer.from(`YUV4MPEG2 W${width} H${height} F${fps}:1 Ip A1:1 C420jpeg\n`);
    await fh.write(header);
    bytes += header.length;
    const tag = Buffer.from('FRAME\n');
    for (let s = 0; s < segments.length; s++) {
      const planes = rgbaToI420(frames[s], width, height);
      const n = Math.round(segments[s].seconds * fps);
      for (let f = 0; f < n; f++) {
        await fh.write(tag);
        await fh.write(planes);
        bytes += tag.length + planes.length;
        count++;
      }
    }
  } finally {
    await fh.close();
  }
  return { frames: count, seconds: count / fps, bytes };
}

/**
 * In the page: which segment the camera's video (#camera-video) shows now, read from the marker
 * block, or -1 before the video plays. Pass to page.evaluate.
 * @param {{markerPx: number, width: number}} clip
 * @returns {number}
 */
export function readClipSegment(clip) {
  const v = document.getElementById('camera-video');
  if (!v || !v.videoWidth) return -1;
  const c = new OffscreenCanvas(clip.markerPx, clip.markerPx);
  const g = c.getContext('2d', { willReadFrequently: true });
  const k = v.videoWidth / clip.width;
  g.drawImage(v, 4 * k, 4 * k, (clip.markerPx - 8) * k, (clip.markerPx - 8) * k, 0, 0, clip.markerPx, clip.markerPx);
  const { data } = g.getImageData(0, 0, clip.markerPx, clip.markerPx);
  let sum = 0;
  for (let i = 0; i < data.length; i += 4) sum += data[i + 1];
  const grey = sum / (data.length / 4);
  // the file's full-range greys come back as written, or stretched as if they were limited-range
  // video ((g - 16) * 255 / 219: Chromium's fake camera does that): the nearest of both
  // (as segmentOfGrey, which this function must carry inside: page.evaluate sends its source only)
  let best = -1;
  let bestErr = Infinity;
  for (let i = 0; i < 8; i++) {
    const g = 40 + 30 * i;
    for (const seen of [g, Math.min(255, ((g - 16) * 255) / 219)]) {
      if (Math.abs(seen - grey) < bestErr) { bestErr = Math.abs(seen - grey); best = i; }
    }
  }
  return best;
}

/**
 * The segment whose marker has this grey level as a frame shows it (readClipSegment's rule: the
 * grey as written or stretched as limited-range video, the nearest of both).
 * @param {number|null} grey mean level of the marker block, 0-255
 * @param {number} [count=8] segments that can be told apart
 * @returns {number} the segment, or -1 for no grey
 */
export function segmentOfGrey(grey, count = 8) {
  if (grey === null || grey === undefined || Number.isNaN(grey)) return -1;
  let best = -1;
  let bestErr = Infinity;
  for (let i = 0; i < count; i++) {
    const g = markerGrey(i);
    for (const seen of [g, Math.min(255, ((g - 16) * 255) / 219)]) {
      if (Math.abs(seen - grey) < bestErr) { bestErr = Math.abs(seen - grey); best = i; }
    }
  }
  return best;
}

/** The marker block's inner part as fractions of the frame (CameraExpression.setProbe's rectangle). */
export const MARKER_PROBE = Object.freeze({ x: 4 / CLIP.width, y: 4 / CLIP.height, w: (CLIP.markerPx - 8) / CLIP.width, h: (CLIP.markerPx - 8) / CLIP.height });
