#!/usr/bin/env node
// `npm run cluster`: nats-server and two relays serving the same rooms, for trying the cluster.
// Relay 1 on http://localhost:8081, relay 2 on http://localhost:8082 (CLUSTER_BASE_PORT moves
// them). A browser on either sees everyone; if one relay dies its browsers move to the other.
import { spawn } from 'node:child_process';
import { randomBytes } from 'node:crypto';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const base = Number(process.env.CLUSTER_BASE_PORT ?? 8081);
const natsPort = Number(process.env.NATS_PORT ?? 4222);
const ports = [base, base + 1];
const urls = ports.map((p) => `ws://localhost:${p}/ws`).join(',');
const children = [];

function run(name, cmd, args, env = {}) {
  const child = spawn(cmd, args, { cwd: ROOT, env: { ...process.env, ...env }, stdio: ['ignore', 'pipe', 'pipe'] });
  const prefix = (d) => d.toString().split('\n').filter(Boolean).map((l) => `[${name}] ${l}`).join('\n');
  child.stdout.on('data', (d) => console.log(prefix(d)));
  child.stderr.on('data', (d) => console.error(prefix(d)));
  child.on('exit', (code, signal) => console.log(`[${name}] exited (${signal ?? code})`));
  children.push(child);
  return child;
}

// NATS asks for a token, fresh for each run, as a deployment should (docs/deployment.md).
const natsToken = process.env.CYBERSPACE_NATS_TOKEN || randomBytes(24).toString('base64url');
run('nats', 'nats-server', ['-a', '127.0.0.1', '-p', String(natsPort), '--auth', natsToken]);
await new Promise((r) => setTimeout(r, 500));
ports.forEach((port, i) => run(`relay${i + 1}`, process.execPath, ['signaling-server/index.js'], {
  PORT: String(port), CYBERSPACE_NATS: `nats://127.0.0.1:${natsPort}`, CYBERSPACE_NATS_TOKEN: natsToken, CYBERSPACE_CLUSTER_URLS: urls,
}));
console.log(`cluster: open http://localhost:${ports[0]}/ and http://localhost:${ports[1]}/ (same rooms); Ctrl-C stops everything`);
const stop = () => {
  for (const c of children) c.kill('SIGTERM');
  setTimeout(() => process.exit(0), 300);
};
process.on('SIGINT', stop);
process.on('SIGTERM', stop);
