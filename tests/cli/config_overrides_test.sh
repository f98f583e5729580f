#!/usr/bin/env bash
# Configs through their field lists (pronk/common/archive_yaml.hpp, docs/architecture.md
# "Configs"): `--set key.path=value` on every executable that takes a config (a bad key or value
# is exit 2 naming the key path), the resolved config written beside the outputs (and loadable
# again), and ROS parameters: every DDS node honours the parameters file / -p it is given (the
# config's key paths) or refuses it with exit 2. Runs inside a network namespace: nothing here
# needs discovery, the nodes are stopped by --print-config or a refused configuration.
# Usage: config_overrides_test.sh BIN_DIR SRC_DIR
set -u
BIN=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
. "$(dirname "$0")/expect.sh"  # run, has, same

CFG="$SRC/planner/config"
SIMCFG="$SRC/sim/config/default.yaml"
CAL="$SRC/hw_bridge/config/vcan_4bus.yaml"
PLAN="$SRC/planner/examples/elastic_plan.json"

# --- pronk-plan: --set through the case's field list; plan.resolved.yaml beside the plan
run 2 "pronk-plan: error: config error: solver.max_iter: expected an integer in \[1, 100000\], got 0" pronk-plan --config "$CFG/stiff.yaml" --out "$T/p.json" --set solver.max_iter=0
run 2 "unknown key solver.max_itr (solver has: tol, constr_viol_tol" pronk-plan --config "$CFG/stiff.yaml" --out "$T/p.json" --set solver.max_itr=5
run 2 "expected key.path=value" pronk-plan --config "$CFG/stiff.yaml" --out "$T/p.json" --set solver
[ ! -e "$T/p.json" ] || { echo "FAIL: a refused --set wrote a plan"; fail=1; }
run 0 "" pronk-plan --config "$CFG/stiff.yaml" --out "$T/p.json" --set solver.print_level=0 --set bounds.tau_max_Nm[0]=47.5
has "$T/p.resolved.yaml" "tau_max_Nm: \[47.5, 71.1, 47.4, 71.1\]"
has "$T/p.resolved.yaml" "--set bounds.tau_max_Nm\[0\]=47.5"
run 0 "" pronk-plan --config "$T/p.resolved.yaml" --out "$T/q.json"  # the resolved case loads
same "$T/p.resolved.yaml" "$T/q.resolved.yaml"  # re-resolving the resolved case keeps it

# --- pronk-sim: --set; DIR/config.resolved.yaml
run 2 "pronk-sim: error: config error: contact.friction_mu: expected a number in \[0, 5\], got -1" pronk-sim --stand --duration 0.05 --out "$T/s" --set contact.friction_mu=-1
[ ! -e "$T/s" ] || { echo "FAIL: a refused --set created the output folder"; fail=1; }
run 0 "" pronk-sim --stand --duration 0.05 --no-plot --out "$T/s" --set contact.friction_mu=0.6 --set terrain.type=rough
has "$T/s/config.resolved.yaml" "friction_mu: 0.6"
has "$T/s/config.resolved.yaml" "type: rough"
run 0 "" pronk-sim --config "$T/s/config.resolved.yaml" --stand --duration 0.05 --no-plot --out "$T/s2"
same "$T/s/config.resolved.yaml" "$T/s2/config.resolved.yaml"

# --- pronk-learn: --set filc.* / sim.*; config.resolved.yaml + sim_config.resolved.yaml
run 2 "filc.variance_s2: expected a number in \[1e-08, 10\], got 0" pronk-learn --plan "$PLAN" --out "$T/l" --iterations 1 --set filc.variance_s2=0
run 2 "unknown key sim.contact.bogus\|unknown key contact.bogus" pronk-learn --plan "$PLAN" --out "$T/l" --iterations 1 --set sim.contact.bogus=1
[ ! -e "$T/l" ] || { echo "FAIL: a refused --set created the learner's output folder"; fail=1; }

# --- pronk-sim-node: ROS parameters (node sim) = the plant config's key paths; --set after them
cat >"$T/sim.params.yaml" <<'YAML'
sim:
  ros__parameters:
    contact:
      friction_mu: 0.55
    terrain.type: rough
YAML
PRONK_PARAMS_FILE="$T/sim.params.yaml" run 0 "friction_mu: 0.55" pronk-sim-node realtime --print-config
has "$T/o" "type: rough"
run 0 "friction_mu: 0.7" pronk-sim-node realtime --print-config --ros-args --params-file "$T/sim.params.yaml" -p contact.friction_mu:=0.7
run 0 "friction_mu: 0.65" pronk-sim-node realtime --print-config --set contact.friction_mu=0.65 --ros-args --params-file "$T/sim.params.yaml"
run 0 "friction_mu: 0.8" pronk-sim-node episode --print-config --ros-args --params-file "$T/sim.params.yaml"  # node sim_episode: no section
printf 'sim:\n  ros__parameters:\n    rate_hzz: 500\n' >"$T/bad.params.yaml"
run 2 "unknown key rate_hzz" pronk-sim-node realtime --ros-args --params-file "$T/bad.params.yaml"
run 2 "contact.friction_mu: expected a number in \[0, 5\], got 9" pronk-sim-node realtime --ros-args -p contact.friction_mu:=9

# --- pronk-hw-bridge: ROS parameters (node hw_bridge) = the calibration's key paths
printf 'hw_bridge:\n  ros__parameters:\n    buses: {bus0: vcan7}\n    safety.max_temperature_C: 70\n' >"$T/hw.params.yaml"
run 0 "bus0: vcan7" pronk-hw-bridge --config "$CAL" --print-config --ros-args --params-file "$T/hw.params.yaml"
has "$T/o" "max_temperature_C: 70"
run 0 "bus0: vcan8" pronk-hw-bridge --config "$CAL" --print-config --set buses.bus0=vcan8 --ros-args --params-file "$T/hw.params.yaml"
run 2 "pronk-hw-bridge: error: config error: safety.max_temperature_C: expected a number in \[0, 150\], got 200" pronk-hw-bridge --config "$CAL" --set safety.max_temperature_C=200
run 2 "unknown key loop.rate" pronk-hw-bridge --config "$CAL" --ros-args -p loop.rate:=500

# --- pronk-learner: ROS parameters (node learner) = filc.* / sim.* key paths
printf 'learner:\n  ros__parameters:\n    filc.q: -1\n' >"$T/learner.params.yaml"
run 2 "filc.q: expected a number in \[1e-12, 1000000000000\], got -1" pronk-learner --plan "$PLAN" --iterations 1 --out "$T/dl" --ros-args --params-file "$T/learner.params.yaml"
run 2 "filc.q: expected a number" pronk-learner --plan "$PLAN" --iterations 1 --out "$T/dl" --set filc.q=0
[ ! -e "$T/dl" ] || { echo "FAIL: a refused parameter created the learner node's output folder"; fail=1; }

# --- pronk-planner: -p uses the parameter file's names
run 2 "max_cache_entries: expected an integer in \[1, 100000\], got 0" pronk-planner --ros-args -p max_cache_entries:=0

# --- nodes without parameters refuse them instead of ignoring them
printf 'pronk_record:\n  ros__parameters: {x: 1}\npronk_replay:\n  ros__parameters: {x: 1}\npronk_foxglove:\n  ros__parameters: {x: 1}\n' >"$T/tools.params.yaml"
run 2 "pronk record: error: .*node pronk_record has no parameters" pronk-record -o "$T/bag" --ros-args --params-file "$T/tools.params.yaml"
run 2 "pronk replay: error: .*node pronk_replay has no parameters" pronk-replay "$T/bag" --ros-args --params-file "$T/tools.params.yaml"
run 2 "pronk foxglove: error: .*node pronk_foxglove has no parameters" pronk-foxglove --ros-args --params-file "$T/tools.params.yaml"
run 2 "pronk foxglove: error: .*-p x: node pronk_foxglove has no parameters" pronk-foxglove --ros-args -p x:=1

exit $fail
