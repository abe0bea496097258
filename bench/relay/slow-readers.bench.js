// Clients that never read (issue 16 item 10): N of them join one room with 4 chatty senders
// (10 AUDIO packets of 1200 bytes every 10 ms each); the relay's memory and the bytes it buffers
// are sampled every second. Run: node bench/relay/slow-readers.bench.js [readers=240] [seconds=20]
// Figures in docs/security.md.
import { fork } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { MsgType } from '../../protocol/wire.js';
import { WireClient } from '../../test/helpers/wire-client.js';

const HERE = fileURLToPath(new URL('.', import.meta.url));
const MIB = 1 << 20;

/**
 * @param {{readers?: number, seconds?: number, limits?: object}} [o]
 * @returns {Promise<{peakRssMiB: number, peakBufferedMiB: number, slowClients: number, connections: number}>}
 */
export async function runSlowReadersBench({ readers = 240, seconds = 20, limits = {} } = {}) {
  // all clients come from 127.0.0.1: lift the per-address limits, keep the rest at their defaults
  const all = { maxConnectionsPerAddress: 8192, maxSocketsPerAddress: 8192, maxConnectsPerMinute: 1e6, maxMessagesPerSecond: 1e6, messageBurst: 1e6, ...limits };
  const child = fork(`${HERE}server-process.js`, [JSON.stringify(all)], { stdio: 'inherit' });
  const port = await new Promise((resolve) => child.once('message', (m) => resolve(m.port)));
  const url = `ws://127.0.0.1:${port}/ws`;
  const senders = [];
  for (let i = 0; i < 4; i++) {
    const c = await new WireClient(url).open();
    await c.join('flood', `Sender${i}`);
    senders.push(c);
  }
  for (let i = 0; i < readers; i++) {
    const c = await new WireClient(url).open();
    await c.join('flood', `Stuck${i}`);
    c.ws._socket.pause();
  }
  const samples = [];
  child.on('message', (m) => { if (m.rssBytes) samples.push(m); });
  const audio = new Uint8Array(1200);
  const burst = Array(10).fill({ type: MsgType.AUDIO, payload: audio });
  const sendTimer = setInterval(() => { for (const s of senders) if (s.ws.readyState === s.ws.OPEN) s.send(...burst); }, 10);
  const statsTimer = setInterval(() => child.send('stats'), 1000);
  await new Promise((resolve) => setTimeout(resolve, seconds * 1000));
  clearInterval(sendTimer);
  clearInterval(statsTimer);
  child.kill('SIGKILL');
  for (const s of senders) s.ws.terminate();
  const last = samples.at(-1) ?? {};
  return {
    peakRssMiB: Math.round(Math.max(...samples.map((m) => m.rssBytes)) / MIB),
    peakBufferedMiB: Math.round(Math.max(...samples.map((m) => m.bufferedBytes)) / MIB),
    slowClients: last.slowClients,
    connections: last.connections,
  };
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const readers = Number(process.argv[2] ?? 240);
  const seconds = Number(process.argv[3] ?? 20);
  const r = await runSlowReadersBench({ readers, seconds });
  console.log(`${readers} clients that never read, 4 senders, ${seconds} s: relay peak RSS ${r.peakRssMiB} MiB, `
    + `peak buffered ${r.peakBufferedMiB} MiB, ${r.slowClients} dropped (ERR_SLOW_CLIENT), ${r.connections} connections left`);
  process.exit(0);
}
