#!/usr/bin/env bash
# Runs the whole suite with ctest. DDS tests wrap themselves in a private
# network namespace (tests/netns_run.sh), so nothing leaves this machine.
#
# The build must have been configured with PRONK_REQUIRE_ALL_TESTS=ON (make test does): then
# every test dependency was found at configure time and no test is silently missing.
set -euo pipefail
BUILD_DIR=${1:-build}
if ! grep -q '^PRONK_REQUIRE_ALL_TESTS:BOOL=ON$' "$BUILD_DIR/CMakeCache.txt" 2>/dev/null; then
  echo "run_tests.sh: $BUILD_DIR is not configured with -DPRONK_REQUIRE_ALL_TESTS=ON" >&2
  echo "  (cmake -S . -B $BUILD_DIR -DPRONK_REQUIRE_ALL_TESTS=ON, or use 'make test')" >&2
  exit 2
fi
cd "$BUILD_DIR"
ctest --output-on-failure -j "$(nproc)" --timeout 900
