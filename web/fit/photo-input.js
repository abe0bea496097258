/**
 * Getting a photo into the fitting tool (file picker, drag and drop, webcam snapshot) and getting
 * the texture out (cropped around the fitted face, re-encoded as JPEG within a bounded size).
 * @module web/fit/photo-input
 */
import { DEFAULT_PROFILE_LIMITS } from '../../protocol/profile-format.js';

/** Largest photo file the tool opens (bytes); the stored texture is re-encoded far smaller. */
export const MAX_PHOTO_BYTES = 25 * 1024 * 1024;
/** Largest side of the stored texture (px) and its byte budget (below the server's limit). */
export const TEXTURE_MAX_SIDE = 1024;
export const TEXTURE_MAX_BYTES = Math.floor(DEFAULT_PROFILE_LIMITS.maxTextureBytes * 0.9);

/** A photo the tool refused, with a code the page shows (same names as the server's). */
export class PhotoError extends Error {
  /** @param {'ERR_IMAGE_TYPE'|'ERR_IMAGE_TOO_LARGE'|'ERR_IMAGE_CORRUPT'|'ERR_IMAGE_DIMENSIONS'|'ERR_CAMERA'} code @param {string} message */
  constructor(code, message) {
    super(message);
    this.code = code;
  }
}

/**
 * Decodes a photo file into a canvas (EXIF orientation applied by the browser).
 * @param {Blob} file
 * @returns {Promise<HTMLCanvasElement>}
 * @throws {PhotoError}
 */
export async function photoFromFile(file) {
  if (file.size > MAX_PHOTO_BYTES) throw new PhotoError('ERR_IMAGE_TOO_LARGE', `that photo is ${(file.size / 1048576).toFixed(1)} MB, more than the ${MAX_PHOTO_BYTES / 1048576} MB this tool takes: choose a smaller one, or save it smaller first`);
  if (file.type && !file.type.startsWith('image/')) throw new PhotoError('ERR_IMAGE_TYPE', `"${file.name ?? 'that file'}" is not a photo: choose a JPEG, PNG or WebP picture of your face`);
  let bitmap;
  try {
    bitmap = await createImageBitmap(file, { imageOrientation: 'from-image' });
  } catch {
    throw new PhotoError(file.type ? 'ERR_IMAGE_CORRUPT' : 'ERR_IMAGE_TYPE', `"${file.name ?? 'that file'}" could not be opened as a picture (it may be damaged): choose another photo`);
  }
  if (bitmap.width < 64 || bitmap.height < 64) throw new PhotoError('ERR_IMAGE_DIMENSIONS', `that picture is only ${bitmap.width} by ${bitmap.height} pixels, too small to show a face: choose one at least 64 pixels each way`);
  const canvas = document.createElement('canvas');
  canvas.width = bitmap.width;
  canvas.height = bitmap.height;
  canvas.getContext('2d').drawImage(bitmap, 0, 0);
  bitmap.close();
  return canvas;
}

/**
 * Wires a drop zone: calls `onFile` with the first dropped file.
 * @param {HTMLElement} el
 * @param {(file: File) => void} onFile
 */
export function acceptDrops(el, onFile) {
  el.addEventListener('dragover', (e) => { e.preventDefault(); el.classList.add('dropping'); });
  el.addEventListener('dragleave', () => el.classList.remove('dropping'));
  el.addEventListener('drop', (e) => {
    e.preventDefault();
    el.classList.remove('dropping');
    const file = e.dataTransfer?.files?.[0];
    if (file) onFile(file);
  });
}

/**
 * Starts the webcam into a <video>; returns a function that takes a snapshot and stops the camera.
 * @param {HTMLVideoElement} video
 * @returns {Promise<() => HTMLCanvasElement>}
 * @throws {PhotoError} ERR_CAMERA
 */
export async function startCamera(video) {
  let stream;
  try {
    stream = await navigator.mediaDevices.getUserMedia({ video: { width: { ideal: 1280 }, height: { ideal: 960 }, facingMode: 'user' }, audio: false });
  } catch (e) {
    throw new PhotoError('ERR_CAMERA', `the camera could not be started (${e.message}): allow the camera for this site (the icon left of the address), or open a photo instead`);
  }
  video.srcObject = stream;
  await video.play();
  return () => {
    const canvas = document.createElement('canvas');
    canvas.width = video.videoWidth;
    canvas.height = video.videoHeight;
    canvas.getContext('2d').drawImage(video, 0, 0);
    for (const t of stream.getTracks()) t.stop();
    video.srcObject = null;
    return canvas;
  };
}

/**
 * Crops the photo around the fitted face (bounding box + margin), scales it so the longer side is
 * at most TEXTURE_MAX_SIDE, and encodes JPEG, lowering quality (then size) until it fits the
 * byte budget.
 * @param {HTMLCanvasElement} photo
 * @param {number[][]} points fitted points in photo pixels
 * @param {{margin?: number}} [o] margin around the face box as a share of its size (default 0.35)
 * @returns {Promise<{blob: Blob, width: number, height: number, points: number[][],
 *   source: {width: number, height: number, crop: number[], scale: number}, quality: number}>}
 *   `points` are in texture pixels
 */
export async function encodeTexture(photo, points, { margin = 0.35 } = {}) {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const [x, y] of points) { x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y); }
  const mx = (x1 - x0) * margin;
  const my = (y1 - y0) * margin;
  const cx = Math.max(0, Math.floor(x0 - mx));
  const cy = Math.max(0, Math.floor(y0 - my));
  const cw = Math.min(photo.width, Math.ceil(x1 + mx)) - cx;
  const ch = Math.min(photo.height, Math.ceil(y1 + my)) - cy;
  let side = TEXTURE_MAX_SIDE;
  for (;;) {
    const scale = Math.min(1, side / Math.max(cw, ch));
    const w = Math.max(64, Math.round(cw * scale));
    const h = Math.max(64, Math.round(ch * scale));
    const canvas = document.createElement('canvas');
    canvas.width = w;
    canvas.height = h;
    const g = canvas.getContext('2d');
    g.imageSmoothingQuality = 'high';
    g.drawImage(photo, cx, cy, cw, ch, 0, 0, w, h);
    for (const quality of [0.92, 0.85, 0.75, 0.6]) {
      const blob = await new Promise((resolve) => canvas.toBlob(resolve, 'image/jpeg', quality));
      if (blob && blob.size <= TEXTURE_MAX_BYTES) {
        const sx = w / cw;
        const sy = h / ch;
        return {
          blob, width: w, height: h, quality,
          points: points.map(([x, y]) => [(x - cx) * sx, (y - cy) * sy]),
          source: { width: photo.width, height: photo.height, crop: [cx, cy, cw, ch], scale: sx },
        };
      }
    }
    side = Math.round(side * 0.75);
    if (side < 128) throw new PhotoError('ERR_IMAGE_TOO_LARGE', 'this photo cannot be made small enough to store: try another photo');
  }
}

/**
 * Base64 of a blob (for the JSON upload).
 * @param {Blob} blob
 * @returns {Promise<string>}
 */
export async function blobToBase64(blob) {
  const bytes = new Uint8Array(await blob.arrayBuffer());
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
}
