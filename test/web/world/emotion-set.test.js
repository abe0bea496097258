// The emotion set (web/world/emotion-set.js, edited on the AU editor page): standard set, custom emotions, redefinition, key binding, reset.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { standardSet, loadEmotionSet, saveEmotionSet, defineEmotion, removeEmotion, emotionForKey } from '../../../web/world/emotion-set.js';
import { STORAGE_KEYS } from '../../../protocol/storage-keys.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..', '..');
const load = (f) => JSON.parse(readFileSync(join(ROOT, 'static/models', f), 'utf8'));
const emotionsJson = load('emotions.json');
const au = load('au.json');
const memory = () => { const m = new Map(); return { getItem: (k) => (m.has(k) ? m.get(k) : null), setItem: (k, v) => m.set(k, String(v)), m }; };

test('nothing saved: the standard six, bound to F1..F6', () => {
  const { set, warning } = loadEmotionSet(memory(), emotionsJson, au);
  assert.equal(warning, null);
  assert.deepEqual(Object.keys(set.emotions).sort(), ['anger', 'disgust', 'fear', 'happiness', 'sadness', 'surprise']);
  assert.equal(emotionForKey(set, 'F1'), 'anger');
  assert.equal(emotionForKey(set, 'F9'), null);
});

test('custom emotion saved, reloaded, key stolen from its previous owner', () => {
  const s = memory();
  let set = standardSet(emotionsJson);
  set = defineEmotion(set, 'smirk', { key: 'F3', aus: { AU12: 0.6, AU14: 0 }, balloon: set.emotions.happiness.balloon }, { actionUnits: { ...au.actionUnits, AU14: {} } });
  saveEmotionSet(s, set);
  const back = loadEmotionSet(s, emotionsJson, { actionUnits: { ...au.actionUnits, AU14: {} } }).set;
  assert.equal(emotionForKey(back, 'F3'), 'smirk');
  assert.equal(back.emotions.happiness.key, null, 'happiness lost F3');
  assert.deepEqual(back.emotions.smirk.aus, { AU12: 0.6 }, 'zero weights dropped');
});

test('redefining a standard emotion and resetting it', () => {
  let set = standardSet(emotionsJson);
  set = defineEmotion(set, 'anger', { key: 'F1', aus: { AU4: 0.5 }, balloon: set.emotions.anger.balloon }, au);
  assert.deepEqual(set.emotions.anger.aus, { AU4: 0.5 });
  set = removeEmotion(set, 'anger', emotionsJson);
  assert.deepEqual(set.emotions.anger.aus, emotionsJson.emotions.anger.aus);
  set = defineEmotion(set, 'wink', { key: null, aus: { AU43: 1 }, balloon: set.emotions.anger.balloon }, au);
  set = removeEmotion(set, 'wink', emotionsJson);
  assert.equal(set.emotions.wink, undefined);
});

test('invalid input is refused with the rule; corrupt storage falls back with a warning', () => {
  const set = standardSet(emotionsJson);
  assert.throws(() => defineEmotion(set, '', { key: null, aus: {}, balloon: {} }, au), /emotion name must be 1-32 letters/);
  assert.throws(() => defineEmotion(set, 'x', { key: 'F13', aus: {}, balloon: {} }, au), /key must be one of F1..F12 or null, got "F13"/);
  assert.throws(() => defineEmotion(set, 'x', { key: null, aus: { AU12: 1.5 }, balloon: {} }, au), /AU12 intensity must be within 0..1, got 1.5/);
  assert.throws(() => defineEmotion(set, 'x', { key: null, aus: { AU99: 1 }, balloon: {} }, au), /unknown action unit "AU99"/);
  const s = memory();
  s.setItem(STORAGE_KEYS.EMOTIONS, '{"version":7}');
  const r = loadEmotionSet(s, emotionsJson, au);
  assert.equal(r.warning, 'saved emotions ignored: not a version 1 emotion set');
  assert.ok(r.set.emotions.anger);
});
