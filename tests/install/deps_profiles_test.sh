#!/usr/bin/env bash
# scripts/install_deps.sh --list PROFILE: demo without test-only packages, test = superset.
set -u
S=$1
fail=0
demo=$(bash "$S" --list demo) || { echo "FAIL: --list demo"; exit 1; }
bench=$(bash "$S" --list bench) || { echo "FAIL: --list bench"; exit 1; }
all=$(bash "$S" --list test) || { echo "FAIL: --list test"; exit 1; }
[ "$(bash "$S" --list)" = "$all" ] && echo "ok: default profile is test" || { echo "FAIL: default is not test"; fail=1; }
for p in qemu-system-x86 podman debootstrap docker-compose nodejs cyclonedds-dev busybox-static libmujoco-dev; do
  if grep -qx "$p" <<<"$demo"; then echo "FAIL: demo profile installs test-only $p"; fail=1; else echo "ok: demo skips $p"; fi
done
for p in cmake libfastrtps-dev fastddsgen coinor-libipopt-dev libsimbody-dev libgtest-dev python3-matplotlib libwebsocketpp-dev; do
  if grep -qx "$p" <<<"$demo"; then echo "ok: demo has $p"; else echo "FAIL: demo profile misses $p"; fail=1; fi
done
for p in $demo $bench; do
  grep -qx "$p" <<<"$all" || { echo "FAIL: test profile misses $p"; fail=1; }
done
echo "ok: test profile holds demo and bench ($(wc -l <<<"$demo") / $(wc -l <<<"$bench") / $(wc -l <<<"$all") packages)"
[ "$(sort <<<"$all" | uniq -d)" = "" ] && echo "ok: no duplicates" || { echo "FAIL: duplicates"; fail=1; }
bash "$S" --list nope >/dev/null 2>&1; [ $? = 2 ] && echo "ok: unknown profile exit 2" || { echo "FAIL: unknown profile"; fail=1; }
grep -q 'bash scripts/install_deps.sh test' "$(dirname "$S")/../Makefile" && echo "ok: make test installs the test profile" \
  || { echo "FAIL: Makefile deps is not the test profile"; fail=1; }
exit $fail
