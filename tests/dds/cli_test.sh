#!/usr/bin/env bash
# CLI tests: pronk dispatcher, pronk-launch (good and bad files, signals, nothing left running),
# pronk-topic (list / echo / hz against dds_talker, unknown topic, bad name).
# Usage: cli_test.sh BIN_DIR TALKER   (run inside tests/netns_run.sh)
set -u
BIN=$1
TALKER=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
check() {  # check NAME EXPECTED_RC ACTUAL_RC
  if [ "$2" != "$3" ]; then echo "FAIL: $1: expected exit $2, got $3"; fail=1; else echo "ok: $1"; fi
}
contains() {  # contains NAME FILE PATTERN
  if grep -q -- "$3" "$2"; then echo "ok: $1"; else echo "FAIL: $1: '$3' not in output:"; cat "$2"; fail=1; fi
}
# Waits (up to 20 s, ending as soon as the event happens) until `cmd` succeeds.
wait_for() {  # wait_for CMD...
  local i
  for i in $(seq 1 400); do "$@" && return 0; sleep 0.05; done
  return 1
}
count_procs() { [ "$(pgrep -fc -- "$1")" -ge "$2" ]; }  # count_procs MARKER N
no_procs() { ! pgrep -f -- "$1" >/dev/null; }
none_left() {  # none_left NAME MARKER  (processes may take a moment to be reaped)
  if ! wait_for no_procs "$2"; then echo "FAIL: $1: processes left running:"; pgrep -af -- "$2"; fail=1;
    pkill -9 -f -- "$2"; else echo "ok: $1"; fi
}

# --- dispatcher
"$BIN/pronk" --help >"$T/o" 2>&1; check "pronk --help" 0 $?
contains "help lists launch" "$T/o" "launch"
contains "help lists topic" "$T/o" "topic"
"$BIN/pronk" no-such-sub >"$T/o" 2>&1; check "unknown subcommand" 2 $?
contains "unknown subcommand message" "$T/o" "unknown subcommand 'no-such-sub'"
"$BIN/pronk" >"$T/o" 2>&1; check "no subcommand" 2 $?

# --- launch: good file, output prefixed, env and parameters passed
echo "x: 1" >"$T/params.yaml"
cat >"$T/ok.yaml" <<YAML
grace_period_s: 1.0
processes:
  - name: talk
    executable: /bin/sh
    args: ["-c", "echo hello \$FOO \$PRONK_PARAMS_FILE; echo oops >&2"]
    env: {FOO: bar}
    parameters: params.yaml
YAML
"$BIN/pronk" launch "$T/ok.yaml" >"$T/o" 2>"$T/e"; check "launch ok" 0 $?
contains "stdout prefixed, env" "$T/o" "^\[talk\] hello bar $T/params.yaml"
contains "stderr prefixed" "$T/e" "^\[talk\] oops"

# --- launch: required process fails -> 1, non-required sleeper stopped
cat >"$T/fail.yaml" <<YAML
grace_period_s: 1.0
processes:
  - name: bad
    executable: /bin/sh
    args: ["-c", "sleep 0.3; exit 3"]
  - name: idle
    executable: sleep
    args: ["31.41"]
    required: false
YAML
"$BIN/pronk" launch "$T/fail.yaml" >"$T/o" 2>&1; check "required process dies" 1 $?
contains "reports exit code" "$T/o" "bad exited with code 3"
none_left "children stopped after failure" "sleep 31.41"

# --- launch: SIGTERM/SIGINT stop everything, including a child that ignores SIGTERM
cat >"$T/sig.yaml" <<YAML
grace_period_s: 0.5
processes:
  - name: a
    executable: sleep
    args: ["31.42"]
  - name: stubborn
    executable: /bin/sh
    args: ["-c", "trap '' TERM; sleep 31.42 & wait; sleep 31.42"]
YAML
for sig in INT TERM; do
  "$BIN/pronk-launch" "$T/sig.yaml" >"$T/o" 2>&1 &
  pid=$!
  # Signal only once all children run (a: sleep; stubborn: sh, and its sleep after the trap).
  wait_for count_procs "sleep 31.42" 3 || { echo "FAIL: launch did not start its children"; fail=1; }
  kill -$sig $pid
  wait $pid; rc=$?
  [ $sig = INT ] && exp=130 || exp=143
  check "launch stops on SIG$sig" $exp $rc
  none_left "nothing left after SIG$sig" "sleep 31.42"
done

# --- launch: bad files -> exit 2, message names the key, nothing started
touch_cmd="touch $T/started"
bad() {  # bad NAME EXPECTED_MESSAGE  (launch file on stdin)
  cat >"$T/bad.yaml"
  rm -f "$T/started"
  "$BIN/pronk" launch "$T/bad.yaml" >"$T/o" 2>&1; check "bad: $1" 2 $?
  contains "bad: $1 message" "$T/o" "$2"
  if [ -e "$T/started" ]; then echo "FAIL: bad: $1 started a process"; fail=1; fi
}
bad "unknown key" "processes\[1\].argz: unknown key" <<YAML
processes:
  - {name: ok, executable: /bin/sh, args: ["-c", "$touch_cmd"]}
  - {name: typo, executable: sleep, argz: ["1"]}
YAML
bad "missing executable" "processes\[0\].executable: missing required key" <<YAML
processes:
  - {name: x}
YAML
bad "executable not found" "processes\[1\].executable: executable 'no-such-binary-xyz' not found" <<YAML
processes:
  - {name: ok, executable: /bin/sh, args: ["-c", "$touch_cmd"]}
  - {name: y, executable: no-such-binary-xyz}
YAML
bad "duplicate name" "duplicate name 'a'" <<YAML
processes:
  - {name: a, executable: /bin/true}
  - {name: a, executable: /bin/true}
YAML
bad "no processes" "processes: missing required key" <<YAML
grace_period_s: 1
YAML
bad "top-level typo" "proceses: unknown key" <<YAML
proceses: []
YAML
bad "args not a list" "processes\[0\].args: expected a list" <<YAML
processes:
  - {name: a, executable: /bin/true, args: "-x"}
YAML
bad "required not bool" "processes\[0\].required: expected true or false" <<YAML
processes:
  - {name: a, executable: /bin/true, required: maybe}
YAML
bad "invalid yaml" "invalid YAML" <<YAML
processes: [ {name: a
YAML
"$BIN/pronk" launch "$T/does-not-exist.yaml" >"$T/o" 2>&1; check "missing launch file" 2 $?
contains "missing file message" "$T/o" "cannot read file"

# --- topic
"$BIN/pronk" topic echo /pronk/nothing_here --timeout 0.5 >"$T/o" 2>&1; check "echo unknown topic" 2 $?
contains "unknown topic message" "$T/o" "topic '/pronk/nothing_here' not found"
"$BIN/pronk" topic hz /pronk/nothing_here --timeout 0.5 >"$T/o" 2>&1; check "hz unknown topic" 2 $?
"$BIN/pronk" topic echo "/bad//name" >"$T/o" 2>&1; check "echo bad name" 2 $?
contains "bad name message" "$T/o" "invalid name"
"$BIN/pronk" topic frobnicate >"$T/o" 2>&1; check "topic unknown command" 2 $?
"$BIN/pronk" topic echo /pronk/joint_states -n 0 >"$T/o" 2>&1; check "echo bad count" 2 $?
ROS_DOMAIN_ID=999 "$BIN/pronk" topic list >"$T/o" 2>&1; check "topic list bad domain id" 2 $?
contains "domain id message" "$T/o" "ROS_DOMAIN_ID"

"$TALKER" 200 >"$T/talker.log" 2>&1 &
talker=$!
for k in 1 2 3 4 5; do  # a lost discovery packet is resent only at the next heartbeat (3 s)
  "$BIN/pronk" topic list -t --wait 1.5 >"$T/o" 2>&1; rc=$?
  grep -q "/pronk/joint_states \[" "$T/o" && break
done
check "topic list" 0 $rc
contains "list shows joint_states with type" "$T/o" "/pronk/joint_states \[pronk_msgs/msg/JointState\] publishers: 1"
contains "list shows best effort qos" "$T/o" "best_effort/volatile"
"$BIN/pronk" topic echo /pronk/joint_states -n 2 >"$T/o" 2>&1; check "topic echo" 0 $?
contains "echo prints YAML" "$T/o" "^position: \["
contains "echo prints stamp" "$T/o" "^  nanosec: "
[ "$(grep -c '^---$' "$T/o")" = 2 ] && echo "ok: echo -n 2 prints 2 messages" || { echo "FAIL: echo count"; cat "$T/o"; fail=1; }
"$BIN/pronk" topic echo /pronk/estop -n 1 >"$T/o" 2>&1; check "echo latched topic" 0 $?
contains "latched estop received" "$T/o" "source: 'dds_talker'"
"$BIN/pronk" topic hz /pronk/joint_states --duration 2 >"$T/o" 2>&1; check "topic hz" 0 $?
# The talker keeps an absolute 200 Hz schedule; on a loaded machine the received rate still
# varies, so the band only guards units and gross errors (period printed as a rate, ms vs s).
rate=$(grep "average rate" "$T/o" | tail -1 | awk '{print $3}')
window=$(grep -o "window: [0-9]*" "$T/o" | tail -1 | awk '{print $2}')
awk -v r="$rate" -v w="${window:-0}" 'BEGIN { exit !(r > 20 && r < 2000 && w >= 2) }' && echo "ok: hz rate $rate over $window messages" || { echo "FAIL: hz rate '$rate' window '$window'"; cat "$T/o"; fail=1; }
kill -TERM $talker; wait $talker; check "talker clean exit" 0 $?

exit $fail
