// Relay benchmark: N simulated clients in one room on loopback, each sending state at 20 Hz,
// a 100 B AUDIO payload every 20 ms and a MOUTH payload (MOUTH_BYTES, its real size: 20 B) every 32 ms.
// Measures deliveries per second, one-way latency (p50/p99) and server CPU, in the same run, with
// per-recipient bundling; with bundling and media connections (audio and mouth on a second
// WebSocket per client, MEDIA_ATTACH, flushed every 10 ms: what the browser client does); and with
// one frame per message. Prints what it measured.
import { fork } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import WebSocket from 'ws';
import { MsgType, MOUTH_BYTES, encodeFrame, encodeMessage, encodeJoin, encodeState, encodeMediaAttach, decodeFrame, decodeWelcome } from '../../protocol/wire.js';

const HERE = fileURLToPath(new URL('.', import.meta.url));
const clock = () => performance.timeOrigin + performance.now();

/** CPU seconds used so far by a process, from /proc (works even when its event loop is stuck). */
function cpuSeconds(pid) {
  const fields = readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return (Number(fields[11]) + Number(fields[12])) / 100; // utime + stime, in USER_HZ (100/s)
}

/** Latency histogram in 0.1 ms bins up to 10 s. */
class Histogram {
  constructor() { this.bins = new Uint32Array(100000); this.count = 0; }
  add(ms) { this.bins[Math.min(this.bins.length - 1, Math.max(0, Math.round(ms * 10)))]++; this.count++; }
  quantile(q) {
    let target = q * this.count;
    for (let i = 0; i < this.bins.length; i++) { target -= this.bins[i]; if (target <= 0) return i / 10; }
    return Infinity;
  }
}

function startServer(limits) {
  const child = fork(`${HERE}server-process.js`, [JSON.stringify(limits)], { stdio: 'inherit' });
  return new Promise((resolve) => child.once('message', (m) => resolve({ port: m.port, child })));
}

/**
 * One configuration.
 * @param {{n:number, bundled:boolean, media?:boolean, measureMs:number}} cfg
 */
export async function runRelayCase({ n, bundled, media = false, measureMs = 4000, warmMs = 1000, drainMs = 2000 }) {
  const server = await startServer({ bundleIntervalMs: bundled ? 20 : 0, maxUsersPerRoom: 1024, maxMessagesPerSecond: 1000, messageBurst: 2000, maxConnectionsPerAddress: 4096, maxSocketsPerAddress: 8192, maxConnections: 8192, maxConnectsPerMinute: 1e6 });
  const url = `ws://127.0.0.1:${server.port}/ws`;
  const hist = new Histogram();
  let measuring = false;
  let windowStart = Infinity;
  let windowEnd = Infinity;
  const received = { state: 0, audio: 0, mouth: 0, inWindow: 0 };
  const sent = { state: 0, audio: 0, mouth: 0 };
  const clients = [];
  const onData = (c) => (data) => {
    const now = clock();
    for (const m of decodeFrame(data)) {
      if (m.type === MsgType.WELCOME) { c.token = decodeWelcome(m.payload).mediaToken; continue; }
      if (m.type === MsgType.MEDIA_READY) { c.attached = true; continue; }
      if (m.type === MsgType.STATE) { if (measuring) received.state++; continue; }
      if (m.type !== MsgType.AUDIO && m.type !== MsgType.MOUTH) continue;
      const t = new DataView(m.payload.buffer, m.payload.byteOffset + 4, 8).getFloat64(0, true);
      if (t >= windowStart && t < windowEnd) {
        received.inWindow++;
        if (m.type === MsgType.AUDIO) received.audio++; else received.mouth++;
        hist.add(now - t);
      }
    }
  };
  const open = async () => {
    const ws = new WebSocket(url, { perMessageDeflate: false });
    ws.binaryType = 'nodebuffer';
    await new Promise((r) => ws.once('open', r));
    return ws;
  };
  for (let i = 0; i < n; i++) {
    const ws = await open();
    const a = (i / n) * Math.PI * 2;
    const c = { ws, a, audio: new Uint8Array(100), mouth: new Uint8Array(MOUTH_BYTES), token: '', attached: false, mediaWs: null };
    ws.on('message', onData(c));
    ws.send(encodeFrame([encodeMessage(MsgType.JOIN, encodeJoin({ room: 'bench', name: `u${i}`, position: [Math.cos(a) * 5, 0, Math.sin(a) * 5], heading: 0 }))]));
    clients.push(c);
  }
  await new Promise((r) => setTimeout(r, 300));
  if (media) {
    for (const c of clients) {
      if (!c.token) throw new Error('a client got no WELCOME');
      c.mediaWs = await open();
      c.mediaWs.on('message', onData(c));
      c.mediaWs.send(encodeFrame([encodeMessage(MsgType.MEDIA_ATTACH, encodeMediaAttach(c.token))]));
    }
    const until = Date.now() + 5000;
    while (clients.some((c) => !c.attached) && Date.now() < until) await new Promise((r) => setTimeout(r, 20));
    if (clients.some((c) => !c.attached)) throw new Error('media connections did not attach');
  }

  const send = (c, type, payload) => {
    if (type !== MsgType.STATE) new DataView(payload.buffer).setFloat64(0, clock(), true);
    (type === MsgType.STATE ? c.ws : c.mediaWs ?? c.ws).send(encodeFrame([encodeMessage(type, payload)]));
  };
  // One 4 ms scheduler for every client and stream (hundreds of setIntervals drift on 2 cores).
  const streams = [
    { periodMs: 50, fire: (c) => { c.a += 0.01; send(c, MsgType.STATE, encodeState({ position: [Math.cos(c.a) * 5, 0, Math.sin(c.a) * 5], heading: c.a })); if (measuring) sent.state++; } },
    { periodMs: 20, fire: (c) => { send(c, MsgType.AUDIO, c.audio); if (measuring) sent.audio++; } },
    { periodMs: 32, fire: (c) => { send(c, MsgType.MOUTH, c.mouth); if (measuring) sent.mouth++; } },
  ];
  const t0 = performance.now();
  clients.forEach((c, i) => { c.due = streams.map((st) => t0 + (i / n) * st.periodMs); });
  const scheduler = setInterval(() => {
    const now = performance.now();
    for (const c of clients) {
      for (let k = 0; k < streams.length; k++) {
        while (c.due[k] <= now) {
          streams[k].fire(c);
          c.due[k] += streams[k].periodMs;
        }
      }
    }
  }, 4);
  const timers = [scheduler];
  await new Promise((r) => setTimeout(r, warmMs));
  const serverCpu0 = cpuSeconds(server.child.pid);
  const clientCpu0 = process.cpuUsage();
  windowStart = clock();
  measuring = true;
  await new Promise((r) => setTimeout(r, measureMs));
  windowEnd = clock();
  const serverCpuS = cpuSeconds(server.child.pid) - serverCpu0;
  const clientCpu = process.cpuUsage(clientCpu0);
  const serverRssBytes = Number(readFileSync(`/proc/${server.child.pid}/status`, 'utf8').match(/VmRSS:\s+(\d+)/)[1]) * 1024;
  const elapsedMs = windowEnd - windowStart;
  measuring = false;
  for (const t of timers) clearInterval(t);
  // Let in-flight messages of the window arrive (bounded).
  const expected = (sent.audio + sent.mouth) * (n - 1);
  const drainUntil = Date.now() + drainMs;
  while (received.inWindow < expected && Date.now() < drainUntil) await new Promise((r) => setTimeout(r, 50));
  for (const c of clients) { c.ws.terminate(); c.mediaWs?.terminate(); }
  await new Promise((resolve) => { server.child.once('exit', resolve); server.child.send('stop'); });
  const result = {
    n,
    mode: !bundled ? 'frame per message' : media ? 'bundled + media' : 'bundled 20 ms',
    deliveriesPerS: ((received.inWindow + received.state) * 1000) / elapsedMs,
    offeredPerS: ((sent.state + sent.audio + sent.mouth) * (n - 1) * 1000) / elapsedMs,
    nominalPerS: n * (n - 1) * (20 + 50 + 1000 / 32),
    deliveredFraction: expected ? received.inWindow / expected : 1,
    p50Ms: hist.quantile(0.5),
    p99Ms: hist.quantile(0.99),
    serverCpuPct: (serverCpuS * 1000 / elapsedMs) * 100,
    serverRssMB: serverRssBytes / 1048576,
    clientsCpuPct: ((clientCpu.user + clientCpu.system) / 1000 / elapsedMs) * 100,
  };
  return result;
}

export function formatRelayRow(r) {
  return `relay: N=${String(r.n).padStart(3)} ${r.mode.padEnd(17)} ${Math.round(r.deliveriesPerS).toLocaleString('en').padStart(10)} deliveries/s `
    + `(offered ${Math.round(r.offeredPerS).toLocaleString('en')}, nominal ${Math.round(r.nominalPerS).toLocaleString('en')}), `
    + `${(r.deliveredFraction * 100).toFixed(2)}% of timed messages delivered, latency p50 ${r.p50Ms.toFixed(1)} ms p99 ${r.p99Ms.toFixed(1)} ms, `
    + `server CPU ${r.serverCpuPct.toFixed(1)}% of a core, server RSS ${r.serverRssMB.toFixed(0)} MB (simulated clients ${r.clientsCpuPct.toFixed(0)}%)`;
}

export async function runRelayBench({ sizes = [8, 32, 128], measureMs = 4000 } = {}) {
  const rows = [];
  for (const n of sizes) {
    for (const [bundled, media] of [[true, false], [true, true], [false, false]]) {
      const r = await runRelayCase({ n, bundled, media, measureMs });
      rows.push(r);
      console.log(formatRelayRow(r));
    }
  }
  return rows;
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const sizes = (process.env.RELAY_SIZES ?? '8,32,128').split(',').map(Number);
  await runRelayBench({ sizes });
}
