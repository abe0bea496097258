/**
 * The profile store: one SQLite table through better-sqlite3, WAL journal, synchronous=FULL (a
 * transaction is on disk when commit returns, so a crash, even a power cut, loses nothing that was
 * committed). Every write is one transaction; a rejected write changes nothing. The store trusts
 * its callers to have validated the data (signaling-server/profiles/api.js does).
 * @module signaling-server/profiles/store
 */
import Database from 'better-sqlite3';
import { randomBytes, createHash, createHmac, timingSafeEqual } from 'node:crypto';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { ProfileError } from '../../protocol/profile-format.js';
import { PROFILE_PROOF_CONTEXT, PROFILE_PROOF_CHARS } from '../../protocol/profile-proof.js';

/**
 * 2: `listed` (profiles are unlisted unless their owner opts in, issue 16 item 8).
 * 3: `look` (balloon colour and face style, chosen in the lobby; issue 18 item 1).
 * 4: `vrm`, `vrm_info` (a VRM avatar and what its check found; issue 21).
 */
const SCHEMA_VERSION = 4;

const SCHEMA = `
CREATE TABLE IF NOT EXISTS profiles (
  id TEXT PRIMARY KEY,
  token_hash BLOB NOT NULL,
  name TEXT NOT NULL,
  avatar TEXT NOT NULL,
  face TEXT,
  texture BLOB,
  texture_type TEXT,
  texture_width INTEGER,
  texture_height INTEGER,
  expressions TEXT,
  balloon TEXT,
  speaker TEXT,
  look TEXT,
  vrm BLOB,
  vrm_info TEXT,
  version INTEGER NOT NULL,
  created_at INTEGER NOT NULL,
  updated_at INTEGER NOT NULL,
  listed INTEGER NOT NULL DEFAULT 0
) STRICT;
CREATE INDEX IF NOT EXISTS profiles_updated ON profiles(updated_at DESC);
`;
/** Created after the migrations (a version 1 table has no `listed` yet). */
const INDEXES = 'CREATE INDEX IF NOT EXISTS profiles_listed ON profiles(listed, updated_at DESC);';
/** Bytes a profile holds: its blobs and JSON texts (what the total quota counts). */
const SIZE_SQL = `(COALESCE(octet_length(texture), 0) + COALESCE(octet_length(face), 0) + COALESCE(octet_length(expressions), 0)
  + COALESCE(octet_length(balloon), 0) + COALESCE(octet_length(speaker), 0) + COALESCE(octet_length(look), 0)
  + COALESCE(octet_length(vrm), 0) + COALESCE(octet_length(vrm_info), 0) + octet_length(name) + octet_length(avatar))`;

const hashToken = (token) => createHash('sha256').update(token).digest();
/** Profile ids: 16 characters of base64url (96 random bits). */
export const PROFILE_ID_RE = /^[A-Za-z0-9_-]{16}$/;

/**
 * @typedef {object} ProfileData fields a create/update may set (already validated)
 * @property {string} [name]
 * @property {object} [avatar]
 * @property {string|null} [face] face JSON text
 * @property {{bytes: Uint8Array, type: string, width: number, height: number}|null} [texture]
 * @property {string|null} [expressions] JSON text
 * @property {string|null} [balloon] JSON text
 * @property {string|null} [speaker] JSON text
 * @property {string|null} [look] JSON text ({balloonColor, faceStyle}, protocol/look.js)
 * @property {boolean} [listed] shown in GET /api/profiles (default false)
 */

/** SQLite profile store. */
export class ProfileStore {
  /**
   * @param {string} dbPath file path or ':memory:'
   * @param {object} [o]
   * @param {() => number} [o.now=Date.now] clock (ms)
   */
  constructor(dbPath, { now = Date.now } = {}) {
    if (dbPath !== ':memory:') mkdirSync(path.dirname(path.resolve(dbPath)), { recursive: true });
    this.db = new Database(dbPath);
    this.now = now;
    this.db.pragma('busy_timeout = 5000'); // first: several test servers may open one file at once
    this.db.pragma('journal_mode = WAL');
    this.db.pragma('synchronous = FULL');
    const v = this.db.pragma('user_version', { simple: true });
    if (v > SCHEMA_VERSION) throw new Error(`profile database schema ${v} is newer than this server (${SCHEMA_VERSION})`);
    this.db.exec(SCHEMA);
    // Version 1 had no `listed`: its profiles become unlisted, as new ones are by default.
    // Columns older versions lack (CREATE TABLE IF NOT EXISTS leaves an old table as it was):
    // version 1 had no `listed` (its profiles become unlisted, as new ones are by default), 1 and 2
    // no `look` (their profiles have none: the lobby's own choice stands).
    const columns = new Set(this.db.prepare('SELECT name FROM pragma_table_info(\'profiles\')').all().map((c) => c.name));
    if (!columns.has('listed')) this.db.exec('ALTER TABLE profiles ADD COLUMN listed INTEGER NOT NULL DEFAULT 0');
    if (!columns.has('look')) this.db.exec('ALTER TABLE profiles ADD COLUMN look TEXT');
    // 1-3 had no VRM avatars
    if (!columns.has('vrm')) this.db.exec('ALTER TABLE profiles ADD COLUMN vrm BLOB');
    if (!columns.has('vrm_info')) this.db.exec('ALTER TABLE profiles ADD COLUMN vrm_info TEXT');
    this.db.exec(INDEXES);
    this.db.pragma(`user_version = ${SCHEMA_VERSION}`);
    this.q = {
      insert: this.db.prepare(`INSERT INTO profiles (id, token_hash, name, avatar, face, texture, texture_type, texture_width,
        texture_height, expressions, balloon, speaker, look, version, created_at, updated_at, listed)
        VALUES (@id, @token_hash, @name, @avatar, @face, @texture, @texture_type, @texture_width, @texture_height,
        @expressions, @balloon, @speaker, @look, 1, @now, @now, @listed)`),
      meta: this.db.prepare(`SELECT id, name, avatar, version, created_at, updated_at, listed, face IS NOT NULL AS has_face,
        texture IS NOT NULL AS has_texture, texture_type, texture_width, texture_height, expressions, balloon, speaker, look,
        vrm_info FROM profiles WHERE id = ?`),
      face: this.db.prepare('SELECT face, version FROM profiles WHERE id = ?'),
      texture: this.db.prepare('SELECT texture, texture_type, version FROM profiles WHERE id = ?'),
      vrm: this.db.prepare('SELECT vrm, version FROM profiles WHERE id = ?'),
      setVrm: this.db.prepare('UPDATE profiles SET vrm = @vrm, vrm_info = @info, version = version + 1, updated_at = @now WHERE id = @id'),
      token: this.db.prepare('SELECT token_hash, version FROM profiles WHERE id = ?'),
      list: this.db.prepare(`SELECT id, name, avatar, version, updated_at, face IS NOT NULL AS has_face
        FROM profiles WHERE listed = 1 ORDER BY updated_at DESC, id LIMIT ? OFFSET ?`),
      countListed: this.db.prepare('SELECT COUNT(*) AS n FROM profiles WHERE listed = 1'),
      usage: this.db.prepare(`SELECT COUNT(*) AS n, COALESCE(SUM(${SIZE_SQL}), 0) AS bytes FROM profiles`),
      remove: this.db.prepare('DELETE FROM profiles WHERE id = ?'),
    };
  }

  /**
   * How many profiles the store holds and their bytes (blobs and JSON texts).
   * @returns {{count: number, bytes: number}}
   */
  usage() {
    const r = this.q.usage.get();
    return { count: r.n, bytes: r.bytes };
  }

  /**
   * Throws ERR_QUOTA when the store is over a quota (inside a write's transaction: it rolls back).
   * @param {{maxProfiles?: number, maxTotalBytes?: number}} quota
   */
  checkQuota({ maxProfiles = Infinity, maxTotalBytes = Infinity }) {
    const { count, bytes } = this.usage();
    if (count > maxProfiles) throw new ProfileError('ERR_QUOTA', `${count} profiles, the server holds at most ${maxProfiles}`);
    if (bytes > maxTotalBytes) throw new ProfileError('ERR_QUOTA', `${bytes} bytes of profiles, the server holds at most ${maxTotalBytes}`);
  }

  /**
   * Creates a profile.
   * @param {ProfileData & {name: string, avatar: object, listed?: boolean}} data
   * @param {{maxProfiles?: number, maxTotalBytes?: number}} [quota={}] refused with ERR_QUOTA when
   *   the store would hold more (checked in the same transaction as the insert)
   * @returns {{id: string, token: string, version: number}} the token is shown once; only its hash is kept
   */
  create(data, quota = {}) {
    const id = randomBytes(12).toString('base64url');
    const token = randomBytes(32).toString('base64url');
    this.db.transaction(() => {
      this.insert(id, token, data);
      this.checkQuota(quota);
    }).immediate();
    return { id, token, version: 1 };
  }

  insert(id, token, data) {
    this.q.insert.run({
      id,
      token_hash: hashToken(token),
      name: data.name,
      avatar: JSON.stringify(data.avatar),
      face: data.face ?? null,
      texture: data.texture?.bytes ?? null,
      texture_type: data.texture?.type ?? null,
      texture_width: data.texture?.width ?? null,
      texture_height: data.texture?.height ?? null,
      expressions: data.expressions ?? null,
      balloon: data.balloon ?? null,
      speaker: data.speaker ?? null,
      look: data.look ?? null,
      listed: data.listed ? 1 : 0,
      now: this.now(),
    });
  }

  /**
   * Checks a token against a profile (constant-time compare of hashes).
   * @param {string} id
   * @param {string|null} token
   * @returns {number} the current version
   * @throws {ProfileError} ERR_NOT_FOUND, ERR_UNAUTHORIZED, ERR_FORBIDDEN
   */
  authorise(id, token) {
    const row = this.q.token.get(id);
    if (!row) throw new ProfileError('ERR_NOT_FOUND', `profile ${id}`);
    if (!token) throw new ProfileError('ERR_UNAUTHORIZED');
    if (!timingSafeEqual(row.token_hash, hashToken(token))) throw new ProfileError('ERR_FORBIDDEN');
    return row.version;
  }

  /**
   * Whether `proof` shows that a JOIN's sender may wear profile `id` (protocol/profile-proof.js:
   * HMAC-SHA256 keyed by the token's SHA-256, which is what this store keeps; constant-time compare).
   * @param {string} id
   * @param {string} proof
   * @returns {boolean} false for an unknown profile or a wrong proof
   */
  joinProofMatches(id, proof) {
    if (typeof proof !== 'string' || proof.length !== PROFILE_PROOF_CHARS || !PROFILE_ID_RE.test(id)) return false;
    const row = this.q.token.get(id);
    if (!row) return false;
    const expected = createHmac('sha256', row.token_hash).update(PROFILE_PROOF_CONTEXT + id).digest();
    const given = Buffer.from(proof, 'base64url');
    return given.length === expected.length && timingSafeEqual(given, expected);
  }

  /**
   * Updates some fields in one transaction (token, version check and write together).
   * @param {string} id
   * @param {string} token
   * @param {ProfileData} data fields to change; `null` clears face/texture/customisations
   * @param {object} [o]
   * @param {number} [o.ifVersion] optimistic concurrency: fail unless this is the current version
   * @param {(meta: object, faceText: string|null) => void} [o.check] called inside the transaction
   *   after the write with the merged row, to validate cross-field rules; throw to roll back
   * @param {{maxTotalBytes?: number}} [o.quota] refused with ERR_QUOTA when the store would hold more
   * @returns {{version: number}}
   */
  update(id, token, data, { ifVersion, check, quota } = {}) {
    const run = this.db.transaction(() => {
      const version = this.authorise(id, token);
      if (ifVersion !== undefined && ifVersion !== version) {
        throw new ProfileError('ERR_VERSION_CONFLICT', `current version ${version}, If-Match ${ifVersion}`);
      }
      const sets = [];
      const params = { id, now: this.now() };
      const put = (col, value) => { sets.push(`${col} = @${col}`); params[col] = value; };
      if (data.name !== undefined) put('name', data.name);
      if (data.avatar !== undefined) put('avatar', JSON.stringify(data.avatar));
      if (data.face !== undefined) put('face', data.face);
      if (data.texture !== undefined) {
        put('texture', data.texture?.bytes ?? null);
        put('texture_type', data.texture?.type ?? null);
        put('texture_width', data.texture?.width ?? null);
        put('texture_height', data.texture?.height ?? null);
      }
      for (const k of ['expressions', 'balloon', 'speaker', 'look']) if (data[k] !== undefined) put(k, data[k]);
      if (data.listed !== undefined) put('listed', data.listed ? 1 : 0);
      this.db.prepare(`UPDATE profiles SET ${[...sets, 'version = version + 1', 'updated_at = @now'].join(', ')} WHERE id = @id`).run(params);
      if (check) check(this.meta(id), this.q.face.get(id).face);
      if (quota) this.checkQuota({ maxTotalBytes: quota.maxTotalBytes });
      return { version: version + 1 };
    });
    return run.immediate();
  }

  /**
   * Deletes a profile.
   * @param {string} id
   * @param {string} token
   */
  delete(id, token) {
    this.db.transaction(() => {
      this.authorise(id, token);
      this.q.remove.run(id);
    }).immediate();
  }

  /**
   * Metadata and customisations of a profile (no blobs, no token).
   * @param {string} id
   * @returns {object|null}
   */
  meta(id) {
    const r = this.q.meta.get(id);
    if (!r) return null;
    return {
      id: r.id,
      name: r.name,
      avatar: JSON.parse(r.avatar),
      version: r.version,
      createdAt: r.created_at,
      updatedAt: r.updated_at,
      listed: r.listed === 1,
      hasFace: r.has_face === 1,
      texture: r.has_texture ? { type: r.texture_type, width: r.texture_width, height: r.texture_height } : null,
      expressions: r.expressions ? JSON.parse(r.expressions) : null,
      balloon: r.balloon ? JSON.parse(r.balloon) : null,
      speaker: r.speaker ? JSON.parse(r.speaker) : null,
      look: r.look ? JSON.parse(r.look) : null,
      vrm: r.vrm_info ? JSON.parse(r.vrm_info) : null,
    };
  }

  /**
   * Stores (or with null removes) the profile's VRM avatar, in one transaction with the token check.
   * @param {string} id
   * @param {string} token
   * @param {{bytes: Uint8Array, info: object}|null} vrm the checked file and what the check found
   *   (signaling-server/profiles/vrm-check.js)
   * @param {{maxTotalBytes?: number}} [quota] refused with ERR_QUOTA when the store would hold more
   * @returns {{version: number}}
   */
  setVrm(id, token, vrm, quota = {}) {
    return this.db.transaction(() => {
      const version = this.authorise(id, token);
      this.q.setVrm.run({ id, vrm: vrm?.bytes ?? null, info: vrm ? JSON.stringify(vrm.info) : null, now: this.now() });
      this.checkQuota({ maxTotalBytes: quota.maxTotalBytes });
      return { version: version + 1 };
    }).immediate();
  }

  /**
   * @param {string} id
   * @returns {{bytes: Buffer|null, version: number}|null} the stored VRM file
   */
  vrm(id) {
    const r = this.q.vrm.get(id);
    return r ? { bytes: r.vrm, version: r.version } : null;
  }

  /**
   * @param {string} id
   * @returns {{face: string|null, version: number}|null} the stored face JSON text
   */
  face(id) {
    return this.q.face.get(id) ?? null;
  }

  /**
   * @param {string} id
   * @returns {{bytes: Buffer|null, type: string|null, version: number}|null}
   */
  texture(id) {
    const r = this.q.texture.get(id);
    return r ? { bytes: r.texture, type: r.texture_type, version: r.version } : null;
  }

  /**
   * The listed profiles (their owners opted in), most recently changed first. Unlisted ones are
   * reachable only by their id.
   * @param {{limit?: number, offset?: number}} [o]
   * @returns {{total: number, profiles: object[]}} total: listed profiles
   */
  list({ limit = 50, offset = 0 } = {}) {
    const rows = this.q.list.all(limit, offset);
    return {
      total: this.q.countListed.get().n,
      profiles: rows.map((r) => ({ id: r.id, name: r.name, avatar: JSON.parse(r.avatar), version: r.version, updatedAt: r.updated_at, hasFace: r.has_face === 1 })),
    };
  }

  /** `PRAGMA integrity_check` result ('ok' when healthy). */
  integrity() {
    return this.db.pragma('integrity_check', { simple: true });
  }

  /** Closes the database (checkpoints the WAL). */
  close() {
    if (this.db.open) this.db.close();
  }
}
