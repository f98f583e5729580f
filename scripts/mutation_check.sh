#!/usr/bin/env bash
# Mutation check of the cores: applies each listed small mutation (a sign flipped, a factor
# changed, a field swapped) ONE AT A TIME to a scratch copy of the sources, rebuilds only the
# affected test targets, runs the affected tests and reports "killed" (a test failed) or
# "survived" (every test passed: the tests do not guard that behaviour). Exit 0 only when every
# mutation is killed. A developer tool, not part of ctest (minutes, not seconds): docs/testing.md.
#
# usage: scripts/mutation_check.sh [--list] [NAME_REGEX]
#   --list        print the mutations and exit
#   NAME_REGEX    run only the mutations whose name matches (grep -E)
# env:   PRONK_MUTATION_DIR  scratch root (default <repo>/build-mutation; src/ and src/build/ in it,
#                            laid out like <repo>/build so ccache (base_dir) shares the objects)
#        PRONK_MUTATION_JOBS build and ctest parallelism (default 2)
#
# Each mutation is a literal text replacement (old -> new) in one or more files. When the old
# text is not found (the code moved on), the mutation reports "NOT APPLIED" and the run fails:
# update the list below. Patterns are distinctive expressions, not line numbers, so small edits
# around them do not break the list.
set -uo pipefail

REPO=$(cd "$(dirname "$0")/.." && pwd)
ROOT=${PRONK_MUTATION_DIR:-$REPO/build-mutation}
SRC=$ROOT/src
BUILD=$SRC/build
JOBS=${PRONK_MUTATION_JOBS:-2}

# ---------------------------------------------------------------------------------------------
# The list. One edit per line, fields separated by " @@ ":
#   name @@ file @@ old text (literal) @@ new text (literal)
# Lines with the same name form one mutation (all edits applied together). For every name, a
# "tests" line gives the build targets and the ctest -R regex of the affected tests:
#   name @@ tests @@ target [target ...] @@ ctest regex
# ---------------------------------------------------------------------------------------------
read -r -d '' MUTATIONS <<'EOF'
planner-spring-sign @@ planner/include/pronk/planner/model.hpp @@ tau(i) - p.k_Nm_per_rad[i] * (theta(i) - p.theta0_rad[i]) @@ tau(i) + p.k_Nm_per_rad[i] * (theta(i) - p.theta0_rad[i])
planner-spring-sign @@ tests @@ test_planner_model @@ ^PlannerModel\.
planner-stance-gravity-sign @@ planner/include/pronk/planner/model.hpp @@ Q(1) / p.m_kg - p.g_mps2 @@ Q(1) / p.m_kg + p.g_mps2
planner-stance-gravity-sign @@ tests @@ test_planner_model @@ ^PlannerModel\.
planner-pitch-inertia-factor @@ planner/include/pronk/planner/model.hpp @@ Q(2) / p.J_kgm2 @@ Q(2) / (2.0 * p.J_kgm2)
planner-pitch-inertia-factor @@ tests @@ test_planner_model @@ ^PlannerModel\.
planner-flight-gravity-factor @@ planner/include/pronk/planner/model.hpp @@ T(0.0), T(-p.g_mps2), T(0.0) @@ T(0.0), T(-2.0 * p.g_mps2), T(0.0)
planner-flight-gravity-factor @@ tests @@ test_planner_model @@ ^PlannerModel\.
ilc-update-sign @@ learner/src/filc.cpp @@ next = alpha_ + L_ * WE; @@ next = alpha_ - L_ * WE;
ilc-update-sign @@ tests @@ test_learner @@ ^(Gain|Updater|LinearFilc)\.
ilc-gain-factor @@ learner/src/filc.cpp @@ return ldlt.solve(HtQ); @@ return Eigen::MatrixXd(0.5 * ldlt.solve(HtQ));
ilc-gain-factor @@ tests @@ test_learner @@ ^(Gain|Updater|LinearFilc)\.
ilc-regularisation-sign @@ learner/src/filc.cpp @@ A.diagonal() += s_diag; @@ A.diagonal() -= 0.5 * s_diag;
ilc-regularisation-sign @@ tests @@ test_learner @@ ^(Gain|Updater|LinearFilc)\.
sim-spring-force-x2 @@ sim/src/model.cpp @@ const double spring = -jc.spring_k_Nm_per_rad[i] @@ const double spring = -2.0 * jc.spring_k_Nm_per_rad[i]
sim-spring-force-x2 @@ tests @@ test_sim_statics @@ ^SimStatics\.
sim-spring-x2-everywhere @@ sim/src/model.cpp @@ const double spring = -jc.spring_k_Nm_per_rad[i] @@ const double spring = -2.0 * jc.spring_k_Nm_per_rad[i]
sim-spring-x2-everywhere @@ sim/src/model.cpp @@ pe += 0.5 * jc.spring_k_Nm_per_rad[i] * e * e; @@ pe += jc.spring_k_Nm_per_rad[i] * e * e;
sim-spring-x2-everywhere @@ sim/src/simulator.cpp @@ out.spring_torque_Nm[i] = -jc.spring_k_Nm_per_rad[i] @@ out.spring_torque_Nm[i] = -2.0 * jc.spring_k_Nm_per_rad[i]
sim-spring-x2-everywhere @@ tests @@ test_sim_statics @@ ^SimStatics\.
sim-spring-sign @@ sim/src/model.cpp @@ const double spring = -jc.spring_k_Nm_per_rad[i] @@ const double spring = jc.spring_k_Nm_per_rad[i]
sim-spring-sign @@ tests @@ test_sim_statics @@ ^SimStatics\.
sim-contact-stiffness-x2 @@ sim/src/model.cpp @@ cc.stiffness_N_per_m1p5 * d * std::sqrt(d) @@ 2.0 * cc.stiffness_N_per_m1p5 * d * std::sqrt(d)
sim-contact-stiffness-x2 @@ tests @@ test_sim_statics @@ ^SimStatics\.
sim-contact-exponent @@ sim/src/model.cpp @@ cc.stiffness_N_per_m1p5 * d * std::sqrt(d) @@ cc.stiffness_N_per_m1p5 * d * std::cbrt(d)
sim-contact-exponent @@ tests @@ test_sim_statics @@ ^SimStatics\.
can-reply-torque-rounding @@ hw_bridge/src/can_codec.cpp @@ m.reply_t_max_Nm, kTorqueBits, Rounding::kTruncate @@ m.reply_t_max_Nm, kTorqueBits, Rounding::kNearest
can-reply-torque-rounding @@ tests @@ test_hw_codec test_hw_bridge @@ ^(CanCodec|CanCodecGolden|Emulator|Bridge|BridgeFaults)\.
can-reply-position-rounding @@ hw_bridge/src/can_codec.cpp @@ kPositionBits, Rounding::kTruncate @@ kPositionBits, Rounding::kNearest
can-reply-position-rounding @@ tests @@ test_hw_codec test_hw_bridge @@ ^(CanCodec|CanCodecGolden|Emulator|Bridge|BridgeFaults)\.
can-reply-uses-command-scale @@ hw_bridge/src/can_codec.cpp @@ uintToFloat(ii, -m.reply_t_max_Nm, m.reply_t_max_Nm, kTorqueBits) @@ uintToFloat(ii, -m.t_max_Nm, m.t_max_Nm, kTorqueBits)
can-reply-uses-command-scale @@ tests @@ test_hw_codec test_hw_bridge @@ ^(CanCodec|CanCodecGolden|Emulator|Bridge|BridgeFaults)\.
can-command-truncates @@ hw_bridge/src/can_codec.cpp @@ std::floor(scaled + 0.5) @@ std::floor(scaled + 0.0)
can-command-truncates @@ tests @@ test_hw_codec test_hw_bridge @@ ^(CanCodec|CanCodecGolden|Emulator|Bridge|BridgeFaults)\.
can-scale-power-of-two @@ hw_bridge/src/can_codec.cpp @@ return double(code) * (hi - lo) / double((1u << bits) - 1u) + lo; @@ return double(code) * (hi - lo) / double(1u << bits) + lo;
can-scale-power-of-two @@ tests @@ test_hw_codec test_hw_bridge @@ ^(CanCodec|CanCodecGolden|Emulator|Bridge|BridgeFaults)\.
can-torque-nibble @@ hw_bridge/src/can_codec.cpp @@ out[6] = uint8_t(((kdi & 0xF) << 4) | (ti >> 8)); @@ out[6] = uint8_t(((kdi & 0xF) << 4) | ((ti >> 8) & 0x7));
can-torque-nibble @@ tests @@ test_hw_codec test_hw_bridge @@ ^(CanCodec|CanCodecGolden|Emulator|Bridge|BridgeFaults)\.
emulator-ignores-drop @@ hw_bridge/src/emulator.cpp @@ if (F.drop_probability > 0.0 && uniform() < F.drop_probability) @@ if (false && F.drop_probability > 0.0 && uniform() < F.drop_probability)
emulator-ignores-drop @@ tests @@ test_hw_bridge @@ ^(Emulator|Bridge|BridgeFaults)\.
emulator-ignores-seed @@ hw_bridge/src/emulator.cpp @@ rng_(seed ? seed : 1) @@ rng_(seed ? 1 : 1)
emulator-ignores-seed @@ tests @@ test_hw_bridge @@ ^(Emulator|Bridge|BridgeFaults)\.
bridge-watchdog-never-trips @@ hw_bridge/src/bridge.cpp @@ mode_ == BridgeMode::kRunning && !inputsFresh(now) @@ mode_ == BridgeMode::kRunning && false && !inputsFresh(now)
bridge-watchdog-never-trips @@ tests @@ test_hw_bridge @@ ^(Bridge|BridgeFaults)\.
bridge-watchdog-doubled @@ hw_bridge/src/bridge.cpp @@ const int64_t wd = int64_t(config_.watchdog_timeout_s * 1e9); @@ const int64_t wd = int64_t(config_.watchdog_timeout_s * 2e9);
bridge-watchdog-doubled @@ tests @@ test_hw_bridge @@ ^(Bridge|BridgeFaults)\.
bridge-torque-clamp-doubled @@ hw_bridge/src/bridge.cpp @@ if (std::abs(pred) > c.tau_max_Nm) { @@ if (std::abs(pred) > 2.0 * c.tau_max_Nm) {
bridge-torque-clamp-doubled @@ tests @@ test_hw_bridge @@ ^(Bridge|BridgeFaults)\.
bridge-soft-stop-sign @@ hw_bridge/src/bridge.cpp @@ tau = config_.soft_stop_kp_Nm_per_rad * (lim - q_meas); @@ tau = config_.soft_stop_kp_Nm_per_rad * (q_meas - lim);
bridge-soft-stop-sign @@ tests @@ test_hw_bridge @@ ^(Bridge|BridgeFaults)\.
bridge-over-temperature-ignored @@ hw_bridge/src/bridge.cpp @@ if (d.temperature_C > config_.max_temperature_C) @@ if (d.temperature_C > 1e9 + config_.max_temperature_C)
bridge-over-temperature-ignored @@ tests @@ test_hw_bridge @@ ^(Bridge|BridgeFaults)\.
bridge-transport-error-ignored @@ hw_bridge/src/bridge.cpp @@ latch(kFaultTransport, -1); @@ (void)0;
bridge-transport-error-ignored @@ tests @@ test_hw_bridge @@ ^(Bridge|BridgeFaults)\.
bridge-enobufs-never-faults @@ hw_bridge/src/bridge.cpp @@ tx_fail_streak_[j] >= config_.enobufs_fault_ticks @@ tx_fail_streak_[j] >= 1000000 * config_.enobufs_fault_ticks
bridge-enobufs-never-faults @@ tests @@ test_hw_bridge @@ ^(Bridge|BridgeFaults)\.
bag-bind-order @@ tools/bag/src/writer.cpp @@ m.insert->bind(1, timestamp_ns); @@ m.insert->bind(2, timestamp_ns);
bag-bind-order @@ tools/bag/src/writer.cpp @@ m.insert->bind(2, static_cast<int64_t>(it->second.id)); @@ m.insert->bind(1, static_cast<int64_t>(it->second.id));
bag-bind-order @@ tests @@ pronk_bag_test @@ ^(Bag[A-Za-z]*)\.
bag-insert-column-order @@ tools/bag/src/writer.cpp @@ INSERT INTO messages (timestamp, topic_id, data) @@ INSERT INTO messages (topic_id, timestamp, data)
bag-insert-column-order @@ tests @@ pronk_bag_test @@ ^(Bag[A-Za-z]*)\.
bag-metadata-not-atomic @@ tools/bag/src/writer.cpp @@ const fs::path tmp_path = fs::path(dir) / ".metadata.yaml.tmp"; @@ const fs::path tmp_path = final_path;
bag-metadata-not-atomic @@ tests @@ pronk_bag_test @@ ^(Bag[A-Za-z]*)\.
bag-commit-period-doubled @@ tools/bag/src/writer.cpp @@ age >= options.commit_period_s @@ age >= 2.0 * options.commit_period_s
bag-commit-period-doubled @@ tests @@ pronk_bag_test @@ ^(Bag[A-Za-z]*)\.
bag-metadata-period-doubled @@ tools/bag/src/writer.cpp @@ .count() >= options.metadata_period_s @@ .count() >= 2.0 * options.metadata_period_s
bag-metadata-period-doubled @@ tests @@ pronk_bag_test @@ ^(Bag[A-Za-z]*)\.
plan-write-not-atomic @@ common/src/plan.cpp @@ const std::string tmp = path + ".tmp"; @@ const std::string tmp = path;
plan-write-not-atomic @@ tests @@ test_common @@ ^Plan\.
weights-write-not-atomic @@ learner/src/filc.cpp @@ const std::string tmp = path + ".tmp"; @@ const std::string tmp = path;
weights-write-not-atomic @@ tests @@ test_learner @@ ^Files\.
EOF

names() { printf '%s\n' "$MUTATIONS" | awk -F' @@ ' '$2 != "tests" {print $1}' | awk '!seen[$0]++'; }
field() { printf '%s\n' "$MUTATIONS" | awk -F' @@ ' -v n="$1" -v f="$2" '$1 == n && $2 == "tests" {print $f}'; }

if [ "${1:-}" = "--list" ]; then
  for n in $(names); do
    printf '%-32s tests %-40s files' "$n" "$(field "$n" 4)"
    printf '%s\n' "$MUTATIONS" | awk -F' @@ ' -v n="$n" '$1 == n && $2 != "tests" {printf " %s", $2}'
    echo
  done
  exit 0
fi
FILTER=${1:-.}

# ---- scratch copy: tracked + untracked (not ignored) files; copy only what differs ----------
mkdir -p "$SRC"
cd "$REPO"
copied=0
while IFS= read -r -d '' f; do
  [ -f "$f" ] || continue
  if ! cmp -s "$f" "$SRC/$f"; then
    mkdir -p "$SRC/$(dirname "$f")"
    cp "$f" "$SRC/$f"  # new mtime: ninja rebuilds what depends on it
    copied=$((copied + 1))
  fi
done < <(git ls-files -z -co --exclude-standard)
echo "mutation_check: scratch $SRC ($copied files updated)"

if [ ! -f "$BUILD/build.ninja" ]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  cmake -S "$SRC" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >"$ROOT/configure.log" 2>&1 ||
    { echo "configure failed, see $ROOT/configure.log"; exit 2; }
fi

selected=$(names | grep -E "$FILTER" || true)
[ -n "$selected" ] || { echo "no mutation matches '$FILTER'"; exit 2; }
all_targets=$(for n in $selected; do field "$n" 3; done | tr ' ' '\n' | sort -u | tr '\n' ' ')

build() { cmake --build "$BUILD" -j "$JOBS" --target $1 >"$ROOT/build.log" 2>&1; }
run_tests() {
  (cd "$BUILD" && ctest -R "$1" -j "$JOBS" --timeout 600 --stop-on-failure >"$ROOT/ctest.log" 2>&1)
}

# ---- baseline: the unmutated tests must pass, or every "killed" below would mean nothing ----
echo "mutation_check: baseline build of $all_targets"
baseline_done=""
build "$all_targets" || { echo "baseline build failed, see $ROOT/build.log"; exit 2; }
for n in $selected; do
  regex=$(field "$n" 4)
  case " $baseline_done " in *" $regex "*) continue ;; esac
  baseline_done="$baseline_done $regex"
  n_tests=$(cd "$BUILD" && ctest -N -R "$regex" | awk '/Total Tests:/ {print $3}')
  [ "${n_tests:-0}" -gt 0 ] || { echo "baseline: no test matches '$regex'"; exit 2; }
  run_tests "$regex" || { echo "baseline: tests '$regex' fail unmutated, see $ROOT/ctest.log"; exit 2; }
done
echo "mutation_check: baseline green"

# ---- one mutation at a time -----------------------------------------------------------------
current_files=()
restore() {
  for f in "${current_files[@]}"; do cp "$REPO/$f" "$SRC/$f"; done  # fresh mtime -> rebuilt
  current_files=()
}
trap 'restore; exit 130' INT TERM

killed=0 survived=0 broken=0
results=()
for n in $selected; do
  targets=$(field "$n" 3)
  regex=$(field "$n" 4)
  ok=1
  while IFS= read -r line; do
    file=$(printf '%s' "$line" | awk -F' @@ ' '{print $2}')
    old=$(printf '%s' "$line" | awk -F' @@ ' '{print $3}')
    new=$(printf '%s' "$line" | awk -F' @@ ' '{print $4}')
    case " ${current_files[*]:-} " in *" $file "*) ;; *) current_files+=("$file") ;; esac
    OLD=$old NEW=$new perl -0pi -e 'BEGIN { $n = 0 } $n += s/\Q$ENV{OLD}\E/$ENV{NEW}/g; END { exit($n ? 0 : 3) }' \
      "$SRC/$file" || { ok=0; echo "  $n: '$old' not found in $file"; }
  done < <(printf '%s\n' "$MUTATIONS" | awk -F' @@ ' -v n="$n" '$1 == n && $2 != "tests"')
  t0=$(date +%s)
  if [ $ok = 0 ]; then
    verdict="NOT APPLIED"
    broken=$((broken + 1))
  elif ! build "$targets"; then
    verdict="BUILD FAILED"  # a mutation must compile to say anything about the tests
    broken=$((broken + 1))
  elif run_tests "$regex"; then
    verdict="SURVIVED"
    survived=$((survived + 1))
  else
    first=$(grep -m1 -E '\*\*\*Failed|\*\*\*Exception|\*\*\*Timeout' "$ROOT/ctest.log" | sed -E 's/^ *[0-9]+\/[0-9]+ Test +#[0-9]+: //; s/ +\.+.*//')
    verdict="killed by ${first:-a failing test}"
    killed=$((killed + 1))
  fi
  restore
  line=$(printf '%-32s %s (%ss)' "$n" "$verdict" "$(($(date +%s) - t0))")
  echo "$line"
  results+=("$line")
done
# Leave the scratch build unmutated (restored sources are newer than the mutated objects).
build "$all_targets" || true

total=$((killed + survived + broken))
echo "mutation_check: $killed/$total killed, $survived survived, $broken not applied or not building"
[ $survived = 0 ] && [ $broken = 0 ]
