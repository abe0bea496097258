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
# Only *.test.js files are tests (test/ also holds helpers and child-process scripts).
mapfile -t unit < <(find test -name '*.test.js' | sort)
mapfile -t e2e < <(find e2e -name '*.test.js' | sort)
run "Node unit tests (test/)" node --test --test-concurrency=2 "${unit[@]}"
run "End-to-end tests (e2e/, headless Chromium)" node --test --test-concurrency=1 --test-timeout=240000 "${e2e[@]}"
echo
if [ $status = 0 ]; then echo "=== all test groups passed"; else echo "=== some test group FAILED"; fi
exit $status
