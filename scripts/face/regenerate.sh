#!/usr/bin/env bash
# Regenerates every face artefact in dependency order: model + mouth.json, au.json + emotions.json,
# rig fixtures, native reference fields, face.wasm. Contact-sheet references are NOT rewritten here
# (they need a human look): UPDATE_FACE_REFERENCE=1 node --test e2e/face/contact-sheet.test.js
set -euo pipefail
cd "$(dirname "$0")/../.."
node scripts/face/build-face-model.js
node scripts/face/author-au.js
node scripts/face/write-rig-fixtures.js
(cd wasm-dsp && FACE_UPDATE_FIXTURES=1 cargo test --release -p face --quiet)
bash scripts/build-wasm.sh
