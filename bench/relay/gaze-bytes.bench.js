// What gaze and blink cost the relay (issue 19): bytes per relayed STATE message and per client per
// second in a talking room, measured at the receiving sockets of a real relay. N clients in one
// room walk a circle and talk as the browser does (STATE 15 Hz, AUDIO every 20 ms with a 60 B Opus
// packet, about 24 kbit/s, MOUTH every 32 ms) while their gaze moves from one person to the next
// every 400 ms; blinks and saccades are drawn by each viewer and send nothing.
//
// The same run can be pointed at another checkout, e.g. the wire before gaze (version 4):
//   mkdir -p /tmp/cs-v4 && git archive dd5e6b4^ protocol signaling-server | tar -x -C /tmp/cs-v4 \
//     && ln -sfn "$PWD/node_modules" /tmp/cs-v4/node_modules
//   GAZE_BENCH_ROOT=/tmp/cs-v4 node bench/relay/gaze-bytes.bench.js
// Prints what it measured on this run.
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import WebSocket from 'ws';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(process.env.GAZE_BENCH_ROOT ?? path.join(HERE, '..', '..'));

/**
 * One run against the relay and wire module of `root`.
 * @param {{root?: string, n?: number, measureMs?: number}} [o]
 * @returns {Promise<object>} what it measured
 */
export async function runGazeBytes({ root = ROOT, n = 8, measureMs = 5000 } = {}) {
  const wire = await import(path.join(root, 'protocol/wire.js'));
  const { createServer } = await import(path.join(root, 'signaling-server/server.js'));
  const { MsgType, MOUTH_BYTES, PROTOCOL_VERSION, encodeFrame, encodeMessage, encodeJoin, encodeState, decodeFrame, decodeWelcome } = wire;
  const server = await createServer({ port: 0, host: '127.0.0.1', profileDbPath: ':memory:', log: () => {}, limits: { maxConnectionsPerAddress: 1024, maxConnectsPerMinute: 1e6 } });
  const url = `ws://127.0.0.1:${server.port}/ws`;
  let measuring = false;
  const got = { frames: 0, wsBytes: 0, state: 0, stateBytes: 0, audio: 0, audioBytes: 0, mouth: 0, mouthBytes: 0, other: 0, otherBytes: 0 };
  const clients = [];
  for (let i = 0; i < n; i++) {
    const ws = new WebSocket(url, { perMessageDeflate: false });
    ws.binaryType = 'nodebuffer';
    await new Promise((r) => ws.once('open', r));
    const c = { ws, i, a: (i / n) * 2 * Math.PI, id: 0 };
    ws.on('message', (data) => {
      const msgs = decodeFrame(data);
      for (const m of msgs) if (m.type === MsgType.WELCOME) c.id = decodeWelcome(m.payload).selfId;
      if (!measuring) return;
      got.frames++;
      got.wsBytes += data.length;
      for (const m of msgs) {
        const bytes = 3 + m.payload.length; // message header + payload, as it sits in the frame
        if (m.type === MsgType.STATE) { got.state++; got.stateBytes += bytes; } else if (m.type === MsgType.AUDIO) { got.audio++; got.audioBytes += bytes; } else if (m.type === MsgType.MOUTH) { got.mouth++; got.mouthBytes += bytes; } else { got.other++; got.otherBytes += bytes; }
      }
    });
    ws.send(encodeFrame([encodeMessage(MsgType.JOIN, encodeJoin({ room: 'gaze-bench', name: `u${i}`, position: [Math.cos(c.a) * 3, 0, Math.sin(c.a) * 3], heading: 0 }))]));
    clients.push(c);
  }
  const until = Date.now() + 5000;
  while (clients.some((c) => !c.id) && Date.now() < until) await new Promise((r) => setTimeout(r, 20));
  const opus = new Uint8Array(4 + 60);
  const mouth = new Uint8Array(MOUTH_BYTES);
  const t0 = performance.now();
  const streams = [
    // walking a circle and looking at the next person, a new one every 400 ms (ignored by a version-4 encodeState)
    { periodMs: 1000 / 15, fire: (c, now) => {
      c.a += 0.005;
      const other = clients[(c.i + 1 + Math.floor((now - t0) / 400)) % n];
      const target = other === c ? null : other.id;
      const gaze = { target, yaw: Math.round(20 * Math.sin(c.a * 7)), pitch: -3 };
      return [MsgType.STATE, encodeState({ position: [Math.cos(c.a) * 3, 0, Math.sin(c.a) * 3], heading: c.a, gaze })];
    } },
    { periodMs: 20, fire: () => [MsgType.AUDIO, opus] },
    { periodMs: 32, fire: () => [MsgType.MOUTH, mouth] },
  ];
  clients.forEach((c, i) => { c.due = streams.map((st) => t0 + (i / n) * st.periodMs); });
  const scheduler = setInterval(() => {
    const now = performance.now();
    for (const c of clients) {
      const msgs = [];
      for (let k = 0; k < streams.length; k++) {
        while (c.due[k] <= now) { const [type, p] = streams[k].fire(c, now); msgs.push(encodeMessage(type, p)); c.due[k] += streams[k].periodMs; }
      }
      if (msgs.length) c.ws.send(encodeFrame(msgs));
    }
  }, 5);
  await new Promise((r) => setTimeout(r, 1000));
  measuring = true;
  const w0 = performance.now();
  await new Promise((r) => setTimeout(r, measureMs));
  measuring = false;
  const seconds = (performance.now() - w0) / 1000;
  clearInterval(scheduler);
  for (const c of clients) c.ws.terminate();
  await server.close();
  const perClientPerS = (bytes) => bytes / n / seconds;
  return {
    root, protocolVersion: PROTOCOL_VERSION, n, seconds,
    bytesPerState: got.stateBytes / got.state,
    statesPerClientPerS: got.state / n / seconds,
    stateBytesPerClientPerS: perClientPerS(got.stateBytes),
    // ws frame headers (2-4 B per frame) come on top of got.wsBytes, the same before and after
    receivedBytesPerClientPerS: perClientPerS(got.wsBytes),
    stateShare: got.stateBytes / got.wsBytes,
    audioBytesPerClientPerS: perClientPerS(got.audioBytes),
    mouthBytesPerClientPerS: perClientPerS(got.mouthBytes),
  };
}

/** Prints one run as the docs table shows it. */
export function printGazeBytes(r) {
  console.log(`gaze bytes: wire version ${r.protocolVersion} (${r.root}), ${r.n} clients, ${r.seconds.toFixed(1)} s`);
  console.log(`  relayed STATE: ${r.bytesPerState.toFixed(1)} B per message (type, length, sender id, payload), ${r.statesPerClientPerS.toFixed(1)} per client per s = ${r.stateBytesPerClientPerS.toFixed(0)} B/s`);
  console.log(`  everything a client receives: ${r.receivedBytesPerClientPerS.toFixed(0)} B/s (audio ${r.audioBytesPerClientPerS.toFixed(0)}, mouth ${r.mouthBytesPerClientPerS.toFixed(0)}); STATE ${(r.stateShare * 100).toFixed(2)} % of it`);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) printGazeBytes(await runGazeBytes());
