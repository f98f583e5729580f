#!/usr/bin/env bash
# pronk-plan --sweep with the default strategy (elastic.yaml's sweep search: cold seeds and
# continuation chains in two worker processes, every seed and chain end on its nearest angle of
# this grid) on a short range of the thesis-bounds elastic case: every point converges,
# sweep.csv and one plan file per angle are written, the 13 deg plan carries its exact
# theta_virt, and no worker directory is left behind.
# usage: test_cli_sweep.sh PRONK_PLAN CONFIG_DIR
set -u
PLAN=$1
CFG=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*"; cat "$TMP/log"; exit 1; }
"$PLAN" --sweep 12:14:1 --config "$CFG/elastic.yaml" --out "$TMP/s" >"$TMP/log" 2>&1 ||
  fail "sweep exit code $?"
grep -q "^sweep: points=3 converged=3" "$TMP/log" || fail "summary line"
[ "$(grep -c ',converged,' "$TMP/s/sweep.csv")" = 3 ] || fail "sweep.csv rows"
for t in 12.00 13.00 14.00; do
  [ -s "$TMP/s/plan_theta_$t.json" ] || fail "plan_theta_$t.json missing"
done
grep -q '"theta_virt": 0.2268928027592' "$TMP/s/plan_theta_13.00.json" || fail "13 deg plan theta"
ls -a "$TMP/s" | grep -q sweep_task && fail "worker directory left behind"
echo "ok: sweep 12:14:1 -> 3/3 converged"
