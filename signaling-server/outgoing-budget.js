/**
 * The server-wide budget of outgoing bytes (issue 16 item 10: 240 clients that never read grew the
 * server to 1.1 GB in 24 s, each allowed 4 MB with no total). Every connection's own buffer is
 * bounded by hardBufferedBytes; this bounds their sum.
 * @module signaling-server/outgoing-budget
 */

/**
 * The connections to close so that the bytes buffered for the rest fit `budgetBytes`: none while
 * the total fits, else those holding the most, largest first (slow readers, not the ones that
 * keep up, which hold little).
 * Closed sessions count too: a closing socket still holds its backlog until it is destroyed.
 * @template {{ws: {bufferedAmount: number}}} S
 * @param {Iterable<S>} sessions
 * @param {number} budgetBytes
 * @returns {{totalBytes: number, over: {session: S, bufferedBytes: number}[]}}
 */
export function overBudget(sessions, budgetBytes) {
  let totalBytes = 0;
  const held = [];
  for (const session of sessions) {
    const bufferedBytes = session.ws.bufferedAmount;
    if (bufferedBytes === 0) continue;
    totalBytes += bufferedBytes;
    held.push({ session, bufferedBytes });
  }
  if (totalBytes <= budgetBytes) return { totalBytes, over: [] };
  held.sort((a, b) => b.bufferedBytes - a.bufferedBytes);
  const over = [];
  let rest = totalBytes;
  for (const h of held) {
    if (rest <= budgetBytes) break;
    over.push(h);
    rest -= h.bufferedBytes;
  }
  return { totalBytes, over };
}
