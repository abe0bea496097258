/**
 * Resolves with predicate()'s value once it is truthy, checking every `everyMs`; rejects after
 * `timeoutMs` naming `what`. For state that changes without an event to listen to (a server's
 * counters after a socket closes).
 * @template T
 * @param {() => T} predicate
 * @param {{timeoutMs?: number, everyMs?: number, what?: string}} [o]
 * @returns {Promise<T>}
 */
export async function waitUntil(predicate, { timeoutMs = 3000, everyMs = 5, what = 'condition' } = {}) {
  const deadline = performance.now() + timeoutMs;
  for (;;) {
    const v = predicate();
    if (v) return v;
    if (performance.now() > deadline) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await new Promise((r) => setTimeout(r, everyMs));
  }
}
