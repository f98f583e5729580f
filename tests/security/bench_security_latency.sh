#!/usr/bin/env bash
# Latency cost of DDS-Security on the 1 kHz joint-state stream: bench_dds_latency without
# security, with pronk's governance (config/security/governance.xml: states submessages signed,
# payload encrypted) and with sros2's default governance (RTPS messages signed too). Run it in
# a network namespace: tests/netns_run.sh tests/security/bench_security_latency.sh BIN_DIR SRC [S]
# Keys go to a temporary directory that is removed afterwards. Prints each bench table and the
# CPU time (user + sys of both processes) of each run.
set -eu
BIN=$1; SRC=$2; DURATION=${3:-10}
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
"$BIN/pronk-security" generate-artifacts -k "$TMP/pronk" --governance "$SRC/config/security/governance.xml" \
  -e /pronk/bench >/dev/null
"$BIN/pronk-security" generate-artifacts -k "$TMP/sros2" -e /pronk/bench >/dev/null
TIMEFORMAT='cpu: %U s user + %S s sys over %R s wall'
run() {
  echo "### $1"
  shift
  time "$@" "$BIN/bench_dds_latency" --duration "$DURATION" --best-effort
}
run "no security" env
for ks in pronk sros2; do
  run "DDS-Security, $ks governance" env ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce \
    ROS_SECURITY_KEYSTORE="$TMP/$ks" ROS_SECURITY_ENCLAVE_OVERRIDE=/pronk/bench
done
