#!/usr/bin/env bash
# ROS_AUTOMATIC_DISCOVERY_RANGE beside ROS_LOCALHOST_ONLY: OFF discovers no other process,
# LOCALHOST gives the loopback-only transports, SUBNET wins over ROS_LOCALHOST_ONLY=1,
# a bad value exits 2 naming the variable. Usage: discovery_range.sh TALKER LISTEN
set -u
TALKER=$1; LISTEN=$2
unset PRONK_LOCALHOST_ONLY ROS_LOCALHOST_ONLY ROS_AUTOMATIC_DISCOVERY_RANGE
fail=0
case_() {  # case_ "ENV..." EXPECTED_RC EXPECTED_LOCALHOST TIMEOUT
  local envs=$1 want_rc=$2 want_lo=$3 t=$4
  env $envs "$TALKER" 20 & talker=$!
  out=$(env $envs "$LISTEN" "$t" 2>&1); rc=$?
  kill -TERM $talker; wait $talker
  echo "[$envs] rc $rc: $out"
  [ "$rc" -eq "$want_rc" ] || { echo "  expected exit $want_rc"; fail=1; }
  if [ -n "$want_lo" ]; then
    echo "$out" | grep -qx "dds_listen: localhost_only $want_lo" || { echo "  expected localhost_only $want_lo"; fail=1; }
  fi
}
case_ "ROS_AUTOMATIC_DISCOVERY_RANGE=OFF" 1 0 3
case_ "ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST" 0 1 15
case_ "ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET ROS_LOCALHOST_ONLY=1" 0 0 15
case_ "ROS_LOCALHOST_ONLY=1" 0 1 15
case_ "ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT" 0 0 15
# PRONK_LOCALHOST_ONLY=1 (pronk's test safety switch) wins over SUBNET
case_ "ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET PRONK_LOCALHOST_ONLY=1" 0 1 15
out=$(ROS_AUTOMATIC_DISCOVERY_RANGE=localhost "$LISTEN" 1 2>&1); rc=$?
echo "bad value: rc $rc: $out"
[ $rc -eq 2 ] && echo "$out" | grep -q "ROS_AUTOMATIC_DISCOVERY_RANGE" || { echo "  bad value not rejected"; fail=1; }
exit $fail
