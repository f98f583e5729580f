#!/usr/bin/env bash
# Real-kernel SocketCAN test of the hardware bridge.
#
# Boots the Debian kernel (linux-image-amd64's dependency, fetched with
# `apt-get download` and cached per machine) under qemu-system-x86_64 with
# TCG (no KVM), no network device, an initramfs holding busybox, the can /
# can-raw / can-dev / vcan modules of that kernel and the two test binaries
# with their shared libraries. Inside the VM: vcan0..vcan3 come up,
# pronk-can-emulator emulates the 12 actuators, pronk-hw-vmcheck runs the
# bridge's SocketCAN transport (enable, command/reply on all buses,
# watchdog -> damping, disable). PASS/FAIL comes back over the serial console.
#
# usage: run_vmtest.sh EMULATOR_BIN VMCHECK_BIN CALIB_YAML
# env:   PRONK_VMTEST_CACHE (default /var/cache/pronk-vmtest, else ~/.cache/pronk-vmtest)
#        PRONK_VMTEST_TIMEOUT_S (default 180)
set -euo pipefail

EMU_BIN=${1:?usage: run_vmtest.sh EMULATOR_BIN VMCHECK_BIN CALIB_YAML}
CHECK_BIN=${2:?missing VMCHECK_BIN}
CALIB=${3:?missing CALIB_YAML}
TIMEOUT_S=${PRONK_VMTEST_TIMEOUT_S:-180}
t_start=$(date +%s.%N)

log() { echo "vmtest: $*"; }
die() { echo "vmtest: FAIL: $*"; exit 1; }

for tool in qemu-system-x86_64 busybox cpio gzip dpkg-deb; do
  command -v "$tool" >/dev/null || die "missing tool '$tool' (scripts/install_deps.sh installs it)"
done
BUSYBOX=$(command -v busybox)
if ldd "$BUSYBOX" >/dev/null 2>&1; then die "$BUSYBOX is not static (install busybox-static)"; fi

CACHE=${PRONK_VMTEST_CACHE:-/var/cache/pronk-vmtest}
if ! mkdir -p "$CACHE" 2>/dev/null || [ ! -w "$CACHE" ]; then
  CACHE=${HOME:-/tmp}/.cache/pronk-vmtest
  mkdir -p "$CACHE"
fi

# ---- kernel package: resolve the ABI (never hard-coded), download once ----
PKG=""
if command -v apt-cache >/dev/null; then
  PKG=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
fi
DEB=""
if [ -n "$PKG" ]; then
  DEB=$(ls "$CACHE"/"${PKG}"_*.deb 2>/dev/null | head -1 || true)
  if [ -z "$DEB" ]; then
    log "downloading $PKG into $CACHE"
    (cd "$CACHE" && apt-get download "$PKG" >/dev/null) || die "apt-get download $PKG failed"
    DEB=$(ls "$CACHE"/"${PKG}"_*.deb | head -1)
  fi
else
  DEB=$(ls "$CACHE"/linux-image-*-amd64_*.deb 2>/dev/null | sort -V | tail -1 || true)
  [ -n "$DEB" ] || die "cannot resolve linux-image-amd64 (apt-cache) and no cached kernel in $CACHE"
  PKG=$(basename "$DEB" | cut -d_ -f1)
fi
KVER=${PKG#linux-image-}
KDIR="$CACHE/$KVER"
if [ ! -f "$KDIR/.extracted" ]; then
  log "extracting vmlinuz and CAN modules of $KVER"
  rm -rf "$KDIR" && mkdir -p "$KDIR"
  dpkg-deb --fsys-tarfile "$DEB" | tar -x -C "$KDIR" --wildcards \
    "./boot/vmlinuz-$KVER" \
    "./lib/modules/$KVER/kernel/net/can/can.ko*" \
    "./lib/modules/$KVER/kernel/net/can/can-raw.ko*" \
    "./lib/modules/$KVER/kernel/drivers/net/can/dev/can-dev.ko*" \
    "./lib/modules/$KVER/kernel/drivers/net/can/vcan.ko*"
  touch "$KDIR/.extracted"
fi
VMLINUZ="$KDIR/boot/vmlinuz-$KVER"
[ -f "$VMLINUZ" ] || die "no kernel image in $KDIR"

# ---- initramfs ----
WORK=$(mktemp -d /tmp/pronk-vmtest.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
ROOT="$WORK/root"
mkdir -p "$ROOT"/{bin,sbin,etc,proc,sys,dev,tmp,lib/modules}
cp "$BUSYBOX" "$ROOT/bin/busybox"
for a in sh mount insmod sleep cat echo poweroff ip grep kill ls dmesg uname; do ln -s busybox "$ROOT/bin/$a"; done
MODBASE="$KDIR/lib/modules/$KVER/kernel"
for m in net/can/can net/can/can-raw drivers/net/can/dev/can-dev drivers/net/can/vcan; do
  src=$(ls "$MODBASE/$m".ko* | head -1)
  name=$(basename "$m")
  case "$src" in
    *.ko) cp "$src" "$ROOT/lib/modules/$name.ko" ;;
    *.ko.xz) xz -dc "$src" > "$ROOT/lib/modules/$name.ko" ;;
    *.ko.zst) zstd -qdc "$src" > "$ROOT/lib/modules/$name.ko" ;;
    *) die "unexpected module file $src" ;;
  esac
done
cp "$EMU_BIN" "$ROOT/bin/pronk-can-emulator"
cp "$CHECK_BIN" "$ROOT/bin/pronk-hw-vmcheck"
cp "$CALIB" "$ROOT/etc/calib.yaml"
# Shared libraries of the test binaries (and the dynamic loader).
for lib in $( (ldd "$EMU_BIN"; ldd "$CHECK_BIN") | awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}' | sort -u); do
  mkdir -p "$ROOT$(dirname "$lib")"
  cp -L "$lib" "$ROOT$lib"
done

cat > "$ROOT/init" <<'INIT'
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
echo "VMTEST kernel $(uname -r)"
for m in can can-raw can-dev vcan; do
  insmod /lib/modules/$m.ko || echo "VMTEST insmod $m failed"
done
for i in 0 1 2 3; do
  ip link add dev vcan$i type vcan && ip link set vcan$i up || echo "VMTEST vcan$i setup failed"
done
/bin/pronk-can-emulator --config /etc/calib.yaml --substep-us 100 > /tmp/emu.log 2>&1 &
EMU=$!
n=0
while ! grep -q EMU_READY /tmp/emu.log 2>/dev/null && [ $n -lt 100 ]; do sleep 0.1; n=$((n+1)); done
cat /tmp/emu.log
/bin/pronk-hw-vmcheck --config /etc/calib.yaml
RC=$?
sleep 0.3
kill -TERM $EMU
wait $EMU
grep EMU_ /tmp/emu.log | grep -v EMU_READY
echo "VMTEST_RC=$RC"
poweroff -f
INIT
chmod +x "$ROOT/init"
(cd "$ROOT" && find . | cpio -o -H newc --quiet | gzip -1 > "$WORK/initrd.gz")
t_prep=$(date +%s.%N)
log "initramfs $(du -h "$WORK/initrd.gz" | cut -f1), kernel $KVER, prepared in $(echo "$t_prep - $t_start" | bc 2>/dev/null || echo '?') s"

# ---- boot (TCG, no network device, no reboot) ----
OUT="$WORK/serial.log"
set +e
timeout "$TIMEOUT_S" qemu-system-x86_64 -accel tcg -m 256 -smp 1 -nodefaults -nographic \
  -serial stdio -nic none -no-reboot \
  -kernel "$VMLINUZ" -initrd "$WORK/initrd.gz" \
  -append "console=ttyS0 quiet panic=-1" < /dev/null > "$OUT" 2>&1
QRC=$?
set -e
t_end=$(date +%s.%N)
tr -d '\r' < "$OUT" | grep -E "^(VMTEST|VMCHECK|EMU)" || true
log "qemu exit $QRC, VM wall time $(echo "$t_end - $t_prep" | bc 2>/dev/null || echo '?') s"
if [ $QRC -eq 124 ]; then tail -30 "$OUT"; die "VM timed out after $TIMEOUT_S s"; fi
grep -q "VMCHECK PASS" "$OUT" || { tail -40 "$OUT"; die "bridge check did not pass"; }
grep -q "EMU_SUMMARY.*all_disabled=1" "$OUT" || die "emulator did not see every motor enabled, commanded and disabled"
grep -q "VMTEST_RC=0" "$OUT" || die "check exit code"
log "PASS"
