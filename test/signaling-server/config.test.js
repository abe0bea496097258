import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { optionsFromEnv, parseLimits, natsAuthFromEnv } from '../../signaling-server/config.js';
import { DEFAULT_LIMITS } from '../../protocol/wire.js';

test('limits from the environment: JSON overrides checked against the defaults, lists for origins and proxies', () => {
  assert.deepEqual(optionsFromEnv({}), { limits: {}, profileLimits: {}, natsAuth: {} });
  const o = optionsFromEnv({
    CYBERSPACE_LIMITS: '{"maxConnections": 4096, "allowedOrigins": ["https://a.example"]}',
    CYBERSPACE_PROFILE_LIMITS: '{"maxTextureBytes": 524288}',
    CYBERSPACE_TRUSTED_PROXIES: '127.0.0.1, 10.0.0.2',
  });
  assert.deepEqual(o, { limits: { maxConnections: 4096, allowedOrigins: ['https://a.example'], trustedProxies: ['127.0.0.1', '10.0.0.2'] }, profileLimits: { maxTextureBytes: 524288 }, natsAuth: {} });
  assert.deepEqual(optionsFromEnv({ CYBERSPACE_ALLOWED_ORIGINS: 'https://a.example,https://b.example' }).limits, { allowedOrigins: ['https://a.example', 'https://b.example'] });
  assert.throws(() => parseLimits('{"maxConection": 1}', DEFAULT_LIMITS, 'CYBERSPACE_LIMITS'), /CYBERSPACE_LIMITS: unknown limit "maxConection"/);
  assert.throws(() => parseLimits('{"maxConnections": "many"}', DEFAULT_LIMITS, 'X'), /X: maxConnections must be a non-negative number, got "many"/);
  assert.throws(() => parseLimits('{"maxConnections": -1}', DEFAULT_LIMITS, 'X'), /non-negative/);
  assert.throws(() => parseLimits('{"trustedProxies": "127.0.0.1"}', DEFAULT_LIMITS, 'X'), /trustedProxies must be a list of strings/);
  assert.throws(() => parseLimits('[1]', DEFAULT_LIMITS, 'X'), /X must be a JSON object/);
  assert.throws(() => parseLimits('{', DEFAULT_LIMITS, 'X'), /X is not JSON/);
});

test('NATS credentials from the environment: user and password together, or a token', () => {
  assert.deepEqual(natsAuthFromEnv({}), {});
  assert.deepEqual(natsAuthFromEnv({ CYBERSPACE_NATS_USER: 'relay', CYBERSPACE_NATS_PASSWORD: 's3cret' }), { user: 'relay', pass: 's3cret' });
  assert.deepEqual(natsAuthFromEnv({ CYBERSPACE_NATS_TOKEN: 't0ken' }), { token: 't0ken' });
  assert.throws(() => natsAuthFromEnv({ CYBERSPACE_NATS_USER: 'relay' }), /CYBERSPACE_NATS_USER and CYBERSPACE_NATS_PASSWORD must be set together/);
  assert.throws(() => natsAuthFromEnv({ CYBERSPACE_NATS_PASSWORD: 'x' }), /must be set together/);
  assert.throws(() => natsAuthFromEnv({ CYBERSPACE_NATS_USER: 'a', CYBERSPACE_NATS_PASSWORD: 'b', CYBERSPACE_NATS_TOKEN: 'c' }), /not both/);
  assert.deepEqual(optionsFromEnv({ CYBERSPACE_NATS_TOKEN: 't0ken' }).natsAuth, { token: 't0ken' });
});

test('npm start refuses a malformed limit with exit status 2 and says which', () => {
  const r = spawnSync(process.execPath, ['signaling-server/index.js'], {
    cwd: new URL('../..', import.meta.url), encoding: 'utf8', timeout: 10000,
    env: { ...process.env, PORT: '0', CYBERSPACE_DB: ':memory:', CYBERSPACE_LIMITS: '{"maxConnections": "lots"}' },
  });
  assert.equal(r.status, 2);
  assert.match(r.stderr, /CYBERSPACE_LIMITS: maxConnections must be a non-negative number/);
});
