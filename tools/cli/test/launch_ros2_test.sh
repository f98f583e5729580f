#!/usr/bin/env bash
# pronk launch with ROS 2 YAML launch files: arguments (name:=value, defaults, --show-args),
# include with args, $(dirname)/$(env)/$(var), on_exit: shutdown, a pronk node publishing to an
# executable that echoes it over DDS, failure exits; and the committed launch files parse.
# Usage: launch_ros2_test.sh BIN_DIR SRC_DIR   (run inside tests/netns_run.sh)
set -u
BIN=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
check() {
  if [ "$2" != "$3" ]; then echo "FAIL: $1: expected exit $2, got $3"; cat "$T/o" "$T/e" 2>/dev/null; fail=1;
  else echo "ok: $1"; fi
}
contains() {
  if grep -q -- "$3" "$2"; then echo "ok: $1"; else echo "FAIL: $1: '$3' not in output:"; cat "$2"; fail=1; fi
}

mkdir -p "$T/sub"
cat >"$T/sub/talk.launch.yaml" <<'YAML'
launch:
- arg: {name: topic}
- arg: {name: seq, default: "7"}
- node:
    pkg: pronk
    exec: pronk-topic
    args: "pub $(var topic) pronk_msgs/msg/JointCommand '{seq: $(var seq), mode: 1}' -w 1 --times 50 --rate 10 --timeout 20"
YAML
cat >"$T/main.launch.yaml" <<'YAML'
# echo exits after one message; on_exit: shutdown then stops the publisher.
launch:
- arg: {name: seq, description: "the seq to send"}
- arg: {name: topic, default: /pronk/launch_test}
- set_env: {name: PRONK_LAUNCH_TEST, value: "from set_env"}
- include:
    file: "$(dirname)/sub/talk.launch.yaml"
    arg: [{name: topic, value: "$(var topic)"}, {name: seq, value: "$(var seq)"}]
- executable:
    name: echo
    cmd: "pronk-topic echo $(var topic) -n 1 --timeout 20"
    on_exit: shutdown
- executable:
    name: env
    cmd: "sh -c 'echo dirname=$0 env=$PRONK_LAUNCH_TEST home=$1' $(dirname) $(env PRONK_UNSET_FOR_TEST fallback)"
YAML
"$BIN/pronk" launch "$T/main.launch.yaml" --show-args >"$T/o" 2>"$T/e"; check "--show-args" 0 $?
contains "show-args lists seq" "$T/o" "^'seq':"
contains "show-args description" "$T/o" "the seq to send"
contains "show-args default" "$T/o" "(default: '/pronk/launch_test')"
"$BIN/pronk" launch "$T/main.launch.yaml" >"$T/o" 2>"$T/e"; check "missing required arg" 2 $?
contains "missing arg named" "$T/e" "argument 'seq' has no default"
"$BIN/pronk" launch "$T/main.launch.yaml" seq:=1 sqe:=2 >"$T/o" 2>"$T/e"; check "undeclared arg" 2 $?
contains "undeclared arg named" "$T/e" "argument 'sqe' given but not declared"
"$BIN/pronk" launch "$T/main.launch.yaml" seq:=42 --print >"$T/o" 2>"$T/e"; check "--print" 0 $?
contains "print: include args reach the node" "$T/o" "^pronk-topic: .*/pronk-topic pub /pronk/launch_test pronk_msgs/msg/JointCommand {seq: 42, mode: 1} -w 1"
contains "print: on_exit shown" "$T/o" "^echo: .*(on_exit: shutdown)"

timeout 60 "$BIN/pronk" launch "$T/main.launch.yaml" seq:=42 >"$T/o" 2>"$T/e"; check "launch runs and ends" 0 $?
contains "echo got the value from the include's arg" "$T/o" "^\[echo\] seq: 42\$"
contains "mode too" "$T/o" "^\[echo\] mode: 1\$"
contains "publisher prefixed by its exec" "$T/o" "^\[pronk-topic\] publishing #1"
contains "dirname, set_env, env default" "$T/o" "^\[env\] dirname=$T env=from set_env home=fallback\$"
contains "echo ended the launch" "$T/e" "echo exited with code 0 (required)"
contains "the publisher was stopped" "$T/e" "stopping the others"

# A required process failing: exit 1, the others stopped (not left running).
cat >"$T/fail.launch.yaml" <<'YAML'
launch:
- executable: {name: sleeper, cmd: "sleep 30.25"}
- executable: {name: bad, cmd: "sh -c 'exit 3'", on_exit: shutdown}
YAML
timeout 20 "$BIN/pronk" launch "$T/fail.launch.yaml" >"$T/o" 2>"$T/e"; check "required failure -> exit 1" 1 $?
contains "failure reported" "$T/e" "bad exited with code 3 (required)"
if pgrep -f "sleep 30.25" >/dev/null; then echo "FAIL: sleeper left running"; fail=1; else echo "ok: sleeper stopped"; fi

# The committed launch files parse (and resolve their executables in this build).
cd "$SRC"
for f in learner/launch/continuous_sim.yaml learner/launch/continuous_hw.yaml; do
  PATH="$BIN:$PATH" "$BIN/pronk" launch "$f" --print >"$T/o" 2>"$T/e"; check "$f parses" 0 $?
done
contains "continuous_hw: the learner line" "$T/o" "^learner: .*pronk-learner --continuous --plan planner/examples/elastic_plan.json --h-in out/continuous_h/H.json --iterations 110"
PATH="$BIN:$PATH" "$BIN/pronk" launch scripts/launch/demo.launch.yaml out:=/tmp/x iterations:=3 --print >"$T/o" 2>"$T/e"
check "demo.launch.yaml parses" 0 $?
contains "demo: worker config from out" "$T/o" "^sim_worker_1: .*pronk-sim-node episode --config /tmp/x/configs/default_com.yaml --service /pronk/sim/episode_1\$"
contains "demo: learner script from root" "$T/o" "^learner: .*bash $SRC/scripts/launch/../../scripts/demo_learner.sh /tmp/x 3"
PATH="$BIN:$PATH" "$BIN/pronk" launch scripts/launch/demo_continuous.launch.yaml plan:=p.json h_in:=H.json out:=o --print >"$T/o" 2>"$T/e"
check "demo_continuous.launch.yaml parses" 0 $?
exit $fail
