#!/usr/bin/env bash
# Installs the test client's npm packages (package-lock.json, exact versions) into
# tests/foxglove/node_modules with `npm ci`, unless node_modules already matches the lock file.
# Called by scripts/install_deps.sh and by the foxglove tests (ctest fixture foxglove_npm).
set -euo pipefail
cd "$(dirname "$0")"
want=$(sha256sum package-lock.json | cut -d' ' -f1)
if [ -f node_modules/.pronk-lock-sha256 ] && [ "$(cat node_modules/.pronk-lock-sha256)" = "$want" ]; then
  exit 0
fi
command -v npm > /dev/null || { echo "npm_setup: npm not found (scripts/install_deps.sh installs nodejs)" >&2; exit 1; }
npm ci --no-audit --no-fund --loglevel=error
echo "$want" > node_modules/.pronk-lock-sha256
echo "npm_setup: installed $(ls node_modules/@foxglove | tr '\n' ' ')in tests/foxglove/node_modules"
