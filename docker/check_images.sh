#!/usr/bin/env bash
# Builds the component images for real on a machine without a Docker engine or registry
# (Debian podman + runc, base image from debootstrap) and checks that each image's entrypoint
# answers --help, run with chroot inside the mounted image (podman run cannot set rlimits in
# this VM; see ../shared/reference/containers.md). Slow: a full project build inside the image.
# Not part of ctest; run by hand or once per CI run:
#
#   sudo docker/check_images.sh                  # all component targets
#   TARGETS="tools" sudo docker/check_images.sh   # one target
#
# Environment: ROOTFS (debootstrap cache, default /var/cache/pronk/bookworm-rootfs),
# MIRROR (default http://deb.debian.org/debian), JOBS (build parallelism, default 2),
# PRONK_COMPONENTS (optional component subset for a quicker check, e.g. "common;idl;tools"),
# LOG (default /tmp/pronk_check_images.log).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
ROOTFS="${ROOTFS:-/var/cache/pronk/bookworm-rootfs}"
MIRROR="${MIRROR:-http://deb.debian.org/debian}"
JOBS="${JOBS:-2}"
PRONK_COMPONENTS="${PRONK_COMPONENTS:-}"
TARGETS="${TARGETS:-planner learner sim hw_bridge tools}"
LOG="${LOG:-/tmp/pronk_check_images.log}"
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

# 2. the images (the deps and build stages are shared; only the first target builds them).
declare -A took
for t in $TARGETS; do
  step "build --target $t -> localhost/pronk/$t"
  t0=$(date +%s)
  "${podman[@]}" build --isolation chroot --build-arg BASE="$BASE" --build-arg JOBS="$JOBS" --build-arg COMPONENTS="$PRONK_COMPONENTS" \
    --ignorefile "$repo/docker/Dockerfile.dockerignore" \
    -f "$repo/docker/Dockerfile" --target "$t" -t "localhost/pronk/$t" "$repo" >> "$LOG" 2>&1 \
    || { echo "check_images: build of $t FAILED (see $LOG)"; exit 1; }
  took[$t]=$(( $(date +%s) - t0 ))
done

# 3. each image's entrypoint answers --help (chroot into the mounted image).
fail=0
for t in $TARGETS; do
  entry="$("${podman[@]}" image inspect --format '{{index .Config.Entrypoint 0}}' "localhost/pronk/$t")"
  mnt="$("${podman[@]}" image mount "localhost/pronk/$t")"
  if chroot "$mnt" /usr/bin/env LD_LIBRARY_PATH=/opt/pronk/lib PATH=/opt/pronk/bin:/usr/bin:/bin \
       "$entry" --help > "/tmp/pronk_help_$t.txt" 2>&1; then
    echo "check_images: $t ok (build ${took[$t]} s): $entry --help -> $(head -1 "/tmp/pronk_help_$t.txt")"
  else
    echo "check_images: $t FAILED: $entry --help exited non-zero:"; head -5 "/tmp/pronk_help_$t.txt"; fail=1
  fi
  if [ "$t" = tools ]; then  # the tools image also carries the record/replay/bag executables
    for exe in pronk-record pronk-replay pronk-bag; do
      if chroot "$mnt" /usr/bin/env LD_LIBRARY_PATH=/opt/pronk/lib "/opt/pronk/bin/$exe" --help > /dev/null 2>&1; then
        echo "check_images: tools: $exe --help ok"
      else
        echo "check_images: tools: $exe --help FAILED"; fail=1
      fi
    done
  fi
  "${podman[@]}" image umount "localhost/pronk/$t" > /dev/null
done

# 4. the dashboard image needs ros:humble-ros-base from a registry: not buildable here.
echo "check_images: dashboard image (FROM ros:humble-ros-base) not built: no registry on this machine"
echo "check_images: total $(( $(date +%s) - t_all )) s, log $LOG"
exit $fail
