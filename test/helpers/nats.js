import { spawn } from 'node:child_process';
import net from 'node:net';

/** A free TCP port on loopback. */
export function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.once('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

/**
 * Starts Debian's nats-server on a free loopback port for one test (stopped by `stop()`).
 * @param {{user?: string, pass?: string, token?: string}} [auth] credentials the server requires
 *   (nats-server --user/--pass, or --auth for a token); none: anyone may connect
 * @returns {Promise<{url:string, port:number, stop:() => Promise<void>}>}
 */
export async function startNats(auth = {}) {
  const port = await freePort();
  const args = ['-a', '127.0.0.1', '-p', String(port)];
  if (auth.user) args.push('--user', auth.user, '--pass', auth.pass);
  if (auth.token) args.push('--auth', auth.token);
  const proc = spawn('nats-server', args, { stdio: ['ignore', 'ignore', 'pipe'] });
  let stderr = '';
  proc.stderr.on('data', (d) => { stderr += d; });
  const exited = new Promise((resolve) => proc.once('exit', resolve));
  const deadline = Date.now() + 10000;
  for (;;) {
    const ok = await new Promise((resolve) => {
      const s = net.connect(port, '127.0.0.1', () => { s.end(); resolve(true); });
      s.once('error', () => resolve(false));
    });
    if (ok) break;
    if (proc.exitCode !== null || Date.now() > deadline) throw new Error(`nats-server did not start: ${stderr}`);
    await new Promise((r) => setTimeout(r, 50));
  }
  return {
    url: `nats://127.0.0.1:${port}`,
    port,
    async stop() {
      proc.kill('SIGTERM');
      await exited;
    },
  };
}
