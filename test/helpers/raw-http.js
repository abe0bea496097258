import net from 'node:net';

/**
 * Sends raw bytes to a server over TCP and collects what comes back until the server closes the
 * connection (or `timeoutMs` passes), for requests no HTTP client would send.
 * @param {number} port
 * @param {string|Buffer} request
 * @param {{timeoutMs?: number, host?: string}} [o]
 * @returns {Promise<{status: number|null, text: string, closedByServer: boolean, elapsedMs: number}>}
 *   status: the status code of the first response line, null when none came
 */
export function rawRequest(port, request, { timeoutMs = 3000, host = '127.0.0.1' } = {}) {
  return new Promise((resolve, reject) => {
    const t0 = performance.now();
    const chunks = [];
    const socket = net.connect(port, host, () => socket.write(request));
    let done = false;
    const finish = (closedByServer) => {
      if (done) return;
      done = true;
      clearTimeout(timer);
      socket.destroy();
      const text = Buffer.concat(chunks).toString('latin1');
      const m = /^HTTP\/1\.[01] (\d{3})/.exec(text);
      resolve({ status: m ? Number(m[1]) : null, text, closedByServer, elapsedMs: performance.now() - t0 });
    };
    const timer = setTimeout(() => finish(false), timeoutMs);
    socket.on('data', (d) => chunks.push(d));
    socket.on('end', () => finish(true));
    socket.on('close', () => finish(true));
    socket.on('error', (err) => (err.code === 'ECONNRESET' ? finish(true) : reject(err)));
  });
}

/** Request headers of a WebSocket upgrade (RFC 6455 §4.1), for `rawRequest`. */
export function upgradeRequest(target, extraHeaders = '') {
  return `GET ${target} HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n`
    + `Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n${extraHeaders}\r\n`;
}
