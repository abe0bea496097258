/**
 * The proof a JOIN carries that its sender may wear the profile it names (issue 16 item 7: JOIN
 * carried any profileId verbatim, so anyone could wear another's face).
 *
 *   profileProof = base64url( HMAC-SHA256( key = SHA-256(owner token), PROFILE_PROOF_CONTEXT + profileId ) )
 *
 * The owner token (from POST /api/profiles, kept in the owner's browser) never travels on the
 * WebSocket; the relay computes the same HMAC from the token's SHA-256, which is what the profile
 * store keeps (signaling-server/profiles/store.js joinProofMatches). A proof lets its holder wear
 * that one face, not change or delete the profile. 43 characters.
 *
 * Browser and Node alike (WebCrypto: secure contexts only in browsers, i.e. https or localhost).
 * @module protocol/profile-proof
 */

/** What the HMAC is over, before the profile id; versioned so that a new rule cannot be confused with this one. */
export const PROFILE_PROOF_CONTEXT = 'cyberspace.profile-join.v1:';
/** Length of a proof: 32 bytes in base64url without padding. */
export const PROFILE_PROOF_CHARS = 43;

const encoder = new TextEncoder();

/** @param {Uint8Array} bytes @returns {string} base64url without padding */
function base64url(bytes) {
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

/**
 * The proof for wearing `profileId`, computed from its owner token.
 * @param {string} profileId
 * @param {string} token the owner token
 * @param {SubtleCrypto} [subtle=globalThis.crypto.subtle]
 * @returns {Promise<string>}
 * @throws {Error} where WebCrypto is missing (a page served over plain http from another host than localhost)
 */
export async function profileJoinProof(profileId, token, subtle = globalThis.crypto?.subtle) {
  if (!subtle) throw new Error('WebCrypto is not available (the page is not a secure context): joining without the profile');
  const keyBytes = new Uint8Array(await subtle.digest('SHA-256', encoder.encode(token)));
  const key = await subtle.importKey('raw', keyBytes, { name: 'HMAC', hash: 'SHA-256' }, false, ['sign']);
  const mac = await subtle.sign('HMAC', key, encoder.encode(PROFILE_PROOF_CONTEXT + profileId));
  return base64url(new Uint8Array(mac));
}
