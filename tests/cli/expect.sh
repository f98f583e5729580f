# Checks shared by the tests/cli scripts (sourced; they set BIN, T and fail=0 first).
#   run EXIT PATTERN PROGRAM ARGS...  $BIN/PROGRAM exits EXIT and PATTERN (grep, "" = any) is in
#                                     its stdout+stderr ($T/o, $T/e keep them)
#   has FILE PATTERN                  FILE contains PATTERN
#   same A B                          A and B are equal apart from their comment lines
run() {
  local code=$1 pat=$2 prog=$3; shift 3
  "$BIN/$prog" "$@" >"$T/o" 2>"$T/e" </dev/null
  local rc=$?
  if [ "$rc" != "$code" ] || { [ -n "$pat" ] && ! cat "$T/o" "$T/e" | grep -q -- "$pat"; }; then
    echo "FAIL: $prog $* -> rc=$rc (want $code, output with '$pat'):"; cat "$T/o" "$T/e" | head -20
    fail=1
  else
    echo "ok: $prog $* -> $rc"
  fi
}
has() {
  if ! grep -q -- "$2" "$1"; then echo "FAIL: $1 lacks '$2'"; head -40 "$1"; fail=1; else echo "ok: $1 has '$2'"; fi
}
same() {
  if ! diff <(grep -v '^#' "$1") <(grep -v '^#' "$2"); then echo "FAIL: $1 and $2 differ"; fail=1; else echo "ok: $1 = $2"; fi
}
