#!/usr/bin/env bash
# --ros-args honoured through pronk::services::init, checked from outside with the Cyclone DDS reader
# of ros_discovery_info: __ns, node-specific __node, global and node-specific remaps (topics and
# services), --params-file; a bad ROS argument exits 2 naming it.
# Usage: ros_args.sh GRAPH_PEER TALKER READER16 CYCLONE_CONFIG
set -u
PEER=$1; TALKER=$2; R16=$3; CONFIG=$4
export PRONK_LOCALHOST_ONLY=1 CYCLONEDDS_URI=file://$CONFIG
out=$(mktemp); peer_out=$(mktemp); params=$(mktemp --suffix=.yaml)
trap 'rm -f "$out" "$peer_out" "$params"' EXIT
fail=0
expect() { grep -qxF -- "$1" "$out" || { echo "MISSING: '$1'"; fail=1; }; }

cat > "$params" <<'YAML'
/**:
  ros__parameters:
    rate_hz: 100.0
plant:
  ros__parameters:
    rate_hz: 500.0
YAML

# Default: the three nodes in /pronk (checked in dds_discovery_info); here everything moved.
"$PEER" --ros-args -r __ns:=/robot2 -r sim:__node:=plant -r joint_states:=/joint_states_raw \
    -r learner:sim/episode:=/x/episode --params-file "$params" -- > "$peer_out" & peer=$!
"$TALKER" 20 --ros-args -r /pronk/estop:=/safety/estop -r __node:=talker2 & talker=$!
"$R16" 30 /robot2/plant /robot2/learner /robot2/hw_bridge /talker2 > "$out"; rc=$?
kill -TERM $peer $talker; wait $peer $talker
cat "$out" "$peer_out"
[ $rc -eq 0 ] || { echo "reader did not find the remapped nodes"; fail=1; }
expect "node /robot2/plant"
expect "  writer rt/joint_states_raw pronk_msgs::msg::dds_::JointState_"
expect "  reader rt/robot2/joint_command pronk_msgs::msg::dds_::JointCommand_"
expect "  reader rq/robot2/plant/episodeRequest pronk_msgs::srv::dds_::Episode_Request_"
expect "node /robot2/learner"
expect "  reader rt/joint_states_raw pronk_msgs::msg::dds_::JointState_"
expect "  writer rq/x/episodeRequest pronk_msgs::srv::dds_::Episode_Request_"
expect "node /robot2/hw_bridge"
expect "  reader rq/robot2/hw_bridge/change_stateRequest lifecycle_msgs::srv::dds_::ChangeState_Request_"
expect "node /talker2"
expect "  writer rt/safety/estop pronk_msgs::msg::dds_::EStop_"
expect "  writer rt/pronk/joint_states pronk_msgs::msg::dds_::JointState_"
grep -q "^node /pronk/\|rt/pronk/estop" "$out" && { echo "an old name is still there"; fail=1; }
grep -qxF "dds_graph_peer: /robot2/plant rate_hz 500.0" "$peer_out" || { echo "params-file: plant"; fail=1; }
grep -qxF "dds_graph_peer: /robot2/learner rate_hz 100.0" "$peer_out" || { echo "params-file: /**"; fail=1; }

# Bad ROS arguments: exit 2 with the argument named, nothing started.
for bad in "-r __ns:=relative" "--bogus" "-r a:=" "--params-file /nonexistent.yaml"; do
  err=$("$PEER" --ros-args $bad 2>&1 >/dev/null); rc=$?
  [ $rc -eq 2 ] || { echo "'$bad': exit $rc, expected 2"; fail=1; }
  echo "$err" | grep -qF -- "${bad##* }" || { echo "'$bad': message does not name it: $err"; fail=1; }
done
exit $fail
