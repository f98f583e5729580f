#!/usr/bin/env bash
# Exit codes and messages of pronk-plan on bad input (no solve needed).
# usage: test_cli.sh PRONK_PLAN CONFIG_DIR
set -u
PLAN=$1
CFG=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
expect() {  # expect CODE PATTERN -- args...
  local code=$1 pattern=$2
  shift 3
  "$PLAN" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  if [ "$rc" != "$code" ] || ! grep -q -- "$pattern" "$TMP/err"; then
    echo "FAIL: pronk-plan $* -> rc=$rc (want $code), stderr:"; cat "$TMP/err"; fail=1
  else
    echo "ok: pronk-plan $* -> $rc"
  fi
}
sed 's/^  m_kg:/  mass_kg: 1.0\n  m_kg:/' "$CFG/elastic.yaml" > "$TMP/badkey.yaml"
expect 2 "model.mass_kg" -- --config "$TMP/badkey.yaml" --out "$TMP/p.json"
# One range of theta_virt for the flags, the YAML key and the planner node: [1, 45] deg.
expect 2 "pronk-plan: error: --theta-virt: expected a number in \[1, 45\], got 'nan'" -- --config "$CFG/elastic.yaml" --theta-virt nan --out "$TMP/p.json"
expect 2 "pronk-plan: error: --theta-virt: expected a number in \[1, 45\], got '80'" -- --config "$CFG/elastic.yaml" --theta-virt 80 --out "$TMP/p.json"
expect 2 "pronk-plan: error: --theta-virt: expected a number in \[1, 45\], got 'abc'" -- --config "$CFG/elastic.yaml" --theta-virt abc --out "$TMP/p.json"
sed 's/theta_virt_deg: 13.0/theta_virt_deg: 0.5/' "$CFG/elastic.yaml" > "$TMP/theta.yaml"
expect 2 "model.theta_virt_deg.*\[1, 45\]" -- --config "$TMP/theta.yaml" --out "$TMP/p.json"
expect 2 "cannot open" -- --config "$TMP/missing.yaml" --out "$TMP/p.json"
expect 2 "pronk-plan: error: .*--bogus" -- --config "$CFG/elastic.yaml" --bogus --out "$TMP/p.json"
expect 2 "pronk-plan: error: .*stray" -- --config "$CFG/elastic.yaml" stray --out "$TMP/p.json"
expect 2 "--out is required" -- --config "$CFG/elastic.yaml"
expect 2 "--jobs: expected an integer in \[1, 64\], got '0'" -- --jobs 0 --sweep 5:30:1 --config "$CFG/elastic.yaml" --out "$TMP/d"
expect 2 "--warm-start: .*maybe" -- --warm-start maybe --sweep 5:30:1 --config "$CFG/elastic.yaml" --out "$TMP/d"
expect 2 "excludes" -- --sweep 5:30:1 --theta-virt 13 --config "$CFG/elastic.yaml" --out "$TMP/d"
expect 2 "sweep" -- --sweep 30:5:1 --config "$CFG/elastic.yaml" --out "$TMP/d"
expect 2 "--sweep: expected A:B:STEP with 1 <= A <= B <= 45" -- --sweep 0:30:1 --config "$CFG/elastic.yaml" --out "$TMP/d"
expect 2 "--sweep: expected A:B:STEP" -- --sweep 5:x:1 --config "$CFG/elastic.yaml" --out "$TMP/d"
# A solve that cannot converge (max_iter 2): non-zero exit, no plan file.
sed 's/max_iter: 3000/max_iter: 2/' "$CFG/stiff.yaml" > "$TMP/short.yaml"
"$PLAN" --config "$TMP/short.yaml" --out "$TMP/short.json" >"$TMP/out" 2>"$TMP/err"
rc=$?
if [ "$rc" = 0 ] || [ -e "$TMP/short.json" ] || ! grep -q "status=" "$TMP/out"; then
  echo "FAIL: unconverged solve rc=$rc"; cat "$TMP/out" "$TMP/err"; fail=1
else
  echo "ok: unconverged solve -> rc=$rc, no plan file: $(cat "$TMP/out")"
fi
[ ! -e "$TMP/p.json" ] || { echo "FAIL: plan written on bad input"; fail=1; }
exit $fail
