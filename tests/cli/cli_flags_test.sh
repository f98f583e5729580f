#!/usr/bin/env bash
# The flags of every pronk executable (pronk/common/cli.hpp, CLI11): --help exits 0 and shows the
# flags; a bad command line exits 2 with "<program>: error: <what>" naming the flag and, for a
# number, the range the flag really accepts; unknown flags and stray arguments are rejected.
# Nothing here reaches DDS: every bad command line is refused before a participant starts.
# Usage: cli_flags_test.sh BIN_DIR SRC_DIR
set -u
BIN=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
# bad EXIT PATTERN PROGRAM ARGS...: PROGRAM ARGS exits EXIT and PATTERN is in its stderr.
bad() {
  local code=$1 pat=$2 prog=$3; shift 3
  "$BIN/$prog" "$@" >"$T/o" 2>"$T/e" </dev/null
  local rc=$?
  if [ "$rc" != "$code" ] || ! grep -q -- "$pat" "$T/e"; then
    echo "FAIL: $prog $* -> rc=$rc (want $code, stderr with '$pat'):"; cat "$T/e"; fail=1
  else
    echo "ok: $prog $* -> $rc: $(head -n 1 "$T/e")"
  fi
}
# help PROGRAM [SUB...] PATTERN: PROGRAM SUB... --help exits 0 and its stdout has PATTERN.
help() {
  local prog=$1 pat=${!#}
  local args=("${@:2:$#-2}")
  "$BIN/$prog" "${args[@]}" --help >"$T/o" 2>"$T/e" </dev/null
  local rc=$?
  if [ "$rc" != 0 ] || ! grep -q -- "$pat" "$T/o"; then
    echo "FAIL: $prog ${args[*]} --help -> rc=$rc (want 0, stdout with '$pat'):"; cat "$T/o" "$T/e"
    fail=1
  else
    echo "ok: $prog ${args[*]} --help"
  fi
}

# --- pronk and its subcommands
help pronk "lifecycle"
help pronk topic "Usage: pronk topic"  # --help after the subcommand is the subcommand's
bad 2 "pronk: error: unknown subcommand 'nope'" pronk nope
bad 2 "pronk: error: SUBCOMMAND is required" pronk
help pronk-lifecycle set "TRANSITION"
bad 2 "pronk lifecycle: error: .*--wait: expected a finite number > 0, got '0'" pronk-lifecycle nodes --wait 0
bad 2 "pronk lifecycle: error: .*--bogus" pronk-lifecycle nodes --bogus
bad 2 "pronk lifecycle: error: .*TRANSITION" pronk-lifecycle set hw_bridge
bad 2 "pronk lifecycle: error: transition id 9 out of range 1..7" pronk-lifecycle set hw_bridge 9
bad 2 "pronk lifecycle: error: unknown subcommand 'nope' (nodes, get, set)" pronk-lifecycle nope
bad 2 "pronk lifecycle: error: .*subcommand" pronk-lifecycle
help pronk-estop "--hold"
bad 2 "pronk estop: error: .*COMMAND: .*stop" pronk-estop stop
bad 2 "pronk estop: error: .*--timeout: expected a finite number > 0, got 'inf'" pronk-estop engage --timeout inf
bad 2 "pronk estop: error: .*--source: must not be empty" pronk-estop engage --source ""
bad 2 "pronk estop: error: .*extra" pronk-estop engage extra
help pronk-service call "YAML"
bad 2 "pronk service: error: .*TYPE is required" pronk-service call /pronk/x
bad 2 "pronk service: error: unknown service type 'x/srv/Nope'" pronk-service call /pronk/x x/srv/Nope
bad 2 "pronk service: error: .*--timeout" pronk-service list --timeout 3
help pronk-node list "--all"
bad 2 "pronk node: error: .*NODE is required" pronk-node info
bad 2 "pronk node: error: .*--wait: expected a finite number > 0, got '-1'" pronk-node list --wait -1
help pronk-topic pub "--qos-durability"
bad 2 "pronk topic: error: .*-n: expected an integer in \[1, 1000000000\], got '1.5'" pronk-topic echo /x -n 1.5
bad 2 "pronk topic: error: .*--qos-reliability: .*sometimes" pronk-topic pub /x pronk_msgs/msg/EStop --qos-reliability sometimes
bad 2 "pronk topic: error: .*--times.*excludes --once\|pronk topic: error: .*--once.*excludes --times" pronk-topic pub /x pronk_msgs/msg/EStop --once --times 2
bad 2 "pronk topic: error: .*--rate: expected a finite number > 0" pronk-topic pub /x pronk_msgs/msg/EStop --rate 0
bad 2 "pronk topic: error: .*--duration" pronk-topic list --duration 2
help pronk-launch "--grace-period-s"
bad 2 "pronk launch: error: .*--grace-period-s: expected a number in (0, 60\], got '61'" pronk-launch x.yaml --grace-period-s 61
bad 2 "pronk launch: error: unexpected argument 'b.yaml'" pronk-launch a.yaml b.yaml
bad 2 "pronk launch: error: .*FILE is required" pronk-launch
help pronk-security generate-artifacts "--policy-files"
bad 2 "pronk security: error: .*DIR is required" pronk-security create-keystore
bad 2 "pronk security: error: invalid enclave name 'pronk'" pronk-security create-enclave "$T/ks" pronk
bad 2 "pronk security: error: .*--governance" pronk-security list-enclaves "$T/ks" --governance g.xml

# --- pronk-plan: planner/test/test_cli.sh; pronk-sim
bad 2 "pronk-sim: error: --duration: expected a number in (0, 3600\], got '4000'" pronk-sim --stand --duration 4000 --out "$T/s"
bad 2 "pronk-sim: error: --stand excludes --plan\|pronk-sim: error: --plan excludes --stand" pronk-sim --stand --plan p.json --duration 1 --out "$T/s"
bad 2 "pronk-sim: error: give exactly one of --plan or --stand" pronk-sim --duration 1 --out "$T/s"
bad 2 "pronk-sim: error: --out is required" pronk-sim --stand --duration 1
help pronk-sim "--no-plot"
help pronk-sim-node realtime "--watchdog-s"
bad 2 "pronk-sim-node: error: unknown subcommand 'fast' (episode, realtime)" pronk-sim-node fast
bad 2 "pronk-sim-node: error: --rate-hz: expected a number in \[100, 5000\], got '50'" pronk-sim-node realtime --rate-hz 50
bad 2 "pronk-sim-node: error: --watchdog-s: expected a number in \[0.001, 1\], got '2'" pronk-sim-node realtime --watchdog-s 2
bad 2 "pronk-sim-node: error: --autostart: later not in" pronk-sim-node realtime --autostart later
bad 2 "pronk-sim-node: error: .*--rtf" pronk-sim-node episode --rtf 2

# --- hw_bridge executables
CAL="$SRC/hw_bridge/config/vcan_4bus.yaml"
help pronk-hw-bridge "--autostart"
bad 2 "pronk-hw-bridge: error: --config is required" pronk-hw-bridge --backend virtual
bad 2 "pronk-hw-bridge: error: --backend: can not in {socketcan,virtual,sim}" pronk-hw-bridge --config "$CAL" --backend can
bad 2 "pronk-hw-bridge: error: --fifo: expected an integer in \[0, 99\], got '100'" pronk-hw-bridge --config "$CAL" --fifo 100
bad 2 "pronk-hw-bridge: error: --diagnostics-rate-Hz: expected a number in \[0.1, 100\], got '0'" pronk-hw-bridge --config "$CAL" --diagnostics-rate-Hz 0
bad 2 "pronk-hw-bridge: error: .*missing.yaml" pronk-hw-bridge --config "$T/missing.yaml"
bad 2 "pronk-can-emulator: error: --reply-dlc: expected an integer in \[6, 8\], got '9'" pronk-can-emulator --config "$CAL" --reply-dlc 9
bad 2 "pronk-can-emulator: error: --config is required" pronk-can-emulator
bad 2 "pronk-hw-vmcheck: error: --rate-Hz: expected a number in \[500, 1000\], got '100'" pronk-hw-vmcheck --config "$CAL" --rate-Hz 100
bad 2 "bench_hw_bridge: error: --buses: expected an integer in \[1, 4\], got '5'" bench_hw_bridge --buses 5

# --- bag tools
help pronk-bag info "BAG"
bad 2 "pronk bag: error: unknown subcommand 'frobnicate' (info)" pronk-bag frobnicate
bad 2 "pronk bag: error: BAG is required" pronk-bag info
bad 2 "pronk record: error: --duration: expected a finite number > 0, got '0'" pronk-record --duration 0
bad 2 "pronk record: error: .*--bogus" pronk-record --bogus
help pronk-replay "--wait-for-subscribers"
bad 2 "pronk replay: error: --rate: expected a number in (0, 1e+09\], got '-1'" pronk-replay b --rate -1
bad 2 "pronk replay: error: --delay: expected a number in \[0, 1e+09\], got 'x'" pronk-replay b --delay x
bad 2 "pronk replay: error: BAG is required" pronk-replay --loop
bad 2 "pronk replay: error: The following argument was not expected: c" pronk-replay b c

# --- pronk foxglove (more in tests/foxglove: foxglove_bad_*)
bad 2 "pronk foxglove: error: --queue-size: expected an integer in \[1, 1000000\], got '0'" pronk-foxglove --queue-size 0
bad 2 "pronk foxglove: error: --stats-s: expected a number in \[0, 86400\], got '-1'" pronk-foxglove --stats-s -1
bad 2 "pronk foxglove: error: .*--bogus" pronk-foxglove --bogus

# --- benchmarks (not tests: their flags only)
bad 2 "bench_dds_latency: error: --repeat: expected an integer in \[1, 100\], got '0'" bench_dds_latency --repeat 0
bad 2 "bench_dds_latency: error: --transport: tcp not in" bench_dds_latency --transport tcp
bad 2 "bench_foxglove: error: --rate: expected a number in (0, 100000\], got '0'" bench_foxglove --rate 0
bad 2 "bench_feedforward_check: error: --repeats: expected an integer in \[1, 100000000\], got 'x'" bench_feedforward_check --repeats x
bad 2 "pronk_record_bench: error: PRONK_RECORD is required" pronk_record_bench
bad 2 "pronk_bag_bench: error: BYTES: expected an integer in \[4, 1073741824\], got '2'" pronk_bag_bench 10 2

# --- the tests/e2e drivers (built with the learner; their ctest runs pass good flags)
if [ -x "$BIN/e2e_episodic" ]; then
  bad 2 "e2e_episodic: error: --plan is required" e2e_episodic --bin "$BIN" --out "$T/work"
  bad 2 "e2e_episodic: error: --iterations: expected an integer in \[1, 10000\], got '0'" e2e_episodic --bin "$BIN" --plan p --out "$T/work" --iterations 0
  bad 2 "e2e_swap: error: --strides: expected an integer in \[2, 100000\], got '1'" e2e_swap --bin "$BIN" --src "$SRC" --work "$T/work" --strides 1
  bad 2 "e2e_worker_loss: error: --sim-config is required" e2e_worker_loss --bin "$BIN" --plan p --config c --out "$T/work"
  bad 2 "e2e_time_origin: error: .*--bogus" e2e_time_origin --bin "$BIN" --src "$SRC" --work "$T/work" --bogus
  [ ! -e "$T/work" ] || { echo "FAIL: an e2e driver touched its work folder on bad flags"; fail=1; }
else
  echo "note: e2e drivers not built (no learner): their rows skipped"
fi

exit $fail
