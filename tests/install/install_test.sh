#!/usr/bin/env bash
# Installs the build into a temporary prefix P and runs the installed programs with the source
# tree (and the build tree) out of reach: a private mount namespace puts an empty tmpfs over
# them, so the compile-time source path no longer exists. The installed `pronk plan` solves a
# stride from P's config, `pronk sim` simulates it with its default config and model found
# relative to itself; a copy of the program without the share/ folder next to it must fail
# (the check can fail). Usage: install_test.sh BUILD_DIR SRC_DIR  (needs root for unshare -m)
set -u
BUILD=$1
SRC=$2
T=$(mktemp -d /tmp/pronk_install_XXXXXX)
trap 'rm -rf "$T"' EXIT
P=$T/prefix
fail=0
check() {
  if [ "$2" != "$3" ]; then echo "FAIL: $1: expected exit $2, got $3"; fail=1; else echo "ok: $1"; fi
}
exists() { if [ -e "$2" ]; then echo "ok: $1"; else echo "FAIL: $1: $2 missing"; fail=1; fi; }

cmake --install "$BUILD" --prefix "$P" >"$T/install.log" 2>&1; check "cmake --install" 0 $?
tail -n 3 "$T/install.log"
exists "pronk dispatcher" "$P/bin/pronk"
for b in pronk-plan pronk-sim pronk-sim-node pronk-learn pronk-launch pronk-topic pronk-lifecycle \
         pronk-estop pronk-service; do
  exists "program $b" "$P/bin/$b"
done
exists "library" "$P/lib/libpronk_common.a"
exists "header" "$P/include/pronk/common/data_dir.hpp"
exists "generated message header" "$P/include/pronk/msgs/all.hpp"
exists "model" "$P/share/pronk/sim/models/ego.urdf"
exists "sim config" "$P/share/pronk/sim/config/default.yaml"
exists "planner config" "$P/share/pronk/planner/config/elastic.yaml"
exists "learner config" "$P/share/pronk/learner/config/episodic.yaml"
exists "plot script" "$P/share/pronk/planner/scripts/plot_sweep.py"
exists "plot script (learner)" "$P/share/pronk/learner/scripts/plot_learning.py"
exists "launch file" "$P/share/pronk/learner/launch/continuous_sim.yaml"
exists "DDS profile" "$P/share/pronk/config/dds/localhost_only.xml"
exists "interface package" "$P/share/pronk/idl/pronk_msgs/package.xml"
exists "interface definition" "$P/share/pronk/idl/pronk_msgs/msg/JointState.msg"
exists "ros2 launch lookup link" "$P/lib/pronk/pronk-sim-node"
if [ -n "$(find "$P" -name '*test*' -path '*/bin/*')" ]; then
  echo "FAIL: test programs installed:"; find "$P/bin" -name '*test*'; fail=1
else echo "ok: no test programs in bin"; fi
# Negative control: the same program without share/ next to it.
mkdir -p "$T/bare/bin" && cp "$P/bin/pronk-sim" "$T/bare/bin/"

cat >"$T/hidden.sh" <<SH
set -u
mount -t tmpfs none "$SRC" || exit 90
[ -e "$SRC/sim/models/ego.urdf" ] && { echo "source tree still visible"; exit 91; }
cd "$T"
env -u PRONK_DATA_DIR PATH="$P/bin:/usr/bin:/bin" pronk plan --config "$P/share/pronk/planner/config/elastic.yaml" \
  --out "$T/plan.json" >"$T/plan.log" 2>&1 || { echo "pronk plan failed:"; tail -n 20 "$T/plan.log"; exit 92; }
env -u PRONK_DATA_DIR PATH="$P/bin:/usr/bin:/bin" pronk sim --plan "$T/plan.json" --duration 0.5 --out "$T/sim" \
  --no-plot >"$T/sim.log" 2>&1 || { echo "pronk sim failed:"; tail -n 20 "$T/sim.log"; exit 93; }
"$T/bare/bin/pronk-sim" --stand --duration 0.1 --out "$T/bare_sim" --no-plot >"$T/bare.log" 2>&1 && exit 94
exit 0
SH
unshare -m --propagation private bash "$T/hidden.sh"; rc=$?
check "installed pronk plan + pronk sim run with the source tree hidden" 0 $rc
[ "$rc" = 94 ] && echo "  (the copy without share/ ran: data still found some other way)"
[ -f "$T/plan.log" ] && grep -iE "status|cost of transport|CoT" "$T/plan.log" | head -n 3 | sed 's/^/  /'
exists "plan written" "$T/plan.json"
ls "$T/sim" >/dev/null 2>&1 && echo "ok: sim output: $(ls "$T/sim" | tr '\n' ' ')" || { echo "FAIL: no sim output"; fail=1; }
if [ -f "$T/bare.log" ]; then
  if grep -q "share/pronk\|$SRC" "$T/bare.log"; then echo "ok: the bare copy names the missing data"; else
    echo "FAIL: bare copy error does not name the data path:"; cat "$T/bare.log"; fail=1; fi
fi
exit $fail
