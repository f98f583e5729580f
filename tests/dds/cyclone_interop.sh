#!/usr/bin/env bash
# Cyclone DDS (loopback-only config) receives JointState from a pronk publisher that runs in
# loopback-only mode (PRONK_LOCALHOST_ONLY=1). Usage: cyclone_interop.sh TALKER CYCLONE_SUB CONFIG
set -u
TALKER=$1; SUB=$2; CONFIG=$3
PRONK_LOCALHOST_ONLY=1 "$TALKER" 200 &
talker=$!
CYCLONEDDS_URI=file://$CONFIG "$SUB" 5 20
rc=$?
kill -TERM $talker
wait $talker
exit $rc
