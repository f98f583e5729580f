#!/usr/bin/env bash
# Operator tools without ROS 2 against a live pronk-hw-bridge (virtual drives):
# pronk lifecycle nodes/get/set, pronk service list/call, pronk estop engage/release (the bridge
# goes to damping = mode fault with the e-stop flag, and back), pronk topic pub (--once, --times,
# YAML errors), each with its failure exits.
# Usage: operator_tools_test.sh BIN_DIR SRC_DIR   (run inside tests/netns_run.sh)
set -u
BIN=$1
SRC=$2
T=$(mktemp -d)
BR=""
cleanup() { [ -n "$BR" ] && kill -INT "$BR" 2>/dev/null && wait "$BR" 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
fail=0
check() {  # check NAME EXPECTED_RC ACTUAL_RC
  if [ "$2" != "$3" ]; then echo "FAIL: $1: expected exit $2, got $3"; cat "$T/o" "$T/e" 2>/dev/null; fail=1;
  else echo "ok: $1"; fi
}
contains() {  # contains NAME FILE PATTERN
  if grep -q -- "$3" "$2"; then echo "ok: $1"; else echo "FAIL: $1: '$3' not in output:"; cat "$2"; fail=1; fi
}
# diag KEY VALUE: the bridge's next /pronk/diagnostics sample has values[KEY] == VALUE
diag() {
  "$BIN/pronk" topic echo /pronk/diagnostics -n 1 --timeout 5 >"$T/d" 2>/dev/null || return 1
  grep -A1 -- "key: '$1'\$" "$T/d" | grep -q -- "value: '$2'\$"
}
# diag_bit KEY BIT: values[KEY] (a decimal bitmask) has BIT set
diag_bit() {
  "$BIN/pronk" topic echo /pronk/diagnostics -n 1 --timeout 5 >"$T/d" 2>/dev/null || return 1
  local v
  v=$(grep -A1 -- "key: '$1'\$" "$T/d" | sed -n "s/.*value: '\([0-9]*\)'\$/\1/p")
  [ -n "$v" ] && [ $(( v & $2 )) -ne 0 ]
}
wait_diag() {  # wait_diag NAME KEY VALUE (up to ~20 s)
  local i
  for i in $(seq 1 20); do diag "$2" "$3" && { echo "ok: $1"; return 0; }; sleep 0.2; done
  echo "FAIL: $1: diagnostics never had $2 = $3; last sample:"; cat "$T/d"; fail=1
}

# until_out PATTERN CMD...: rerun CMD (up to 5 times) until its stdout ($T/o) matches PATTERN.
# Discovery over reliable DDS endpoints recovers a lost packet only at the next heartbeat (3 s), so
# on a loaded machine one --wait window can end before a remote node's state arrives.
until_out() {
  local pat=$1 k; shift
  for k in 1 2 3 4 5; do "$@" >"$T/o" 2>"$T/e"; rc=$?; grep -q -- "$pat" "$T/o" && return 0; done
  return 0
}

"$BIN/pronk" --help >"$T/o" 2>&1
for s in lifecycle estop service topic; do contains "pronk --help lists $s" "$T/o" "  $s\$"; done

# No plant yet: estop and lifecycle must fail, not hang.
"$BIN/pronk" estop engage --timeout 1 >"$T/o" 2>"$T/e"; check "estop without plant" 1 $?
contains "estop without plant says so" "$T/e" "no subscriber of /pronk/estop"
"$BIN/pronk" lifecycle get hw_bridge --timeout 1 >"$T/o" 2>"$T/e"; check "lifecycle get unknown node" 2 $?
contains "unknown node named" "$T/e" "managed node 'hw_bridge' not found"

"$BIN/pronk-hw-bridge" --config "$SRC/hw_bridge/config/vcan_4bus.yaml" --backend virtual \
  >"$T/bridge.log" 2>&1 &
BR=$!

# --- lifecycle: the bridge configures itself (unconfigured -> inactive); activate it from the CLI.
for i in $(seq 1 40); do
  "$BIN/pronk" lifecycle get hw_bridge >"$T/o" 2>"$T/e"; rc=$?
  grep -q "^inactive \[2\]\$" "$T/o" && break
  sleep 0.25
done
check "lifecycle get" 0 $rc
contains "bridge reaches inactive" "$T/o" "^inactive \[2\]\$"
until_out "hw_bridge\$" "$BIN/pronk" lifecycle nodes --wait 3; check "lifecycle nodes" 0 $rc
contains "nodes lists the bridge" "$T/o" "hw_bridge\$"
BRIDGE=$(grep 'hw_bridge$' "$T/o" | head -1)
"$BIN/pronk" lifecycle set hw_bridge activat >"$T/o" 2>"$T/e"; check "lifecycle set bad label" 2 $?
contains "bad label named" "$T/e" "unknown lifecycle transition 'activat'"
"$BIN/pronk" lifecycle set "$BRIDGE" activate >"$T/o" 2>"$T/e"; check "lifecycle set activate" 0 $?
contains "activate reported" "$T/o" "Transitioning successful: $BRIDGE inactive -> active"
"$BIN/pronk" lifecycle get "$BRIDGE" >"$T/o" 2>"$T/e"; check "lifecycle get after activate" 0 $?
contains "bridge active" "$T/o" "^active \[3\]\$"
# Motors enabled: damping until a command comes (under heavy load the emulated drives can also
# trip a reply-timeout fault, which is damping too).
for i in $(seq 1 20); do diag mode damping && break; diag mode fault && break; sleep 0.2; done
if grep -A1 "key: 'mode'\$" "$T/d" | grep -qE "value: '(damping|fault)'"; then echo "ok: active bridge enabled (damping)";
else echo "FAIL: active bridge not in damping:"; cat "$T/d"; fail=1; fi
"$BIN/pronk" lifecycle set "$BRIDGE" activate >"$T/o" 2>"$T/e"; check "activate twice refused" 1 $?
contains "refusal reported" "$T/e" "Transitioning failed"

# --- service: generic call of the bridge's own lifecycle service.
until_out "$BRIDGE/get_state \[" "$BIN/pronk" service list -t --wait 3; check "service list" 0 $rc
contains "service list has get_state with type" "$T/o" "$BRIDGE/get_state \[lifecycle_msgs/srv/GetState\]"
"$BIN/pronk" service call "$BRIDGE/get_state" lifecycle_msgs/srv/GetState >"$T/o" 2>"$T/e"
check "service call get_state" 0 $?
contains "reply decoded: id 3" "$T/o" "^  id: 3\$"
contains "reply decoded: label" "$T/o" "^  label: 'active'\$"
"$BIN/pronk" service call "$BRIDGE/get_state" lifecycle_msgs/srv/Nope >"$T/o" 2>"$T/e"
check "service call unknown type" 2 $?
"$BIN/pronk" service call "$BRIDGE/change_state" lifecycle_msgs/srv/ChangeState '{transition: {idd: 3}}' \
  >"$T/o" 2>"$T/e"; check "service call bad request field" 2 $?
contains "bad field named" "$T/e" "transition: unknown field 'idd'"
"$BIN/pronk" service call /no/such_service lifecycle_msgs/srv/GetState --timeout 1 >"$T/o" 2>"$T/e"
check "service call without server" 1 $?

# --- estop: engage -> damping (bridge mode fault, e-stop flag), release clears the flag.
"$BIN/pronk" estop engage --reason "ctest" >"$T/o" 2>"$T/e"; check "estop engage" 0 $?
contains "engage acknowledged" "$T/o" "acknowledged by 1 subscriber"
wait_diag "e-stop flag set" estop 1
wait_diag "bridge in damping (fault mode) after e-stop" mode fault
for i in $(seq 1 20); do diag_bit faults 64 && break; sleep 0.2; done
diag_bit faults 64; check "the fault is the e-stop (faults bit 64)" 0 $?
contains "bridge logged the e-stop" "$T/bridge.log" "e-stop engaged by 'operator'"
"$BIN/pronk" estop release >"$T/o" 2>"$T/e"; check "estop release" 0 $?
wait_diag "e-stop flag cleared" estop 0

# --- topic pub: an e-stop of another source through the generic publisher.
"$BIN/pronk" topic pub /pronk/estop pronk_msgs/msg/EStop '{engaged: true, source: pub_test, stamp: now}' \
  --once >"$T/o" 2>"$T/e"; check "topic pub --once" 0 $?
contains "pub reports" "$T/o" "publishing #1: pronk_msgs/msg/EStop on /pronk/estop"
wait_diag "e-stop flag set by topic pub" estop 1
contains "bridge logged the pub source" "$T/bridge.log" "e-stop engaged by 'pub_test'"
"$BIN/pronk" estop release >"$T/o" 2>"$T/e"; check "release of another source" 0 $?
sleep 0.5
diag estop 1; check "operator release leaves pub_test's e-stop engaged" 0 $?
"$BIN/pronk" topic pub /pronk/estop pronk_msgs/EStop '{engaged: false, source: pub_test}' --times 2 \
  --rate 20 >"$T/o" 2>"$T/e"; check "topic pub --times 2" 0 $?
contains "second message" "$T/o" "publishing #2"
wait_diag "e-stop flag cleared by its own source" estop 0
"$BIN/pronk" topic pub /pronk/estop pronk_msgs/msg/EStop '{engaged: yes please}' --once >"$T/o" 2>"$T/e"
check "topic pub bad value" 2 $?
contains "bad value named" "$T/e" "engaged: expected true or false"
"$BIN/pronk" topic pub /pronk/nobody pronk_msgs/msg/EStop '{}' --once --timeout 1 >"$T/o" 2>"$T/e"
check "topic pub --once without subscriber" 1 $?

# --- topic pub -> topic echo: values arrive in the right fields.
"$BIN/pronk" topic echo /pronk/cli_test_cmd -n 1 --timeout 15 >"$T/echo" 2>&1 &
EC=$!
"$BIN/pronk" topic pub /pronk/cli_test_cmd pronk_msgs/msg/JointCommand \
  '{seq: 42, mode: 2, kd: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, -12.5]}' -w 1 --once --timeout 15 \
  >"$T/o" 2>"$T/e"; check "topic pub JointCommand" 0 $?
wait $EC; check "topic echo received it" 0 $?
contains "echo seq" "$T/echo" "^seq: 42\$"
contains "echo mode" "$T/echo" "^mode: 2\$"
contains "echo kd" "$T/echo" "^kd: \[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, -12.5\]\$"

# --- node list / info (ros_discovery_info), when this build has pronk-node.
if [ -x "$BIN/pronk-node" ]; then
  until_out "hw_bridge\$" "$BIN/pronk" node list --wait 3; check "node list" 0 $rc
  contains "node list shows the bridge" "$T/o" "hw_bridge\$"
  NODE=$(grep 'hw_bridge$' "$T/o" | head -1)
  if grep -q "pronk_topic_\|pronk_node_" "$T/o"; then echo "FAIL: CLI nodes listed"; cat "$T/o"; fail=1; else echo "ok: CLI nodes hidden"; fi
  for k in 1 2 3 4 5; do  # until all three endpoints below have been discovered
    "$BIN/pronk" node info "$NODE" --wait 3 >"$T/o" 2>"$T/e"; rc=$?
    grep -q "get_state \[" "$T/o" && grep -q "/pronk/diagnostics \[" "$T/o" && grep -q "/pronk/estop \[" "$T/o" && break
  done
  check "node info" 0 $rc
  contains "info: lifecycle service server" "$T/o" "^    $BRIDGE/get_state \[lifecycle_msgs/srv/GetState\]\$"
  contains "info: diagnostics publisher" "$T/o" "/pronk/diagnostics \[pronk_msgs/msg/Diagnostics\]\$"
  contains "info: e-stop subscriber" "$T/o" "/pronk/estop \[pronk_msgs/msg/EStop\]\$"
  "$BIN/pronk" node info /no/such_node --wait 1 >"$T/o" 2>"$T/e"; check "node info unknown node" 2 $?
else
  echo "skip: pronk-node not built (the runtime has no ros_discovery_info yet)"
fi

# --- deactivate, and the bridge's exit is orderly.
"$BIN/pronk" lifecycle set "$BRIDGE" deactivate >"$T/o" 2>"$T/e"; check "lifecycle set deactivate" 0 $?
kill -INT "$BR"; wait "$BR"; check "bridge exits cleanly" 0 $?
BR=""
exit $fail
