import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));

/**
 * Starts `npm start`'s entry point (signaling-server/index.js) as its own process, so that a relay
 * that hangs or dies cannot take the test runner with it.
 * @param {object} o
 * @param {number} o.port
 * @param {Record<string, string>} [o.env] more environment (CYBERSPACE_NATS, CYBERSPACE_CLUSTER_URLS…)
 * @param {number} [o.startTimeoutMs=15000]
 * @returns {Promise<{proc: import('node:child_process').ChildProcess, port: number, url: string,
 *   log: () => string, stop: () => Promise<void>}>}
 */
export async function startRelayProcess({ port, env = {}, startTimeoutMs = 15000 }) {
  const proc = spawn(process.execPath, ['signaling-server/index.js'], {
    cwd: ROOT,
    env: { ...process.env, PORT: String(port), HOST: '127.0.0.1', CYBERSPACE_DB: ':memory:', ...env },
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let out = '';
  proc.stdout.on('data', (d) => { out += d; });
  proc.stderr.on('data', (d) => { out += d; });
  const exited = new Promise((resolve) => proc.once('exit', resolve));
  const deadline = Date.now() + startTimeoutMs;
  while (!out.includes('cyberspace is up')) {
    if (proc.exitCode !== null || Date.now() > deadline) {
      proc.kill('SIGKILL');
      throw new Error(`relay on ${port} did not start (exit ${proc.exitCode}):\n${out}`);
    }
    await new Promise((r) => setTimeout(r, 50));
  }
  return {
    proc,
    port,
    url: `http://127.0.0.1:${port}`,
    log: () => out,
    async stop() {
      if (proc.exitCode === null) proc.kill('SIGKILL');
      await exited;
    },
  };
}
