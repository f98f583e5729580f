#!/usr/bin/env bash
# Builds the component images for real on a machine without a Docker engine or registry
# (Debian podman + runc, base image from debootstrap) and checks each image: its entrypoint
# answers --help, and a short functional run works inside it (run with chroot in the mounted
# image: podman run cannot set rlimits in this VM: its container runtime lacks the privileges).
# The functional runs also start the DDS nodes that docker/compose.yaml uses (pronk-planner and
# pronk-learner --help, pronk-sim-node realtime for 0.5 s simulated).
# Slow: a full project build inside the image. Not part of ctest; run by hand or once per CI run:
#
#   sudo docker/check_images.sh                  # all component targets
#   TARGETS="tools" sudo docker/check_images.sh   # one target
#
# Environment: ROOTFS (debootstrap cache, default /var/cache/pronk/bookworm-rootfs),
# MIRROR (default http://deb.debian.org/debian), JOBS (build parallelism, default 2),
# PRONK_COMPONENTS (optional component subset for a quicker check, e.g. "common;idl;tools"),
# CONTEXT (build context, default this repository; e.g. a clean `git clone` of it),
# DOCKERFILE (default docker/Dockerfile of this repository), SMOKE=0 skips the functional runs,
# LOG (default /tmp/pronk_check_images.log), SUMMARY (markdown table, default
# /tmp/pronk_check_images_summary.md).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
ROOTFS="${ROOTFS:-/var/cache/pronk/bookworm-rootfs}"
MIRROR="${MIRROR:-http://deb.debian.org/debian}"
JOBS="${JOBS:-2}"
PRONK_COMPONENTS="${PRONK_COMPONENTS:-}"
TARGETS="${TARGETS:-planner learner sim hw_bridge tools}"
CONTEXT="${CONTEXT:-$repo}"
DOCKERFILE="${DOCKERFILE:-$repo/docker/Dockerfile}"
SMOKE="${SMOKE:-1}"
LOG="${LOG:-/tmp/pronk_check_images.log}"
SUMMARY="${SUMMARY:-/tmp/pronk_check_images_summary.md}"
BASE=localhost/debian:bookworm
podman=(podman --runtime runc)

[ "$(id -u)" -eq 0 ] || { echo "check_images: run as root (debootstrap, podman image mount, chroot)"; exit 2; }
for tool in debootstrap podman runc; do
  command -v "$tool" >/dev/null || { echo "check_images: $tool missing (scripts/install_deps.sh)"; exit 2; }
done
: > "$LOG"
step() { echo "check_images: $*"; echo "=== $*" >> "$LOG"; }
t_all=$(date +%s)

# 1. bookworm base image from Debian's packages (cached per machine).
if ! "${podman[@]}" image exists "$BASE"; then
  if [ ! -x "$ROOTFS/bin/bash" ]; then
    step "debootstrap --variant=minbase bookworm $ROOTFS"
    rm -rf "$ROOTFS" && mkdir -p "$ROOTFS"
    env -u COMPONENTS debootstrap --variant=minbase bookworm "$ROOTFS" "$MIRROR" >> "$LOG" 2>&1
  fi
  step "podman import $BASE"
  tar -C "$ROOTFS" -c . | "${podman[@]}" import - "$BASE" >> "$LOG" 2>&1
fi

# 2. the images (the deps and build stages are shared; only the first target builds them, the
#    others reuse the cached layers).
declare -A took
for t in $TARGETS; do
  step "build --target $t -> localhost/pronk/$t (context $CONTEXT)"
  t0=$(date +%s)
  "${podman[@]}" build --isolation chroot --build-arg BASE="$BASE" --build-arg JOBS="$JOBS" --build-arg COMPONENTS="$PRONK_COMPONENTS" \
    --ignorefile "$repo/docker/Dockerfile.dockerignore" \
    -f "$DOCKERFILE" --target "$t" -t "localhost/pronk/$t" "$CONTEXT" >> "$LOG" 2>&1 \
    || { echo "check_images: build of $t FAILED (see $LOG)"; exit 1; }
  took[$t]=$(( $(date +%s) - t0 ))
  echo "check_images: built $t in ${took[$t]} s"
done

# 3. each image: entrypoint --help, then a short functional run (chroot into the mounted image;
#    a scratch directory is bind-mounted on the image's /tmp for outputs: the mounted image is
#    read-only).
fail=0
scratch=$(mktemp -d /tmp/pronk_check_images.XXXXXX)
in_image() {  # in_image MNT CMD... : runs CMD inside the image root with the image's environment
  local mnt=$1; shift
  chroot "$mnt" /usr/bin/env -i HOME=/root LD_LIBRARY_PATH=/opt/pronk/lib \
    PATH=/opt/pronk/bin:/usr/local/bin:/usr/bin:/bin PYTHONPATH=/opt/pronk/lib "$@"
}
in_image_netns() {  # the same in a fresh network namespace (loopback only, tests/netns_run.sh)
  local mnt=$1; shift
  "$repo/tests/netns_run.sh" chroot "$mnt" /usr/bin/env -i HOME=/root LD_LIBRARY_PATH=/opt/pronk/lib \
    PATH=/opt/pronk/bin:/usr/local/bin:/usr/bin:/bin PYTHONPATH=/opt/pronk/lib PRONK_LOCALHOST_ONLY=1 "$@"
}
{
  echo "| image | build [s] | size | entrypoint | --help | functional check |"
  echo "|---|---|---|---|---|---|"
} > "$SUMMARY"
for t in $TARGETS; do
  entry="$("${podman[@]}" image inspect --format '{{index .Config.Entrypoint 0}}' "localhost/pronk/$t")"
  size="$("${podman[@]}" image inspect --format '{{.Size}}' "localhost/pronk/$t" | awk '{printf "%.2f GB", $1/1e9}')"
  mnt="$("${podman[@]}" image mount "localhost/pronk/$t")"
  help="ok"
  if in_image "$mnt" "$entry" --help > "/tmp/pronk_help_$t.txt" 2>&1; then
    echo "check_images: $t: $entry --help -> $(head -1 "/tmp/pronk_help_$t.txt")"
  else
    rc=$?
    help="FAILED (exit $rc)"
    echo "check_images: $t FAILED: $entry --help exited $rc:"; head -3 "/tmp/pronk_help_$t.txt"; fail=1
  fi
  smoke="-"
  if [ "$SMOKE" = 1 ]; then
    rm -rf "${scratch:?}"/*
    if ! mount --bind "$scratch" "$mnt/tmp"; then
      echo "check_images: $t: cannot bind-mount a scratch /tmp into the image"; fail=1
      echo "| $t | ${took[$t]} | $size | \`$entry\` | $help | FAILED: no scratch /tmp |" >> "$SUMMARY"
      "${podman[@]}" image umount "localhost/pronk/$t" > /dev/null
      continue
    fi
    case $t in
      planner) cmd=(sh -c "pronk-planner --help > /dev/null && pronk-plan --config /src/planner/config/elastic.yaml --out /tmp/plan.json")
               check() { /usr/bin/python3 -c "import json,sys; p=json.load(open(sys.argv[1])); assert p['solver']['status']=='converged', p['solver']; print('plan: converged, CoT %.4g' % p['cot'])" "$scratch/plan.json"; } ;;
      sim)     cmd=(sh -c "pronk-sim --stand --duration 0.5 --out /tmp/sim --no-plot && pronk-sim-node realtime --rtf 0 --duration 0.5")
               check() { [ -s "$scratch/sim/summary.json" ] && echo "sim: summary.json $(wc -c < "$scratch/sim/summary.json") B"; } ;;
      learner) cmd=(sh -c "pronk-learner --help > /dev/null && pronk-plan --config /src/planner/config/elastic.yaml --out /tmp/plan.json > /dev/null && pronk-learn --plan /tmp/plan.json --iterations 3 --no-plots --out /tmp/learn")
               check() { /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print('learn: %s iterations, status %s, mae %.3g' % (s['iterations_run'], s['status'], s['final_mae']))" "$scratch/learn/summary.json"; } ;;
      hw_bridge) cmd=(timeout --preserve-status -s INT 3 pronk-hw-bridge --config /src/hw_bridge/config/vcan_4bus.yaml --backend virtual)
               check() { grep -q "configured: 4 bus" "/tmp/pronk_smoke_$t.txt" && grep -q "finalized" "/tmp/pronk_smoke_$t.txt" && echo "hw_bridge: virtual backend configured, SIGINT -> finalized"; } ;;
      tools)   cmd=(sh -c "pronk-record --help && pronk-replay --help && pronk-bag --help && python3 -c 'import pronk_py, numpy, matplotlib; print(\"pronk_py types:\", len(pronk_py.known_types()))'")
               check() { grep -h "pronk_py types" "/tmp/pronk_smoke_$t.txt"; } ;;
      *)       cmd=(true); check() { true; } ;;
    esac
    if in_image_netns "$mnt" "${cmd[@]}" > "/tmp/pronk_smoke_$t.txt" 2>&1 && msg="$(check 2>&1)"; then
      smoke="ok: \`${cmd[*]}\`${msg:+ ($msg)}"
      echo "check_images: $t: functional check ok${msg:+: $msg}"
    else
      smoke="FAILED: \`${cmd[*]}\`"
      echo "check_images: $t: functional check FAILED: ${cmd[*]}"; tail -5 "/tmp/pronk_smoke_$t.txt"; fail=1
    fi
    umount "$mnt/tmp"
  fi
  echo "| $t | ${took[$t]} | $size | \`$entry\` | $help | ${smoke//|/\\|} |" >> "$SUMMARY"
  "${podman[@]}" image umount "localhost/pronk/$t" > /dev/null
done
rm -rf "$scratch"

# 4. the dashboard image needs ros:humble-ros-base from a registry: not buildable here.
echo "check_images: dashboard image (FROM ros:humble-ros-base) not built: no registry on this machine"
echo "check_images: total $(( $(date +%s) - t_all )) s, log $LOG, summary $SUMMARY"
cat "$SUMMARY"
exit $fail
