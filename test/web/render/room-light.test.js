import test from 'node:test';
import assert from 'node:assert/strict';
import * as THREE from 'three';
import { ROOM_LIGHT, SUN_DIRECTION, bakeRoomLight, lambertLight } from '../../../web/render/room-light.js';

// Reference values: three.js's Lambert shading (lights_lambert_pars_fragment: irradiance x
// BRDF_Lambert = colour / pi; getHemisphereLightIrradiance: mix(ground, sky, 0.5 n.y + 0.5)),
// worked out here from the light definitions with sRGB -> linear done by three.js's Color.
const linear = (hex, k) => new THREE.Color(hex).multiplyScalar(k);
const sky = linear(ROOM_LIGHT.hemisphere.sky, ROOM_LIGHT.hemisphere.intensity);
const bounce = linear(ROOM_LIGHT.hemisphere.ground, ROOM_LIGHT.hemisphere.intensity);
const sun = linear(ROOM_LIGHT.sun.colour, ROOM_LIGHT.sun.intensity);
const close = (a, b, what) => {
  // float32 vertex colours in the geometry test: 1e-6 relative is their precision
  for (const k of ['r', 'g', 'b']) assert.ok(Math.abs(a[k] - b[k]) < 1e-6, `${what}.${k}: ${a[k]} vs ${b[k]}`);
};

test('a surface facing down gets only the grass bounce; facing up the sky and the sun at its height', () => {
  close(lambertLight({ x: 0, y: -1, z: 0 }), { r: bounce.r / Math.PI, g: bounce.g / Math.PI, b: bounce.b / Math.PI }, 'down');
  const h = SUN_DIRECTION.y;
  close(lambertLight({ x: 0, y: 1, z: 0 }), { r: (sky.r + sun.r * h) / Math.PI, g: (sky.g + sun.g * h) / Math.PI, b: (sky.b + sun.b * h) / Math.PI }, 'up');
  // The numbers themselves, so that a change of the lights shows here: a white ground is drawn at
  // about 0.71 of its colour (linear).
  const up = lambertLight({ x: 0, y: 1, z: 0 });
  assert.deepEqual([up.r, up.g, up.b].map((v) => Math.round(v * 1000) / 1000), [0.709, 0.705, 0.682]);
});

test('a wall facing away from the sun gets no sunlight, half the hemisphere mix', () => {
  const away = new THREE.Vector3(-SUN_DIRECTION.x, 0, -SUN_DIRECTION.z).normalize();
  const mid = sky.clone().add(bounce).multiplyScalar(0.5 / Math.PI);
  close(lambertLight(away), mid, 'away');
});

test('bakeRoomLight multiplies the vertex colours by the light of each normal, after orient', () => {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute([0, 0, 0, 1, 0, 0], 3));
  g.setAttribute('normal', new THREE.Float32BufferAttribute([0, 2, 0, 0, 1, 0], 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute([0.5, 1, 0.25, 1, 1, 1], 3));
  bakeRoomLight(g, (n, i) => { if (i === 1) n.negate(); });
  const c = g.attributes.color;
  const up = lambertLight({ x: 0, y: 1, z: 0 });
  const down = lambertLight({ x: 0, y: -1, z: 0 });
  close({ r: c.getX(0), g: c.getY(0), b: c.getZ(0) }, { r: 0.5 * up.r, g: up.g, b: 0.25 * up.b }, 'vertex 0 (normal normalised)');
  close({ r: c.getX(1), g: c.getY(1), b: c.getZ(1) }, down, 'vertex 1 (flipped by orient)');
  // Without colours, white.
  const plain = new THREE.BufferGeometry();
  plain.setAttribute('normal', new THREE.Float32BufferAttribute([0, -1, 0], 3));
  bakeRoomLight(plain);
  close({ r: plain.attributes.color.getX(0), g: plain.attributes.color.getY(0), b: plain.attributes.color.getZ(0) }, down, 'white vertex');
});
