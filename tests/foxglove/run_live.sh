#!/usr/bin/env bash
# Live test of `pronk foxglove`: starts `pronk-sim-node realtime` (500 Hz) and `pronk foxglove`,
# then runs the Node.js client (foxglove_client.js MODE). Run inside tests/netns_run.sh.
#   [SIM_ARGS="--rtf 0.5"] run_live.sh BIN_DIR MODE [pronk-foxglove args...]
set -euo pipefail
BIN=$1 MODE=$2
shift 2
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  echo "--- pronk foxglove log"; cat "$WORK/foxglove.log" || true
  echo "--- sim log"; tail -5 "$WORK/sim.log" || true
  rm -rf "$WORK"
}
trap cleanup EXIT
"$HERE/npm_setup.sh" > /dev/null
"$BIN/pronk-sim-node" realtime --rate-hz 500 --duration 120 ${SIM_ARGS:-} > "$WORK/sim.log" 2>&1 &
pids+=($!)
"$BIN/pronk" foxglove --port 8765 "$@" > "$WORK/foxglove.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q "listening on" "$WORK/foxglove.log" && break; sleep 0.1; done
grep -q "listening on ws://127.0.0.1:8765" "$WORK/foxglove.log"
NODE_PATH="$HERE/node_modules" node "$HERE/foxglove_client.js" "$MODE" ws://127.0.0.1:8765
if [ "$MODE" = publish ]; then
  # The sim's own count: exactly the 5 non-finite commands the client published were rejected.
  kill -INT "${pids[0]}"
  wait "${pids[0]}" || true
  grep -q "rejected commands 5," "$WORK/sim.log" && echo "ok   sim rejected exactly the 5 non-finite commands" \
    || { echo "FAIL sim log does not report 5 rejected commands"; exit 1; }
fi
