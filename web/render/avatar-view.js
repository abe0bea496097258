import * as THREE from 'three';
import { mergeGeometries } from 'three/addons/utils/BufferGeometryUtils.js';
import { defaultFaceTexture } from './default-face.js';
import { paintedTexture, softShadowTexture } from './canvas-texture.js';
import { AvatarFace } from './face/avatar-face.js';
import { AvatarGaze } from './avatar-gaze.js';
import { mouthOpeningMm, mouthWidthMm } from '../../protocol/mouth-layout.js';
import { DEFAULT_LOOK } from '../../protocol/look.js';
import { CANVAS_FONT_FAMILIES, textSprite, whenFontsLoad } from './canvas-text.js';

/** Balloon radius and the height of its centre above the ground, metres. */
export const BALLOON_RADIUS = 0.55;
export const BALLOON_CENTRE_Y = 1.35;
/** Eye height for Walk Mode. */
export const EYE_HEIGHT = 1.55;

// 28 x 18 segments: smooth under Phong shading at avatar distances, a third of the triangles of 40 x 28.
const balloonGeometry = new THREE.SphereGeometry(BALLOON_RADIUS, 28, 18);
// The face: a cap of a slightly larger sphere over the front (-z) of the balloon.
const FACE_WIDTH_RAD = 1.7;
const FACE_HEIGHT_RAD = 1.5;
const faceGeometry = new THREE.SphereGeometry(
  BALLOON_RADIUS * 1.012, 32, 24,
  1.5 * Math.PI - FACE_WIDTH_RAD / 2, FACE_WIDTH_RAD,
  Math.PI / 2 - FACE_HEIGHT_RAD / 2, FACE_HEIGHT_RAD,
);
// Knot and string in one geometry (one draw call): the knot at the bottom of the balloon, the
// string hanging below it.
const knotAndStringGeometry = mergeGeometries([
  new THREE.ConeGeometry(0.07, 0.12, 12).translate(0, -BALLOON_RADIUS * 1.08 - 0.03, 0),
  new THREE.CylinderGeometry(0.008, 0.008, 0.75, 4).translate(0, -BALLOON_RADIUS * 1.08 - 0.45, 0),
]);
// The open mouth over the default face: a dark ellipse scaled by the 13 mouth parameters.
const mouthGeometry = new THREE.CircleGeometry(0.07, 24);
const mouthMaterial = new THREE.MeshBasicMaterial({ color: 0x3a0d12 });
const speakingMaterial = new THREE.SpriteMaterial({ color: 0x3ddc84, depthWrite: false });
const shadowGeometry = new THREE.CircleGeometry(0.6, 24).rotateX(-Math.PI / 2);
let shadowMaterial = null;

/** A soft round shadow on the ground, shared by every avatar. */
function getShadowMaterial() {
  if (shadowMaterial) return shadowMaterial;
  shadowMaterial = new THREE.MeshBasicMaterial({ map: softShadowTexture([[0, 'rgba(0,0,0,0.45)'], [1, 'rgba(0,0,0,0)']], 2), transparent: true, depthWrite: false });
  return shadowMaterial;
}

/**
 * The painted face's open mouth for a mouth frame: a dark ellipse, as wide relative to the circle
 * as the mouth is relative to its rest width, and as tall as the lips are apart (12 mm = the
 * circle). Hidden below 0.6 mm of opening, and without rest values (no mouth model loaded).
 * @param {ArrayLike<number>|null|undefined} mouth the 13 mouth values (mm), protocol/mouth-layout.js order
 * @param {ArrayLike<number>|null} rest the mouth model's rest values (static/models/mouth.json)
 * @returns {{visible:boolean, scaleX:number, scaleY:number}}
 */
export function paintedMouth(mouth, rest) {
  if (!mouth || !rest) return { visible: false, scaleX: 1, scaleY: 1 };
  const openMm = mouthOpeningMm(mouth);
  return { visible: openMm > 0.6, scaleX: mouthWidthMm(mouth) / mouthWidthMm(rest), scaleY: Math.min(1.6, openMm / 12) };
}

let mutedMaterial = null;

/** The mic-off badge: a red disc with a struck-through microphone, shared by every avatar. */
function getMutedMaterial() {
  if (mutedMaterial) return mutedMaterial;
  const texture = paintedTexture(64, (g) => {
    g.fillStyle = '#d64545';
    g.beginPath();
    g.arc(32, 32, 30, 0, 2 * Math.PI);
    g.fill();
    g.strokeStyle = '#fff';
    g.fillStyle = '#fff';
    g.lineWidth = 4;
    g.lineCap = 'round';
    g.beginPath();
    g.roundRect(25, 13, 14, 24, 7);
    g.fill();
    g.beginPath();
    g.arc(32, 31, 12, 0.15 * Math.PI, 0.85 * Math.PI);
    g.moveTo(32, 43);
    g.lineTo(32, 50);
    g.moveTo(24, 51);
    g.lineTo(40, 51);
    g.stroke();
    g.strokeStyle = '#d64545';
    g.lineWidth = 9;
    g.beginPath();
    g.moveTo(16, 14);
    g.lineTo(48, 50);
    g.stroke();
    g.strokeStyle = '#fff';
    g.lineWidth = 4;
    g.stroke();
  });
  mutedMaterial = new THREE.SpriteMaterial({ map: texture, depthWrite: false, transparent: true });
  return mutedMaterial;
}

/** The glow a speaking avatar's balloon gets (emissive colour). */
const SPEAKING_GLOW = new THREE.Color(0x1f6b3a);
const NO_GLOW = new THREE.Color(0x000000);

/**
 * One user's avatar: a shaded balloon body with a face on its front and a name label. It draws a
 * given state; it decides nothing.
 */
/**
 * One frame of an avatar, as the renderer hands it to {@link AvatarView#update}.
 * @typedef {object} AvatarFrame
 * @property {{position:number[], heading:number}} state
 * @property {import('../world/balloon-motion.js').BalloonPose} pose
 * @property {string} emotion
 * @property {ArrayLike<number>} [mouth] the 13 mouth values (mm) to show, when the user has a voice
 * @property {boolean} [speaking]
 * @property {boolean} [muted] the user's microphone is muted (a mic-off badge)
 * @property {string|null} [reaction] a quick reaction shown above the balloon
 * @property {string|null} [bubble] a chat message shown above the balloon
 * @property {Record<string, number>|null} [aus] a custom emotion's AU weights
 * @property {import('./avatar-gaze.js').AvatarGazeFrame|null} [gaze] where it looks (null: ahead)
 * @property {import('../world/voice-liveliness.js').LivelinessFrame|null} [prosody] the voice's
 *   sway, hop and brow raise, added to the emotion's pose and face (issue 19)
 */

/** Height of a name label above the ground (m), in its own place. */
const LABEL_Y = BALLOON_CENTRE_Y + 0.95;
/** A label that finds or loses a free place fades in or out over this long (s). */
const LABEL_EASE_S = 0.2;

/** Name labels are fully opaque up to this distance from the viewer (m)… */
export const LABEL_FULL_M = 15;
/** …fade out linearly to nothing at this one, so that a crowd far off is not a pile of names. */
export const LABEL_HIDE_M = 40;

/**
 * Opacity of a name label seen from `distanceM` away.
 * @param {number} distanceM
 * @returns {number} 0..1
 */
export function labelOpacity(distanceM) {
  if (!(distanceM > LABEL_FULL_M)) return 1;
  return Math.max(0, (LABEL_HIDE_M - distanceM) / (LABEL_HIDE_M - LABEL_FULL_M));
}

function isEmpty(o) {
  for (const _ in o) return false;
  return true;
}

/** True when two AU weight sets (or nulls) hold the same weights. */
export function sameWeights(a, b) {
  if (a === b) return true;
  if (!a || !b) return !a && !b;
  let n = 0;
  for (const k in a) {
    if (a[k] !== b[k]) return false;
    n++;
  }
  for (const _ in b) n--;
  return n === 0;
}

export class AvatarView {
  /**
   * @param {object} opts
   * @param {number} opts.id
   * @param {string} opts.name
   * @param {boolean} [opts.isSelf=false]
   * @param {import('../../protocol/look.js').Look} [opts.look] balloon colour and face style
   */
  constructor({ id, name, isSelf = false, look = DEFAULT_LOOK }) {
    this.id = id;
    this.root = new THREE.Group();
    this.root.name = `avatar-${id}`;
    this.body = new THREE.Group();
    this.body.position.y = BALLOON_CENTRE_Y;
    this.root.add(this.body);

    this.look = { ...look };
    this.baseColour = new THREE.Color(look.balloonColor);
    this.balloonMaterial = new THREE.MeshPhongMaterial({ color: this.baseColour.clone(), shininess: 80, specular: 0x444444 });
    this.balloon = new THREE.Mesh(balloonGeometry, this.balloonMaterial);
    this.balloon.scale.set(0.92, 1.08, 0.92);
    this.body.add(this.balloon);

    this.faceMaterial = new THREE.MeshLambertMaterial({ map: defaultFaceTexture('neutral'), transparent: true });
    this.face = new THREE.Mesh(faceGeometry, this.faceMaterial);
    this.face.scale.copy(this.balloon.scale);
    this.body.add(this.face);

    this.mouth = new THREE.Mesh(mouthGeometry, mouthMaterial);
    this.mouth.position.set(0, -0.212, -0.486);
    this.mouth.rotation.set(0.36, Math.PI, 0);
    this.mouth.visible = false;
    this.body.add(this.mouth);
    /** Rest values of the mouth model, which the painted mouth is scaled against (setMouthRest). */
    this.mouthRest = null;

    this.body.add(new THREE.Mesh(knotAndStringGeometry, this.balloonMaterial));

    this.shadow = new THREE.Mesh(shadowGeometry, getShadowMaterial());
    this.shadow.position.y = 0.01;
    this.root.add(this.shadow);

    this.isSelf = isSelf;
    this.labelText = name;
    this.label = makeLabel(isSelf ? `${name} (you)` : name);
    this.label.position.y = LABEL_Y;
    /** The label's height above the avatar's feet in its own place (m). */
    this.labelBaseY = LABEL_Y;
    this.root.add(this.label);
    /** The label's opacity as last drawn (fadeLabel × placeLabel). */
    this.labelOpacity = 1;
    /** The label's opacity for its distance alone (fadeLabel). */
    this.distanceOpacity = 1;
    /** Where the label is drawn among the places above its own (web/render/label-declutter.js; -1: not drawn). */
    this.labelPlace = 0;
    /** Eases the label in and out as it finds or loses a free place (0..1). */
    this.labelShown = 1;
    /** Where the label is on the screen (CSS px, [left, top, right, bottom]) as last placed, or null. */
    this.labelBox = null;
    this.band = makeNameBand(name, look.balloonColor);
    this.body.add(this.band);
    this.speaking = new THREE.Sprite(speakingMaterial);
    this.speaking.scale.set(0.14, 0.14, 1);
    this.speaking.position.y = BALLOON_CENTRE_Y + 1.2;
    this.speaking.visible = false;
    this.root.add(this.speaking);
    this.mutedBadge = new THREE.Sprite(getMutedMaterial());
    this.mutedBadge.scale.set(0.24, 0.24, 1);
    this.mutedBadge.position.y = BALLOON_CENTRE_Y + 1.3;
    this.mutedBadge.visible = false;
    this.root.add(this.mutedBadge);
    /** The reaction and the chat bubble above the balloon, redrawn only when they change. */
    this.overhead = { reaction: null, bubble: null };
    this.reactionSprite = null;
    this.bubbleSprite = null;
    this.emotion = 'neutral';
    /** The custom AU weights last applied to the face model (null: the emotion's own). */
    this.aus = null;
    /** Eye rotation, saccades and head turn (issue 19). */
    this.gaze = new AvatarGaze(id);
    this.tmpColour = new THREE.Color();
  }

  /**
   * Shows one frame of this avatar.
   * @param {AvatarFrame} frame what the avatar shows now
   * @param {number} [nowS] seconds (performance.now clock)
   */
  update(frame, nowS = performance.now() / 1000) {
    const { state: s, pose, emotion, mouth, speaking = false, muted = false, aus = null } = frame;
    this.speaking.visible = speaking && !muted;
    this.mutedBadge.visible = muted;
    this.balloonMaterial.emissive.copy(speaking && !muted ? SPEAKING_GLOW : NO_GLOW);
    this.vrmBody?.setGlow(speaking && !muted ? SPEAKING_GLOW : NO_GLOW);
    this.showOverhead(frame.reaction ?? null, frame.bubble ?? null);
    this.root.position.set(s.position[0], s.position[1], s.position[2]);
    this.root.rotation.y = s.heading;
    const pr = frame.prosody;
    this.body.position.set(pose.offset[0], BALLOON_CENTRE_Y + pose.offset[1] + (pr?.liftM ?? 0), pose.offset[2]);
    this.body.scale.set(pose.scale[0], pose.scale[1], pose.scale[2]);
    // The shadow shrinks as the balloon rises.
    const lift = Math.max(0, pose.offset[1] + (pr?.liftM ?? 0));
    this.shadow.scale.setScalar(pose.scale[0] / (1 + lift * 1.5));
    // Positive pitch leans forward, i.e. the top moves towards -z: a negative rotation about x.
    this.body.rotation.set(-(pose.pitch + (pr?.pitchRad ?? 0)), pose.yaw, pose.roll + (pr?.rollRad ?? 0), 'YXZ');
    if (this.faceModel) {
      // Custom or redefined emotions come with their own AU weights (compared by value, without
      // building a string per avatar per frame).
      const custom = aus && !isEmpty(aus) ? aus : null;
      if (emotion !== this.faceModel.emotion || !sameWeights(custom, this.aus)) {
        this.faceModel.setEmotion(emotion, nowS, custom ? { aus: custom } : {});
        this.aus = custom && { ...custom };
      }
      // the eyes (and past their reach the balloon: it adds the head turn to the body's rotation)
      const eyes = this.gaze.update(this.root, this.body, frame.gaze, nowS);
      const brow = pr?.brow ?? 0;
      this.shown = this.faceModel.update(nowS, { mouth, gaze: eyes, addAus: brow > 0 ? { AU1: brow, AU2: brow } : null });
      if (this.vrmBody) {
        // a VRM avatar shows what the face would, and reacts as the balloon does (issue 21)
        this.vrmBody.setPose(this.body, BALLOON_CENTRE_Y);
        this.vrmBody.update(this.shown, { gaze: eyes, nowS });
      }
      this.mouth.visible = false;
    } else if (mouth) {
      const m = paintedMouth(mouth, this.mouthRest);
      this.mouth.visible = m.visible;
      this.mouth.scale.set(m.scaleX, m.scaleY, 1);
    } else {
      this.mouth.visible = false;
    }
    const a = pose.tintAmount;
    const tint = this.tmpColour.setRGB(pose.tint[0], pose.tint[1], pose.tint[2]);
    this.balloonMaterial.color.copy(this.baseColour).lerp(tint, a);
    this.faceMaterial.color.setRGB(1, 1, 1).lerp(tint, a * 0.6);
    this.faceModel?.setTint(pose.tint, a * 0.6);
    this.vrmBody?.setTint(pose.tint, a);
    if (emotion !== this.emotion) {
      this.emotion = emotion;
      this.faceMaterial.map = defaultFaceTexture(emotion);
      this.faceMaterial.needsUpdate = true;
    }
  }

  /**
   * Changes the balloon colour and the standard face's painted style (a profile's own face keeps
   * its own).
   * @param {import('../../protocol/look.js').Look} look
   */
  setLook(look) {
    const styleChanged = look.faceStyle !== this.look.faceStyle;
    const colourChanged = look.balloonColor !== this.look.balloonColor;
    this.look = { ...look };
    if (colourChanged) this.replaceBand();
    this.baseColour.set(look.balloonColor);
    if (styleChanged && this.faceArgs && !this.faceArgs.parts) this.attachFace(this.faceArgs.face, this.faceArgs.renderer);
  }

  /**
   * Shows a reaction and a chat bubble above the balloon (null: none); sprites are redrawn only
   * when what they show changes.
   * @param {string|null} reaction @param {string|null} bubble
   */
  showOverhead(reaction, bubble) {
    if (reaction !== this.overhead.reaction) {
      this.overhead.reaction = reaction;
      this.reactionSprite = replaceSprite(this.root, this.reactionSprite, reaction && makeReaction(reaction), BALLOON_CENTRE_Y + 1.55);
    }
    if (bubble !== this.overhead.bubble) {
      this.overhead.bubble = bubble;
      this.bubbleSprite = replaceSprite(this.root, this.bubbleSprite, bubble && makeBubble(bubble), BALLOON_CENTRE_Y + (reaction ? 2.0 : 1.65));
    }
  }

  /**
   * Fades the name label with the avatar's distance from the viewer ({@link labelOpacity}).
   * @param {{x:number, z:number}} viewer the camera's position
   */
  fadeLabel(viewer) {
    const o = labelOpacity(Math.hypot(this.root.position.x - viewer.x, this.root.position.z - viewer.z));
    this.distanceOpacity = o;
    this.band.visible = o > 0;
    this.showLabel();
  }

  /**
   * Puts the label in the place the declutter chose for it (web/render/label-declutter.js) and
   * eases it in or out over LABEL_EASE_S.
   * @param {number} place 0 = its own, k = k label heights higher, -1 = not drawn
   * @param {number[]|null} box where it is on the screen in that place (CSS px), null when not drawn
   * @param {number} dtS seconds since the last frame
   */
  placeLabel(place, box, dtS) {
    if (place >= 0) {
      this.labelPlace = place;
      this.label.position.y = LABEL_Y + place * this.label.scale.y;
    }
    this.labelBox = place >= 0 ? box : null;
    const step = Math.min(1, Math.max(0, dtS) / LABEL_EASE_S);
    this.labelShown = place >= 0 ? Math.min(1, this.labelShown + step) : Math.max(0, this.labelShown - step);
    this.showLabel();
  }

  showLabel() {
    const o = this.distanceOpacity * this.labelShown;
    this.labelOpacity = o;
    this.label.material.opacity = o;
    this.label.visible = o > 0;
  }

  /**
   * The mouth model's rest values, the reference of the painted face's mouth (until the face model
   * replaces it). Without them the painted face shows no open mouth.
   * @param {ArrayLike<number>|null} rest static/models/mouth.json `parameters[i].rest`
   */
  setMouthRest(rest) {
    this.mouthRest = rest;
  }

  /**
   * Replaces the painted default face by the deforming standard face model (FACS AUs + mouth).
   * @param {object} face from loadStandardFace()
   * @param {THREE.WebGLRenderer} renderer
   * @param {{texture?: THREE.Texture, style?: string, positions?: Float32Array, uvs?: Float32Array, fields?: object}} [o]
   *   a profile's face (web/fit/profile-avatar.js loadProfileFaceParts); else a painted style by id
   */
  attachFace(face, renderer, parts) {
    const { texture, style, positions, uvs, fields } = parts ?? {};
    this.faceArgs = { face, renderer, parts: parts ?? null };
    this.faceModel?.dispose();
    if (this.faceModel) this.body.remove(this.faceModel.object);
    this.faceModel = new AvatarFace({
      THREE, face: fields ? { ...face, fields } : face, renderer, texture, seed: this.id,
      positions: positions ?? undefined, uvs: uvs ?? undefined,
      style: style ?? this.look.faceStyle,
      balloon: { radiusM: BALLOON_RADIUS, scale: [0.92, 1.08, 0.92], front: '-z' },
    });
    this.body.add(this.faceModel.object);
    this.gaze.attach(this.faceModel.object, this.faceModel.avatar.mesh, eyeCentres(face.model, positions));
    this.face.visible = false;
    this.faceModel.setEmotion(this.emotion, performance.now() / 1000);
  }

  /**
   * Wears a VRM avatar instead of the balloon (issue 21): the balloon, its face and name band are
   * hidden, the VRM stands in their place and is driven with what the face would show (the face
   * model keeps running unseen, so its timing and blinks are the same); it takes the balloon's
   * pose every frame (swelling, bouncing, sway, tilt, head turn), its tint and speaking glow.
   * null goes back to the balloon.
   * @param {import('./vrm/vrm-avatar.js').VrmBody|null} vrmBody
   */
  attachVrm(vrmBody) {
    this.vrmBody?.dispose();
    this.vrmBody = vrmBody;
    if (vrmBody) this.root.add(vrmBody.object);
    this.body.visible = !vrmBody;
  }

  /**
   * Draws a new name label (a name shared by two people present gets a suffix: web/world/people.js).
   * @param {string} name
   */
  setName(name) {
    if (name === this.labelText) return;
    this.labelText = name;
    this.replaceBand();
    const old = this.label;
    this.label = makeLabel(this.isSelf ? `${name} (you)` : name);
    this.label.position.copy(old.position);
    this.label.material.opacity = old.material.opacity;
    swapDrawn(this.root, old, this.label);
  }

  /** Draws the name band on the back again (a new name or balloon colour). */
  replaceBand() {
    const old = this.band;
    this.band = makeNameBand(this.labelText, this.look.balloonColor);
    swapDrawn(this.body, old, this.band);
  }

  dispose() {
    this.faceModel?.dispose();
    this.vrmBody?.dispose();
    this.balloonMaterial.dispose();
    this.faceMaterial.dispose();
    this.label.material.map.dispose();
    this.label.material.dispose();
    this.band.material.map.dispose();
    this.band.material.dispose();
    this.reactionSprite = replaceSprite(this.root, this.reactionSprite, null, 0);
    this.bubbleSprite = replaceSprite(this.root, this.bubbleSprite, null, 0);
  }

  /**
   * The eyes as drawn, for state(): their rotation in the face and the head's turn (degrees), how
   * far (degrees) they point from a camera, and where each eye's centre is on that camera's screen
   * (CSS px; null before the face model, or behind the camera).
   * @param {THREE.PerspectiveCamera} camera @param {number} width @param {number} height CSS px
   * @returns {{yaw:number, pitch:number, head:{yaw:number, pitch:number}, offCameraDeg:number|null, screen:number[][]|null}}
   */
  shownEyes(camera, width, height) {
    const g = this.gaze;
    const out = { yaw: round2(g.drawn.yawDeg), pitch: round2(g.drawn.pitchDeg), head: { yaw: round2(g.head.yaw), pitch: round2(g.head.pitch) }, offCameraDeg: null, screen: null };
    if (!this.faceModel || !g.eyeMid) return out;
    const eye = g.eyeWorld(this.root, this.body, new THREE.Vector3());
    const toCamera = camera.position.clone().sub(eye).normalize();
    const dir = g.eyeDirectionWorld(this.root, this.body, new THREE.Vector3());
    out.offCameraDeg = round2(THREE.MathUtils.radToDeg(Math.acos(Math.max(-1, Math.min(1, dir.dot(toCamera))))));
    camera.updateMatrixWorld();
    const screen = g.eyeCentres.map((c) => {
      const p = g.eyeWorld(this.root, this.body, new THREE.Vector3(), c).project(camera);
      return p.z < 1 ? [round2(((p.x + 1) / 2) * width), round2(((1 - p.y) / 2) * height)] : null;
    });
    out.screen = screen.every(Boolean) ? screen : null;
    return out;
  }
}

const round2 = (v) => Math.round(v * 100) / 100;

/**
 * Each eyeball's centre (model mm) of a face: the standard model's, moved with the eyeball of a
 * personal model (web/render/face/personal-model.js moves the eyeballs with the fitted eye rings).
 * @param {object} model face-model.json @param {ArrayLike<number>} [positions] a personal model's
 * @returns {{centre:number[]}[]}
 */
function eyeCentres(model, positions) {
  if (!positions) return model.eyes;
  return model.eyes.map((eye) => {
    const part = model.parts.find((p) => p.name === eye.part);
    const shift = [0, 0, 0];
    for (let v = part.vertexStart; v < part.vertexStart + part.vertexCount; v++) {
      for (let k = 0; k < 3; k++) shift[k] += (positions[v * 3 + k] - model.positions[v * 3 + k]) / part.vertexCount;
    }
    return { centre: eye.centre.map((c, k) => c + shift[k]) };
  });
}

/** Swaps `old` (disposed) for `next` at height `y` under `root`; returns `next`. */
function replaceSprite(root, old, next, y) {
  if (old) {
    root.remove(old);
    old.material.map?.dispose();
    old.material.dispose();
  }
  if (next) {
    next.position.y = y;
    root.add(next);
  }
  return next;
}

function makeReaction(emoji) {
  const font = `60px ${CANVAS_FONT_FAMILIES}`;
  return textSprite((canvas) => {
    canvas.width = canvas.height = 96;
    const g = canvas.getContext('2d');
    // A white disc behind the emoji, so it reads against any scenery.
    g.fillStyle = 'rgba(255, 255, 255, 0.92)';
    g.beginPath();
    g.arc(48, 48, 46, 0, 2 * Math.PI);
    g.fill();
    g.font = font;
    g.fillStyle = '#1b2030';
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    g.fillText(emoji, 48, 52);
    return 0.5;
  }, font, emoji, 'reaction');
}

/** A speech bubble of at most three lines of about 28 characters (longer text ends in an ellipsis). */
function makeBubble(text) {
  const font = `600 30px ${CANVAS_FONT_FAMILIES}`;
  const flat = text.replace(/\s+/g, ' ');
  return textSprite((canvas) => {
    const g = canvas.getContext('2d');
    g.font = font;
    const maxW = 520;
    // Words, or for scripts without spaces single characters, fill lines up to maxW.
    const units = /\s/.test(flat) ? flat.split(' ').map((w, k) => (k ? ` ${w}` : w)) : [...flat];
    const lines = [];
    let line = '';
    let used = 0;
    for (const u of units) {
      if (line && g.measureText(line + u).width > maxW) {
        lines.push(line);
        line = u.trimStart();
        if (lines.length === 3) break;
      } else {
        line += u;
      }
      used++;
    }
    if (lines.length < 3 && line) lines.push(line);
    if (used < units.length) lines[lines.length - 1] = `${lines[lines.length - 1].replace(/.$/u, '')}…`;
    const w = Math.min(maxW, Math.max(...lines.map((l) => g.measureText(l).width))) + 40;
    const h = lines.length * 38 + 30;
    canvas.width = Math.ceil(w);
    canvas.height = h + 14;
    g.font = font;
    g.fillStyle = 'rgba(255, 255, 255, 0.94)';
    g.beginPath();
    g.roundRect(0, 0, canvas.width, h, 18);
    g.moveTo(canvas.width / 2 - 12, h);
    g.lineTo(canvas.width / 2, h + 14);
    g.lineTo(canvas.width / 2 + 12, h);
    g.fill();
    g.fillStyle = '#1b2030';
    g.textBaseline = 'middle';
    g.textAlign = 'center';
    // fillText draws text, never markup: a chat message cannot inject anything here.
    lines.forEach((l, k) => g.fillText(l, canvas.width / 2, 15 + 19 + k * 38, maxW));
    return (canvas.height / 64) * 0.3;
  }, font, text, 'bubble');
}

/**
 * Puts `next` where `old` was drawn (same parent, same visibility) and frees `old`'s texture and
 * material (a redrawn label or name band).
 */
function swapDrawn(parent, old, next) {
  next.visible = old.visible;
  parent.remove(old);
  old.material.map.dispose();
  old.material.dispose();
  parent.add(next);
}

// The name band: a strip around the back of the balloon at its widest, just outside its surface,
// so that someone seen from behind is known by name (the label above may be faded or far off).
const BAND_ARC_RAD = 1.7;
const BAND_HEIGHT_M = 0.15;
const BAND_RADIUS_M = BALLOON_RADIUS * 0.92 * 1.012;
const bandGeometry = new THREE.CylinderGeometry(BAND_RADIUS_M, BAND_RADIUS_M, BAND_HEIGHT_M, 20, 1, true, -BAND_ARC_RAD / 2, BAND_ARC_RAD);
const BAND_CANVAS = { width: 512, height: Math.round(512 * BAND_HEIGHT_M / (BAND_RADIUS_M * BAND_ARC_RAD)) };

/**
 * @param {string} name
 * @param {string} balloonColor "#rrggbb"
 * @returns {THREE.Mesh} the band, in the balloon's frame (its back is +z)
 */
function makeNameBand(name, balloonColor) {
  const font = `700 ${Math.round(BAND_CANVAS.height * 0.7)}px ${CANVAS_FONT_FAMILIES}`;
  const shade = new THREE.Color(balloonColor).multiplyScalar(0.55);
  const paint = (g, w, h) => {
    g.clearRect(0, 0, w, h);
    g.fillStyle = `#${shade.getHexString()}`;
    g.beginPath();
    g.roundRect(0, 0, w, h, h / 2);
    g.fill();
    g.font = font;
    g.fillStyle = '#fff';
    g.textBaseline = 'middle';
    g.textAlign = 'center';
    // fillText draws text, never markup: names cannot inject anything here.
    g.fillText(name, w / 2, h * 0.54, w - h);
  };
  const texture = paintedTexture(BAND_CANVAS, paint);
  whenFontsLoad(font, name, () => {
    paint(texture.image.getContext('2d'), BAND_CANVAS.width, BAND_CANVAS.height);
    texture.needsUpdate = true;
  });
  const band = new THREE.Mesh(bandGeometry, new THREE.MeshLambertMaterial({ map: texture, transparent: true }));
  band.name = 'name-band';
  return band;
}

function makeLabel(text) {
  const font = `600 40px ${CANVAS_FONT_FAMILIES}`;
  return textSprite((canvas) => {
    const g = canvas.getContext('2d');
    g.font = font;
    canvas.width = Math.ceil(g.measureText(text).width) + 36;
    canvas.height = 64;
    g.font = font;
    g.fillStyle = 'rgba(20, 24, 40, 0.72)';
    g.beginPath();
    g.roundRect(0, 4, canvas.width, 56, 28);
    g.fill();
    g.fillStyle = '#fff';
    g.textBaseline = 'middle';
    g.textAlign = 'center';
    // fillText draws text, never markup: names cannot inject anything here.
    g.fillText(text, canvas.width / 2, 33);
    return 0.32;
  }, font, text, 'label');
}
