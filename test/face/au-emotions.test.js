// au.json and emotions.json: every AU the six prototypes need, valid markers, sane magnitudes.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { auChannels } from '../../protocol/rig-blob.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const load = (f) => JSON.parse(readFileSync(join(ROOT, 'static/models', f), 'utf8'));
const model = load('face-model.json');
const au = load('au.json');
const emotions = load('emotions.json');
const REQUIRED = [1, 2, 4, 5, 6, 7, 9, 10, 12, 15, 16, 17, 20, 23, 24, 25, 26, 27].map((n) => `AU${n}`);

test('au.json defines every required AU with units and FACS names', () => {
  assert.equal(au.version, 1);
  assert.match(au.units, /^mm/);
  for (const k of REQUIRED) {
    assert.ok(au.actionUnits[k], k);
    assert.ok(au.actionUnits[k].name.length > 3, `${k} name`);
    assert.ok(Object.keys(au.actionUnits[k].markers).length > 0, `${k} markers`);
  }
  assert.equal(au.actionUnits.AU12.name, 'Lip Corner Puller');
  assert.equal(au.actionUnits.AU26.name, 'Jaw Drop');
});

test('AU displacements name real markers, are mirror-symmetric and below 2 cm', () => {
  const names = new Set(model.markers.expression.map((m) => m.name));
  for (const [k, def] of Object.entries(au.actionUnits)) {
    for (const [m, d] of Object.entries(def.markers)) {
      assert.ok(names.has(m), `${k}: ${m}`);
      assert.ok(Math.hypot(...d) <= 20, `${k}.${m}: ${Math.hypot(...d)} mm`);
      if (m.endsWith('_r')) {
        const l = def.markers[m.slice(0, -2) + '_l'];
        assert.deepEqual(l, [-d[0] + 0, d[1], d[2]], `${k}.${m} mirrored`);
      }
    }
  }
  // a marker absent from au.json does not move; present ones land in the right slot
  const ch = auChannels(model, au);
  const c = ch.names.indexOf('AU12');
  const m = model.markers.expression.findIndex((x) => x.name === 'mouth_corner_l');
  assert.deepEqual(Array.from(ch.displacements.slice((c * 48 + m) * 3, (c * 48 + m) * 3 + 3)).map((x) => Math.round(x * 10) / 10), au.actionUnits.AU12.markers.mouth_corner_l);
  assert.throws(() => auChannels(model, { actionUnits: { AU99: { markers: { nope: [0, 0, 0] } } } }), /AU99: unknown expression marker "nope"/);
});

test('FACS directions: AU12 raises corners, AU15 lowers them, AU1 raises inner brows, AU4 lowers them, AU26 drops the chin', () => {
  const m = (k, marker) => au.actionUnits[k].markers[marker];
  assert.ok(m('AU12', 'mouth_corner_l')[1] > 4 && m('AU12', 'mouth_corner_l')[0] > 4);
  assert.ok(m('AU15', 'mouth_corner_l')[1] < -4);
  assert.ok(m('AU1', 'brow_inner_upper_r')[1] > 4);
  assert.ok(m('AU4', 'brow_inner_upper_r')[1] < -4 && m('AU4', 'brow_inner_upper_r')[0] > 0, 'down and toward the midline');
  assert.ok(m('AU26', 'chin')[1] < -8);
  assert.ok(m('AU5', 'lid_upper_l')[1] > 2);
});

test('emotions.json: six basic emotions as AU combinations with intensities 0..1 and balloon reactions', () => {
  assert.deepEqual(Object.keys(emotions.emotions).sort(), ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise']);
  const keys = new Set();
  for (const [name, e] of Object.entries(emotions.emotions)) {
    for (const [k, w] of Object.entries(e.aus)) {
      assert.ok(au.actionUnits[k], `${name}: ${k}`);
      assert.ok(w > 0 && w <= 1, `${name}.${k} = ${w}`);
    }
    for (const p of Object.keys(emotions.balloonParameters)) if (p !== 'yawAwayDeg') assert.equal(typeof e.balloon[p], p === 'tint' ? 'string' : 'number', `${name}.balloon.${p}`);
    keys.add(e.key);
  }
  assert.equal(keys.size, 6, 'one function key each');
  const E = emotions.emotions;
  assert.ok(E.happiness.aus.AU6 > 0 && E.happiness.aus.AU12 > 0, 'Duchenne smile');
  assert.ok(E.surprise.aus.AU1 && E.surprise.aus.AU2 && E.surprise.aus.AU5 && E.surprise.aus.AU26);
  assert.ok(E.sadness.aus.AU1 && E.sadness.aus.AU15);
  assert.ok(E.anger.balloon.scale > 1.2 && E.anger.balloon.tintAmount > 0.5 && /^#[e-f]/.test(E.anger.balloon.tint), 'anger swells and turns red');
  assert.ok(E.surprise.balloon.bounceAmplitudeM > 0.2, 'surprise bounces');
  assert.ok(E.happiness.balloon.swayPitchDeg > 0 && E.happiness.balloon.swayRollDeg > 0, 'happiness sways back/forth and left/right');
});
