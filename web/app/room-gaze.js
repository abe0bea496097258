/**
 * This user's own gaze, and where every avatar's eyes aim in this view (issue 19). The choice is
 * web/world/gaze.js `chooseGaze` (plain data); this module feeds it the pointer (which person it
 * rests on in Walk Mode, picked by the renderer) and the people around, at the state rate, and
 * turns every avatar's wire gaze into a point to look at for the renderer.
 * @module web/app/room-gaze
 */
import { chooseGaze } from '../world/gaze.js';
import { EYE_HEIGHT } from '../render/avatar-view.js';
import { GAZE_AHEAD } from '../../protocol/wire.js';

/** The gaze is chosen again this often (ms): the state rate. */
const CHOOSE_INTERVAL_MS = 1000 / 15;
/**
 * A speaker stays "the one speaking" this long (ms) after the voice stops: the pauses between
 * words and sentences do not flick the eyes away and back (nor send a STATE each time).
 */
export const SPEAKER_HOLD_MS = 2000;

/**
 * Follows the pointer over the canvas: where it rests (no button held: a drag turns the view), or
 * null when it is elsewhere.
 * @param {HTMLCanvasElement} canvas
 * @returns {{at: () => {x:number, y:number}|null}} CSS px from the canvas's top left
 */
export function trackPointer(canvas) {
  let at = null;
  const canvasOnPointerMove = (ev) => {
    if (ev.pointerType === 'touch' || ev.buttons !== 0) { at = null; return; }
    const r = canvas.getBoundingClientRect();
    at = { x: ev.clientX - r.left, y: ev.clientY - r.top };
  };
  canvas.addEventListener('pointermove', canvasOnPointerMove);
  canvas.addEventListener('pointerdown', () => { at = null; });
  canvas.addEventListener('pointerleave', () => { at = null; });
  return { at: () => at };
}

/**
 * The own gaze, chosen again at most every CHOOSE_INTERVAL_MS.
 * @param {import('./room-app.js').RoomContext} ctx reads world, renderer and mode
 * @param {{at: () => {x:number, y:number}|null}} pointer
 * @returns {{update: (nowMs:number, people: {id:number, position:number[], speaking?:boolean}[]) => import('../../protocol/wire.js').Gaze}}
 *   people: the others where they are shown now; the result is also kept in world.self.gaze
 */
export function ownGaze(ctx, pointer) {
  let chosenAtMs = -Infinity;
  /** When each person was last heard speaking (ms). */
  const spokeAtMs = new Map();
  return {
    update(nowMs, people) {
      const { world } = ctx;
      if (nowMs - chosenAtMs < CHOOSE_INTERVAL_MS && world.self.gaze) return world.self.gaze;
      chosenAtMs = nowMs;
      for (const p of people) if (p.speaking) spokeAtMs.set(p.id, nowMs);
      for (const id of spokeAtMs.keys()) if (!world.peers.has(id)) spokeAtMs.delete(id);
      const heard = people.map((p) => ({ id: p.id, position: p.position, speaking: nowMs - (spokeAtMs.get(p.id) ?? -Infinity) < SPEAKER_HOLD_MS }));
      const walk = ctx.mode === 'walk';
      const at = walk ? pointer.at() : null;
      const pointerTarget = at ? ctx.renderer.pickAvatar(at.x, at.y) : null;
      world.self.gaze = chooseGaze({ self: world.self, people: heard, view: GAZE_AHEAD, pointerTarget, eyeHeightM: EYE_HEIGHT });
      return world.self.gaze;
    },
  };
}

/**
 * Where an avatar's eyes aim in this view: the eyes of the person it looks at (this user's own
 * eyes, i.e. the Walk Mode camera, when it looks at this user), or its direction when the target
 * is nobody or unknown here.
 * @param {import('../../protocol/wire.js').Gaze|undefined} gaze as received (or chosen, for oneself)
 * @param {(id:number) => number[]|null} positionOf where someone is shown now (this user included)
 * @returns {import('../render/avatar-gaze.js').AvatarGazeFrame}
 */
export function gazeFrame(gaze, positionOf) {
  const g = gaze ?? GAZE_AHEAD;
  const p = g.target === null ? null : positionOf(g.target);
  return { at: p ? [p[0], p[1] + EYE_HEIGHT, p[2]] : null, yaw: g.yaw, pitch: g.pitch };
}
