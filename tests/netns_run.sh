#!/usr/bin/env bash
# Runs a command in a fresh network namespace that has only a loopback
# interface: lo up, multicast enabled on it and 224.0.0.0/4 routed to it, so
# DDS discovery works and no packet can leave the namespace.
set -euo pipefail
if [ "${PRONK_IN_NETNS:-0}" = "1" ]; then exec "$@"; fi
exec unshare -n -- env PRONK_IN_NETNS=1 bash -c '
  set -e
  ip link set lo up
  ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo
  exec "$@"' netns_run "$@"
