#!/usr/bin/env node
/**
 * Writes the rig blobs of the standard face used by the Rust tests and the wasm-vs-native Node test:
 *   test/face/fixtures/mouth-rig.bin  (13 mouth-parameter channels, 40 mouth markers)
 *   test/face/fixtures/au-rig.bin     (Action Unit channels from static/models/au.json, 48 markers)
 * Usage: node scripts/face/write-rig-fixtures.js
 * @module scripts/face/write-rig-fixtures
 */
import { readFileSync, writeFileSync, existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { buildRigBlob, mouthChannels, auChannels } from '../../protocol/rig-blob.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const model = JSON.parse(readFileSync(join(ROOT, 'static/models/face-model.json'), 'utf8'));
const out = join(ROOT, 'test/face/fixtures');
const mouth = mouthChannels(model);
writeFileSync(join(out, 'mouth-rig.bin'), new Uint8Array(buildRigBlob({ model, ...mouth })));
console.log(`[face] wrote test/face/fixtures/mouth-rig.bin (${mouth.names.length} channels)`);
const auPath = join(ROOT, 'static/models/au.json');
if (existsSync(auPath)) {
  const au = auChannels(model, JSON.parse(readFileSync(auPath, 'utf8')));
  writeFileSync(join(out, 'au-rig.bin'), new Uint8Array(buildRigBlob({ model, ...au })));
  console.log(`[face] wrote test/face/fixtures/au-rig.bin (${au.names.length} channels)`);
}
