#!/usr/bin/env bash
# Every pronk executable honours --ros-args through pronk::services::initCommandLine: a bad ROS
# argument exits 2 naming it (before any participant), and pronk-sim-node's node is /pronk/sim by
# default with its topics unchanged (/pronk/joint_states), /pronk/plant2 with -r __node:=plant2,
# as read from ros_discovery_info by the Cyclone reader.
# Usage: executables_ros_args.sh BIN_DIR READER16 CYCLONE_CONFIG
set -u
BIN=$1; R16=$2; CONFIG=$3
export PRONK_LOCALHOST_ONLY=1 CYCLONEDDS_URI=file://$CONFIG
fail=0
checked=0
for exe in pronk-planner pronk-sim-node pronk-learner pronk-hw-bridge pronk-record pronk-replay \
           pronk-foxglove pronk-topic; do
  [ -x "$BIN/$exe" ] || { echo "$exe: not built, skipped"; continue; }
  err=$("$BIN/$exe" --ros-args --no-such-ros-flag 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 2 ] || ! echo "$err" | grep -q -- "--no-such-ros-flag"; then
    echo "$exe: exit $rc, stderr: $err"; fail=1
  else
    echo "$exe: ok ($err)"
    checked=$((checked + 1))
  fi
done
# optional components (foxglove, bag) may be absent from a build; the core ones may not
[ $checked -ge 4 ] || { echo "only $checked executables checked"; fail=1; }
[ -x "$BIN/pronk-sim-node" ] || { echo "pronk-sim-node missing"; fail=1; }

out=$(mktemp); trap 'rm -f "$out"' EXIT
check_sim() {  # check_sim EXPECTED_NODE [ROS ARGS...]
  local node=$1; shift
  "$BIN/pronk-sim-node" realtime "$@" > /dev/null 2>&1 & sim=$!
  "$R16" 30 "$node" > "$out"; rc=$?
  kill -TERM $sim; wait $sim
  cat "$out"
  [ $rc -eq 0 ] || { echo "node $node not found"; fail=1; }
  grep -qxF "node $node" "$out" || fail=1
  grep -qxF "  writer rt/pronk/joint_states pronk_msgs::msg::dds_::JointState_" "$out" ||
    { echo "$node: /pronk/joint_states writer missing"; fail=1; }
}
if [ -x "$BIN/pronk-sim-node" ]; then
  check_sim /pronk/sim
  check_sim /pronk/plant2 --ros-args -r __node:=plant2
fi
exit $fail
