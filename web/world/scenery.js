/**
 * Where the default room's solid things stand, in one place: the renderer builds its meshes from
 * these (web/render/world-scene.js) and movement keeps avatars out of them (./movement.js), so
 * what you see is what you bump into. Metres, x to the east, z to the south; y is up.
 * @module web/world/scenery
 */

/** An avatar's footprint: the balloon's horizontal radius (web/render/avatar-view.js, 0.55 m x 0.92). */
export const AVATAR_RADIUS_M = 0.5;

/** The fountain in the centre: basin radius (its rim) and height. */
export const FOUNTAIN = Object.freeze({ x: 0, z: 0, radiusM: 2.4, heightM: 0.6 });

/** The ring of pillars around the meeting place. */
export const PILLARS = Object.freeze(Array.from({ length: 8 }, (_, i) => {
  const a = (i / 8) * Math.PI * 2;
  return Object.freeze({ x: Math.cos(a) * 14, z: Math.sin(a) * 14, radiusM: 0.4, heightM: 4 });
}));

/** Trees scattered outside the ring (trunk radius; their crowns are above head height). */
export const TREES = Object.freeze([[-22, -8], [-26, 12], [20, -24], [28, 6], [6, 30], [-10, -30], [34, -14], [-34, 30]]
  .map(([x, z]) => Object.freeze({ x, z, radiusM: 0.3, crownRadiusM: 1.8 })));

/** The red tower far north, a square of side `sizeM`. */
export const TOWER = Object.freeze({ x: 0, z: -45, sizeM: 3, heightM: 14 });

/**
 * Every solid thing at avatar height as a circle (the tower by its circumscribed circle).
 * @type {readonly {x:number, z:number, r:number}[]}
 */
export const SOLID_CIRCLES = Object.freeze([
  { x: FOUNTAIN.x, z: FOUNTAIN.z, r: FOUNTAIN.radiusM },
  ...PILLARS.map((p) => ({ x: p.x, z: p.z, r: p.radiusM })),
  ...TREES.map((t) => ({ x: t.x, z: t.z, r: t.radiusM })),
  { x: TOWER.x, z: TOWER.z, r: (TOWER.sizeM / 2) * Math.SQRT2 },
].map((c) => Object.freeze(c)));
