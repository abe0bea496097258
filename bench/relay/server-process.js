// The relay under test, in its own process so that its CPU time is measured apart from the
// simulated clients. Started by relay.bench.js with the limits as JSON in argv[2]. Answers 'stats'
// with its memory and the bytes buffered for its connections (slow-readers.bench.js).
import { createServer } from '../../signaling-server/server.js';

const limits = JSON.parse(process.argv[2] ?? '{}');
const server = await createServer({ port: 0, host: '127.0.0.1', limits, log: process.env.RELAY_LOG ? (m) => console.error(m) : () => {} });
process.on('message', async (m) => {
  if (m === 'stop') {
    await server.close();
    process.exit(0);
  }
  if (m === 'stats') {
    let bufferedBytes = 0;
    for (const s of server.sessions) bufferedBytes += s.ws.bufferedAmount;
    process.send({ rssBytes: process.memoryUsage().rss, bufferedBytes, connections: server.sessions.size, slowClients: server.stats.errors.ERR_SLOW_CLIENT ?? 0 });
  }
});
process.send({ port: server.port });
