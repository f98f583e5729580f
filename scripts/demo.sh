#!/usr/bin/env bash
# The end-to-end demo (README Quick start, `make demo`):
#  1. plans the elastic and the stiff stride and the theta_virt sweep (Fig. 4) with `pronk plan`;
#  2. `pronk launch` starts the recorder, the planner service, four sim episode workers, the sim
#     in real-time mode and the learner as separate DDS processes (loopback only); the learner
#     runs 150 episodic fILC iterations per case through the sim workers, then launch stops all;
#  3. replays the recording into `pronk dashboard --png` (frames in out/demo/dashboard/);
#  4. `pronk learn` runs the same episodic cases in-process (plots, tracking files), then learns
#     continuously on flat and on rough terrain;
#  5. when pronk-learner has --continuous: continuous learning as DDS processes (sim real time);
#  6. writes out/demo/report.md (measured numbers beside the thesis' Table III).
# Live view: the demo prints how to watch it with `pronk foxglove` + Foxglove/Lichtblick.
# Progress: one line per iteration / stride / sweep point on the terminal; full logs in logs/.
# Environment: PRONK_DEMO_ITERATIONS (150), PRONK_DEMO_CONTINUOUS_ITERATIONS (110),
# PRONK_DEMO_OUT (out/demo), PRONK_DEMO_CONTINUOUS_DDS (1; 0 skips step 5).
set -euo pipefail
BUILD_DIR=${1:-build}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=$ROOT/$BUILD_DIR/bin
OUT=${PRONK_DEMO_OUT:-$ROOT/out/demo}
ITER=${PRONK_DEMO_ITERATIONS:-150}
CITER=${PRONK_DEMO_CONTINUOUS_ITERATIONS:-110}
export PRONK_LOCALHOST_ONLY=${PRONK_LOCALHOST_ONLY:-1}   # embedded single-machine default
export PATH=$BIN:$PATH

rm -rf "$OUT"
mkdir -p "$OUT"/plans "$OUT"/logs
# Progress: every step prints [k/N] and the elapsed time; the iteration / stride / sweep lines
# inside a step carry their own [k/N elapsed eta] (pronk::Progress).
STEP=0
STEPS=10
if [ "${PRONK_DEMO_CONTINUOUS_DDS:-1}" = 1 ] && pronk-learner --help 2>&1 | grep -q -- "--continuous"; then STEPS=11; fi
step() {
  STEP=$((STEP + 1))
  printf '\n\033[1m[demo %d/%d %s, +%s] %s\033[0m\n' "$STEP" "$STEPS" "$(date +%H:%M:%S)" \
    "$(elapsed $(( $(date +%s) - T0 )))" "$*"
}
elapsed() { printf '%d:%02d' $(( $1 / 60 )) $(( $1 % 60 )); }
T0=$(date +%s)
# How to watch the DDS steps live (launch, continuous over DDS) in Foxglove or Lichtblick.
live_hint() {
  echo "  watch live: in another terminal run"
  echo "    PRONK_LOCALHOST_ONLY=$PRONK_LOCALHOST_ONLY $BIN/pronk foxglove"
  echo "  then open Foxglove or Lichtblick -> Open connection -> Foxglove WebSocket -> ws://localhost:8765"
  echo "  and import the layout $ROOT/tools/foxglove/pronk_layout.json (docs/tools.md, \"Live view\")"
}
# Progress: runs a command with its whole output in LOG and shows the lines matching the ERE
# FILTER on the terminal as they come (one line per iteration / stride / sweep point).
# stdbuf makes the C/C++ programs line-buffer their stdout into the pipe. Returns the command's
# exit code.
run_logged() {
  local log=$1 filter=$2 rc
  shift 2
  set +e
  stdbuf -oL -eL "$@" 2>&1 | tee "$log" | grep --line-buffered -E "$filter" | sed -u 's/^/  /'
  rc=${PIPESTATUS[0]}
  set -e
  return "$rc"
}

step "live view (optional): pronk foxglove"
live_hint

step "planning the elastic and the stiff stride (Ipopt)"
pids=()
for c in elastic stiff; do
  pronk plan --config "$ROOT/planner/config/$c.yaml" --out "$OUT/plans/${c}_plan.json" \
    > "$OUT/logs/plan_$c.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || echo "  a plan failed (see $OUT/logs)"; done
sed 's/^/  /' "$OUT"/logs/plan_*.log

step "theta_virt sweep 5:30:1 (Fig. 4, thesis bounds; cold seeds + continuation chains, see docs/planner.md)"
run_logged "$OUT/logs/sweep.log" '^sweep' \
  pronk plan --sweep 5:30:1 --config "$ROOT/planner/config/elastic.yaml" --out "$OUT/sweep" \
  --jobs 2 || echo "  sweep failed (see $OUT/logs/sweep.log)"

step "pronk launch: recorder, planner service, 4 sim episode workers, sim real-time, learner"
# The episode workers run the plants the learner configs name (learner/config/episodic.yaml:
# sim/config/default.yaml; episodic_stiff.yaml: sim/config/stiff.yaml) with the sagittal state at
# the whole-body CoM (the configs' output_point), two workers per case.
mkdir -p "$OUT/configs"
for c in default stiff; do
  sed 's/^  point: trunk_origin/  point: com/' "$ROOT/sim/config/$c.yaml" > "$OUT/configs/${c}_com.yaml"
  grep -q '^  point: com' "$OUT/configs/${c}_com.yaml" || { echo "demo: cannot set outputs.point in $c.yaml"; exit 1; }
done
# Committed launch file (ROS 2 YAML launch format), arguments on the command line.
LAUNCH_ARGS=("out:=$OUT" "iterations:=$ITER" "root:=$ROOT")
pronk launch "$ROOT/scripts/launch/demo.launch.yaml" "${LAUNCH_ARGS[@]}" --print > "$OUT/logs/launch_plan.txt" 2>&1 \
  || sed 's/^/  /' "$OUT/logs/launch_plan.txt"
echo "  (one line per iteration from the learner; full output of every process in logs/launch.log)"
pronk launch "$ROOT/scripts/launch/demo.launch.yaml" "${LAUNCH_ARGS[@]}" 2>&1 | tee "$OUT/logs/launch.log" \
  | grep --line-buffered -E "^\[learner\]" | grep --line-buffered -vE "^\[learner\] +$" \
  | sed -u -E 's/\[[0-9T:.-]+Z\] \[[A-Z]+\] \[learner\] //; s/status [0-9]+ it [0-9]+: (iteration [0-9]+:)/\1/; s/^/  /' || true
pronk bag info "$OUT/recording" > "$OUT/logs/bag_info.txt" 2>&1 || true
head -n 12 "$OUT/logs/bag_info.txt"

step "dashboard from the recording: pronk replay (x10) -> pronk dashboard --png (pronk_py)"
if [ -x "$BIN/pronk-dashboard" ] && [ -d "$OUT/recording" ]; then
  pronk dashboard --source pronk_py --png "$OUT/dashboard" --frames 4 --period 1.5 --wait 10 \
    --stats "$OUT/dashboard/stats.json" > "$OUT/logs/dashboard.log" 2>&1 &
  dash=$!
  run_logged "$OUT/logs/replay.log" 'published' \
    pronk replay "$OUT/recording" --rate 10 --wait-for-subscribers --delay 0.5 \
    --topics /pronk/reference /pronk/stride_result /pronk/learning_status /pronk/base_state \
    /pronk/joint_states || echo "  replay failed (see $OUT/logs/replay.log)"
  wait "$dash" || echo "  dashboard failed (see $OUT/logs/dashboard.log)"
  sed 's/^/  /' "$OUT/logs/dashboard.log" | tail -n 2
else
  echo "  skipped (no pronk-dashboard or no recording)"
fi

for c in elastic stiff; do
  step "episodic fILC in-process (pronk learn, default config for the plan: plots and tracking files), $c, $ITER iterations"
  run_logged "$OUT/logs/learn_$c.log" '^(H identified|convergence|iter |open loop|fILC after|total wall)' \
    pronk learn --plan "$OUT/plans/${c}_plan.json" --iterations "$ITER" --out "$OUT/learn_$c" \
    || echo "  pronk learn exited non-zero (see $OUT/logs/learn_$c.log)"
done

step "continuous fILC on flat terrain, $CITER strides"
run_logged "$OUT/logs/continuous_flat.log" '^(stride|continuous)' \
  pronk learn --continuous --plan "$OUT/plans/elastic_plan.json" --iterations "$CITER" \
  --terrain flat --out "$OUT/continuous_flat" \
  || echo "  pronk learn --continuous exited non-zero (see $OUT/logs/continuous_flat.log)"

step "continuous fILC on rough terrain (seed 3, 2 cm, learner/config/continuous_rough.yaml), starting from the flat weights"
weights_in=()
[ -f "$OUT/continuous_flat/weights.json" ] && weights_in=(--weights-in "$OUT/continuous_flat/weights.json")
run_logged "$OUT/logs/continuous_rough.log" '^(stride|continuous)' \
  pronk learn --continuous --plan "$OUT/plans/elastic_plan.json" --iterations "$CITER" \
  --terrain rough --seed 3 --amplitude 0.02 "${weights_in[@]}" \
  --config "$ROOT/learner/config/continuous_rough.yaml" --out "$OUT/continuous_rough" \
  || echo "  pronk learn --continuous exited non-zero (see $OUT/logs/continuous_rough.log)"

# Continuous fILC as separate DDS processes (pronk-sim-node realtime streams the robot, pronk-learner
# --continuous learns stride by stride from /pronk/base_state and latches /pronk/feedforward),
# when this build's pronk-learner has the mode. H is identified in simulation first (as the
# thesis did). PRONK_DEMO_CONTINUOUS_DDS=0 skips it.
if [ "${PRONK_DEMO_CONTINUOUS_DDS:-1}" = 1 ] && pronk-learner --help 2>&1 | grep -q -- "--continuous"; then
  step "continuous fILC over DDS: pronk launch (pronk-sim-node realtime + pronk-learner --continuous), $CITER strides"
  echo "  identifying H in simulation first (pronk learn --continuous --iterations 1):"
  run_logged "$OUT/logs/continuous_dds_h.log" '^(H identified|continuous)' \
    pronk learn --continuous --plan "$OUT/plans/elastic_plan.json" --iterations 1 --no-plots --quiet \
    --out "$OUT/continuous_dds_h" || echo "  H identification failed (see $OUT/logs/continuous_dds_h.log)"
  pronk launch "$ROOT/scripts/launch/demo_continuous.launch.yaml" "plan:=$OUT/plans/elastic_plan.json" \
    "h_in:=$OUT/continuous_dds_h/H.json" "iterations:=$CITER" "out:=$OUT/continuous_dds" 2>&1 | tee "$OUT/logs/launch_continuous.log" \
    | grep --line-buffered -E "^\[learner\] (stride|continuous|pronk-learner)" | sed -u 's/^/  /' || true
fi

step "writing report (Table III: measured beside the thesis)"
/usr/bin/python3 "$ROOT/scripts/demo_report.py" "$OUT" "$(( $(date +%s) - T0 ))" --summary
echo "report: $OUT/report.md"
echo "live view next time: $BIN/pronk foxglove (ws://localhost:8765, layout tools/foxglove/pronk_layout.json)"
