/**
 * The server's limits from the environment, for `npm start` (signaling-server/index.js). Every
 * limit of DEFAULT_LIMITS and DEFAULT_PROFILE_LIMITS can be set; docs/security.md lists them.
 *
 *   CYBERSPACE_LIMITS='{"maxConnections": 4096, "hardBufferedBytes": 524288}'
 *   CYBERSPACE_PROFILE_LIMITS='{"maxTextureBytes": 524288}'
 *   CYBERSPACE_ALLOWED_ORIGINS=https://cyberspace.example,https://www.cyberspace.example
 *   CYBERSPACE_TRUSTED_PROXIES=127.0.0.1
 *   CYBERSPACE_NATS_USER=relay CYBERSPACE_NATS_PASSWORD=…   (or CYBERSPACE_NATS_TOKEN=…)
 * @module signaling-server/config
 */
import { DEFAULT_LIMITS } from '../protocol/wire.js';
import { DEFAULT_PROFILE_LIMITS } from '../protocol/profile-format.js';

/**
 * Overrides of `defaults` from a JSON object, each checked against the default's kind: a
 * non-negative finite number, or a list of strings (`allowedOrigins` may also be null).
 * @param {string|undefined} json
 * @param {object} defaults
 * @param {string} name the variable, for messages
 * @returns {object}
 * @throws {Error} naming the variable and the key that is wrong
 */
export function parseLimits(json, defaults, name) {
  if (json === undefined || json.trim() === '') return {};
  let value;
  try {
    value = JSON.parse(json);
  } catch (e) {
    throw new Error(`${name} is not JSON: ${e.message}`);
  }
  if (value === null || typeof value !== 'object' || Array.isArray(value)) throw new Error(`${name} must be a JSON object of limits`);
  for (const [key, v] of Object.entries(value)) {
    if (!(key in defaults)) throw new Error(`${name}: unknown limit "${key}" (known: ${Object.keys(defaults).join(', ')})`);
    const d = defaults[key];
    const list = Array.isArray(v) && v.every((x) => typeof x === 'string');
    const ok = typeof d === 'number' ? typeof v === 'number' && Number.isFinite(v) && v >= 0
      : Array.isArray(d) ? list
        : d === null ? v === null || list
          : typeof v === typeof d;
    if (!ok) throw new Error(`${name}: ${key} must be ${typeof d === 'number' ? 'a non-negative number' : 'a list of strings'}, got ${JSON.stringify(v)}`);
  }
  return value;
}

const list = (text) => (text ?? '').split(',').map((s) => s.trim()).filter(Boolean);

/**
 * The options of createServer that come from the environment.
 * @param {Record<string, string|undefined>} [env=process.env]
 * @returns {{limits: object, profileLimits: object, natsAuth: object}}
 * @throws {Error} on a malformed variable
 */
export function optionsFromEnv(env = process.env) {
  const limits = parseLimits(env.CYBERSPACE_LIMITS, DEFAULT_LIMITS, 'CYBERSPACE_LIMITS');
  if (env.CYBERSPACE_ALLOWED_ORIGINS) limits.allowedOrigins = list(env.CYBERSPACE_ALLOWED_ORIGINS);
  if (env.CYBERSPACE_TRUSTED_PROXIES) limits.trustedProxies = list(env.CYBERSPACE_TRUSTED_PROXIES);
  const profileLimits = parseLimits(env.CYBERSPACE_PROFILE_LIMITS, DEFAULT_PROFILE_LIMITS, 'CYBERSPACE_PROFILE_LIMITS');
  return { limits, profileLimits, natsAuth: natsAuthFromEnv(env) };
}

/**
 * NATS credentials of a relay from the environment: CYBERSPACE_NATS_USER with
 * CYBERSPACE_NATS_PASSWORD (nats-server --user/--pass), or CYBERSPACE_NATS_TOKEN
 * (nats-server --auth). Passed to the NATS client's connect().
 * @param {Record<string, string|undefined>} [env=process.env]
 * @returns {{user?: string, pass?: string, token?: string}} {} when none are set
 * @throws {Error} on a user without a password (or the reverse), or both a user and a token
 */
export function natsAuthFromEnv(env = process.env) {
  const user = env.CYBERSPACE_NATS_USER || '';
  const pass = env.CYBERSPACE_NATS_PASSWORD || '';
  const token = env.CYBERSPACE_NATS_TOKEN || '';
  if (Boolean(user) !== Boolean(pass)) throw new Error('CYBERSPACE_NATS_USER and CYBERSPACE_NATS_PASSWORD must be set together');
  if (user && token) throw new Error('set either CYBERSPACE_NATS_USER/CYBERSPACE_NATS_PASSWORD or CYBERSPACE_NATS_TOKEN, not both');
  if (user) return { user, pass };
  if (token) return { token };
  return {};
}
