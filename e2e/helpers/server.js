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
