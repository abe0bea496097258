/**
 * Moments of the room page's start, as User Timing marks (performance.mark): the render bench
 * reads them (bench/render/render.bench.js) to report how long the page takes from opening the
 * room's URL (the navigation's start, time 0) to its first frame and to being in the room.
 * @module web/app/page-marks
 */

/** The mark names. */
export const PAGE_MARKS = Object.freeze({
  /** The frame loop drew its first frame (the room, before anyone else is in it). */
  firstFrame: 'room:first-frame',
  /** The relay's WELCOME arrived: this user is in the room and sees who else is. */
  joined: 'room:joined',
});

/**
 * Sets a mark the first time only (a reconnect's second WELCOME is not the page's start).
 * @param {string} name one of PAGE_MARKS
 */
export function markOnce(name) {
  if (performance.getEntriesByName(name, 'mark').length === 0) performance.mark(name);
}
