/**
 * Reference enrolment for the speaker model: finds the five vowels in one recording (a, i, u,
 * e, o separated by pauses). Mirrors the core's automatic segmentation (wasm-dsp/voice/src/adapt.rs)
 * at the speaker model's 16 ms hop.
 * @module tools/lipsync/speaker-enrol
 */

/** Gate openness for an enrolment frame. */
export const ENROL_GATE = 0.9;
/** Unvoiced frames (16 ms) that end a segment. */
export const ENROL_GAP_FRAMES = 8;
/** Frames trimmed at each end of a segment (transitions), when it is long enough. */
export const ENROL_TRIM_FRAMES = 4;

/**
 * @param {{cep:ArrayLike<number>, gate:number}[]} frames at the 16 ms hop
 * @returns {ArrayLike<number>[][]} five arrays of cepstra, a i u e o
 * @throws {Error} with `code` ERR_ENROL_SEGMENTS when fewer than five segments are found
 */
export function segmentEnrolment(frames) {
  const runs = [];
  let cur = null;
  let last = -Infinity;
  frames.forEach((f, i) => {
    if (f.gate < ENROL_GATE) return;
    if (!cur || i - last > ENROL_GAP_FRAMES) { cur = []; runs.push({ start: i, frames: cur }); }
    cur.push(f.cep);
    last = i;
  });
  const long = runs.filter((r) => r.frames.length >= 6);
  if (long.length < 5) throw Object.assign(new Error(`ERR_ENROL_SEGMENTS: expected 5 voiced segments (a i u e o), found ${long.length}`), { code: 'ERR_ENROL_SEGMENTS' });
  const five = [...long].sort((a, b) => b.frames.length - a.frames.length || a.start - b.start).slice(0, 5).sort((a, b) => a.start - b.start);
  return five.map((r) => (r.frames.length >= 4 * ENROL_TRIM_FRAMES ? r.frames.slice(ENROL_TRIM_FRAMES, -ENROL_TRIM_FRAMES) : r.frames));
}
