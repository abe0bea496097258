/**
 * HTTP API of the profile store, under /api/ (issue 6, "Your own face"). Routes, bodies, caching
 * and error codes are documented in docs/profiles.md; the contract (face format, limits, codes)
 * lives in protocol/profile-format.js.
 *
 *   GET    /api/profiles                the listed profiles (?limit, ?offset; unlisted unless the owner opts in)
 *   POST   /api/profiles                create (JSON) -> 201 {id, token, version}
 *   GET    /api/profiles/<id>           metadata + customisations
 *   PATCH  /api/profiles/<id>           change fields        (Authorization: Bearer <token>)
 *   DELETE /api/profiles/<id>           delete               (Authorization: Bearer <token>)
 *   GET    /api/profiles/<id>/face      fitted face JSON     (ETag, ?v=<version> is immutable)
 *   GET    /api/profiles/<id>/texture   texture image        (ETag, ?v=<version> is immutable)
 *   PUT    /api/profiles/<id>/vrm       a VRM avatar (model/gltf-binary; Bearer token; checked by vrm-check.js)
 *   GET    /api/profiles/<id>/vrm       the VRM file         (ETag, ?v=<version> is immutable)
 *   DELETE /api/profiles/<id>/vrm       remove it            (Bearer token)
 * @module signaling-server/profiles/api
 */
import { ProfileStore, PROFILE_ID_RE } from './store.js';
import { checkImage } from './image-check.js';
import { checkVrm } from './vrm-check.js';
import { parseRequestTarget } from '../request-target.js';
import { BucketMap } from '../rate-limiter.js';
import { addressKey } from '../admission.js';
import {
  ProfileError, DEFAULT_PROFILE_LIMITS, validateFace, validateCustom, validateLook, validateName, validateAvatar,
} from '../../protocol/profile-format.js';

const JSON_TYPE = 'application/json; charset=utf-8';
const BODY_FIELDS = new Set(['name', 'avatar', 'face', 'texture', 'expressions', 'balloon', 'speaker', 'look', 'listed']);
const CUSTOM_FIELDS = ['expressions', 'balloon', 'speaker'];
const IMMUTABLE = 'public, max-age=31536000, immutable';

function sendJson(res, status, body, headers = {}) {
  const text = JSON.stringify(body);
  res.writeHead(status, { 'Content-Type': JSON_TYPE, 'Content-Length': Buffer.byteLength(text), 'X-Content-Type-Options': 'nosniff', 'Cache-Control': 'no-store', ...headers });
  res.end(res.req?.method === 'HEAD' ? undefined : text);
}

function sendError(res, err) {
  const body = { error: err.code, message: err.message };
  if (err.detail) body.detail = err.detail;
  const headers = err.code === 'ERR_BODY_TOO_LARGE' || err.code === 'ERR_VRM_TOO_LARGE' ? { Connection: 'close' } : {};
  if (err.retryAfterS) headers['Retry-After'] = String(err.retryAfterS);
  sendJson(res, err.status, body, headers);
}

/** Reads a JSON body, refusing it before buffering past the limit. */
async function readJsonBody(req, limits) {
  const type = String(req.headers['content-type'] ?? '').split(';')[0].trim().toLowerCase();
  if (type !== 'application/json') throw new ProfileError('ERR_CONTENT_TYPE', `got ${JSON.stringify(type || null)}`);
  const declared = Number(req.headers['content-length']);
  if (Number.isFinite(declared) && declared > limits.maxBodyBytes) {
    req.resume();
    throw new ProfileError('ERR_BODY_TOO_LARGE', `Content-Length ${declared}, limit ${limits.maxBodyBytes}`);
  }
  const chunks = [];
  let size = 0;
  for await (const chunk of req) {
    size += chunk.length;
    if (size > limits.maxBodyBytes) {
      req.resume();
      throw new ProfileError('ERR_BODY_TOO_LARGE', `more than ${limits.maxBodyBytes} bytes`);
    }
    chunks.push(chunk);
  }
  let body;
  try {
    body = JSON.parse(Buffer.concat(chunks).toString('utf8'));
  } catch (e) {
    throw new ProfileError('ERR_JSON', e.message);
  }
  if (body === null || typeof body !== 'object' || Array.isArray(body)) throw new ProfileError('ERR_JSON', 'body must be a JSON object');
  checkJsonDepth(body, limits.maxJsonDepth);
  for (const k of Object.keys(body)) if (!BODY_FIELDS.has(k)) throw new ProfileError('ERR_FIELD', `unknown field "${k}"`);
  return body;
}

/** Content types a VRM upload may declare (a .vrm is a binary glTF). */
const VRM_UPLOAD_TYPES = new Set(['model/gltf-binary', 'model/vrm', 'application/octet-stream']);
const VRM_TYPE = 'model/gltf-binary';

/** Reads a binary body of at most `maxBytes`, refusing it on Content-Length before buffering. */
async function readVrmBody(req, limits) {
  const type = String(req.headers['content-type'] ?? '').split(';')[0].trim().toLowerCase();
  if (!VRM_UPLOAD_TYPES.has(type)) {
    req.resume();
    throw new ProfileError('ERR_CONTENT_TYPE', `got ${JSON.stringify(type || null)}, expected ${VRM_TYPE}`);
  }
  const declared = Number(req.headers['content-length']);
  if (Number.isFinite(declared) && declared > limits.maxVrmBytes) {
    req.resume();
    throw new ProfileError('ERR_VRM_TOO_LARGE', `Content-Length ${declared}, limit ${limits.maxVrmBytes}`);
  }
  const chunks = [];
  let size = 0;
  for await (const chunk of req) {
    size += chunk.length;
    if (size > limits.maxVrmBytes) {
      req.resume();
      throw new ProfileError('ERR_VRM_TOO_LARGE', `more than ${limits.maxVrmBytes} bytes`);
    }
    chunks.push(chunk);
  }
  return new Uint8Array(Buffer.concat(chunks));
}

/**
 * Refuses JSON nested deeper than `maxDepth` (the body object is depth 1), without recursion: a
 * `face.fit` nested 100,000 deep overflowed the stack of JSON.stringify and answered 500 (issue 16
 * item 12).
 * @throws {ProfileError} ERR_JSON_DEPTH
 */
function checkJsonDepth(value, maxDepth) {
  const stack = [[value, 1]];
  while (stack.length) {
    const [v, depth] = stack.pop();
    if (v === null || typeof v !== 'object') continue;
    if (depth > maxDepth) throw new ProfileError('ERR_JSON_DEPTH', `more than ${maxDepth} levels of arrays and objects`);
    for (const x of Object.values(v)) if (x !== null && typeof x === 'object') stack.push([x, depth + 1]);
  }
}

/**
 * An integer query parameter, clamped to [min, max]; `fallback` when absent or not a number.
 * (`?offset=100000000000000000000` reached SQLite as a float and answered 500, issue 16 item 12.)
 */
function intParam(text, { fallback, min, max }) {
  if (text === null || text.trim() === '') return fallback;
  const n = Number(text);
  if (Number.isNaN(n)) return fallback;
  return Math.min(max, Math.max(min, Math.trunc(n)));
}

const BASE64_RE = /^[A-Za-z0-9+/]*={0,2}$/;

/** Decodes and checks `{base64}` (the type is sniffed, a declared `type` must agree). */
function parseTexture(t, limits) {
  if (t === null) return null;
  if (t === undefined) return undefined;
  if (typeof t !== 'object' || typeof t.base64 !== 'string') throw new ProfileError('ERR_FIELD', 'texture must be {type?, base64} or null');
  const b64 = t.base64.replace(/\s+/g, '');
  if (b64.length > Math.ceil((limits.maxTextureBytes * 4) / 3) + 4) {
    throw new ProfileError('ERR_IMAGE_TOO_LARGE', `about ${Math.floor((b64.length * 3) / 4)} bytes, limit ${limits.maxTextureBytes}`);
  }
  if (!BASE64_RE.test(b64) || b64.length % 4 === 1) throw new ProfileError('ERR_FIELD', 'texture.base64 is not base64');
  const bytes = Buffer.from(b64, 'base64');
  const info = checkImage(bytes, limits);
  if (t.type !== undefined && t.type !== info.type) throw new ProfileError('ERR_IMAGE_TYPE', `declared ${t.type}, the bytes are ${info.type}`);
  return { bytes, ...info };
}

/** Validates every field of a body; returns store-ready data plus the parsed face. */
function parseFields(body, limits, standard) {
  const data = {};
  let face;
  if (body.name !== undefined) data.name = validateName(body.name, limits);
  if (body.avatar !== undefined) data.avatar = validateAvatar(body.avatar);
  if (body.listed !== undefined) {
    if (typeof body.listed !== 'boolean') throw new ProfileError('ERR_FIELD', 'listed must be true or false');
    data.listed = body.listed;
  }
  if (body.face !== undefined) {
    face = body.face === null ? null : validateFace(body.face, standard);
    data.face = face === null ? null : JSON.stringify(face);
  }
  const texture = parseTexture(body.texture, limits);
  if (texture !== undefined) data.texture = texture;
  for (const k of CUSTOM_FIELDS) {
    if (body[k] !== undefined) data[k] = body[k] === null ? null : validateCustom(k, body[k], limits);
  }
  if (body.look !== undefined) data.look = body.look === null ? null : JSON.stringify(validateLook(body.look));
  return { data, face };
}

/** Cross-field rules on the resulting profile. */
function checkConsistency({ avatar, faceDims, textureDims }) {
  if ((faceDims && !textureDims) || (!faceDims && textureDims)) {
    throw new ProfileError('ERR_FACE_MISSING', faceDims ? 'the face has no texture' : 'the texture has no face');
  }
  if (faceDims && (faceDims.width !== textureDims.width || faceDims.height !== textureDims.height)) {
    throw new ProfileError('ERR_TEXTURE_MISMATCH', `face.texture ${faceDims.width}x${faceDims.height}, image ${textureDims.width}x${textureDims.height}`);
  }
  if (avatar.kind === 'photo' && !faceDims) throw new ProfileError('ERR_FACE_MISSING', 'avatar kind "photo"');
}

function bearer(req) {
  const m = /^Bearer\s+([A-Za-z0-9_-]{16,128})\s*$/.exec(String(req.headers.authorization ?? ''));
  return m ? m[1] : null;
}

function urls(id, version) {
  return { face: `/api/profiles/${id}/face?v=${version}`, texture: `/api/profiles/${id}/texture?v=${version}` };
}

/** The versioned (immutable) URL of a profile's VRM avatar. */
function vrmUrl(id, version) {
  return `/api/profiles/${id}/vrm?v=${version}`;
}

/** Conditional GET: 304 when the ETag matches; immutable caching when ?v= names this version. */
function sendVersioned(req, res, url, { etag, version, type, body }) {
  const asked = url.searchParams.get('v');
  const headers = {
    ETag: etag,
    'Cache-Control': asked === String(version) ? IMMUTABLE : 'no-cache',
    'X-Profile-Version': String(version),
    'X-Content-Type-Options': 'nosniff',
  };
  const inm = req.headers['if-none-match'];
  if (inm && inm.split(',').map((s) => s.trim()).includes(etag)) {
    res.writeHead(304, headers);
    return res.end();
  }
  res.writeHead(200, { ...headers, 'Content-Type': type, 'Content-Length': body.length });
  res.end(req.method === 'HEAD' ? undefined : body);
}

/**
 * Creates the API handler.
 * @param {object} opts
 * @param {string} opts.dbPath SQLite file (':memory:' for tests)
 * @param {(msg:string) => void} [opts.log]
 * @param {Partial<typeof DEFAULT_PROFILE_LIMITS>} [opts.limits] overrides of DEFAULT_PROFILE_LIMITS
 * @param {{standardWidthMm: number, standardHeightMm: number}} [opts.standard] standard face size (face-model.json rig.standardSize)
 * @returns {{handle:(req, res) => Promise<void>, close:() => void, store: ProfileStore, limits: object}}
 */
export function createApi({ dbPath, log = () => {}, limits = {}, standard } = {}) {
  const lim = Object.freeze({ ...DEFAULT_PROFILE_LIMITS, ...limits });
  const store = new ProfileStore(dbPath);
  log(`profiles: ${dbPath} (WAL), ${store.usage().count} profiles`);
  /** Creations per address: a burst, then createsPerHourPerAddress. */
  const creates = new BucketMap(lim.createsPerHourPerAddress / 3600, lim.createsBurstPerAddress);
  const quota = { maxProfiles: lim.maxProfiles, maxTotalBytes: lim.maxTotalBytes };

  function needProfile(id) {
    const meta = store.meta(id);
    if (!meta) throw new ProfileError('ERR_NOT_FOUND', `profile ${id}`);
    return meta;
  }

  async function create(req, res, id, url, address) {
    // Counted before the body is read: a refused creation costs no upload.
    const key = addressKey(address);
    if (!creates.take(key)) {
      req.resume();
      const err = new ProfileError('ERR_RATE_LIMITED', `${lim.createsBurstPerAddress} at once, then ${lim.createsPerHourPerAddress} an hour per address`);
      err.retryAfterS = Math.max(1, Math.ceil(creates.waitMs(key) / 1000));
      throw err;
    }
    const body = await readJsonBody(req, lim);
    if (body.name === undefined) throw new ProfileError('ERR_NAME', 'name is required');
    const { data, face } = parseFields(body, lim, standard);
    data.avatar ??= face ? { kind: 'photo' } : { kind: 'cartoon', style: 'cartoon' };
    checkConsistency({ avatar: data.avatar, faceDims: face?.texture, textureDims: data.texture });
    const created = store.create(data, quota);
    log(`profiles: created ${created.id} (${data.avatar.kind}${data.listed ? ', listed' : ''})`);
    sendJson(res, 201, { id: created.id, token: created.token, version: created.version, listed: Boolean(data.listed), urls: urls(created.id, created.version) }, { Location: `/api/profiles/${created.id}` });
  }

  async function update(req, res, id) {
    const token = bearer(req);
    store.authorise(id, token); // 401/403/404 before reading a large body
    const body = await readJsonBody(req, lim);
    const { data } = parseFields(body, lim, standard);
    const im = req.headers['if-match'];
    const ifVersion = im === undefined ? undefined : Number(String(im).replace(/^W\//, '').replace(/"/g, '').replace(/^v/, ''));
    const { version } = store.update(id, token, data, {
      ifVersion,
      quota,
      check(meta, faceText) {
        checkConsistency({ avatar: meta.avatar, faceDims: faceText ? JSON.parse(faceText).texture : null, textureDims: meta.texture });
      },
    });
    sendJson(res, 200, { id, version, urls: urls(id, version) });
  }

  const routes = [
    [/^\/api\/profiles$/, {
      GET(req, res, id, url) {
        const q = url.searchParams;
        const limit = intParam(q.get('limit'), { fallback: 50, min: 1, max: lim.maxListLimit });
        // Past the last row the list is empty whatever the offset: any larger one means the same.
        const offset = intParam(q.get('offset'), { fallback: 0, min: 0, max: Number.MAX_SAFE_INTEGER });
        const { total, profiles } = store.list({ limit, offset });
        sendJson(res, 200, { total, limit, offset, profiles: profiles.map((p) => ({ ...p, urls: p.hasFace ? urls(p.id, p.version) : null })) });
      },
      POST: create,
    }],
    [/^\/api\/profiles\/([^/]+)$/, {
      GET(req, res, id) {
        const meta = needProfile(id);
        const vrm = meta.vrm && { ...meta.vrm, url: vrmUrl(id, meta.version) };
        sendJson(res, 200, { ...meta, vrm, urls: meta.hasFace ? urls(id, meta.version) : null });
      },
      PATCH: update,
      DELETE(req, res, id) {
        store.delete(id, bearer(req));
        log(`profiles: deleted ${id}`);
        res.writeHead(204, { 'Cache-Control': 'no-store' });
        res.end();
      },
    }],
    [/^\/api\/profiles\/([^/]+)\/face$/, {
      GET(req, res, id, url) {
        const row = store.face(id);
        if (!row?.face) throw new ProfileError('ERR_NOT_FOUND', row ? `profile ${id} has no fitted face` : `profile ${id}`);
        sendVersioned(req, res, url, { etag: `"${id}-v${row.version}-face"`, version: row.version, type: JSON_TYPE, body: Buffer.from(row.face) });
      },
    }],
    [/^\/api\/profiles\/([^/]+)\/vrm$/, {
      GET(req, res, id, url) {
        const v = store.vrm(id);
        if (!v?.bytes) throw new ProfileError('ERR_NOT_FOUND', v ? `profile ${id} has no VRM avatar` : `profile ${id}`);
        sendVersioned(req, res, url, { etag: `"${id}-v${v.version}-vrm"`, version: v.version, type: VRM_TYPE, body: v.bytes });
      },
      async PUT(req, res, id) {
        const token = bearer(req);
        store.authorise(id, token); // 401/403/404 before reading up to 16 MB
        const bytes = await readVrmBody(req, lim);
        const info = checkVrm(bytes, lim); // parsed as data, never executed; refused: nothing stored
        const { version } = store.setVrm(id, token, { bytes, info }, quota);
        log(`profiles: ${id} has a VRM avatar (${info.specVersion}, ${info.vertices} vertices, ${bytes.byteLength} bytes)`);
        sendJson(res, 200, { id, version, vrm: { ...info, url: vrmUrl(id, version) } });
      },
      DELETE(req, res, id) {
        const { version } = store.setVrm(id, bearer(req), null, quota);
        sendJson(res, 200, { id, version, vrm: null });
      },
    }],
    [/^\/api\/profiles\/([^/]+)\/texture$/, {
      GET(req, res, id, url) {
        const t = store.texture(id);
        if (!t?.bytes) throw new ProfileError('ERR_NOT_FOUND', t ? `profile ${id} has no texture` : `profile ${id}`);
        sendVersioned(req, res, url, { etag: `"${id}-v${t.version}-tex"`, version: t.version, type: t.type, body: t.bytes });
      },
    }],
  ];

  return {
    store,
    limits: lim,
    /**
     * Answers one /api/* request.
     * @param {import('node:http').IncomingMessage} req
     * @param {import('node:http').ServerResponse} res
     * @param {URL|null} [url=parseRequestTarget(req.url)] the parsed request target
     * @param {string} [address=req.socket.remoteAddress] the client's address (admission.js
     *   clientAddress: behind a trusted proxy, the forwarded one), for the per-address creation limit
     */
    async handle(req, res, url = parseRequestTarget(req.url), address = req.socket?.remoteAddress) {
      try {
        if (!url) throw new ProfileError('ERR_BAD_URL', JSON.stringify(String(req.url)).slice(0, 80));
        const pathname = url.pathname.replace(/\/+$/, '');
        for (const [re, methods] of routes) {
          const m = re.exec(pathname);
          if (!m) continue;
          const id = m[1];
          if (id !== undefined && !PROFILE_ID_RE.test(id)) throw new ProfileError('ERR_NOT_FOUND', `malformed profile id ${JSON.stringify(id.slice(0, 40))}`);
          const method = req.method === 'HEAD' ? 'GET' : req.method;
          const fn = methods[method];
          if (!fn) {
            res.setHeader('Allow', [...Object.keys(methods), ...(methods.GET ? ['HEAD'] : [])].join(', '));
            throw new ProfileError('ERR_METHOD', `${req.method} ${pathname}`);
          }
          return await fn(req, res, id, url, address);
        }
        throw new ProfileError('ERR_NOT_FOUND', `no API route ${req.method} ${pathname}`);
      } catch (err) {
        if (!(err instanceof ProfileError)) throw err; // server.js logs it and answers 500
        if (err.status >= 500 || err.code === 'ERR_BODY_TOO_LARGE') log(`profiles: ${err.code} ${req.method} ${req.url}: ${err.detail ?? ''}`);
        sendError(res, err);
      }
    },
    close() {
      store.close();
    },
  };
}
