#!/usr/bin/env bash
# Runs every benchmark executable (build/bin/bench_*) and prints its figures.
set -euo pipefail
BUILD_DIR=${1:-build}
for b in "$BUILD_DIR"/bin/bench_*; do
  [ -x "$b" ] || continue
  echo "=== $(basename "$b")"
  "$b"
done
