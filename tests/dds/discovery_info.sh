#!/usr/bin/env bash
# ros_discovery_info read by an independent (Cyclone DDS C) reader: every node of a small pronk
# graph with its publishers, subscriptions and service endpoints, for the Jazzy (16-byte) and
# the Humble (24-byte, PRONK_ROS_DISTRO=humble) Gid; a 16-byte reader must not accept the
# Humble layout. Usage: discovery_info.sh GRAPH_PEER TALKER READER16 READER24 CYCLONE_CONFIG
set -u
PEER=$1; TALKER=$2; R16=$3; R24=$4; CONFIG=$5
export PRONK_LOCALHOST_ONLY=1 CYCLONEDDS_URI=file://$CONFIG
out=$(mktemp); trap 'rm -f "$out"' EXIT
fail=0

expect() {  # expect LINE: the report must contain this exact line
  if ! grep -qxF -- "$1" "$out"; then echo "MISSING: '$1'"; fail=1; fi
}

run_case() {  # run_case DISTRO READER
  PRONK_ROS_DISTRO=$1 "$PEER" & peer=$!
  PRONK_ROS_DISTRO=$1 "$TALKER" 20 & talker=$!
  "$2" 30 /pronk/sim /pronk/learner /pronk/hw_bridge /dds_talker > "$out"
  rc=$?
  kill -TERM $peer $talker; wait $peer $talker
  cat "$out"
  [ $rc -eq 0 ] || { echo "reader failed ($1)"; fail=1; }
  expect "node /pronk/sim"
  expect "  writer rt/pronk/joint_states pronk_msgs::msg::dds_::JointState_"
  expect "  reader rt/pronk/joint_command pronk_msgs::msg::dds_::JointCommand_"
  expect "  reader rq/pronk/sim/episodeRequest pronk_msgs::srv::dds_::Episode_Request_"
  expect "  writer rr/pronk/sim/episodeReply pronk_msgs::srv::dds_::Episode_Response_"
  expect "node /pronk/learner"
  expect "  reader rt/pronk/joint_states pronk_msgs::msg::dds_::JointState_"
  expect "  writer rq/pronk/sim/episodeRequest pronk_msgs::srv::dds_::Episode_Request_"
  expect "  reader rr/pronk/sim/episodeReply pronk_msgs::srv::dds_::Episode_Response_"
  expect "node /pronk/hw_bridge"
  expect "  reader rq/pronk/hw_bridge/change_stateRequest lifecycle_msgs::srv::dds_::ChangeState_Request_"
  expect "  reader rq/pronk/hw_bridge/get_stateRequest lifecycle_msgs::srv::dds_::GetState_Request_"
  expect "node /dds_talker"
  expect "  writer rt/joint_states sensor_msgs::msg::dds_::JointState_"
  expect "  writer rt/pronk/estop pronk_msgs::msg::dds_::EStop_"
  # each node lists exactly its own endpoints: sim 4, learner 3, talker 3
  for n in /pronk/sim:4 /pronk/learner:3 /dds_talker:3; do
    got=$(awk -v n="node ${n%%:*}" '$0==n{f=1;next} /^node |^participant/{f=0} f && /^  (writer|reader) /' "$out" | wc -l)
    [ "$got" -eq "${n##*:}" ] || { echo "node ${n%%:*}: $got endpoints, expected ${n##*:}"; fail=1; }
  done
}

run_case jazzy "$R16"
run_case humble "$R24"

# The Humble layout must not parse as the Jazzy one (the setting really changes the wire).
PRONK_ROS_DISTRO=humble "$PEER" & peer=$!
"$R16" 4 /pronk/sim > "$out" 2>&1; rc=$?
kill -TERM $peer; wait $peer
if [ $rc -eq 0 ]; then echo "a 16-byte reader accepted the 24-byte Gid layout"; fail=1; fi
exit $fail
