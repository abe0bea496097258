/**
 * The room page's frame loop: once per animation frame it moves this user by the controls' intent
 * (never into the scenery or another avatar),
 * sends the state (15 Hz while moving or while the own gaze changes, once a second when idle), samples the others' interpolated
 * states, draws their mouths for the sound heard when the frame reaches the screen, and renders;
 * the microphone button follows the level the others hear, and a note says when the room is drawn
 * below the page's resolution.
 * @module web/app/room-frame-loop
 */
import { step } from '../world/movement.js';
import { meterFraction } from '../audio/level-meter.js';
import { AVATAR_RADIUS_M } from '../world/scenery.js';
import { shownBubble, shownReaction } from '../world/world-state.js';
import { PAGE_MARKS, markOnce } from './page-marks.js';
import { sameGaze } from '../world/gaze.js';
import { gazeFrame, ownGaze, trackPointer } from './room-gaze.js';

/** State is sent at this rate while moving (the issue asks 10-20 Hz). */
const STATE_SEND_HZ = 15;
/** An idle avatar's state heartbeat. */
const IDLE_STATE_INTERVAL_MS = 1000;

/**
 * What the frame loop measures, for the test API.
 * @typedef {object} FrameLoop
 * @property {() => number} fps frames drawn per second over the last whole second
 * @property {() => {frameMs:number, heardS:number}|null} lastDrawn the rAF time of the last frame
 *   drawn and the heard time its mouths were drawn for
 * @property {() => number} displayedHeardTime the voice session's heard time (s) at the next
 *   vsync; only while `ctx.voice` is set
 */

/**
 * Starts drawing (requestAnimationFrame) until the page goes.
 * @param {import('./room-app.js').RoomContext} ctx reads world, conn, renderer, voice, people, hud
 * @param {{intent: () => object}} controls
 * @returns {FrameLoop}
 */
export function startFrameLoop(ctx, controls) {
  const { world, conn, renderer } = ctx;
  let lastFrameMs = performance.now();
  let lastSentMs = 0;
  let unsentMove = false;
  let frames = 0;
  let fpsWindowStart = lastFrameMs;
  let fps = 0;
  // A frame drawn now reaches the screen at the next vsync: mouths are drawn for the sound heard
  // at that moment, not at this one. The vsync period is the shortest recent frame interval.
  const recentIntervalsMs = [];
  let vsyncMs = 1000 / 60;
  const displayedHeardTime = () => ctx.voice.heardTime() + vsyncMs / 1000;
  /** The rAF time of the last frame drawn and the heard time its mouths were drawn for. */
  let lastDrawn = null;
  // The own gaze (issue 19): a change is sent like a move, at the state rate.
  const gaze = ownGaze(ctx, trackPointer(ctx.canvas));
  let sentGaze = world.self.gaze;

  function frame(nowMs) {
    const { voice } = ctx;
    const dtS = (nowMs - lastFrameMs) / 1000;
    lastFrameMs = nowMs;
    recentIntervalsMs.push(dtS * 1000);
    if (recentIntervalsMs.length > 60) recentIntervalsMs.shift();
    vsyncMs = Math.max(4, Math.min(...recentIntervalsMs));
    // Walking keeps out of the scenery and the others' footprints (web/world/scenery.js).
    const intent = controls.intent();
    // A "go to" (people panel) glides the avatar until it arrives or the keys take over.
    const next = ctx.people?.goToFrame(nowMs, intent) ?? step(world.self, intent, dtS, intent.forward ? world.solids() : [], AVATAR_RADIUS_M);
    if (next.moved) {
      world.self.position = next.position;
      world.self.heading = next.heading;
      unsentMove = true;
    }
    const nowS = nowMs / 1000;
    const voiceOf = new Map();
    const heard = voice ? displayedHeardTime() : 0;
    const shown = new Map();
    const people = [];
    for (const p of world.peers.values()) {
      const state = p.buffer.sample(nowMs);
      shown.set(p.id, state);
      const v = voice?.peerVoice(p.id, heard);
      voiceOf.set(p.id, v);
      people.push({ id: p.id, position: state.position, speaking: Boolean(v?.speaking) });
    }
    const selfGaze = gaze.update(nowMs, people);
    if (!sameGaze(selfGaze, sentGaze)) unsentMove = true;
    // Idle avatars still send one state a second, so that viewers far away, who get positions at
    // a reduced rate (interest management), converge on where everyone stands.
    if ((unsentMove && nowMs - lastSentMs >= 1000 / STATE_SEND_HZ) || nowMs - lastSentMs >= IDLE_STATE_INTERVAL_MS) {
      // Also sends the final resting state one interval after the last movement.
      if (conn.sendState(world.self)) {
        lastSentMs = nowMs;
        unsentMove = next.moved;
        sentGaze = selfGaze;
      }
    }
    const positionOf = (id) => (id === world.self.id ? world.self.position : shown.get(id)?.position ?? null);
    const selfMouth = voice?.localFrame && voice.transmitting ? { mouth: voice.localFrame.mouth, speaking: voice.localSpeaking } : null;
    const self = world.self;
    // The voice's prosody on the balloon (issue 19): the own at once, the others' as heard.
    const list = [{
      id: self.id, state: self, pose: self.animator.pose(nowS), emotion: self.expression.emotion, aus: self.expression.aus, mouth: selfMouth?.mouth, speaking: selfMouth?.speaking,
      muted: self.muted, reaction: shownReaction(self, nowMs), bubble: shownBubble(self, nowMs), gaze: gazeFrame(selfGaze, positionOf),
      prosody: voice?.selfProsody().frame ?? null,
    }];
    lastDrawn = { frameMs: nowMs, heardS: heard };
    for (const p of world.peers.values()) {
      const state = shown.get(p.id);
      const v = voiceOf.get(p.id);
      list.push({
        id: p.id, state, pose: p.animator.pose(nowS), emotion: p.expression.emotion, aus: p.expression.aus, mouth: v?.mouth, speaking: v?.speaking,
        muted: p.muted, reaction: shownReaction(p, nowMs), bubble: shownBubble(p, nowMs), gaze: gazeFrame(p.gaze, positionOf),
        prosody: v?.prosody?.frame ?? null,
      });
    }
    voice?.update(world.self, shown);
    ctx.hud.showMicLevel(micLevelShown(voice));
    renderer.render(list);
    ctx.hud.showResolution(renderer.resolutionScale, renderer.selfViewRect());
    if (frames === 0 && fps === 0) markOnce(PAGE_MARKS.firstFrame);
    frames++;
    if (nowMs - fpsWindowStart >= 1000) {
      fps = (frames * 1000) / (nowMs - fpsWindowStart);
      frames = 0;
      fpsWindowStart = nowMs;
    }
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);

  return { fps: () => fps, lastDrawn: () => lastDrawn, displayedHeardTime };
}

/**
 * What the microphone button shows (issue 18 §3): the level the others hear, as the microphone
 * meters show it (0 while muted, with push-to-talk released, or without a working microphone,
 * whose level reads 0), and whether push-to-talk is held now.
 * @param {import('../voice-chat/voice-session.js').VoiceSession|null} voice
 * @returns {{level:number, live:boolean}}
 */
function micLevelShown(voice) {
  if (!voice?.transmitting) return { level: 0, live: false };
  return { level: meterFraction(voice.mic?.levelDb ?? -Infinity), live: voice.pushToTalk };
}
