// Fan-out benchmark: the relay's per-message path in one process, without sockets: Room.relay
// (interest grid, per-recipient queues, the relayed message encoded once) and every member's
// 20 ms bundle (encodeFrame), for N members walking and talking in a 160 m square at the crowd
// bench's rates (STATE 15/s, AUDIO 50/s of 100 B, MOUTH ~31/s). CPU time per simulated second,
// the least of several runs. FANOUT_BASE_ROOT=<another checkout> times that checkout's
// signaling-server/room.js and protocol/wire.js in the same run, alternating, and prints the ratio.
// Usage: node bench/relay/fanout.bench.js (BENCH=fanout npm run bench); FANOUT_SIZES=128,256,512.
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const AREA_M = 160;
const SECONDS = 2;

async function load(root) {
  const wire = await import(pathToFileURL(path.join(root, 'protocol/wire.js')).href);
  const { Room } = await import(pathToFileURL(path.join(root, 'signaling-server/room.js')).href);
  return { wire, Room };
}

/** One simulated crowd: builds the room, then runs `SECONDS` of traffic; returns ms of CPU and deliveries. */
function runOnce({ wire, Room }, n, seed0) {
  const { MsgType, DEFAULT_LIMITS, MOUTH_BYTES, encodeFrame, encodeState } = wire;
  const limits = { ...DEFAULT_LIMITS };
  const room = new Room('bench', limits.nearRadiusM);
  let seed = seed0;
  const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  let delivered = 0;
  let bytes = 0;
  const members = [];
  for (let i = 0; i < n; i++) {
    const m = {
      id: i + 1, name: `u${i}`, position: [(rand() - 0.5) * AREA_M, 0, (rand() - 0.5) * AREA_M], heading: rand() * 6.28,
      expression: null, profileId: null, look: null, muted: false, limits, media: null, closed: false,
      stats: { filteredByInterest: 0 }, lastFarStateMs: -Infinity, lastCrowdStateMs: -Infinity, mouthSeq: 0,
      control: [], stream: [],
      record() { return { id: this.id, name: this.name, position: this.position, heading: this.heading, expression: null, profileId: null, look: null, muted: false }; },
      enqueueControl(msg) { this.control.push(msg); },
      enqueueStream(msg) { this.stream.push(msg); },
    };
    room.members.set(m.id, m);
    room.grid.place(m);
    members.push(m);
  }
  const audio = new Uint8Array(100);
  const mouth = new Uint8Array(MOUTH_BYTES);
  const t0 = process.cpuUsage();
  const ticks = SECONDS * 50;
  for (let tick = 1; tick <= ticks; tick++) {
    const now = tick * 20;
    for (const m of members) {
      if (tick % 3 === 0) {
        m.heading += (rand() - 0.5) * 0.3;
        m.position = [Math.max(-AREA_M / 2, Math.min(AREA_M / 2, m.position[0] + Math.sin(m.heading) * 0.08)), 0, Math.max(-AREA_M / 2, Math.min(AREA_M / 2, m.position[2] + Math.cos(m.heading) * 0.08))];
        room.relay(MsgType.STATE, m, encodeState({ position: m.position, heading: m.heading }), now);
      }
      room.relay(MsgType.AUDIO, m, audio, now);
      if (tick % 8 < 5) room.relay(MsgType.MOUTH, m, mouth, now);
    }
    for (const m of members) {
      const msgs = m.control.length ? m.control.concat(m.stream) : m.stream;
      m.control = [];
      m.stream = [];
      if (!msgs.length) continue;
      bytes += encodeFrame(msgs).length;
      delivered += msgs.length;
    }
  }
  const u = process.cpuUsage(t0);
  return { cpuMs: (u.user + u.system) / 1000, delivered, bytes };
}

export async function runFanoutBench({ sizes = (process.env.FANOUT_SIZES ?? '128,256,512').split(',').map(Number), runs = 5 } = {}) {
  const builds = [['this tree', await load(ROOT)]];
  if (process.env.FANOUT_BASE_ROOT) builds.push([`base ${process.env.FANOUT_BASE_ROOT}`, await load(path.resolve(process.env.FANOUT_BASE_ROOT))]);
  const rows = [];
  for (const n of sizes) {
    const best = builds.map(() => ({ cpuMs: Infinity }));
    for (let r = 0; r < runs; r++) {
      // Alternate the builds' order so that neither always runs first (warm caches, GC debt).
      const order = r % 2 ? [...builds.keys()].reverse() : [...builds.keys()];
      for (const b of order) {
        const res = runOnce(builds[b][1], n, 12345);
        if (res.cpuMs < best[b].cpuMs) best[b] = res;
      }
    }
    builds.forEach(([name], b) => {
      const perS = best[b].cpuMs / SECONDS;
      console.log(`fanout: N=${String(n).padStart(4)} ${name.padEnd(12)} ${(perS / 10).toFixed(1).padStart(5)} % of a core per simulated second (${perS.toFixed(0)} ms/s), ${Math.round(best[b].delivered / SECONDS).toLocaleString('en')} deliveries/s, ${(best[b].bytes / SECONDS / 1e6).toFixed(1)} MB/s bundled`);
    });
    if (builds.length > 1) console.log(`fanout: N=${String(n).padStart(4)} base / this tree = x${(best[1].cpuMs / best[0].cpuMs).toFixed(2)} (deliveries ${best[0].delivered === best[1].delivered ? 'identical' : `differ: ${best[0].delivered} vs ${best[1].delivered}`})`);
    rows.push({ n, best });
  }
  return rows;
}

if (import.meta.url === `file://${process.argv[1]}`) await runFanoutBench();
