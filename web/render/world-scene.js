import * as THREE from 'three';
import { mergeGeometries } from 'three/addons/utils/BufferGeometryUtils.js';
import { FOUNTAIN, PILLARS, TOWER, TREES } from '../world/scenery.js';
import { seededRandom } from '../../protocol/seeded-random.js';
import { paintedTexture, softShadowTexture } from './canvas-texture.js';
import { SUN_DIRECTION, bakeRoomLight, createRoomLights, lambertLight } from './room-light.js';

/** Radius of the paved square around the fountain, metres (the pillars stand on its edge). */
export const PLAZA_RADIUS_M = 15.5;

/**
 * The space everyone shares: a sky with the sun's glow, hills on the horizon, a grass meadow with
 * a paved square and paths, the fountain, a ring of columns, trees and the clock tower, each with
 * a soft shadow. Built for software WebGL: a handful of draw calls (geometries merged by
 * material), no shadow maps (shadows are textured decals), vertex colours instead of textures
 * where they do the job, and no lighting per pixel for what never moves: the room's light is
 * baked into the ground's, the paving's and the landmarks' colours (web/render/room-light.js),
 * drawn unlit; the sky is drawn last, only where nothing else covers it.
 * @param {{anisotropy?: number, blendMipmaps?: boolean}} [o] ground and paving texture filtering:
 *   anisotropic filtering is the most expensive thing in the scene on software WebGL (measured: 4x
 *   cost a 4-avatar room half its fps); blendMipmaps false samples one mipmap level instead of
 *   blending two (half the texel reads of the two largest surfaces; on SwiftShader about a third
 *   off their cost, and screenshots differ by 0.1/255 on average)
 * @returns {THREE.Scene}
 */
export function createWorldScene({ anisotropy = 1, blendMipmaps = true } = {}) {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x9cc7ee);
  scene.fog = new THREE.Fog(0xc4dcf0, 45, 140);

  const sunDirection = SUN_DIRECTION;
  scene.add(createSky(sunDirection));
  scene.add(createHills());
  const filtering = { anisotropy, minFilter: blendMipmaps ? THREE.LinearMipmapLinearFilter : THREE.LinearMipmapNearestFilter };
  scene.add(createGround(filtering));
  scene.add(createPlaza(filtering));

  for (const light of createRoomLights()) scene.add(light);

  addLandmarks(scene, sunDirection);
  return scene;
}

/** The normal of the ground and the paving. */
const UP = new THREE.Vector3(0, 1, 0);

function createSky(sunDirection) {
  const geometry = new THREE.SphereGeometry(150, 48, 24);
  const material = new THREE.ShaderMaterial({
    side: THREE.BackSide,
    depthWrite: false,
    fog: false,
    // At the far plane (z = w below) and drawn after everything opaque (renderOrder): the depth
    // test leaves it only the pixels nothing else covers, instead of shading the whole screen
    // first and then painting the ground and the rest over it (issue 20).
    uniforms: {
      top: { value: new THREE.Color(0x2f6fc8) },
      horizon: { value: new THREE.Color(0xd6e9f8) },
      sunColour: { value: new THREE.Color(0xfff4d8) },
      sunDir: { value: sunDirection },
    },
    // The colour is worked out per vertex (48 x 24 of them): the sky covers half the screen, and
    // per-pixel powers halved the room's frame rate on software WebGL. The glow is wide enough to
    // be smooth at that density.
    vertexShader: `uniform vec3 top; uniform vec3 horizon; uniform vec3 sunColour; uniform vec3 sunDir; varying vec3 c;
      void main() {
        vec3 n = normalize(position);
        c = mix(horizon, top, pow(max(n.y, 0.0), 0.55));
        float s = max(dot(n, sunDir), 0.0);
        c += sunColour * (0.3 * pow(s, 12.0) + 0.5 * pow(s, 120.0));
        gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
        gl_Position.z = gl_Position.w;
      }`,
    fragmentShader: 'varying vec3 c; void main() { gl_FragColor = vec4(c, 1.0); }',
  });
  const sky = new THREE.Mesh(geometry, material);
  sky.name = 'sky';
  sky.renderOrder = 1;
  // Drawn whenever the camera is inside it (it moves with nobody: the bounds would not say so).
  sky.frustumCulled = false;
  return sky;
}

/** Low hills on the horizon (one mesh, vertex colours, fading into the fog). */
function createHills() {
  const rand = seededRandom(7);
  const n = 72;
  const positions = [];
  const colours = [];
  const near = new THREE.Color(0x5f8f4a);
  const far = new THREE.Color(0x8fb0a0);
  for (let i = 0; i <= n; i++) {
    const a = (i / n) * Math.PI * 2;
    const r = 118;
    const h = 6 + 7 * Math.abs(Math.sin(a * 3.1 + 1)) + 5 * rand();
    const [x, z] = [Math.cos(a) * r, Math.sin(a) * r];
    positions.push(x * 1.08, -0.5, z * 1.08, x, h, z);
    colours.push(near.r, near.g, near.b, far.r, far.g, far.b);
  }
  const index = [];
  for (let i = 0; i < n; i++) {
    const [a, b, c, d] = [2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3];
    index.push(a, c, b, b, c, d);
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
  geometry.setIndex(index);
  geometry.computeVertexNormals();
  // Lit on the side that faces the room (the centre).
  bakeRoomLight(geometry, (normal, i) => {
    if (normal.x * positions[i * 3] + normal.z * positions[i * 3 + 2] > 0) normal.negate();
  });
  const hills = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.DoubleSide }));
  hills.name = 'hills';
  return hills;
}

function createGround(filtering) {
  // Grass: mottled greens with short blades, tiling every 4 m; faint darker bands every 4 m still
  // make movement readable at a glance.
  const texture = paintedTexture(256, (g, size) => {
    const rand = seededRandom(3);
    g.fillStyle = '#78a84f';
    g.fillRect(0, 0, size, size);
    for (let i = 0; i < 90; i++) {
      g.fillStyle = `rgba(${rand() < 0.5 ? '60,110,40' : '140,180,90'},${0.08 + 0.1 * rand()})`;
      const r = 8 + 24 * rand();
      const [x, y] = [rand() * size, rand() * size];
      // Drawn at the neighbouring tiles' offsets too, so the texture tiles without seams.
      for (const dx of [-size, 0, size]) {
        for (const dy of [-size, 0, size]) {
          g.beginPath();
          g.arc(x + dx, y + dy, r, 0, 2 * Math.PI);
          g.fill();
        }
      }
    }
    g.lineWidth = 1.2;
    for (let i = 0; i < 1400; i++) {
      const x = rand() * size;
      const y = rand() * size;
      g.strokeStyle = rand() < 0.5 ? 'rgba(50,95,35,0.45)' : 'rgba(165,200,110,0.4)';
      g.beginPath();
      g.moveTo(x, y);
      g.lineTo(x + (rand() - 0.5) * 3, y - 3 - 3 * rand());
      g.stroke();
    }
    g.strokeStyle = 'rgba(40,80,30,0.12)';
    g.lineWidth = 4;
    g.strokeRect(0, 0, size, size);
  }, { ...filtering, repeat: 60 });
  // Pushed back in depth, so that the paving and the shadows on it never fight with it.
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(240, 240), new THREE.MeshBasicMaterial({ map: texture, color: lambertLight(UP), polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }));
  ground.rotation.x = -Math.PI / 2;
  // Drawn after everything else opaque (the paving, the avatars and the landmarks cover it first:
  // their pixels of grass fail the depth test before being shaded), before the sky.
  ground.renderOrder = 0.5;
  ground.name = 'ground';
  return ground;
}

/** The paved square around the fountain and four paths out of it (north to the tower). */
function createPlaza(filtering) {
  const stones = paintedTexture(256, (g, size) => {
    const rand = seededRandom(11);
    g.fillStyle = '#cdbfa6';
    g.fillRect(0, 0, size, size);
    const n = 4;
    const cell = size / n;
    for (let row = 0; row < n; row++) {
      for (let col = 0; col < n; col++) {
        const shade = 196 + Math.floor(rand() * 18);
        g.fillStyle = `rgb(${shade},${shade - 12},${shade - 30})`;
        const off = row % 2 ? cell / 2 : 0;
        for (const dx of [0, -size]) g.fillRect(col * cell + off + dx + 2, row * cell + 2, cell - 4, cell - 4);
      }
    }
  }, { ...filtering, repeat: 1 });
  const material = new THREE.MeshBasicMaterial({ map: stones, color: lambertLight(UP) });
  const parts = [new THREE.CircleGeometry(PLAZA_RADIUS_M, 48).rotateX(-Math.PI / 2)];
  for (const [a, len] of [[0, 40], [Math.PI / 2, 60], [Math.PI, 60], [-Math.PI / 2, 60]]) {
    const path = new THREE.PlaneGeometry(3, len).rotateX(-Math.PI / 2).translate(0, 0, -(PLAZA_RADIUS_M + len / 2 - 1));
    parts.push(path.rotateY(a));
  }
  // World-space texture coordinates: one stone pattern tile per 2 m everywhere.
  for (const p of parts) {
    const pos = p.attributes.position;
    const uv = p.attributes.uv;
    for (let i = 0; i < pos.count; i++) uv.setXY(i, pos.getX(i) / 2, pos.getZ(i) / 2);
  }
  const plaza = new THREE.Mesh(mergeGeometries(parts), material);
  // Above the grass (which is pushed back in depth, createGround), below the avatars' shadows (1 cm).
  plaza.position.y = 0.004;
  // Drawn with the avatars and landmarks, nearest first (the paving behind a balloon is not
  // shaded), and before the grass (createGround), which then fails the depth test under it.
  plaza.name = 'plaza';
  return plaza;
}

/** Geometry with every vertex coloured `hex` (so that one vertex-coloured material draws many parts). */
function tinted(geometry, hex) {
  const c = new THREE.Color(hex);
  const n = geometry.attributes.position.count;
  const colours = new Float32Array(n * 3);
  for (let i = 0; i < n; i++) colours.set([c.r, c.g, c.b], i * 3);
  const g = geometry.index ? geometry.toNonIndexed() : geometry;
  if (g !== geometry) return tinted(g, hex);
  g.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  return g;
}

function addLandmarks(scene, sunDirection) {
  const rand = seededRandom(5);
  const solid = []; // matte parts, vertex-coloured: one draw call
  const shadows = []; // ground decals: [x, z, radius]

  // Columns on the square's edge (where they stand: web/world/scenery.js, which movement also
  // keeps avatars out of): base, shaft, capital.
  for (const p of PILLARS) {
    solid.push(
      tinted(new THREE.BoxGeometry(1.1, 0.3, 1.1).translate(p.x, 0.15, p.z), 0xbdb39f),
      tinted(new THREE.CylinderGeometry(p.radiusM - 0.06, p.radiusM, p.heightM - 0.55, 14).translate(p.x, 0.3 + (p.heightM - 0.55) / 2, p.z), 0xe3dccb),
      tinted(new THREE.BoxGeometry(1.0, 0.25, 1.0).translate(p.x, p.heightM - 0.12, p.z), 0xbdb39f),
    );
    shadows.push([p.x, p.z, 1.2]);
  }
  // Trees outside the ring: a trunk and a crown of three rounded clumps.
  for (const t of TREES) {
    const k = 0.85 + 0.35 * rand();
    solid.push(tinted(new THREE.CylinderGeometry(t.radiusM - 0.08, t.radiusM, 2.6 * k, 8).translate(t.x, 1.3 * k, t.z), 0x6b4a2e));
    for (const [dx, dy, dz, r, colour] of [[0, 3.6, 0, 1.9, 0x3d8a3a], [0.9, 3.0, 0.5, 1.3, 0x35803a], [-0.7, 4.4, -0.4, 1.2, 0x4a9a44]]) {
      solid.push(tinted(new THREE.IcosahedronGeometry(r * k * (t.crownRadiusM / 1.8), 1).translate(t.x + dx * k, dy * k, t.z + dz * k), colour));
    }
    shadows.push([t.x, t.z, 2.6 * k]);
  }
  // The clock tower far north, a compass for everyone: brick body, a white band with clock
  // faces, a dark pyramid roof.
  const { x: tx, z: tz, sizeM: s, heightM: h } = TOWER;
  solid.push(
    tinted(new THREE.BoxGeometry(s, h, s).translate(tx, h / 2, tz), 0xb5432f),
    tinted(new THREE.BoxGeometry(s + 0.3, 0.4, s + 0.3).translate(tx, 0.2, tz), 0x8e3323),
    tinted(new THREE.BoxGeometry(s + 0.2, 1.8, s + 0.2).translate(tx, h - 1.6, tz), 0xf2eee6),
    tinted(new THREE.ConeGeometry(s * 0.82, 3.2, 4).rotateY(Math.PI / 4).translate(tx, h + 1.6, tz), 0x3b4256),
  );
  for (const [nx, nz] of [[0, 1], [0, -1], [1, 0], [-1, 0]]) {
    solid.push(tinted(new THREE.CylinderGeometry(0.65, 0.65, 0.06, 20).rotateX(Math.PI / 2).rotateY(Math.atan2(nx, nz))
      .translate(tx + nx * (s / 2 + 0.13), h - 1.6, tz + nz * (s / 2 + 0.13)), 0x23262e));
  }
  shadows.push([tx, tz, 3.4]);
  // The fountain in the centre: a basin with a rim, a pedestal and an upper bowl.
  const { x: fx, z: fz, radiusM: fr, heightM: fh } = FOUNTAIN;
  solid.push(
    tinted(new THREE.CylinderGeometry(fr, fr + 0.1, fh, 32).translate(fx, fh / 2, fz), 0xbfb49d),
    tinted(new THREE.TorusGeometry(fr - 0.1, 0.12, 6, 32).rotateX(Math.PI / 2).translate(fx, fh, fz), 0xd8cfbc),
    tinted(new THREE.CylinderGeometry(0.25, 0.35, 1.4, 12).translate(fx, fh + 0.5, fz), 0xd8cfbc),
    tinted(new THREE.CylinderGeometry(0.9, 0.3, 0.35, 20).translate(fx, fh + 1.3, fz), 0xd8cfbc),
  );
  shadows.push([fx, fz, fr + 1.4]);
  const world = new THREE.Mesh(bakeRoomLight(mergeGeometries(solid)), new THREE.MeshBasicMaterial({ vertexColors: true }));
  world.name = 'landmarks';
  scene.add(world);

  const waterMaterial = new THREE.MeshPhongMaterial({ color: 0x4aa8e0, shininess: 90, specular: 0xbfe6ff, transparent: true, opacity: 0.9 });
  const water = new THREE.Mesh(mergeGeometries([
    new THREE.CylinderGeometry(fr - 0.2, fr - 0.2, 0.04, 32).translate(fx, fh - 0.08, fz),
    new THREE.CylinderGeometry(0.8, 0.8, 0.04, 20).translate(fx, fh + 1.45, fz),
    // the jet and its fall, as thin translucent cones
    new THREE.ConeGeometry(0.09, 0.9, 8, 1, true).translate(fx, fh + 1.9, fz),
  ]), waterMaterial);
  water.name = 'water';
  scene.add(water);

  // Soft shadows as ground decals, offset away from the sun: one mesh, one texture.
  const shadowTexture = softShadowTexture([[0, 'rgba(25,30,15,0.5)'], [0.6, 'rgba(25,30,15,0.4)'], [1, 'rgba(25,30,15,0)']]);
  const away = new THREE.Vector2(-sunDirection.x, -sunDirection.z).normalize();
  const decals = shadows.map(([x, z, r]) => new THREE.PlaneGeometry(2 * r, 2 * r).rotateX(-Math.PI / 2).translate(x + away.x * r * 0.5, 0.012, z + away.y * r * 0.5));
  const shadowMesh = new THREE.Mesh(mergeGeometries(decals), new THREE.MeshBasicMaterial({
    map: shadowTexture, transparent: true, depthWrite: false,
    // 8 mm above the paving is below the depth buffer's resolution a few metres away on
    // software WebGL: the offset keeps the decals in front of the ground they lie on.
    polygonOffset: true, polygonOffsetFactor: -4, polygonOffsetUnits: -16,
  }));
  shadowMesh.name = 'shadows';
  shadowMesh.renderOrder = 1;
  scene.add(shadowMesh);
}
