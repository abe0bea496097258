import * as THREE from 'three';
import { createWorldScene } from './world-scene.js';
import { AvatarView, BALLOON_CENTRE_Y, EYE_HEIGHT } from './avatar-view.js';
import { ResolutionGovernor } from './resolution-governor.js';
import { LABEL_PLACES, placeLabels } from './label-declutter.js';

/** Layer of your own avatar and the lights, for the self-view camera. */
const SELF_LAYER = 1;

/** View modes, as in the paper's menu. */
export const ViewMode = Object.freeze({ WALK: 'walk', FLY: 'fly' });

/**
 * Whether WebGL runs on a software rasteriser (SwiftShader, llvmpipe): there, multisampling and
 * high pixel ratios cost more than they give, so the renderer turns them off.
 * @returns {boolean}
 */
export function isSoftwareRenderer() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return false;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return /swiftshader|llvmpipe|software/i.test(String(name));
}

/**
 * Owns the WebGL renderer, the scene, the camera and one AvatarView per user. The app hands it
 * plain data every frame; nothing outside web/render/ touches three.js.
 */
export class SceneRenderer {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {object} [opts]
   * @param {'auto'|'high'|'low'} [opts.quality='auto'] 'low' = no multisampling, pixel ratio 1;
   *   'auto' picks 'low' on software WebGL
   */
  constructor(canvas, { quality = 'auto' } = {}) {
    this.canvas = canvas;
    this.quality = quality === 'auto' ? (isSoftwareRenderer() ? 'low' : 'high') : quality;
    const high = this.quality === 'high';
    /** The three.js namespace, for modules outside web/render/ that build textures (profiles). */
    this.THREE = THREE;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: high, powerPreference: 'high-performance' });
    this.basePixelRatio = high ? Math.min(window.devicePixelRatio, 2) : 1;
    this.governor = new ResolutionGovernor();
    this.renderer.setPixelRatio(this.basePixelRatio);
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.scene = createWorldScene({ anisotropy: high ? Math.min(8, this.renderer.capabilities.getMaxAnisotropy()) : 1, blendMipmaps: high });
    this.camera = new THREE.PerspectiveCamera(60, 1, 0.05, 400);
    /** @type {Map<number, AvatarView>} */
    this.avatars = new Map();
    /** Profile faces by avatar id (loadProfileFaceParts results). */
    this.profileFaces = new Map();
    /** Rest values of the mouth model (setMouthModel), null until it has loaded. */
    this.mouthRest = null;
    this.selfId = 0;
    this.mode = ViewMode.WALK;
    /** Fly Mode orbit around your avatar: yaw and pitch in radians, distance in metres. */
    this.orbit = { yaw: 0.5, pitch: 0.55, distance: 9 };
    this.initSelfView();
    this.resize();
    window.addEventListener('resize', () => this.resize());
  }

  /**
   * The self-view: a small mirror of your own face (expression and mouth) in the top-right corner,
   * which the paper's users lacked. Your avatar, mirrored (scale x = -1: three.js keeps the faces'
   * winding right), is drawn alone from in front of its face straight into that corner of the
   * canvas: no render target, so no extra pass to wait for on software WebGL.
   */
  initSelfView() {
    const camera = new THREE.PerspectiveCamera(26, 1, 0.1, 20);
    camera.layers.set(SELF_LAYER);
    this.scene.traverse((o) => { if (o.isLight) o.layers.enable(SELF_LAYER); });
    this.selfView = { on: true, camera, rect: null, centre: new THREE.Vector3(), insetRightPx: 0 };
  }

  /** @param {boolean} on show the self-view */
  setSelfView(on) {
    this.selfView.on = Boolean(on);
  }

  /**
   * Moves the self-view left by `px` from the top-right corner (to keep it beside a panel on the
   * right, web/ui/hud-layout.js).
   * @param {number} px
   */
  setSelfViewInset(px) {
    this.selfView.insetRightPx = Math.max(0, px) || 0;
  }

  /**
   * Where the self-view goes on a canvas of this size (CSS pixels from the top left), whether or
   * not it is shown.
   * @returns {{x:number, y:number, width:number, height:number}}
   */
  selfViewPlacement(w = this.canvas.clientWidth || window.innerWidth, h = this.canvas.clientHeight || window.innerHeight) {
    const size = Math.round(Math.min(220, Math.max(110, Math.min(w, h) * 0.24)));
    const x = Math.max(12, w - size - 12 - this.selfView.insetRightPx);
    return { x, y: 52, width: size, height: size };
  }

  /** Whether the self-view is switched on. */
  get selfViewOn() {
    return this.selfView.on;
  }

  /** Where the self-view is on the canvas (CSS pixels from the top left), or null when hidden. */
  selfViewRect() {
    return this.selfView.on ? this.selfView.rect : null;
  }

  renderSelfView(self) {
    const sv = this.selfView;
    const view = this.avatars.get(this.selfId);
    sv.rect = null;
    if (!sv.on || !view || !self) return;
    const w = this.canvas.clientWidth || window.innerWidth;
    const h = this.canvas.clientHeight || window.innerHeight;
    const { x, y: top, width: size } = this.selfViewPlacement(w, h);
    sv.rect = { x, y: top, width: size, height: size };
    const wasVisible = view.root.visible;
    const labelWasVisible = view.label.visible;
    view.root.visible = true;
    view.root.traverse((o) => o.layers.enable(SELF_LAYER));
    view.label.visible = false;
    view.root.scale.x = -1;
    view.root.updateMatrixWorld(true);
    const c = view.body.getWorldPosition(sv.centre);
    const fx = -Math.sin(self.heading);
    const fz = -Math.cos(self.heading);
    sv.camera.position.set(c.x + fx * 2.5, c.y + 0.05, c.z + fz * 2.5);
    sv.camera.lookAt(c.x, c.y + 0.05, c.z);
    const r = this.renderer;
    const y = h - top - size; // viewport y counts from the bottom
    r.setScissorTest(true);
    // A thin white frame, then the face on the sky colour (render() clears inside the scissor).
    r.setScissor(x - 2, y - 2, size + 4, size + 4);
    const clear = r.getClearColor(this.tmpClear ??= new THREE.Color());
    const alpha = r.getClearAlpha();
    r.setClearColor(0xffffff, 1);
    r.clear();
    r.setClearColor(clear, alpha);
    r.setScissor(x, y, size, size);
    r.setViewport(x, y, size, size);
    r.render(this.scene, sv.camera);
    r.setScissorTest(false);
    r.setViewport(0, 0, w, h);
    view.root.scale.x = 1;
    view.root.visible = wasVisible;
    view.label.visible = labelWasVisible;
  }

  /**
   * Keeps name labels from piling up on the screen (web/render/label-declutter.js): each label in
   * view gets its box in CSS pixels, nearest first takes the lowest free place above its own.
   * @param {number} dtS seconds since the last frame
   */
  declutterLabels(dtS) {
    const cam = this.camera;
    cam.updateMatrixWorld();
    const w = this.canvas.clientWidth || window.innerWidth;
    const h = this.canvas.clientHeight || window.innerHeight;
    const forward = cam.getWorldDirection(this.tmpForward ??= new THREE.Vector3());
    const p = this.tmpLabel ??= new THREE.Vector3();
    const tanHalfFov = Math.tan(THREE.MathUtils.degToRad(cam.fov) / 2);
    const boxes = [];
    const views = [];
    for (const view of this.avatars.values()) {
      if (!view.root.visible || view.distanceOpacity <= 0) {
        view.labelBox = null;
        continue;
      }
      p.set(view.root.position.x, view.root.position.y + view.labelBaseY, view.root.position.z);
      const c = cam.position;
      const depth = (p.x - c.x) * forward.x + (p.y - c.y) * forward.y + (p.z - c.z) * forward.z;
      if (depth < cam.near) {
        view.labelBox = null;
        continue;
      }
      p.project(cam);
      const cx = ((p.x + 1) / 2) * w;
      const cy = ((1 - p.y) / 2) * h;
      const pxPerM = h / 2 / (depth * tanHalfFov);
      const hw = (view.label.scale.x * pxPerM) / 2;
      const hh = (view.label.scale.y * pxPerM) / 2;
      if (cx + hw < 0 || cx - hw > w || cy + hh < -2 * hh * LABEL_PLACES || cy - hh > h) {
        view.labelBox = null;
        continue;
      }
      boxes.push({ key: view.id, distance: depth, x0: cx - hw, y0: cy - hh, x1: cx + hw, y1: cy + hh, drawn: view.labelShown > 0 });
      views.push(view);
    }
    const places = placeLabels(boxes);
    views.forEach((view, i) => {
      const b = boxes[i];
      const place = places.get(view.id);
      const lift = Math.max(0, place) * (b.y1 - b.y0);
      view.placeLabel(place, [b.x0, b.y0 - lift, b.x1, b.y1 - lift], dtS);
    });
  }

  resize() {
    this.renderer.setPixelRatio(this.basePixelRatio * this.governor.scale);
    const w = this.canvas.clientWidth || window.innerWidth;
    const h = this.canvas.clientHeight || window.innerHeight;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  /**
   * Puts the standard face model on every avatar, now and from now on.
   * @param {object} face from loadStandardFace() (web/render/face/face-fields.js)
   */
  setFaceModel(face) {
    this.faceModel = face;
    for (const view of this.avatars.values()) view.attachFace(face, this.renderer, this.profileFaces.get(view.id));
  }

  /**
   * The mouth model (static/models/mouth.json, as web/voice-chat/voice-session.js loadMouthModel
   * gives it): its rest values scale the painted faces' mouths, now and from now on.
   * @param {{rest:number[]}} mouthModel
   */
  setMouthModel(mouthModel) {
    this.mouthRest = mouthModel.rest;
    for (const view of this.avatars.values()) view.setMouthRest(this.mouthRest);
  }

  /**
   * Gives an avatar its user's own face (photo or chosen cartoon) from their profile.
   * @param {number} id
   * @param {object} parts from web/fit/profile-avatar.js loadProfileFaceParts
   */
  setProfileFace(id, parts) {
    this.profileFaces.set(id, parts);
    const view = this.avatars.get(id);
    if (view && this.faceModel) view.attachFace(this.faceModel, this.renderer, parts);
  }

  /**
   * Gives an avatar its user's VRM avatar (issue 21; web/render/vrm/vrm-avatar.js), in place of
   * the balloon; the face model still runs and drives it.
   * @param {number} id
   * @param {import('./vrm/vrm-avatar.js').VrmBody} vrmBody
   */
  setProfileVrm(id, vrmBody) {
    const view = this.avatars.get(id);
    if (!view) { vrmBody.dispose(); return; }
    view.attachVrm(vrmBody);
  }

  /** How many avatars (yours included in Fly Mode) are inside the camera's view now. */
  avatarsInView() {
    return this.countInView(true);
  }

  /**
   * How many avatars have their balloon (a 0.8 m sphere round its centre) inside the camera's
   * view, as placed now; without allocating (it runs every frame, for the resolution governor).
   * @param {boolean} withSelf count your own avatar when it is drawn (Fly Mode)
   */
  countInView(withSelf) {
    const cam = this.camera;
    cam.updateMatrixWorld();
    const frustum = this.tmpFrustum ??= new THREE.Frustum();
    frustum.setFromProjectionMatrix((this.tmpMatrix ??= new THREE.Matrix4()).multiplyMatrices(cam.projectionMatrix, cam.matrixWorldInverse));
    const sphere = this.tmpSphere ??= new THREE.Sphere(new THREE.Vector3(), 0.8);
    let n = 0;
    for (const v of this.avatars.values()) {
      if (!v.root.visible || (!withSelf && v.id === this.selfId)) continue;
      sphere.center.set(v.root.position.x, v.root.position.y + BALLOON_CENTRE_Y, v.root.position.z);
      if (frustum.intersectsSphere(sphere)) n++;
    }
    return n;
  }

  /** What an avatar's face shows now: {aus, mouth}, or null before the face model loaded. */
  shownFace(id) {
    return this.avatars.get(id)?.shown ?? null;
  }

  /**
   * An avatar's eyes as drawn (issue 19): rotation in the face, head turn, how far they point from
   * this view's camera, where they are on the screen (AvatarView#shownEyes); null for nobody.
   * @param {number} id
   */
  shownEyes(id) {
    const v = this.avatars.get(id);
    if (!v) return null;
    return v.shownEyes(this.camera, this.canvas.clientWidth || window.innerWidth, this.canvas.clientHeight || window.innerHeight);
  }

  /**
   * The other avatar whose balloon is under a point of the canvas (the nearest), for the gaze: the
   * person the pointer rests on.
   * @param {number} x @param {number} y CSS px from the canvas's top left
   * @returns {number|null} its id
   */
  pickAvatar(x, y) {
    const w = this.canvas.clientWidth || window.innerWidth;
    const h = this.canvas.clientHeight || window.innerHeight;
    const ray = (this.tmpRaycaster ??= new THREE.Raycaster());
    ray.setFromCamera(new THREE.Vector2((x / w) * 2 - 1, 1 - (y / h) * 2), this.camera);
    let best = null;
    let bestDistance = Infinity;
    for (const view of this.avatars.values()) {
      if (view.id === this.selfId || !view.root.visible) continue;
      const hit = ray.intersectObject(view.balloon, false)[0];
      if (hit && hit.distance < bestDistance) { best = view.id; bestDistance = hit.distance; }
    }
    return best;
  }

  /** @param {number} id @returns {number|null} the opacity its name label was last drawn with */
  labelOpacity(id) {
    return this.avatars.get(id)?.labelOpacity ?? null;
  }

  /**
   * @param {number} id
   * @returns {{labelBox:number[]|null, labelPlace:number}} where its name label is on the screen
   *   (CSS px, [left, top, right, bottom]; null when out of view, not drawn or unknown) and in which
   *   place above its own (web/render/label-declutter.js)
   */
  labelPlacement(id) {
    const v = this.avatars.get(id);
    return { labelBox: v?.labelBox ? v.labelBox.map((x) => Math.round(x)) : null, labelPlace: v?.labelPlace ?? 0 };
  }

  /**
   * @param {number} id @param {string} name @param {boolean} isSelf
   * @param {import('../../protocol/look.js').Look} [look] balloon colour and face style
   */
  addAvatar(id, name, isSelf, look) {
    this.removeAvatar(id);
    const view = new AvatarView({ id, name, isSelf, look });
    view.setMouthRest(this.mouthRest);
    if (this.faceModel) view.attachFace(this.faceModel, this.renderer, this.profileFaces.get(id));
    this.avatars.set(id, view);
    this.scene.add(view.root);
    if (isSelf) this.selfId = id;
    return view;
  }

  /** @param {number} id @param {import('../../protocol/look.js').Look} look */
  setLook(id, look) {
    this.avatars.get(id)?.setLook(look);
  }

  /** Redraws an avatar's name label. @param {number} id @param {string} name */
  setName(id, name) {
    this.avatars.get(id)?.setName(name);
  }

  /**
   * What an avatar shows of its user's presence, as last drawn: its balloon colour and face style,
   * the mic-off badge, the speaking glow, the reaction and chat bubble above it, and the name on
   * the band round its back (null while the band is not drawn).
   * @param {number} id
   * @returns {{balloonColor:string, faceStyle:string, mutedBadge:boolean, speakingGlow:boolean, reaction:string|null, bubble:string|null, nameBand:string|null}|null}
   */
  shownPresence(id) {
    const v = this.avatars.get(id);
    if (!v) return null;
    return {
      balloonColor: `#${v.baseColour.getHexString()}`,
      faceStyle: v.faceModel ? v.faceModel.style : v.look.faceStyle,
      mutedBadge: v.mutedBadge.visible,
      speakingGlow: v.balloonMaterial.emissive.getHex() !== 0,
      reaction: v.overhead.reaction,
      bubble: v.overhead.bubble,
      nameBand: v.band.visible ? v.labelText : null,
    };
  }

  /** @param {number} id */
  removeAvatar(id) {
    this.profileFaces.delete(id);
    const view = this.avatars.get(id);
    if (!view) return;
    this.scene.remove(view.root);
    view.dispose();
    this.avatars.delete(id);
  }

  /** @param {'walk'|'fly'} mode */
  setMode(mode) {
    this.mode = mode === ViewMode.FLY ? ViewMode.FLY : ViewMode.WALK;
  }

  /**
   * Orbit and zoom of the Fly Mode camera.
   * @param {number} dYaw radians
   * @param {number} dPitch radians
   * @param {number} zoomFactor multiplies the distance
   */
  adjustOrbit(dYaw, dPitch, zoomFactor = 1) {
    const o = this.orbit;
    o.yaw += dYaw;
    o.pitch = Math.min(1.5, Math.max(0.08, o.pitch + dPitch));
    o.distance = Math.min(80, Math.max(2.5, o.distance * zoomFactor));
  }

  /**
   * Draws one frame.
   * @param {(import('./avatar-view.js').AvatarFrame & {id:number})[]} avatars
   */
  render(avatars) {
    const nowS = performance.now() / 1000;
    let self = null;
    for (const a of avatars) {
      const view = this.avatars.get(a.id);
      if (!view) continue;
      view.update(a, nowS);
      if (a.id === this.selfId) self = a.state;
    }
    const selfView = this.avatars.get(this.selfId);
    if (selfView) selfView.root.visible = this.mode === ViewMode.FLY;
    if (self) this.placeCamera(self);
    for (const view of this.avatars.values()) view.fadeLabel(this.camera.position);
    this.declutterLabels(nowS - (this.lastRenderS ?? nowS));
    this.lastRenderS = nowS;
    // With a few people in view the resolution stays at 75 % or more (issue 20).
    if (this.governor.setAvatarsInView(this.countInView(false))) this.resize();
    this.renderer.render(this.scene, this.camera);
    const info = this.renderer.info.render;
    this.lastFrameInfo = { drawCalls: info.calls, triangles: info.triangles };
    this.renderSelfView(self);
    if (this.governor.frame(performance.now())) this.resize();
  }

  /** Draw calls and triangles of the last frame's main view and of its self-view (three.js renderer.info). */
  frameStats() {
    const main = this.lastFrameInfo ?? { drawCalls: 0, triangles: 0 };
    const r = this.renderer.info.render;
    const self = this.selfView.rect ? { drawCalls: r.calls, triangles: r.triangles } : { drawCalls: 0, triangles: 0 };
    return { ...main, selfView: self };
  }

  /** The governor's scale now: 1 = the page's full resolution, 0.75 = 75 % of its width and height. */
  get resolutionScale() {
    return this.governor.scale;
  }

  /** Internal render size in pixels, and the governor's scale (1 = full resolution). */
  renderSize() {
    const size = this.renderer.getDrawingBufferSize(new THREE.Vector2());
    return { width: size.x, height: size.y, scale: this.governor.scale };
  }

  placeCamera(self) {
    const [x, y, z] = self.position;
    const h = self.heading;
    if (this.mode === ViewMode.WALK) {
      // Through the avatar's eyes: gaze = face direction.
      this.camera.position.set(x, y + EYE_HEIGHT, z);
      this.camera.rotation.set(-0.05, h, 0, 'YXZ');
      return;
    }
    const o = this.orbit;
    const yaw = h + o.yaw;
    const horizontal = Math.cos(o.pitch) * o.distance;
    this.camera.position.set(
      x + Math.sin(yaw) * horizontal,
      y + EYE_HEIGHT + Math.sin(o.pitch) * o.distance,
      z + Math.cos(yaw) * horizontal,
    );
    this.camera.lookAt(x, y + 1.2, z);
  }
}
