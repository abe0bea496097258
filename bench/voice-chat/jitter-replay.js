#!/usr/bin/env node
// Replays recorded packet arrival traces through jitter-buffer variants (PlayoutClock settings),
// offline: how the playout delay (above the fastest transit) and the late share would have been.
// Record traces with the voice bench, one file per run:
//   VOICE_MEASURE_MS=30000 VOICE_TRACE_FILE=/tmp/trace1.json node bench/voice-chat/voice-latency.bench.js
// then: node bench/voice-chat/jitter-replay.js /tmp/trace*.json
// Settings chosen this way are checked on fresh bench runs, never on the traces they came from.
import { readFileSync } from 'node:fs';
import { PlayoutClock } from '../../web/voice-chat/playout-clock.js';

/** Render quantum at 16 kHz: the earliest a packet reaching the worklet can sound (ms). */
const QUANTUM_MS = 8;
const q = (a, f) => { const s = [...a].sort((x, y) => x - y); return s[Math.min(s.length - 1, Math.floor(s.length * f))]; };

/**
 * @param {{c:number, a:number}[]} packets capture time of the first sample and arrival, ms, by arrival
 * @param {object} settings PlayoutClock options
 * @returns {{p50:number, p95:number, late:number}} delay above the fastest transit (ms), late share
 */
export function replay(packets, settings) {
  const base = Math.min(...packets.map((p) => p.a + QUANTUM_MS - p.c));
  const clock = new PlayoutClock(settings);
  const offsets = packets.map((p) => [p.a, clock.observe(p.c / 1000, (p.a + QUANTUM_MS) / 1000) * 1000]);
  // The offset in force at time t: the one set by the last arrival before t.
  const offsetAt = (t) => {
    let lo = 0;
    let hi = offsets.length - 1;
    let r = offsets[0][1];
    while (lo <= hi) {
      const m = (lo + hi) >> 1;
      if (offsets[m][0] <= t) { r = offsets[m][1]; lo = m + 1; } else hi = m - 1;
    }
    return r;
  };
  let late = 0;
  const delay = [];
  for (const p of packets) {
    const o = offsetAt(p.c + offsetAt(p.c + offsets[0][1]));
    delay.push(o - base);
    if (p.a + QUANTUM_MS > p.c + o) late++;
  }
  return { p50: q(delay, 0.5), p95: q(delay, 0.95), late: late / packets.length };
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const files = process.argv.slice(2);
  if (!files.length) throw new Error('usage: jitter-replay.js TRACE.json...');
  const traces = files.map((f) => JSON.parse(readFileSync(f, 'utf8')).decoded.map(([cs, wallMs]) => ({ c: cs / 16, a: wallMs })).sort((x, y) => x.a - y.a));
  console.log('| window | quantile | max jitter | margin | per trace: delay p50/p95 ms, late | mean p95 | mean late |\n|---|---|---|---|---|---|---|');
  for (const window of [150, 50]) for (const quantile of [0.95, 0.9]) for (const maxJitterS of [0.2, 0.12]) {
    const settings = { window, quantile, maxJitterS, marginS: 0.01 };
    const rows = traces.map((t) => replay(t, settings));
    const mean = (k) => rows.reduce((s, r) => s + r[k], 0) / rows.length;
    console.log(`| ${window} | ${quantile} | ${maxJitterS * 1000} ms | 10 ms | ${rows.map((r) => `${r.p50.toFixed(0)}/${r.p95.toFixed(0)}, ${(r.late * 100).toFixed(1)} %`).join('; ')} | ${mean('p95').toFixed(0)} | ${(mean('late') * 100).toFixed(1)} % |`);
  }
}
