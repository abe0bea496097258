#!/usr/bin/env bash
# Runs every test: Rust unit tests, Node unit tests, then the headless-browser e2e suite.
# Called by `npm test` after scripts/setup.sh --test.
set -uo pipefail
cd "$(dirname "$0")/.."
status=0
run() {
  echo
  echo "=== $1"
  shift
  "$@" || { echo "=== FAILED: $*"; status=1; }
}
run "Rust unit tests (wasm-dsp)" bash -c 'cd wasm-dsp && cargo test --release --workspace --quiet'
run "Node unit tests (test/)" node --test --test-concurrency=2 test/
run "End-to-end tests (e2e/, headless Chromium)" node --test --test-concurrency=1 --test-timeout=240000 e2e/
exit $status
