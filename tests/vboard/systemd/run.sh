#!/bin/bash
# The systemd virtual board (docs/virtual-board.md, "The systemd board"): the packaged talkface
# proven as a user gets it. Boots a Debian 12 root with systemd as PID 1 (make-root.sh, made by
# debootstrap once and cached) on the host's Debian kernel under qemu-system-x86_64 (TCG), where
# guest.sh installs the .deb with apt, starts talkface.service on vkms and checks the socket's
# permissions, the watchdog and the purge; check_board.py reads the results on the host.
#
#   run.sh PKG_DIR [WORK_DIR]
#
# PKG_DIR: where CPack put talkface_VERSION_amd64.deb (the pkg preset: cmake --preset pkg &&
# cmake --build --preset pkg && cpack --preset pkg, which writes build/pkg). WORK_DIR (default
# PKG_DIR/vboard-systemd): vkms.ko, the per-run disk, console.log, results/.
# Anything missing (qemu, the kernel, debootstrap, the .deb) is an error naming what to install:
# this test never skips. The first run makes the root (debootstrap, needs root and the network
# to Debian); later runs boot the cached one.
# Environment: VBOARD_DEB_CACHE (default /var/cache/talkface-vboard: the root goes in its
# systemd-root/), VBOARD_TIMEOUT (s, default 900, a boot), VBOARD_WATCHDOG_S (30: the drop-in's
# WatchdogSec, three times the unit's, as TCG draws about ten times slower than a board),
# VBOARD_START_S (600: the drop-in's TimeoutStartSec), VBOARD_BOOT_TIMEOUT (s, default 270:
# a boot that has not started the test by then is shown and tried once more), VBOARD_SMP (2), VBOARD_MEM (2048 MB),
# VBOARD_CPU (Nehalem, as the other x86-64 board: llvmpipe's 128-bit code runs faster under TCG).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
usage="usage: run.sh PKG_DIR [WORK_DIR]"
fail() { echo "vboard: systemd: FAIL: $*" >&2; exit 1; }
make_deb="cmake --preset pkg && cmake --build --preset pkg && cpack --preset pkg"
[ -d "${1:?$usage}" ] || fail "$1: no such folder, so no .deb to install (make it first: $make_deb)"
pkg=$(cd "$1" && pwd)
work=${2:-$pkg/vboard-systemd}
start=$(date +%s.%N)
step() { printf 'vboard: systemd: [%6.1f s] %s\n' "$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')" "$*"; }

command -v qemu-system-x86_64 >/dev/null || fail "qemu-system-x86_64 not found (install qemu-system-x86: tests/vboard/install.sh)"
for t in dpkg-deb dpkg-query python3 tar modinfo make gcc; do
  command -v $t >/dev/null || fail "$t not found (tests/vboard/install.sh installs what the board needs)"
done
deb=$(ls -t "$pkg"/talkface_*_amd64.deb 2>/dev/null | head -n 1) || fail "no talkface_*_amd64.deb in $pkg ($make_deb)"
[ -n "$deb" ] || fail "no talkface_*_amd64.deb in $pkg ($make_deb)"
depends=$(dpkg-deb -f "$deb" Depends) || fail "$deb: cannot read its Depends"

# The kernel: whatever linux-image-amd64 (the meta package) depends on now, as the x86-64 board.
dep=$(dpkg-query -W -f='${Depends}' linux-image-amd64 2>/dev/null) ||
  fail "linux-image-amd64 is not installed (tests/vboard/install.sh)"
kver=$(sed -n 's/^linux-image-\([^ ,]*\).*/\1/p' <<<"$dep")
[ -n "$kver" ] || fail "cannot read the kernel release from linux-image-amd64's Depends: '$dep'"
kernel=/boot/vmlinuz-$kver
[ -r "$kernel" ] || fail "cannot read $kernel (package linux-image-$kver; it is root's only)"
step "kernel $kver, package $(basename "$deb")"

mkdir -p "$work"
# vkms, built against the kernel's headers (tests/vboard/build-modules.sh, shared with the other
# boards); rebuilt when the kernel changed.
if [ "$(cat "$work/modules/kver" 2>/dev/null)" != "$kver" ] || [ ! -f "$work/modules/vkms.ko" ]; then
  rm -f "$work/modules/kver"
  bash "$here/../build-modules.sh" "$kver" "$work/modules" x86 >&2
  echo "$kver" >"$work/modules/kver"
fi
step "vkms.ko ready"

cache=${VBOARD_DEB_CACHE:-/var/cache/talkface-vboard}/systemd-root
rootdir=$(bash "$here/make-root.sh" "$cache" "$kver" "$depends" | tail -n 1) || fail "no Debian root (see above)"
step "root ready: $rootdir"

# The run's disk: a tar archive of guest.sh, its settings, the .deb and vkms.ko, which the guest
# unpacks and overwrites with its results.
in=$work/in
rm -rf "$in" "$work/results" "$work/disk.img"
mkdir -p "$in" "$work/results"
cp "$here/guest.sh" "$in/guest.sh"
cp "$deb" "$in/talkface.deb"
cp "$work/modules/vkms.ko" "$in/vkms.ko"
printf 'VBOARD_WATCHDOG_S=%s\nVBOARD_START_S=%s\n' "${VBOARD_WATCHDOG_S:-30}" "${VBOARD_START_S:-600}" >"$in/env"

con=$work/console.log
# One boot of the board. A boot that has not reached guest.sh's first line within
# VBOARD_BOOT_TIMEOUT (host wall time; 27 s is usual, so the default allows ten times that on a
# loaded machine) is stopped and shown: the console's last lines say where it stood. It is then
# booted once more, from the same untouched root (snapshot=on), and the run says so loudly: a
# second hang fails the test. A board that did start has the whole VBOARD_TIMEOUT.
boot() {
  local attempt=$1 boot0 t
  rm -f "$con"
  # The run's disk is rewritten for every boot: guest.sh writes its results over it.
  tar -cf "$work/disk.img" -C "$in" .
  truncate -s 512M "$work/disk.img"
  step "booting qemu (TCG), attempt $attempt"
  boot0=$(date +%s.%N)
  timeout "${VBOARD_TIMEOUT:-900}" qemu-system-x86_64 -M q35 -cpu "${VBOARD_CPU:-Nehalem}" -accel tcg,thread=multi \
    -smp "${VBOARD_SMP:-2}" -m "${VBOARD_MEM:-2048}" -nographic -vga none -nic none -no-reboot -serial mon:stdio \
    -kernel "$kernel" -initrd "$rootdir/initrd.img" \
    -append "console=ttyS0 root=/dev/vda rw panic=-1 loglevel=4 systemd.show_status=error" \
    -drive "if=virtio,format=raw,file=$rootdir/root.img,snapshot=on" \
    -drive "if=virtio,format=raw,file=$work/disk.img" </dev/null >"$con" 2>&1 &
  qpid=$!
  # Boot to the test: host wall time from qemu's start to guest.sh's first line.
  while kill -0 $qpid 2>/dev/null && ! grep -aq 'vboard: debian .* up ' "$con" 2>/dev/null; do
    t=$(awk -v a="$boot0" -v b="$(date +%s.%N)" 'BEGIN { printf "%d", b - a }')
    if [ "$t" -ge "${VBOARD_BOOT_TIMEOUT:-270}" ]; then
      kill $qpid 2>/dev/null; wait $qpid 2>/dev/null || true
      echo "vboard: systemd: the boot did not reach guest.sh in $t s; the console's last lines:" >&2
      tail -n 30 "$con" | tr -d '\r' | sed 's/^/  console: /' >&2
      return 2
    fi
    sleep 0.2
  done
  grep -aq 'vboard: debian .* up ' "$con" &&
    step "boot to systemd's multi-user.target and guest.sh: $(awk -v a="$boot0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s host wall time"
  qrc=0
  wait $qpid || qrc=$?
  return 0
}
qrc=0
if ! boot 1; then
  echo "vboard: systemd: WARNING: the first boot hung before the test began; booting again (attempt 2 of 2)" >&2
  boot 2 || fail "the board hung twice before the test began (console: $con)"
fi
# The guest's lines come through the journal to the console, after its prefix.
grep -ao 'vboard: .*' "$con" | tr -d '\r' || true
step "qemu exited ($qrc)"
if [ $qrc -ne 0 ]; then
  tail -n 30 "$con" | tr -d '\r' | sed 's/^/  console: /' >&2
  [ $qrc -ne 124 ] || fail "qemu timed out after ${VBOARD_TIMEOUT:-900} s (console: $con)"
fi
grep -aq 'vboard: done rc=' "$con" || { tail -n 40 "$con" >&2; fail "the board did not finish its script (console: $con)"; }
tar -xf "$work/disk.img" -C "$work/results" || fail "no results archive on the board's disk"
python3 "$here/check_board.py" "$work/results" || fail "checks failed (results: $work/results, console: $con)"
step "PASS"
