/**
 * Parsing of HTTP request targets, in one place for every path that reads `req.url` (static files,
 * the profile API, the WebSocket upgrade). A target that cannot be parsed is answered 400 by the
 * caller; nothing here throws (issue 16 item 1: `GET //` with upgrade headers used to end the
 * process, because `new URL('//', base)` reads `//` as an empty host and throws).
 * @module signaling-server/request-target
 */

/** Host of the URL an origin-form target is resolved against; never contacted. */
const PLACEHOLDER_ORIGIN = 'http://request.invalid';
/** Longest request target accepted, in characters (Node's own header limit is 16 KiB). */
export const MAX_REQUEST_TARGET_CHARS = 8192;

/**
 * Parses a request target (RFC 9112 §3.2): origin-form `/path?query`, whose path is taken as it
 * is (`//x` is the path `//x`, not the host `x`), or absolute-form `http(s)://host/path`.
 * @param {unknown} target `req.url`
 * @returns {URL|null} null when the target is not one of the two forms or does not parse
 */
export function parseRequestTarget(target) {
  if (typeof target !== 'string' || target.length === 0 || target.length > MAX_REQUEST_TARGET_CHARS) return null;
  try {
    if (target.startsWith('/')) return new URL(PLACEHOLDER_ORIGIN + target);
    if (/^https?:\/\//i.test(target)) return new URL(target);
  } catch {
    // not a URL: the caller answers 400
  }
  return null;
}
