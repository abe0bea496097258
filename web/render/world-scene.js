import * as THREE from 'three';
import { FOUNTAIN, PILLARS, TOWER, TREES } from '../world/scenery.js';

/**
 * The space everyone shares: a gradient sky, a textured ground and a few landmarks so that
 * movement is visible from any view.
 * @param {{anisotropy?: number}} [o] ground texture filtering; anisotropic filtering is the most
 *   expensive thing in the scene on software WebGL (measured: 4x cost a 4-avatar room half its fps)
 * @returns {THREE.Scene}
 */
export function createWorldScene({ anisotropy = 1 } = {}) {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x9cc7ee);
  scene.fog = new THREE.Fog(0xbcd7f0, 40, 120);

  scene.add(createSky());
  scene.add(createGround(anisotropy));

  const hemi = new THREE.HemisphereLight(0xdfefff, 0x5a6b3a, 1.4);
  scene.add(hemi);
  const sun = new THREE.DirectionalLight(0xfff2dd, 1.6);
  sun.position.set(20, 40, 10);
  scene.add(sun);

  addLandmarks(scene);
  return scene;
}

function createSky() {
  const geometry = new THREE.SphereGeometry(150, 24, 12);
  const material = new THREE.ShaderMaterial({
    side: THREE.BackSide,
    depthWrite: false,
    fog: false,
    uniforms: {
      top: { value: new THREE.Color(0x3d7fd6) },
      horizon: { value: new THREE.Color(0xcfe5f7) },
    },
    vertexShader: `varying float h; void main() { h = normalize(position).y; gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }`,
    fragmentShader: `uniform vec3 top; uniform vec3 horizon; varying float h; void main() { gl_FragColor = vec4(mix(horizon, top, pow(max(h, 0.0), 0.6)), 1.0); }`,
  });
  const sky = new THREE.Mesh(geometry, material);
  sky.name = 'sky';
  sky.renderOrder = -1;
  return sky;
}

function createGround(anisotropy) {
  const size = 256;
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = size;
  const g = canvas.getContext('2d');
  g.fillStyle = '#7fae5a';
  g.fillRect(0, 0, size, size);
  // A checker of slightly different greens, with lines every 2 m, so motion reads at a glance.
  g.fillStyle = '#76a352';
  g.fillRect(0, 0, size / 2, size / 2);
  g.fillRect(size / 2, size / 2, size / 2, size / 2);
  g.strokeStyle = 'rgba(255,255,255,0.35)';
  g.lineWidth = 3;
  g.strokeRect(0, 0, size, size);
  const texture = new THREE.CanvasTexture(canvas);
  texture.wrapS = texture.wrapT = THREE.RepeatWrapping;
  texture.repeat.set(60, 60);
  texture.anisotropy = anisotropy;
  texture.colorSpace = THREE.SRGBColorSpace;
  const ground = new THREE.Mesh(
    new THREE.PlaneGeometry(240, 240),
    new THREE.MeshLambertMaterial({ map: texture }),
  );
  ground.rotation.x = -Math.PI / 2;
  ground.name = 'ground';
  return ground;
}

function addLandmarks(scene) {
  const stone = new THREE.MeshLambertMaterial({ color: 0xc9c1b0 });
  const wood = new THREE.MeshLambertMaterial({ color: 0x7a5230 });
  const leaves = new THREE.MeshLambertMaterial({ color: 0x2f7d32 });
  const red = new THREE.MeshLambertMaterial({ color: 0xc0392b });

  // A ring of pillars around the meeting place (where they stand: web/world/scenery.js, which
  // movement also keeps avatars out of).
  for (const p of PILLARS) {
    const pillar = new THREE.Mesh(new THREE.CylinderGeometry(p.radiusM - 0.05, p.radiusM, p.heightM, 12), stone);
    pillar.position.set(p.x, p.heightM / 2, p.z);
    scene.add(pillar);
  }
  // Trees scattered outside it.
  for (const t of TREES) {
    const trunk = new THREE.Mesh(new THREE.CylinderGeometry(t.radiusM - 0.05, t.radiusM, 2.4, 8), wood);
    trunk.position.set(t.x, 1.2, t.z);
    const crown = new THREE.Mesh(new THREE.ConeGeometry(t.crownRadiusM, 4, 10), leaves);
    crown.position.set(t.x, 4.2, t.z);
    scene.add(trunk, crown);
  }
  // A red tower far north: a compass for everyone.
  const tower = new THREE.Mesh(new THREE.BoxGeometry(TOWER.sizeM, TOWER.heightM, TOWER.sizeM), red);
  tower.position.set(TOWER.x, TOWER.heightM / 2, TOWER.z);
  scene.add(tower);
  // A fountain in the centre.
  const basin = new THREE.Mesh(new THREE.CylinderGeometry(FOUNTAIN.radiusM - 0.2, FOUNTAIN.radiusM, FOUNTAIN.heightM, 24), stone);
  basin.position.set(FOUNTAIN.x, FOUNTAIN.heightM / 2, FOUNTAIN.z);
  const water = new THREE.Mesh(new THREE.CylinderGeometry(FOUNTAIN.radiusM - 0.4, FOUNTAIN.radiusM - 0.4, 0.05, 24), new THREE.MeshLambertMaterial({ color: 0x4aa3df }));
  water.position.set(FOUNTAIN.x, FOUNTAIN.heightM, FOUNTAIN.z);
  scene.add(basin, water);
}
