#!/usr/bin/env bash
# A node's parameters and options (docs/runtime.md "Parameters"): --print-config of every plant /
# planner node prints YAML that loads again (its provenance lines are comments), and nothing
# given to a node is ignored: a key it does not know is exit 2 naming the key. Runs inside a
# network namespace; every node here stops at --print-config or at a refused argument, so nothing
# waits for discovery.
# Usage: node_params_test.sh BIN_DIR SRC_DIR
set -u
BIN=$1
SRC=$2
export PRONK_DATA_DIR="$SRC"
unset PRONK_PARAMS_FILE
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/expect.sh"  # run, has, same
CAL="$SRC/hw_bridge/config/vcan_4bus.yaml"

# --- pronk-planner --print-config: a parameters file of node planner (file + -p + flags)
run 0 "max_cache_entries: 64" pronk-planner --print-config
run 0 "max_cache_entries: 8" pronk-planner --print-config --timeout-s 30 --preload stiff --ros-args -p max_cache_entries:=8
cp "$T/o" "$T/planner.yaml"
grep -q "solve_timeout_s: 30" "$T/planner.yaml" && grep -q "preload: stiff" "$T/planner.yaml" \
  || { echo "FAIL: flags missing from the planner's resolved parameters"; cat "$T/planner.yaml"; fail=1; }
grep -q "^#   --timeout-s 30" "$T/planner.yaml" || { echo "FAIL: the flag is not in the header"; fail=1; }
run 0 "planner:" pronk-planner --params "$T/planner.yaml" --print-config  # loads again, unchanged
same "$T/planner.yaml" "$T/o"
PRONK_PARAMS_FILE="$T/planner.yaml" run 0 "preload: stiff" pronk-planner --print-config
run 2 "unknown key max_cach " pronk-planner --print-config --ros-args -p max_cach:=8
printf 'planner:\n  ros__parameters:\n    solve_timeout_s: 0\n' >"$T/bad_planner.yaml"
run 2 "planner.ros__parameters.solve_timeout_s: expected a number in" pronk-planner --params "$T/bad_planner.yaml" --print-config
run 2 "default_case: no readable" pronk-planner --print-config --default-case nosuchcase

# --- the plant nodes' --print-config with overrides: the output is a config that loads again
run 0 "friction_mu: 0.55" pronk-sim-node realtime --print-config --set contact.friction_mu=0.55 --set terrain.type=rough
cp "$T/o" "$T/sim.yaml"
run 0 "friction_mu: 0.55" pronk-sim-node realtime --config "$T/sim.yaml" --print-config
same "$T/sim.yaml" "$T/o"
run 0 "bus0: vcan8" pronk-hw-bridge --config "$CAL" --print-config --set buses.bus0=vcan8 --set safety.max_temperature_C=70
cp "$T/o" "$T/hw.yaml"
run 0 "bus0: vcan8" pronk-hw-bridge --config "$T/hw.yaml" --print-config
same "$T/hw.yaml" "$T/o"

# --- node options as parameters (flat names beside the config's key paths); the flags win
printf 'sim:\n  ros__parameters:\n    rate_hz: 1000\n    watchdog_s: 0.2\n    contact.friction_mu: 0.55\n' >"$T/simopt.params.yaml"
run 0 "node options (parameters, then flags): {rtf: 1, rate_hz: 1000, duration_s: 0, watchdog_s: 0.2," pronk-sim-node realtime --print-config --ros-args --params-file "$T/simopt.params.yaml"
grep -q "friction_mu: 0.55" "$T/o" || { echo "FAIL: the config key beside the options was lost"; fail=1; }
run 0 "rate_hz: 2000, duration_s: 0, watchdog_s: 0.2," pronk-sim-node realtime --print-config --rate-hz 2000 --ros-args --params-file "$T/simopt.params.yaml"
run 2 "pronk-sim-node: error: config error: rate_hz: expected a number in \[100, 5000\], got 50" pronk-sim-node realtime --print-config --ros-args -p rate_hz:=50
run 2 "pronk-sim-node: error: --rate-hz: expected a number in \[100, 5000\], got '50'" pronk-sim-node realtime --rate-hz 50
run 2 "unknown key rate_hz" pronk-sim-node episode --print-config --ros-args -r __node:=sim_episode -p rate_hz:=1000  # episode mode: no such option
printf 'hw_bridge:\n  ros__parameters:\n    fifo_priority: 20\n    backend: virtual\n    buses: {bus0: vcan7}\n' >"$T/hwopt.params.yaml"
run 0 "backend: virtual, .*fifo_priority: 20, cpu: -1" pronk-hw-bridge --config "$CAL" --print-config --ros-args --params-file "$T/hwopt.params.yaml"
grep -q "bus0: vcan7" "$T/o" || { echo "FAIL: the calibration key beside the options was lost"; fail=1; }
run 0 "backend: socketcan, .*fifo_priority: 30, cpu: 1" pronk-hw-bridge --config "$CAL" --print-config --backend socketcan --fifo 30 --cpu 1 --ros-args --params-file "$T/hwopt.params.yaml"
run 2 "pronk-hw-bridge: error: config error: fifo_priority: expected an integer in \[0, 99\], got 100" pronk-hw-bridge --config "$CAL" --print-config --ros-args -p fifo_priority:=100
run 2 "backend: expected one of {socketcan, virtual, sim}, got 'can'" pronk-hw-bridge --config "$CAL" --print-config --ros-args -p backend:=can
run 2 "unknown key fifo " pronk-hw-bridge --config "$CAL" --print-config --ros-args -p fifo:=10

# --- pronk topic has no parameters (node pronk_topic_<pid>): -p and a "/**" section are refused,
# a section of another node is not its business; a flag of another subcommand is named with it
printf '/**:\n  ros__parameters: {use_sim_time: false}\n' >"$T/all.params.yaml"
printf 'sim:\n  ros__parameters: {rate_hz: 500}\n' >"$T/sim.params.yaml"
run 2 "pronk topic: error: .*-p x: node pronk_topic_[0-9]* has no parameters" pronk-topic list --wait 0.1 --ros-args -p x:=1
run 2 "pronk topic: error: .*node pronk_topic_[0-9]* has no parameters, but the file sets use_sim_time" pronk-topic list --wait 0.1 --ros-args --params-file "$T/all.params.yaml"
PRONK_PARAMS_FILE="$T/all.params.yaml" run 2 "has no parameters, but the file sets use_sim_time" pronk-topic echo /pronk/x --timeout 0.1
printf 'mytopic:\n  ros__parameters: {x: 1}\n' >"$T/mytopic.params.yaml"
run 2 "node mytopic has no parameters" pronk-topic list --wait 0.1 --ros-args -r __node:=mytopic --params-file "$T/mytopic.params.yaml"
run 0 "" pronk-topic list --wait 0.1 --ros-args --params-file "$T/sim.params.yaml"
run 2 "pronk topic: error: --rate: not a flag of \`pronk topic echo\` (a flag of: pub)" pronk-topic echo /pronk/x --rate 5
run 2 "pronk topic: error: --timeout: not a flag of \`pronk topic list\` (a flag of: echo, hz, pub)" pronk-topic list --timeout 1
run 2 "pronk record: error: --once: not a flag of \`pronk record\` (see --help)" pronk-record --once

exit $fail
