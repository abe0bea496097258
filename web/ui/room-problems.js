/**
 * What the connection banner says, in plain words: what happened and what to do. The relay's
 * codes and technical messages (protocol/wire.js ErrorCode) stay in the console and the test API.
 * @module web/ui/room-problems
 */

/** By error code: why the room cannot be joined or was left, for people. */
export const ROOM_PROBLEMS = Object.freeze({
  ERR_NAME_INVALID: 'That name cannot be used here (it is empty, too long or has characters names may not have). Go back to the lobby and choose another.',
  ERR_ROOM_INVALID: 'That room name cannot be used. Go back to the lobby and choose another.',
  ERR_UNSUPPORTED_VERSION: 'This page is older than the server. Reload the page.',
  ERR_PASSCODE: 'This room is private and the passcode was not right.',
  ERR_PASSCODE_BACKOFF: 'Too many wrong passcodes were tried. Wait a few minutes, then try again.',
  ERR_ROOM_PUBLIC: 'This room is open to everyone: join it without a passcode.',
  ERR_ROOM_FULL: 'This room is full.',
  ERR_SERVER_FULL: 'The server is full.',
  ERR_SLOW_CLIENT: 'Your connection fell too far behind.',
  ERR_RATE_LIMITED: 'Your browser sent more than the room allows.',
  ERR_CLUSTER_UNAVAILABLE: 'The server could not check this room in time.',
  ERR_JOIN_TIMEOUT: 'Joining took too long.',
});

/**
 * The banner's sentence for a connection status.
 * @param {{connected: boolean, reconnectInMs: number, error: string|null, code?: string|null}} s
 * @returns {string|null} null while connected
 */
export function statusText(s) {
  if (s.connected) return null;
  const problem = (s.code && ROOM_PROBLEMS[s.code]) || null;
  if (s.reconnectInMs < 0) return `Cannot join. ${problem ?? 'The server refused the connection. Reload the page to try again.'}`;
  const seconds = Math.max(0, s.reconnectInMs / 1000).toFixed(s.reconnectInMs < 10000 ? 1 : 0);
  return `${problem ? `${problem} ` : 'Connection lost. '}Trying again in ${seconds} s…`;
}
