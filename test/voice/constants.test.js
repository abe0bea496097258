import { test } from 'node:test';
import assert from 'node:assert/strict';
import { statSync } from 'node:fs';
import { voiceModule, WASM } from './helpers.js';
import * as C from '../../protocol/voice-constants.js';

test('JS constants equal the values the wasm core exports', () => {
  const { exports } = new WebAssembly.Instance(voiceModule(), {});
  C.CONSTANT_IDS.forEach((want, id) => {
    assert.equal(exports.voice_constant(id), want, `constant id ${id}`);
  });
  assert.equal(exports.voice_constant(C.CONSTANT_IDS.length), -1, 'unknown id');
  assert.equal(C.RECORD_LEN, 4 + C.MOUTH_LEN + C.CEPSTRUM_LEN);
  assert.deepEqual(C.VOWELS, ['a', 'i', 'u', 'e', 'o', 'closed']);
});

test('worklet module has no imports (instantiable in AudioWorkletGlobalScope) and fits 48 KB', () => {
  const m = voiceModule();
  assert.deepEqual(WebAssembly.Module.imports(m), []);
  const names = WebAssembly.Module.exports(m).map((e) => e.name);
  for (const n of ['memory', 'voice_create', 'voice_push', 'voice_load_weights', 'voice_enroll_finish']) {
    assert.ok(names.includes(n), n);
  }
  // Guard against std/fmt creeping into the worklet module (38.8 KB at opt-level 3, 25.8 KB at
  // opt-level "s"; the target is 32 KB, see docs/benchmarks-voice.md).
  assert.ok(statSync(WASM).size <= 48 * 1024, `${statSync(WASM).size} bytes`);
});
