/**
 * Loader and thin wrapper for the `face` wasm module (static/wasm/face.wasm): raw `extern "C"`
 * exports over linear memory, no glue. Works in the browser and in Node.
 * @module web/render/face/face-wasm
 */

/** Error from the face wasm module, with its stable numeric code (see docs/face-model.md). */
export class FaceWasmError extends Error {
  /**
   * @param {number} code negative error code
   * @param {string} message
   */
  constructor(code, message) {
    super(`face wasm error ${code}: ${message}`);
    this.code = code;
  }
}

/**
 * Instantiates the module.
 * @param {BufferSource|WebAssembly.Module|string|URL} source wasm bytes, a compiled module, or a URL
 *   to fetch (browser)
 * @returns {Promise<FaceWasm>}
 */
export async function loadFaceWasm(source = '/static/wasm/face.wasm') {
  let module;
  if (source instanceof WebAssembly.Module) module = source;
  else if (typeof source === 'string' || source instanceof URL) {
    const res = await fetch(source);
    if (!res.ok) throw new Error(`fetching ${source}: HTTP ${res.status}`);
    module = await WebAssembly.compile(await res.arrayBuffer());
  } else module = await WebAssembly.compile(source);
  const instance = await WebAssembly.instantiate(module, {});
  return new FaceWasm(instance.exports);
}

/** A live face wasm instance. */
export class FaceWasm {
  /** @param {WebAssembly.Exports} exports */
  constructor(exports) {
    this.x = exports;
  }

  #error() {
    const code = this.x.face_last_error_code();
    const cap = 256;
    const p = this.x.face_alloc(cap);
    const len = this.x.face_last_error_message(p, cap);
    const msg = new TextDecoder().decode(new Uint8Array(this.x.memory.buffer, p, Math.min(len, cap)));
    this.x.face_free(p, cap);
    return new FaceWasmError(code, msg);
  }

  #withRig(blob, fn) {
    const bytes = new Uint8Array(blob);
    const p = this.x.face_alloc(bytes.length);
    new Uint8Array(this.x.memory.buffer, p, bytes.length).set(bytes);
    const rig = this.x.face_rig_new(p, bytes.length);
    this.x.face_free(p, bytes.length);
    if (rig === 0) throw this.#error();
    try {
      return fn(rig);
    } finally {
      this.x.face_rig_free(rig);
    }
  }

  /**
   * Computes every channel's displacement field.
   * @param {ArrayBuffer} blob a rig blob (see rig-blob.js)
   * @returns {Float32Array} `channels x vertices x 3` (mm), channel-major
   * @throws {FaceWasmError}
   */
  fields(blob) {
    return this.#withRig(blob, (rig) => {
      const len = this.x.face_rig_channel_count(rig) * this.x.face_rig_vertex_count(rig) * 3;
      const p = this.x.face_alloc(len * 4);
      try {
        const rc = this.x.face_rig_fields(rig, p, len);
        if (rc !== 0) throw this.#error();
        // re-create the view after the call: memory may have grown
        return new Float32Array(this.x.memory.buffer, p, len).slice();
      } finally {
        this.x.face_free(p, len * 4);
      }
    });
  }

  /**
   * Per-vertex interpolation weights.
   * @param {ArrayBuffer} blob
   * @returns {{markers: Uint32Array, weights: Float32Array}} `vertices x 3` each
   * @throws {FaceWasmError}
   */
  weights(blob) {
    return this.#withRig(blob, (rig) => {
      const len = this.x.face_rig_vertex_count(rig) * 3;
      const pm = this.x.face_alloc(len * 4);
      const pw = this.x.face_alloc(len * 4);
      try {
        const rc = this.x.face_rig_weights(rig, pm, pw, len);
        if (rc !== 0) throw this.#error();
        return {
          markers: new Uint32Array(this.x.memory.buffer, pm, len).slice(),
          weights: new Float32Array(this.x.memory.buffer, pw, len).slice(),
        };
      } finally {
        this.x.face_free(pm, len * 4);
        this.x.face_free(pw, len * 4);
      }
    });
  }
}
