#!/usr/bin/env bash
# Builds the Rust crates in wasm-dsp/ to WebAssembly and copies them to static/wasm/.
# Skips the build when the sources have not changed since the last one (hash stamp),
# unless --force is given. wasm-opt (Debian binaryen) is used when present.
set -euo pipefail
cd "$(dirname "$0")/.."
out=static/wasm
stamp="$out/.build-stamp"
hash=$( (find wasm-dsp -path wasm-dsp/target -prune -o -type f \( -name '*.rs' -o -name '*.toml' -o -name '*.lock' \) -print | LC_ALL=C sort | xargs sha256sum) | sha256sum | cut -d' ' -f1)
if [ "${1:-}" != "--force" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$hash" ]; then
  exit 0
fi
echo "[build-wasm] compiling wasm-dsp crates to wasm32 (release)…"
(cd wasm-dsp && cargo build --quiet --release --target wasm32-unknown-unknown --lib)
mkdir -p "$out"
for crate in voice face; do
  src="wasm-dsp/target/wasm32-unknown-unknown/release/$crate.wasm"
  if command -v wasm-opt >/dev/null 2>&1; then
    wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
      --enable-mutable-globals --enable-multivalue --enable-reference-types --enable-simd \
      "$src" -o "$out/$crate.wasm"
  else
    cp "$src" "$out/$crate.wasm"
  fi
  echo "[build-wasm] $out/$crate.wasm $(stat -c %s "$out/$crate.wasm") bytes"
done
echo "$hash" > "$stamp"
