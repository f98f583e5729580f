#!/usr/bin/env bash
# Cyclone DDS (loopback-only config) receives JointState from a pronk publisher that runs in
# loopback-only mode (PRONK_LOCALHOST_ONLY=1), then
# sensor_msgs/JointState on /joint_states. Usage: cyclone_interop.sh TALKER CYCLONE_SUB CONFIG
set -u
TALKER=$1; SUB=$2; CONFIG=$3
PRONK_LOCALHOST_ONLY=1 "$TALKER" 200 &
talker=$!
CYCLONEDDS_URI=file://$CONFIG "$SUB" 5 20
rc=$?
# ROS 2 tools' /joint_states (sensor_msgs/msg/JointState), as rviz2 / robot_state_publisher read it
if [ $rc -eq 0 ]; then
  CYCLONEDDS_URI=file://$CONFIG "$SUB" --joint-states /joint_states 5 20
  rc=$?
fi
kill -TERM $talker
wait $talker
exit $rc
