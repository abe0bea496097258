/**
 * A short, soft two-note chime for "Play a test sound" in Audio settings: the user hears which
 * speaker is chosen and how loud the output volume is, before anyone speaks.
 * @module web/audio/test-sound
 */

/** The chime's notes (Hz), each this long (s), at this peak gain (about -20 dBFS). */
const NOTES_HZ = [660, 880];
const NOTE_S = 0.22;
const PEAK_GAIN = 0.1;

/**
 * Plays the chime on `context` into `destination` (which applies the output volume).
 * @param {BaseAudioContext} context
 * @param {AudioNode} destination
 * @returns {number} its length, s
 */
export function playTestSound(context, destination) {
  const t0 = context.currentTime + 0.03;
  NOTES_HZ.forEach((hz, i) => {
    const osc = new OscillatorNode(context, { type: 'sine', frequency: hz });
    const g = new GainNode(context, { gain: 0 });
    const t = t0 + i * NOTE_S;
    g.gain.setValueAtTime(0, t);
    g.gain.linearRampToValueAtTime(PEAK_GAIN, t + 0.02);
    g.gain.exponentialRampToValueAtTime(0.0005, t + NOTE_S);
    osc.connect(g).connect(destination);
    osc.start(t);
    osc.stop(t + NOTE_S + 0.02);
    osc.onended = () => g.disconnect();
  });
  return NOTES_HZ.length * NOTE_S + 0.05;
}
