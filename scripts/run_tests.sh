#!/usr/bin/env bash
# Runs the whole suite with ctest. DDS tests wrap themselves in a private
# network namespace (tests/netns_run.sh), so nothing leaves this machine.
set -euo pipefail
BUILD_DIR=${1:-build}
cd "$BUILD_DIR"
ctest --output-on-failure -j "$(nproc)" --timeout 900
