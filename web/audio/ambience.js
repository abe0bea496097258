/**
 * The default room's quiet ambient sound, made on the spot (no recording): the fountain's water
 * as filtered noise that grows louder as you walk up to it, and now and then a bird far off. Off
 * until the user turns it on (the menu's Ambience button); about -32 dBFS at the fountain, so
 * voices always stay on top.
 * @module web/audio/ambience
 */
import { FOUNTAIN } from '../world/scenery.js';

/** Level of the water right at the fountain's rim (linear gain of the noise bed). */
export const FOUNTAIN_GAIN = 0.025;
/** Distance at which the water has faded to a tenth, metres. */
export const FOUNTAIN_FALLOFF_M = 18;

/**
 * Gain of the fountain's water heard from `distanceM` away: full at the rim, a tenth at
 * FOUNTAIN_FALLOFF_M, never quite silent (a square's murmur).
 * @param {number} distanceM
 * @returns {number}
 */
export function fountainGain(distanceM) {
  const d = Math.max(0, distanceM);
  return FOUNTAIN_GAIN * (0.08 + 0.92 / (1 + (d / (FOUNTAIN_FALLOFF_M / 3)) ** 2));
}

/**
 * Starts the ambience on `context`, into `destination`.
 * @param {AudioContext} context
 * @param {AudioNode} destination
 * @returns {{setListener: (x: number, z: number) => void, stop: () => void, level: () => number}}
 */
export function startAmbience(context, destination) {
  // Two seconds of noise, looped: pink-ish (a one-pole low-pass of white), then band-passed.
  const seconds = 2;
  const buffer = context.createBuffer(1, context.sampleRate * seconds, context.sampleRate);
  const data = buffer.getChannelData(0);
  let b = 0;
  let seed = 1;
  for (let i = 0; i < data.length; i++) {
    seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0;
    b = 0.97 * b + 0.03 * (seed / 2147483648 - 1);
    data[i] = b * 6;
  }
  const noise = context.createBufferSource();
  noise.buffer = buffer;
  noise.loop = true;
  const band = context.createBiquadFilter();
  band.type = 'bandpass';
  band.frequency.value = 900;
  band.Q.value = 0.6;
  const water = context.createGain();
  water.gain.value = fountainGain(10);
  noise.connect(band).connect(water).connect(destination);
  noise.start();

  // A bird every 6-16 s: two or three quick falling whistles, quiet.
  let birdTimer = null;
  const chirp = () => {
    const t0 = context.currentTime + 0.05;
    const notes = 2 + Math.floor(Math.random() * 2);
    for (let k = 0; k < notes; k++) {
      const osc = context.createOscillator();
      const g = context.createGain();
      const t = t0 + k * 0.16;
      osc.frequency.setValueAtTime(3600 + Math.random() * 800, t);
      osc.frequency.exponentialRampToValueAtTime(2200, t + 0.11);
      g.gain.setValueAtTime(0, t);
      g.gain.linearRampToValueAtTime(0.006, t + 0.02);
      g.gain.exponentialRampToValueAtTime(0.0001, t + 0.12);
      osc.connect(g).connect(destination);
      osc.start(t);
      osc.stop(t + 0.14);
    }
    birdTimer = setTimeout(chirp, 6000 + Math.random() * 10000);
  };
  birdTimer = setTimeout(chirp, 3000);

  return {
    /** Where the listener stands. */
    setListener(x, z) {
      const d = Math.hypot(x - FOUNTAIN.x, z - FOUNTAIN.z) - FOUNTAIN.radiusM;
      water.gain.setTargetAtTime(fountainGain(d), context.currentTime, 0.3);
    },
    stop() {
      clearTimeout(birdTimer);
      noise.stop();
      noise.disconnect();
      water.disconnect();
    },
    /** The water's gain now (tests). */
    level: () => water.gain.value,
  };
}
