import { mkdtempSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createServer } from '../../signaling-server/server.js';

/**
 * Starts the real server on a free port for one test file.
 * @param {object} [limits] overrides of DEFAULT_LIMITS
 * @param {number} [port=0] 0 picks a free port
 * @param {{profileDbPath?: string}} [o] profile store (default: in memory, or $CYBERSPACE_DB)
 */
export async function startTestServer(limits = {}, port = 0, { profileDbPath = process.env.CYBERSPACE_DB ?? ':memory:' } = {}) {
  const logs = [];
  const server = await createServer({ profileDbPath, port, host: '127.0.0.1', limits, log: (m) => logs.push(m) });
  return { ...server, logs };
}

/**
 * Starts the real server with a profile store of its own: a SQLite file in a temporary folder,
 * removed by `close()` (profile tests: what one file stores, no other file sees).
 * @param {string} prefix name of the temporary folder, e.g. 'fit-e2e-'
 * @param {object} [limits] overrides of DEFAULT_LIMITS
 */
export async function startServerWithProfileStore(prefix, limits = {}) {
  const dir = mkdtempSync(path.join(os.tmpdir(), prefix));
  const server = await startTestServer(limits, 0, { profileDbPath: path.join(dir, 'profiles.sqlite') });
  return {
    ...server,
    close: async () => {
      await server.close();
      rmSync(dir, { recursive: true, force: true });
    },
  };
}
