/**
 * Volume by distance, as in the paper, plus the hearing radius of interest management.
 * @module web/voice-chat/spatial
 */
import { HEARING_RADIUS_M } from '../../protocol/wire.js';

/**
 * Distance gain: 1 within `refM`, falling as refM/d (inverse distance law) beyond it, and faded
 * smoothly to 0 over the last `fadeM` before the hearing radius so that walking out of range never
 * clicks.
 * @param {number} distanceM
 * @param {{refM?:number, hearingRadiusM?:number, fadeM?:number}} [o] hearingRadiusM: the server's,
 *   from WELCOME (RoomConnection.hearingRadiusM); [refM=1.5] [hearingRadiusM=HEARING_RADIUS_M] [fadeM=5]
 * @returns {number} 0..1
 */
export function distanceGain(distanceM, { refM = 1.5, hearingRadiusM = HEARING_RADIUS_M, fadeM = 5 } = {}) {
  if (!(distanceM >= 0)) return 0;
  if (distanceM >= hearingRadiusM) return 0;
  const inverse = distanceM <= refM ? 1 : refM / distanceM;
  const edge = Math.min(1, (hearingRadiusM - distanceM) / fadeM);
  return inverse * edge * edge * (3 - 2 * edge);
}
