import { createHash } from 'node:crypto';
import { readFile, stat } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';
import { gzip } from 'node:zlib';
import { parseRequestTarget } from './request-target.js';

/** Repository root (one level above this folder). */
export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.woff2': 'font/woff2',
  '.woff': 'font/woff',
  '.json': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.jpeg': 'image/jpeg',
  '.webp': 'image/webp',
  '.svg': 'image/svg+xml',
  '.bin': 'application/octet-stream',
  '.wav': 'audio/wav',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/markdown; charset=utf-8',
};

/**
 * Types sent gzip-compressed to browsers that accept it (issue 20, page weight: three.js alone is
 * 2 MB of source, about a quarter of that compressed). Fonts, images and sounds are compressed
 * already.
 */
const COMPRESSIBLE = new Set(['.html', '.js', '.mjs', '.css', '.json', '.wasm', '.svg', '.txt', '.md', '.bin']);
/** Smaller bodies go as they are: the gzip header and a round of deflate gain nothing. */
const COMPRESS_MIN_BYTES = 1024;
/** Compressed bodies kept (by file and ETag), so that each file is compressed once per version. */
const COMPRESSED_CACHE_MAX_BYTES = 64 * 1024 * 1024;
const compressedCache = new Map();
let compressedCacheBytes = 0;
const gzipAsync = promisify(gzip);

/**
 * The gzip body of `file` at version `etag`, compressed once and kept (least recently used
 * dropped beyond COMPRESSED_CACHE_MAX_BYTES).
 * @param {string} file @param {string} etag @param {Buffer} body
 * @returns {Promise<Buffer>}
 */
async function compressedBody(file, etag, body) {
  const key = `${file}\0${etag}`;
  const hit = compressedCache.get(key);
  if (hit) {
    compressedCache.delete(key);
    compressedCache.set(key, hit);
    return hit;
  }
  const gz = await gzipAsync(body, { level: 6 });
  compressedCache.set(key, gz);
  compressedCacheBytes += gz.length;
  for (const [k, v] of compressedCache) {
    if (compressedCacheBytes <= COMPRESSED_CACHE_MAX_BYTES) break;
    compressedCache.delete(k);
    compressedCacheBytes -= v.length;
  }
  return gz;
}

/** Whether the request's Accept-Encoding allows gzip (and does not refuse it with q=0). */
export function acceptsGzip(acceptEncoding = '') {
  for (const part of String(acceptEncoding).toLowerCase().split(',')) {
    const [coding, ...params] = part.trim().split(';');
    if (coding.trim() !== 'gzip' && coding.trim() !== '*') continue;
    const q = params.map((p) => p.trim()).find((p) => p.startsWith('q='));
    return !q || Number(q.slice(2)) > 0;
  }
  return false;
}

/**
 * URL prefixes and the folders they serve. Everything the browser needs comes from the project
 * or its npm dependencies: no CDN.
 */
export const MOUNTS = [
  // face landmarks for the fitting tool (issue 6): @vladmandic/human, its models, tfjs wasm binaries
  { prefix: '/vendor/human/', dir: path.join(ROOT, 'node_modules/@vladmandic/human/dist') },
  { prefix: '/vendor/human-models/', dir: path.join(ROOT, 'node_modules/@vladmandic/human/models') },
  { prefix: '/vendor/tfjs-wasm/', dir: path.join(ROOT, 'node_modules/@tensorflow/tfjs-backend-wasm/dist') },
  { prefix: '/static/', dir: path.join(ROOT, 'static') },
  { prefix: '/protocol/', dir: path.join(ROOT, 'protocol') },
  { prefix: '/vendor/three/build/', dir: path.join(ROOT, 'node_modules/three/build') },
  // fonts for names and chat in any script where the system has none (SIL OFL 1.1, docs/sources.md)
  { prefix: '/vendor/fonts/noto-sans-jp/', dir: path.join(ROOT, 'node_modules/@fontsource/noto-sans-jp') },
  { prefix: '/vendor/fonts/noto-emoji/', dir: path.join(ROOT, 'node_modules/@fontsource/noto-emoji') },
  { prefix: '/vendor/three/examples/jsm/', dir: path.join(ROOT, 'node_modules/three/examples/jsm') },
  // VRM avatars (issue 21): @pixiv/three-vrm's ES module build, imported as '@pixiv/three-vrm' through the import map
  { prefix: '/vendor/three-vrm/', dir: path.join(ROOT, 'node_modules/@pixiv/three-vrm/lib') },
  { prefix: '/', dir: path.join(ROOT, 'web') },
];

/** Pages by route: the lobby and the room (any /r/<room>). */
function routePage(pathname) {
  if (pathname === '/' || pathname === '/index.html') return path.join(ROOT, 'web/index.html');
  if (/^\/r\/[^/]+\/?$/.test(pathname)) return path.join(ROOT, 'web/room.html');
  // Pages of the app that live in a folder: /editor/ (AU editor), /fit/ (face fitting).
  const page = pathname.match(/^\/(editor|fit)\/?$/);
  if (page) return path.join(ROOT, `web/${page[1]}/index.html`);
  return null;
}

/**
 * Maps a URL path to a file inside one of the mounts, refusing anything that escapes it.
 * @param {string} pathname decoded URL path
 * @returns {string|null}
 */
export function resolveFile(pathname) {
  const page = routePage(pathname);
  if (page) return page;
  for (const { prefix, dir } of MOUNTS) {
    if (!pathname.startsWith(prefix)) continue;
    const rel = pathname.slice(prefix.length);
    const file = path.resolve(dir, rel);
    if (file !== dir && !file.startsWith(dir + path.sep)) return null;
    return file;
  }
  return null;
}

const INLINE_SCRIPT = /<script(?:\s[^>]*)?>([\s\S]*?)<\/script>/g;

/**
 * Content-Security-Policy for a page: only this origin, plus the hashes of the page's own inline
 * scripts (the import map must be inline). WebSockets may go to this origin ('self' covers ws: and
 * wss: to the page's own host, CSP Level 3) and to the other relays of the cluster, nowhere else
 * (issue 16 item 12: `ws: wss:` allowed any host).
 * @param {string} html
 * @param {{connectOrigins?: string[]}} [o] origins such as `wss://relay2.example` the page may
 *   also connect to (the cluster's relays)
 */
export function contentSecurityPolicy(html, { connectOrigins = [] } = {}) {
  const hashes = [];
  for (const m of html.matchAll(INLINE_SCRIPT)) {
    if (m[1].trim()) hashes.push(`'sha256-${createHash('sha256').update(m[1]).digest('base64')}'`);
  }
  return [
    "default-src 'self'",
    `script-src 'self' 'wasm-unsafe-eval' ${hashes.join(' ')}`.trim(),
    "style-src 'self' 'unsafe-inline'",
    "img-src 'self' data: blob:",
    "media-src 'self' blob:",
    ["connect-src 'self'", ...connectOrigins].join(' '),
    "worker-src 'self' blob:",
    "object-src 'none'",
    "base-uri 'none'",
    "frame-ancestors 'none'",
  ].join('; ');
}

/**
 * The origins (`ws://host:port`) of WebSocket URLs, for the CSP's connect-src and the Origin check.
 * @param {string[]} urls e.g. `wss://relay2.example/ws`
 * @returns {string[]}
 * @throws {Error} naming the URL that is not a ws: or wss: URL (a configuration error)
 */
export function webSocketOrigins(urls) {
  return urls.map((u) => {
    let url;
    try {
      url = new URL(u);
    } catch {
      throw new Error(`cluster URL ${JSON.stringify(u)} is not a URL (expected ws://host:port/ws or wss://...)`);
    }
    if (url.protocol !== 'ws:' && url.protocol !== 'wss:') throw new Error(`cluster URL ${JSON.stringify(u)} is not a ws: or wss: URL`);
    return url.origin;
  });
}

/**
 * Serves one GET/HEAD request from the mounts.
 * @param {import('node:http').IncomingMessage} req
 * @param {import('node:http').ServerResponse} res
 * @param {URL|null} [url=parseRequestTarget(req.url)] the parsed request target
 * @param {{connectOrigins?: string[]}} [o] see contentSecurityPolicy
 */
export async function serveStatic(req, res, url = parseRequestTarget(req.url), { connectOrigins = [] } = {}) {
  if (!url) return sendText(res, 400, 'bad request target');
  let pathname;
  try {
    pathname = decodeURIComponent(url.pathname);
  } catch {
    return sendText(res, 400, 'bad URL encoding');
  }
  if (pathname.includes('\0')) return sendText(res, 400, 'bad path');
  // A room link is one path segment as sent (a room name may hold an encoded "/", which the room
  // page sends back to the lobby with the reason), so the room route is matched before decoding.
  const file = /^\/r\/[^/]+\/?$/.test(url.pathname) ? path.join(ROOT, 'web/room.html') : resolveFile(pathname);
  if (!file) return sendText(res, 404, `not found: ${pathname}`);
  let info;
  try {
    info = await stat(file);
  } catch {
    return sendText(res, 404, `not found: ${pathname}`);
  }
  if (!info.isFile()) return sendText(res, 404, `not found: ${pathname}`);
  const version = `${info.size.toString(16)}-${Math.floor(info.mtimeMs).toString(16)}`;
  const ext = path.extname(file).toLowerCase();
  const gzipped = COMPRESSIBLE.has(ext) && info.size >= COMPRESS_MIN_BYTES && acceptsGzip(req.headers['accept-encoding']);
  // The compressed body is another representation: its own ETag.
  const etag = gzipped ? `"${version}-gz"` : `"${version}"`;
  const headers = {
    'Content-Type': MIME[ext] ?? 'application/octet-stream',
    'Cache-Control': 'no-cache',
    ETag: etag,
    'X-Content-Type-Options': 'nosniff',
  };
  if (COMPRESSIBLE.has(ext)) headers.Vary = 'Accept-Encoding';
  if (req.headers['if-none-match'] === etag) {
    res.writeHead(304, headers);
    return res.end();
  }
  const body = await readFile(file);
  if (file.endsWith('.html')) {
    headers['Content-Security-Policy'] = contentSecurityPolicy(body.toString('utf8'), { connectOrigins });
    headers['Referrer-Policy'] = 'no-referrer';
  }
  const sent = gzipped ? await compressedBody(file, etag, body) : body;
  if (gzipped) headers['Content-Encoding'] = 'gzip';
  headers['Content-Length'] = sent.length;
  res.writeHead(200, headers);
  res.end(req.method === 'HEAD' ? undefined : sent);
}

/** @param {import('node:http').ServerResponse} res */
export function sendText(res, status, text) {
  res.writeHead(status, { 'Content-Type': 'text/plain; charset=utf-8', 'X-Content-Type-Options': 'nosniff' });
  res.end(text);
}
