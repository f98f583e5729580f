#!/usr/bin/env bash
# DDS-Security end to end (run inside its own network namespace; docs/security.md).
# Usage: security_test.sh SCENARIO WORKDIR SOURCE_DIR BIN_DIR [extra...]
#   keystore    generate the test keystore from config/security/{policy,governance}.xml
#   enforce     (a) learner drives bridge + sim, (b) intruder without credentials, (c) valid
#               identity without permission; the learner checks the bridge accepted nothing else
#   tampered    (d) a permissions.p7s changed after signing is refused at start-up
#   strategy    Enforce without an enclave fails; Permissive without one runs unsecured
#   cyclone     (e) Cyclone DDS with the DDS-Security plugins and a keystore enclave reads the
#               joint states of a secured pronk publisher; without credentials it reads none
# Test keys are generated here, under WORKDIR (the build tree), never committed.
set -u
SCENARIO=$1; WORK=$2; SRC=$3; BIN=$4; shift 4
KS=$WORK/keystore
PROBE=$BIN/security_probe
fail() { echo "security_test: FAILED: $*" >&2; exit 1; }

make_keystore() {  # $1 = keystore dir
  rm -rf "$1"
  "$BIN/pronk-security" generate-artifacts -k "$1" -p "$SRC/config/security/policy.xml" \
    --governance "$SRC/config/security/governance.xml" || fail "generate-artifacts"
  "$BIN/pronk-security" create-enclave "$1" /pronk/test/talker || fail "create-enclave"
  openssl smime -verify -text -in "$1/enclaves/pronk/learner/permissions.p7s" \
    -CAfile "$1/public/permissions_ca.cert.pem" -out /dev/null 2>/dev/null \
    || fail "openssl does not verify permissions.p7s"
  openssl verify -CAfile "$1/public/identity_ca.cert.pem" "$1/enclaves/pronk/learner/cert.pem" \
    >/dev/null || fail "openssl does not verify cert.pem"
}

secure() {  # secure ENCLAVE cmd...: run with Enforce and that enclave
  local enclave=$1; shift
  env ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce ROS_SECURITY_KEYSTORE="$KS" \
    ROS_SECURITY_ENCLAVE_OVERRIDE="$enclave" "$@"
}
secure_bg() {  # secure_bg ENCLAVE cmd... &: the same, exec'd in the background subshell, so $! is
  local enclave=$1; shift  # the program itself and the cleanup's kill reaches it
  exec env ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce ROS_SECURITY_KEYSTORE="$KS" \
    ROS_SECURITY_ENCLAVE_OVERRIDE="$enclave" "$@"
}

case $SCENARIO in
keystore)
  # Shipped files are strict XML (lxml in sros2 rejects e.g. "--" inside comments; tinyxml2 not).
  xmllint --noout "$SRC/config/security/policy.xml" "$SRC/config/security/governance.xml" \
    || fail "config/security XML is not well-formed"
  make_keystore "$KS"
  xmllint --noout "$KS"/enclaves/governance.xml "$KS"/enclaves/pronk/*/permissions.xml \
    || fail "generated XML is not well-formed"
  for e in /pronk/learner /pronk/controller /pronk/operator /pronk/hw_bridge /pronk/sim \
           /pronk/planner /pronk/monitor /pronk/test/talker; do
    d=$KS/enclaves${e}
    for f in cert.pem key.pem permissions.xml permissions.p7s identity_ca.cert.pem \
             permissions_ca.cert.pem governance.p7s; do
      [ -e "$d/$f" ] || fail "$d/$f missing"
    done
  done
  [ "$(stat -c %a "$KS/enclaves/pronk/learner/key.pem")" = 600 ] || fail "key.pem not 0600"
  grep -q '<topic>rt/pronk/joint_command</topic>' "$KS/enclaves/pronk/hw_bridge/permissions.xml" \
    || fail "bridge permissions lack the command topic deny rule"
  echo "security_test: keystore OK"
  ;;
enforce)
  make_keystore "$KS"
  cfg=$WORK/bridge.yaml
  /usr/bin/python3 - "$SRC/hw_bridge/config/vcan_4bus.yaml" "$cfg" <<'PY' || fail "config"
import sys, yaml
c = yaml.safe_load(open(sys.argv[1]))
c["loop"].update(reply_timeout_s=0.3, watchdog_timeout_s=0.1, ramp_s=0.1, rate_Hz=500)
yaml.safe_dump(c, open(sys.argv[2], "w"))
PY
  rm -f "$WORK/ready" "$WORK/go"
  secure_bg /pronk/hw_bridge "$BIN/pronk-hw-bridge" --config "$cfg" --backend virtual \
    --autostart none --diagnostics-rate-Hz 20 > "$WORK/bridge.log" 2>&1 &
  bridge=$!
  secure_bg /pronk/sim "$BIN/pronk-sim-node" episode > "$WORK/sim.log" 2>&1 &
  sim=$!
  cleanup() { kill -TERM $bridge $sim 2>/dev/null; wait $bridge $sim 2>/dev/null; }
  trap cleanup EXIT
  secure_bg /pronk/learner "$PROBE" learner "$WORK/ready" "$WORK/go" &
  learner=$!
  for _ in $(seq 600); do [ -e "$WORK/ready" ] && break; kill -0 $learner 2>/dev/null || break; sleep 0.1; done
  [ -e "$WORK/ready" ] || { wait $learner; fail "learner did not get ready (bridge log: $(tail -5 "$WORK/bridge.log"))"; }
  rc=0
  echo "--- (b) intruder without credentials"
  env -u ROS_SECURITY_ENABLE -u ROS_SECURITY_KEYSTORE "$PROBE" intruder || rc=1
  echo "--- (c) valid identity /pronk/monitor without command permissions"
  secure /pronk/monitor "$PROBE" unpermitted || rc=1
  touch "$WORK/go"
  echo "--- (a) learner checks the bridge"
  wait $learner || rc=1
  [ $rc -eq 0 ] || fail "see the [security_probe] lines above"
  echo "security_test: enforce OK"
  ;;
tampered)
  make_keystore "$KS"
  bad=$WORK/keystore_tampered
  rm -rf "$bad"; cp -a "$KS" "$bad"
  p7s=$bad/enclaves/pronk/monitor/permissions.p7s
  # Grant the monitor the command topic by editing the signed text (keeps the signature block).
  sed -i 's|<topic>rt/\*</topic>|<topic>rt/pronk/joint_command</topic><topic>rt/*</topic>|' "$p7s"
  grep -q 'rt/pronk/joint_command' "$p7s" || fail "tampering did not change the file"
  out=$(env ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce ROS_SECURITY_KEYSTORE="$bad" \
        ROS_SECURITY_ENCLAVE_OVERRIDE=/pronk/monitor "$PROBE" start 2>&1); rc=$?
  echo "$out"
  [ $rc -ne 0 ] || fail "participant started with a tampered permissions.p7s"
  echo "$out" | grep -q 'permissions.p7s: signature verification against permissions_ca.cert.pem failed' \
    || fail "no clear error naming permissions.p7s"
  # Same in Permissive: present but invalid artifacts are never ignored.
  env ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE="$bad" ROS_SECURITY_ENCLAVE_OVERRIDE=/pronk/monitor \
    "$PROBE" start 2>/dev/null && fail "Permissive started with a tampered permissions.p7s"
  # A foreign CA's governance is refused as well.
  other=$WORK/keystore_other
  rm -rf "$other"; "$BIN/pronk-security" create-keystore "$other" >/dev/null || fail "create-keystore"
  cp "$other/enclaves/governance.p7s" "$bad/enclaves/governance.p7s"
  cp "$KS/enclaves/pronk/monitor/permissions.p7s" "$p7s"
  out=$(secure /pronk/monitor env ROS_SECURITY_KEYSTORE="$bad" "$PROBE" start 2>&1) \
    && fail "participant started with a governance signed by another CA"
  echo "$out" | grep -q 'governance.p7s: signature verification' || fail "no clear error naming governance.p7s: $out"
  # The untouched keystore starts.
  secure /pronk/monitor "$PROBE" start || fail "valid keystore refused"
  echo "security_test: tampered OK"
  ;;
strategy)
  make_keystore "$KS"
  out=$(secure /pronk/nobody "$PROBE" start 2>&1) && fail "Enforce started without an enclave"
  echo "$out" | grep -q "SECURITY ERROR: unable to find a folder matching the name '/pronk/nobody'" \
    || fail "unclear Enforce error: $out"
  out=$(env ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Permissive ROS_SECURITY_KEYSTORE="$KS" \
        ROS_SECURITY_ENCLAVE_OVERRIDE=/pronk/nobody "$PROBE" start 2>&1) || fail "Permissive did not start: $out"
  echo "$out" | grep -q "running unsecured (Permissive)" || fail "no Permissive warning: $out"
  # ROS_SECURITY_ENABLE must be exactly "true" (as rcl): anything else leaves security off.
  env ROS_SECURITY_ENABLE=TRUE ROS_SECURITY_STRATEGY=Enforce ROS_SECURITY_KEYSTORE=/nonexistent \
    "$PROBE" start || fail "ROS_SECURITY_ENABLE=TRUE should not enable security"
  echo "security_test: strategy OK"
  ;;
cyclone)
  # Fast DDS 2.9.1 ignores allow_unauthenticated_participants, so an unsecured Cyclone reader
  # gets nothing from a secured pronk; a Cyclone reader with the DDS-Security plugins and the
  # /pronk/monitor enclave of the same keystore (what rmw_cyclonedds would load) reads states.
  TALKER=$1; SUB=$2; XML=$3
  make_keystore "$KS"
  E=$KS/enclaves/pronk/monitor
  L=/usr/lib/x86_64-linux-gnu/libddsc0debian
  [ -e "$L/libdds_security_auth.so" ] || L=$(dirname "$(find /usr/lib -name libdds_security_auth.so | head -1)")
  SEC=$WORK/cyclone_security.xml
  cat > "$SEC" <<XML
<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any"><Security>
  <Authentication>
    <Library path="$L/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
    <IdentityCA>file:$E/identity_ca.cert.pem</IdentityCA>
    <IdentityCertificate>file:$E/cert.pem</IdentityCertificate>
    <PrivateKey>file:$E/key.pem</PrivateKey>
  </Authentication>
  <AccessControl>
    <Library path="$L/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
    <PermissionsCA>file:$E/permissions_ca.cert.pem</PermissionsCA>
    <Governance>file:$E/governance.p7s</Governance>
    <Permissions>file:$E/permissions.p7s</Permissions>
  </AccessControl>
  <Cryptographic>
    <Library path="$L/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
  </Cryptographic>
</Security></Domain></CycloneDDS>
XML
  secure_bg /pronk/test/talker env PRONK_LOCALHOST_ONLY=1 "$TALKER" 200 > "$WORK/talker.log" 2>&1 &
  talker=$!
  trap 'kill -TERM $talker 2>/dev/null; wait $talker 2>/dev/null' EXIT
  echo "--- Cyclone with the /pronk/monitor identity"
  CYCLONEDDS_URI="file://$XML,file://$SEC" "$SUB" 5 30 || fail "secured Cyclone did not receive the joint states"
  echo "--- Cyclone without credentials"
  CYCLONEDDS_URI="file://$XML" "$SUB" 1 5 && fail "an unsecured Cyclone reader received joint states"
  echo "security_test: cyclone OK"
  ;;
*) fail "unknown scenario $SCENARIO" ;;
esac
