// The face wasm build computes the same fields as the native build: the Rust test
// (wasm-dsp/face/tests/standard_face.rs, native_reference_fields) checks native output against the
// committed references, and this test checks the wasm output against the same files.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';
import { loadFaceWasm, FaceWasmError } from '../../web/render/face/face-wasm.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const WASM = join(ROOT, 'static/wasm/face.wasm');
const fixture = (name) => {
  const b = readFileSync(join(ROOT, 'test/face/fixtures', name));
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
};

test('static/wasm/face.wasm exists (bash scripts/build-wasm.sh)', () => {
  assert.ok(existsSync(WASM), `${WASM} missing: run bash scripts/build-wasm.sh`);
});

for (const name of ['mouth', 'au']) {
  test(`wasm fields equal the native reference: ${name}`, async () => {
    const wasm = await loadFaceWasm(readFileSync(WASM));
    const fields = wasm.fields(fixture(`${name}-rig.bin`));
    const native = new Float32Array(fixture(`${name}-fields.native.bin`));
    assert.equal(fields.length, native.length);
    let worst = 0;
    let at = -1;
    for (let i = 0; i < native.length; i++) {
      const d = Math.abs(fields[i] - native[i]);
      if (d > worst) { worst = d; at = i; }
    }
    // same Rust code on both targets; 1e-5 mm leaves room for a last-ulp libm difference (atan2)
    assert.ok(worst <= 1e-5, `${name}: wasm differs from native by ${worst} mm at float ${at}`);
    assert.ok(native.some((x) => Math.abs(x) > 1), 'reference is not all zeros');
  });
}

test('wasm reports typed errors with stable codes', async () => {
  const wasm = await loadFaceWasm(readFileSync(WASM));
  assert.throws(() => wasm.fields(new ArrayBuffer(12)), (e) => e instanceof FaceWasmError && e.code === -2
    && e.message === 'face wasm error -2: rig blob must be 88 bytes, got 12');
  const bad = new Uint8Array(fixture('mouth-rig.bin'));
  bad[0] = 0x58;
  assert.throws(() => wasm.fields(bad.buffer), (e) => e.code === -3);
  const v2 = new Uint8Array(fixture('mouth-rig.bin'));
  v2[4] = 2;
  assert.throws(() => wasm.fields(v2.buffer), (e) => e.code === -4 && /version must be 1, got 2/.test(e.message));
});

test('wasm weights: marker vertices have weight 1 on themselves', async () => {
  const wasm = await loadFaceWasm(readFileSync(WASM));
  const model = JSON.parse(readFileSync(join(ROOT, 'static/models/face-model.json'), 'utf8'));
  const { markers, weights } = wasm.weights(fixture('mouth-rig.bin'));
  model.markers.mouth.forEach((mk, i) => {
    assert.equal(markers[mk.vertex * 3], i, mk.name);
    assert.equal(weights[mk.vertex * 3], 1, mk.name);
  });
});
