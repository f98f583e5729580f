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
expect 2 "theta" -- --config "$CFG/elastic.yaml" --theta-virt nan --out "$TMP/p.json"
expect 2 "theta" -- --config "$CFG/elastic.yaml" --theta-virt 80 --out "$TMP/p.json"
expect 2 "not a number" -- --config "$CFG/elastic.yaml" --theta-virt abc --out "$TMP/p.json"
expect 2 "cannot open" -- --config "$TMP/missing.yaml" --out "$TMP/p.json"
expect 2 "unknown argument" -- --config "$CFG/elastic.yaml" --bogus --out "$TMP/p.json"
expect 2 "--out is required" -- --config "$CFG/elastic.yaml"
expect 2 "sweep" -- --sweep 30:5:1 --config "$CFG/elastic.yaml" --out "$TMP/d"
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
