// Crowd benchmark: one room with N simulated clients spread over a 160 m square, walking and talking
// (state at 15 Hz, a 100 B AUDIO packet every 20 ms and a MOUTH frame every 32 ms, sent in one
// WebSocket frame per 20 ms tick as the browser does), with interest management. Measures
// deliveries/s, latency p50/p99 of audio and mouth, how many audio packets reached the listeners
// within hearing range, server CPU and memory; one process and two relays through NATS in one run.
// Bounded: each case runs a few seconds. SOAK_MS runs one long case and samples memory.
// Cores: with two or more, each relay is pinned to its own core (taskset) and this process, the
// load generator, to the rest, so that the generator does not take the relay's CPU (on a 2-core
// machine: relay on core 0, generator on core 1; two relays then share core 0, said in the row).
// CROWD_PIN=0 leaves them unpinned. CROWD_BASE_ROOT=<another checkout> runs that checkout's relay as well, in the same run.
import { execFileSync, fork } from 'node:child_process';
import { readFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import WebSocket from 'ws';
import { MsgType, MOUTH_BYTES, DEFAULT_LIMITS, FRAME_HEADER_BYTES, MESSAGE_HEADER_BYTES, encodeFrame, encodeMessage, encodeJoin, encodeState } from '../../protocol/wire.js';
import { startNats } from '../../test/helpers/nats.js';

const HERE = fileURLToPath(new URL('.', import.meta.url));
const clock = () => performance.timeOrigin + performance.now();
const AREA_M = 160;

function cpuSeconds(pid) {
  const f = readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return (Number(f[11]) + Number(f[12])) / 100;
}
const rssMB = (pid) => Number(readFileSync(`/proc/${pid}/status`, 'utf8').match(/VmRSS:\s+(\d+)/)[1]) / 1024;

class Histogram {
  constructor() { this.bins = new Uint32Array(100000); this.count = 0; }
  add(ms) { this.bins[Math.min(99999, Math.max(0, Math.round(ms * 10)))]++; this.count++; }
  quantile(q) {
    let t = q * this.count;
    for (let i = 0; i < this.bins.length; i++) { t -= this.bins[i]; if (t <= 0) return i / 10; }
    return Infinity;
  }
}

const CORES = os.cpus().length;
const canPin = process.env.CROWD_PIN !== '0' && (() => { try { execFileSync('taskset', ['-p', String(process.pid)], { stdio: 'ignore' }); return CORES >= 2; } catch { return false; } })();
/** Core of relay `k`: relays take the first cores (all on core 0 when there are too few), the generator the rest. */
const relayCores = (relays) => Math.max(1, Math.min(relays, CORES - 1));
function pin(pid, cores) {
  if (canPin) execFileSync('taskset', ['-a', '-p', '-c', cores, String(pid)], { stdio: 'ignore' });
}

function startRelay(limits, nats, core, root = path.join(HERE, '..', '..')) {
  const child = fork(path.join(root, 'bench/relay/server-process.js'), [JSON.stringify(limits)], { stdio: 'inherit', env: { ...process.env, ...(nats ? { CYBERSPACE_NATS: nats } : {}) } });
  return new Promise((resolve) => child.once('message', (m) => {
    pin(child.pid, String(core));
    resolve({ port: m.port, child });
  }));
}

/**
 * Calls `fn(type, view, offset)` for every message of a relayed frame, reading only the headers
 * (no object per message: at 512 users the generator reads millions of messages a second).
 */
function forEachMessage(frame, fn) {
  const view = new DataView(frame.buffer, frame.byteOffset, frame.byteLength);
  let o = FRAME_HEADER_BYTES;
  while (o + MESSAGE_HEADER_BYTES <= frame.length) {
    const len = frame[o + 1] | (frame[o + 2] << 8);
    fn(frame[o], view, o + MESSAGE_HEADER_BYTES);
    o += MESSAGE_HEADER_BYTES + len;
  }
}

/**
 * @param {{n:number, relays:1|2, measureMs?:number, memorySampleMs?:number}} cfg
 */
export async function runCrowdCase({ n, relays, measureMs = 4000, memorySampleMs = 0, root }) {
  const nats = relays > 1 ? await startNats() : null;
  const limits = { maxUsersPerRoom: 2048, maxConnectionsPerAddress: 4096, maxSocketsPerAddress: 8192, maxConnections: 8192, maxConnectsPerMinute: 1e6, maxMessagesPerSecond: 1000, messageBurst: 2000 };
  const servers = [];
  const rc = relayCores(relays);
  for (let i = 0; i < relays; i++) servers.push(await startRelay(limits, nats?.url, i % rc, root));
  if (nats?.pid) pin(nats.pid, '0');
  pin(process.pid, rc >= CORES ? '0' : `${rc}-${CORES - 1}`);
  const hear2 = DEFAULT_LIMITS.hearingRadiusM ** 2;
  const hist = new Histogram();
  const crossHist = new Histogram();
  const sameHist = new Histogram();
  let windowStart = Infinity;
  let windowEnd = Infinity;
  let measuring = false;
  let delivered = 0;
  // Per (listener, speaker) pair: audio packets expected (listener well inside the hearing radius
  // when sent) and received, during the window.
  const expectedPairs = new Int32Array(n * n);
  const receivedPairs = new Int32Array(n * n);
  const clients = [];
  let seed = 12345;
  const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  for (let i = 0; i < n; i++) {
    const relay = i % relays;
    const ws = new WebSocket(`ws://127.0.0.1:${servers[relay].port}/ws`, { perMessageDeflate: false });
    ws.binaryType = 'nodebuffer';
    await new Promise((r, j) => { ws.once('open', r); ws.once('error', j); });
    const c = { i, ws, relay, x: (rand() - 0.5) * AREA_M, z: (rand() - 0.5) * AREA_M, dir: rand() * 6.28, audio: new Uint8Array(100), mouth: new Uint8Array(MOUTH_BYTES) };
    new DataView(c.audio.buffer).setUint32(8, i, true);
    ws.on('message', (data) => {
      const now = clock();
      forEachMessage(data, (type, dv, at) => {
        if (measuring) delivered++;
        if (type !== MsgType.AUDIO && type !== MsgType.MOUTH) return;
        // Relayed payload: the sender's id (4 bytes), then the sender's stamp and index.
        const t = dv.getFloat64(at + 4, true);
        if (t < windowStart || t >= windowEnd) return;
        hist.add(now - t);
        if (type === MsgType.AUDIO) {
          const fromIndex = dv.getUint32(at + 12, true);
          receivedPairs[c.i * n + fromIndex]++;
          (clients[fromIndex].relay !== c.relay ? crossHist : sameHist).add(now - t);
        }
      });
    });
    ws.send(encodeFrame([encodeMessage(MsgType.JOIN, encodeJoin({ room: 'crowd', name: `u${i}`, position: [c.x, 0, c.z], heading: 0 }))]));
    clients.push(c);
  }
  await new Promise((r) => setTimeout(r, 1000 + (relays > 1 ? 1000 : 0)));

  let tick = 0;
  const stamp = (buf) => new DataView(buf.buffer).setFloat64(0, clock(), true);
  const timer = setInterval(() => {
    tick++;
    const now = clock();
    for (const c of clients) {
      const msgs = [];
      if (tick % 3 === 0) {
        // Walk 1.2 m/s, turning a little; stay inside the area.
        c.dir += (rand() - 0.5) * 0.3;
        c.x = Math.max(-AREA_M / 2, Math.min(AREA_M / 2, c.x + Math.sin(c.dir) * 0.08));
        c.z = Math.max(-AREA_M / 2, Math.min(AREA_M / 2, c.z + Math.cos(c.dir) * 0.08));
        msgs.push(encodeMessage(MsgType.STATE, encodeState({ position: [c.x, 0, c.z], heading: c.dir })));
      }
      stamp(c.audio);
      msgs.push(encodeMessage(MsgType.AUDIO, c.audio));
      if (tick % 8 < 5) { stamp(c.mouth); msgs.push(encodeMessage(MsgType.MOUTH, c.mouth)); } // 25 of 40 ticks: ~31/s
      c.ws.send(encodeFrame(msgs));
      if (now >= windowStart && now < windowEnd) {
        for (const o of clients) if (o !== c && (o.x - c.x) ** 2 + (o.z - c.z) ** 2 <= hear2 * 0.9) expectedPairs[o.i * n + c.i]++;
      }
    }
  }, 20);

  await new Promise((r) => setTimeout(r, 1000));
  const cpu0 = servers.map((s) => cpuSeconds(s.child.pid));
  windowStart = clock();
  measuring = true;
  const memory = [];
  if (memorySampleMs) {
    const t0 = Date.now();
    while (Date.now() - t0 < measureMs) {
      await new Promise((r) => setTimeout(r, memorySampleMs));
      memory.push(servers.map((s) => rssMB(s.child.pid)));
    }
  } else {
    await new Promise((r) => setTimeout(r, measureMs));
  }
  windowEnd = clock();
  const elapsedMs = windowEnd - windowStart;
  const cpu = servers.map((s, k) => ((cpuSeconds(s.child.pid) - cpu0[k]) * 1000 / elapsedMs) * 100);
  const rss = servers.map((s) => rssMB(s.child.pid));
  measuring = false;
  clearInterval(timer);
  await new Promise((r) => setTimeout(r, 500));
  for (const c of clients) c.ws.terminate();
  for (const s of servers) await new Promise((resolve) => { s.child.once('exit', resolve); s.child.send('stop'); });
  await nats?.stop();
  pin(process.pid, `0-${CORES - 1}`);
  let expectedSum = 0;
  let deliveredSum = 0;
  for (let k = 0; k < n * n; k++) {
    expectedSum += expectedPairs[k];
    deliveredSum += Math.min(expectedPairs[k], receivedPairs[k]);
  }
  return {
    n, relays, build: root ? 'base' : 'this tree',
    pinned: canPin ? `relay${relays > 1 ? 's' : ''} on core ${relays > rc ? '0 (shared)' : [...Array(relays).keys()].join('+')}, generator on ${rc >= CORES ? 'core 0 too' : `core${CORES - rc > 1 ? 's' : ''} ${rc}-${CORES - 1}`}` : 'not pinned',
    deliveriesPerS: (delivered * 1000) / elapsedMs,
    // Listeners 10% inside the radius at send time (positions drift a little before delivery).
    audioInRangeFraction: expectedSum ? deliveredSum / expectedSum : 1,
    audioReceived: deliveredSum,
    audioExpected: expectedSum,
    p50Ms: hist.quantile(0.5),
    p99Ms: hist.quantile(0.99),
    crossP50Ms: crossHist.count ? crossHist.quantile(0.5) : null,
    sameP50Ms: sameHist.quantile(0.5),
    cpuPct: cpu,
    rssMB: rss,
    memory,
  };
}

export function formatCrowdRow(r) {
  return `crowd: N=${String(r.n).padStart(4)} ${r.build === 'base' ? '[base] ' : ''}${r.relays === 1 ? 'one process   ' : 'two relays+NATS'} ${Math.round(r.deliveriesPerS).toLocaleString('en').padStart(9)} deliveries/s, `
    + `audio to listeners in range ${(r.audioInRangeFraction * 100).toFixed(1)}% (${r.audioReceived}/${r.audioExpected}), `
    + `latency p50 ${r.p50Ms.toFixed(1)} ms p99 ${r.p99Ms.toFixed(1)} ms${r.crossP50Ms !== null ? `, audio p50 same relay ${r.sameP50Ms.toFixed(1)} ms vs across relays ${r.crossP50Ms.toFixed(1)} ms (+${(r.crossP50Ms - r.sameP50Ms).toFixed(1)} ms)` : ''}, `
    + `server CPU ${r.cpuPct.map((c) => `${c.toFixed(0)}%`).join(' + ')}, RSS ${r.rssMB.map((m) => `${m.toFixed(0)} MB`).join(' + ')} (${r.pinned})`;
}

export async function runCrowdBench({ sizes = [128, 256, 512] } = {}) {
  const rows = [];
  const base = process.env.CROWD_BASE_ROOT ? path.resolve(process.env.CROWD_BASE_ROOT) : null;
  for (const n of sizes) {
    const r = await runCrowdCase({ n, relays: 1 });
    rows.push(r);
    console.log(formatCrowdRow(r));
    if (base) {
      const b = await runCrowdCase({ n, relays: 1, root: base });
      rows.push(b);
      console.log(formatCrowdRow(b));
    }
  }
  const r2 = await runCrowdCase({ n: 256, relays: 2 });
  rows.push(r2);
  console.log(formatCrowdRow(r2));
  if (process.env.SOAK_MS) {
    const ms = Number(process.env.SOAK_MS);
    const soak = await runCrowdCase({ n: 128, relays: 1, measureMs: ms, memorySampleMs: 10000 });
    const mem = soak.memory.map((m) => m[0]);
    const firstMin = mem.slice(0, 6);
    const lastMin = mem.slice(-6);
    const avg = (a) => a.reduce((x, y) => x + y, 0) / a.length;
    console.log(`soak: N=128 for ${(ms / 60000).toFixed(1)} min: RSS ${mem.map((m) => m.toFixed(0)).join(' ')} MB; first-minute mean ${avg(firstMin).toFixed(1)} MB, last-minute mean ${avg(lastMin).toFixed(1)} MB (${(((avg(lastMin) - avg(firstMin)) / avg(firstMin)) * 100).toFixed(1)}%)`);
    rows.push(soak);
  }
  return rows;
}

if (import.meta.url === `file://${process.argv[1]}`) await runCrowdBench({ sizes: (process.env.CROWD_SIZES ?? '128,256,512').split(',').map(Number) });
