/**
 * The room's light, defined once: a hemisphere light (sky above, grass bounce below) and the sun.
 * The scene gets them as three.js lights (avatars are lit per frame), and the static scenery is
 * lit once, when it is built, by {@link lambertLight}: on software WebGL per-pixel lighting of the
 * ground and paving cost more than anything else in the room (issue 20), and for a flat surface
 * the baked light is exactly what three.js's Lambert shading draws.
 * @module web/render/room-light
 */
import * as THREE from 'three';

/** Where the sunlight comes from (unit vector, world space; y up). */
export const SUN_DIRECTION = Object.freeze(new THREE.Vector3(0.45, 0.62, -0.64).normalize());

/** The lights' colours (sRGB hex) and intensities. */
export const ROOM_LIGHT = Object.freeze({
  hemisphere: Object.freeze({ sky: 0xe4f1ff, ground: 0x5d6e3c, intensity: 1.35 }),
  sun: Object.freeze({ colour: 0xfff0d6, intensity: 1.9 }),
});

/**
 * The room's lights as three.js objects (the sun 60 m up its direction, aimed at the origin).
 * @returns {THREE.Light[]}
 */
export function createRoomLights() {
  const { hemisphere: h, sun: s } = ROOM_LIGHT;
  const hemisphere = new THREE.HemisphereLight(h.sky, h.ground, h.intensity);
  const sun = new THREE.DirectionalLight(s.colour, s.intensity);
  sun.position.copy(SUN_DIRECTION).multiplyScalar(60);
  return [hemisphere, sun];
}

const sky = new THREE.Color(ROOM_LIGHT.hemisphere.sky).multiplyScalar(ROOM_LIGHT.hemisphere.intensity);
const bounce = new THREE.Color(ROOM_LIGHT.hemisphere.ground).multiplyScalar(ROOM_LIGHT.hemisphere.intensity);
const sunColour = new THREE.Color(ROOM_LIGHT.sun.colour).multiplyScalar(ROOM_LIGHT.sun.intensity);

/**
 * What the room's lights make of a white Lambert surface facing `normal`: the factor (linear
 * RGB) that three.js's MeshLambertMaterial multiplies the surface's colour by — the hemisphere's
 * irradiance mix(ground, sky, 0.5 n.y + 0.5), plus the sun's max(n . sun, 0), times 1/pi.
 * @param {{x:number, y:number, z:number}} normal unit vector, world space
 * @param {THREE.Color} [target]
 * @returns {THREE.Color} linear RGB
 */
export function lambertLight(normal, target = new THREE.Color()) {
  const up = 0.5 * normal.y + 0.5;
  const toSun = Math.max(0, normal.x * SUN_DIRECTION.x + normal.y * SUN_DIRECTION.y + normal.z * SUN_DIRECTION.z);
  target.r = (bounce.r + (sky.r - bounce.r) * up + sunColour.r * toSun) / Math.PI;
  target.g = (bounce.g + (sky.g - bounce.g) * up + sunColour.g * toSun) / Math.PI;
  target.b = (bounce.b + (sky.b - bounce.b) * up + sunColour.b * toSun) / Math.PI;
  return target;
}

/**
 * Bakes the room's light into a geometry's vertex colours (white where it has none), from its
 * normals: drawn with MeshBasicMaterial({vertexColors: true}) it looks as it did under Lambert
 * shading, lit per vertex instead of per pixel.
 * @param {THREE.BufferGeometry} geometry with normals, world-space positions
 * @param {(normal: THREE.Vector3, index: number) => void} [orient] may flip a vertex's normal
 *   in place (a double-sided surface: the side that faces the viewers)
 * @returns {THREE.BufferGeometry} the same geometry
 */
export function bakeRoomLight(geometry, orient) {
  const normals = geometry.attributes.normal;
  const n = normals.count;
  const colours = geometry.attributes.color?.array ?? new Float32Array(n * 3).fill(1);
  const normal = new THREE.Vector3();
  const light = new THREE.Color();
  for (let i = 0; i < n; i++) {
    normal.fromBufferAttribute(normals, i).normalize();
    orient?.(normal, i);
    lambertLight(normal, light);
    colours[i * 3] *= light.r;
    colours[i * 3 + 1] *= light.g;
    colours[i * 3 + 2] *= light.b;
  }
  geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  return geometry;
}
