/**
 * The default room's quiet ambient sound, made on the spot (no recording): the fountain's water
 * as filtered noise that comes from the fountain and grows louder as you walk up to it, and now
 * and then a bird far off, somewhere around the square. Off until the user turns it on (Audio
 * settings, kept with the view choices); about -32 dBFS at the fountain's rim, so voices always
 * stay on top. It plays into a destination of the caller's: the voice session's ambience bus,
 * which follows the output volume.
 * @module web/audio/ambience
 */
import { FOUNTAIN } from '../world/scenery.js';

/** Level of the water right at the fountain's rim (linear gain of the noise bed). */
export const FOUNTAIN_GAIN = 0.025;
/** Distance at which the water has faded to a tenth, metres. */
export const FOUNTAIN_FALLOFF_M = 18;
/** Peak gain of one bird's whistle (about -44 dBFS): far off, never over a voice. */
export const BIRD_GAIN = 0.006;
/** Fade in and out when the switch is turned, s (time constant): no click. */
const FADE_S = 0.4;
/** A bird sings every BIRD_EVERY_S[0] .. [1] seconds. */
const BIRD_EVERY_S = [6, 16];
/** Birds sit this far from the fountain, m, and this high. */
const BIRD_DISTANCE_M = [22, 40];
const BIRD_HEIGHT_M = 8;

/**
 * Gain of the fountain's water heard from `distanceM` away (from its rim): full at the rim, a
 * tenth at FOUNTAIN_FALLOFF_M, never quite silent (a square's murmur).
 * @param {number} distanceM
 * @returns {number}
 */
export function fountainGain(distanceM) {
  const d = Math.max(0, distanceM);
  return FOUNTAIN_GAIN * (0.08 + 0.92 / (1 + (d / (FOUNTAIN_FALLOFF_M / 3)) ** 2));
}

/**
 * A panner that places a sound by direction only: the distance law is ours (fountainGain), the
 * listener is the context's (the voice session moves it with your avatar). Equal-power panning
 * costs a fraction of HRTF, and a murmur needs no more.
 */
function directionPanner(context, x, y, z) {
  return new PannerNode(context, {
    panningModel: 'equalpower', distanceModel: 'linear', rolloffFactor: 0, refDistance: 1,
    positionX: x, positionY: y, positionZ: z,
  });
}

/**
 * @typedef {object} Ambience
 * @property {(x: number, z: number) => void} setListener where the listener stands (m)
 * @property {() => void} stop fades out and releases its nodes
 * @property {() => boolean} playing true from start until stop
 * @property {() => number} level the water's gain now, before the destination (tests)
 */

/**
 * Starts the ambience on `context`, into `destination`; it fades in.
 * @param {AudioContext} context
 * @param {AudioNode} destination
 * @param {{random?: () => number}} [o] random source for the birds (tests)
 * @returns {Ambience}
 */
export function startAmbience(context, destination, { random = Math.random } = {}) {
  const out = context.createGain();
  out.gain.value = 0;
  out.gain.setTargetAtTime(1, context.currentTime, FADE_S);
  out.connect(destination);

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
  let targetGain = fountainGain(10);
  water.gain.value = targetGain;
  noise.connect(band).connect(water).connect(directionPanner(context, FOUNTAIN.x, FOUNTAIN.heightM, FOUNTAIN.z)).connect(out);
  noise.start();

  // A bird every 6-16 s, somewhere around the square: two or three quick falling whistles.
  let birdTimer = null;
  let playing = true;
  const chirp = () => {
    const a = random() * Math.PI * 2;
    const r = BIRD_DISTANCE_M[0] + random() * (BIRD_DISTANCE_M[1] - BIRD_DISTANCE_M[0]);
    const place = directionPanner(context, FOUNTAIN.x + Math.sin(a) * r, BIRD_HEIGHT_M, FOUNTAIN.z + Math.cos(a) * r);
    place.connect(out);
    const t0 = context.currentTime + 0.05;
    const notes = 2 + Math.floor(random() * 2);
    for (let k = 0; k < notes; k++) {
      const osc = context.createOscillator();
      const g = context.createGain();
      const t = t0 + k * 0.16;
      osc.frequency.setValueAtTime(3600 + random() * 800, t);
      osc.frequency.exponentialRampToValueAtTime(2200, t + 0.11);
      g.gain.setValueAtTime(0, t);
      g.gain.linearRampToValueAtTime(BIRD_GAIN, t + 0.02);
      g.gain.exponentialRampToValueAtTime(0.0001, t + 0.12);
      osc.connect(g).connect(place);
      osc.start(t);
      osc.stop(t + 0.14);
      if (k === notes - 1) osc.onended = () => place.disconnect();
    }
    birdTimer = setTimeout(chirp, (BIRD_EVERY_S[0] + random() * (BIRD_EVERY_S[1] - BIRD_EVERY_S[0])) * 1000);
  };
  birdTimer = setTimeout(chirp, 3000);

  return {
    setListener(x, z) {
      const d = Math.hypot(x - FOUNTAIN.x, z - FOUNTAIN.z) - FOUNTAIN.radiusM;
      const g = fountainGain(d);
      // Called every frame: a new ramp only when the gain moves by 1 % or more.
      if (Math.abs(g - targetGain) < targetGain * 0.01) return;
      targetGain = g;
      water.gain.setTargetAtTime(g, context.currentTime, 0.3);
    },
    stop() {
      if (!playing) return;
      playing = false;
      clearTimeout(birdTimer);
      out.gain.cancelScheduledValues(context.currentTime);
      out.gain.setTargetAtTime(0, context.currentTime, FADE_S / 4);
      // Released once faded (five time constants: below -40 dB).
      setTimeout(() => {
        noise.stop();
        noise.disconnect();
        out.disconnect();
      }, FADE_S * 1250);
    },
    playing: () => playing,
    level: () => water.gain.value,
  };
}
