/**
 * The microphone level meter of the voice setup (the guided take and the vowel-by-vowel panel),
 * the lobby's microphone test and the Audio settings: a <meter> over the frame level in dBFS,
 * marked `voiced` while the frame would count for the enrolment (its gate at the core's capture
 * gate).
 * @module web/audio/level-meter
 */
import { ENROL_CAPTURE_GATE } from '../../protocol/voice-take.js';

/** The meter's range, dBFS: silence at the bottom, the loud end of speech at the top. */
export const LEVEL_METER_DB = Object.freeze({ min: -70, max: 0, low: -50, high: -10 });

/**
 * @param {Document} doc
 * @param {string} [label]
 * @returns {HTMLMeterElement}
 */
export function createLevelMeter(doc, label = 'Microphone level') {
  const m = doc.createElement('meter');
  Object.assign(m, { ...LEVEL_METER_DB, value: LEVEL_METER_DB.min, title: label });
  m.className = 'voice-level';
  m.setAttribute('aria-label', label);
  return m;
}

/**
 * How full a level meter is for a frame level: 0 at LEVEL_METER_DB.min and below (and for no
 * signal at all, -Infinity), 1 at LEVEL_METER_DB.max.
 * @param {number} levelDb
 * @returns {number} 0..1
 */
export function meterFraction(levelDb) {
  if (!(levelDb > LEVEL_METER_DB.min)) return 0;
  return Math.min(1, (levelDb - LEVEL_METER_DB.min) / (LEVEL_METER_DB.max - LEVEL_METER_DB.min));
}

/**
 * Empties the meter: no microphone, no level (never the last loud frame, frozen).
 * @param {HTMLMeterElement} meter
 */
export function clearLevel(meter) {
  meter.value = LEVEL_METER_DB.min;
  meter.classList.remove('voiced');
}

/**
 * Shows one capture frame on the meter.
 * @param {HTMLMeterElement} meter
 * @param {{levelDb:number, gate:number}} frame a capture `frame` event's detail
 */
export function showLevel(meter, frame) {
  meter.value = Math.max(LEVEL_METER_DB.min, Math.min(LEVEL_METER_DB.max, frame.levelDb));
  meter.classList.toggle('voiced', frame.gate >= ENROL_CAPTURE_GATE);
}
