#!/bin/bash
# The virtual board: boots Debian's kernel under qemu-system (TCG, no KVM) with vkms, gpio-sim
# and uhid, runs `talkface run --display kms` inside (tests/vboard/init.sh) and checks the
# frames it drew (tests/vboard/check_frames.py) and that it put the display back on SIGTERM
# (tests/vboard/check_kms_state.py), once with the atomic and once with the legacy KMS API;
# the voice plays into snd-aloop's card and tests/vboard/check_sync.py checks lip sync against
# what the card played, and the card going away and coming back mid-speech.
# docs/virtual-board.md explains it.
#
#   run.sh x86_64|aarch64 BUILD_DIR [WORK_DIR]
#
# x86_64 boots the installed linux-image-amd64 under qemu-system-x86_64 (-M q35); aarch64 boots
# Debian's arm64 kernel under qemu-system-aarch64 (-M virt -cpu cortex-a57), unpacked from the
# .debs tests/vboard/install.sh fetched (tests/vboard/guest-kernel.sh), with the modules
# cross-built against its headers and Mesa's arm64 driver from the :arm64 packages.
# BUILD_DIR: a talkface build tree of the guest's architecture (firmware_app/talkface, assets/).
# WORK_DIR (default BUILD_DIR/vboard-ARCH): modules, initramfs, console-API.log, results/API.
# Anything missing (qemu, the kernel package, headers, a build output) is an error that names
# what to install: this test never skips.
# Environment: VBOARD_KMS_APIS ("atomic legacy": one boot per API, in this order),
# VBOARD_TIMEOUT (s, default 1200, per boot), VBOARD_MODE (640x480), VBOARD_WPM (120),
# VBOARD_DUMP_EVERY (1), VBOARD_KEY_MS (600), VBOARD_WATCHDOG_S (20: twice the unit's WatchdogSec,
# as TCG draws about ten times slower than a board; the longest the frame loop may go unfed), VBOARD_EXIT_S (30: how long talkface may take to
# exit after SIGTERM), VBOARD_SMP (2), VBOARD_MEM (2048 MB), VBOARD_CPU
# (x86_64: Nehalem: no AVX, so llvmpipe's 128-bit code, which TCG runs about twice as fast as
# AVX2; aarch64: cortex-a57), VBOARD_DEB_CACHE (aarch64: where install.sh put the .debs,
# default /var/cache/talkface-vboard).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
usage="usage: run.sh x86_64|aarch64 BUILD_DIR [WORK_DIR]"
arch=${1:?$usage}
build=$(cd "${2:?$usage}" && pwd)
work=${3:-$build/vboard-$arch}
fail() { echo "vboard: FAIL: $*" >&2; exit 1; }
start=$(date +%s.%N)
step() { printf 'vboard: [%6.1f s] %s\n' "$(echo "$(date +%s.%N) - $start" | bc 2>/dev/null || echo 0)" "$*"; }

case $arch in
  x86_64)
    debarch=amd64 triple=x86_64-linux-gnu kmake=x86 qemu=qemu-system-x86_64
    qemu_args=(-M q35 -cpu "${VBOARD_CPU:-Nehalem}" -accel tcg,thread=multi)
    console=ttyS0 cc=gcc qpkg=qemu-system-x86
    # The kernel's check that the IO-APIC timer ticks waits a fixed number of loops, which a
    # loaded host's TCG can outrun: "IO-APIC + timer doesn't work!", a panic at 0.056 s (seen at
    # a load average of 9). The timer works; the check is skipped.
    kargs=no_timer_check
    disk=(-drive "if=virtio,format=raw,file=$work/results.img") display=(-vga none)
    ;;
  aarch64)
    debarch=arm64 triple=aarch64-linux-gnu kmake=arm64 qemu=qemu-system-aarch64
    qemu_args=(-M virt -cpu "${VBOARD_CPU:-cortex-a57}" -accel tcg,thread=multi)
    console=ttyAMA0 cc=aarch64-linux-gnu-gcc qpkg=qemu-system-arm kargs=
    # virtio over PCI, as on x86_64 (init.sh loads virtio_pci; the virt machine's PCIe host
    # bridge driver is built into Debian's arm64 kernel). The virt machine has no display.
    disk=(-drive "if=none,id=results,format=raw,file=$work/results.img" -device virtio-blk-pci,drive=results) display=()
    ;;
  *) fail "unknown board '$arch' (x86_64 or aarch64)" ;;
esac
command -v $qemu >/dev/null || fail "$qemu not found (install $qpkg: tests/vboard/install.sh)"
for t in readelf modinfo modprobe depmod cpio gcc make python3 tar dpkg-deb; do
  command -v $t >/dev/null || fail "$t not found (tests/vboard/install.sh installs what the board needs)"
done
command -v $cc >/dev/null || fail "$cc not found (the $debarch cross compiler: scripts/install-cross.sh $debarch)"

mkdir -p "$work"
if [ "$arch" = x86_64 ]; then
  # The kernel: whatever linux-image-$debarch (the meta package) depends on now.
  dep=$(dpkg-query -W -f='${Depends}' "linux-image-$debarch" 2>/dev/null) ||
    fail "linux-image-$debarch is not installed (tests/vboard/install.sh)"
  kver=$(sed -n 's/^linux-image-\([^ ,]*\).*/\1/p' <<<"$dep")
  [ -n "$kver" ] || fail "cannot read the kernel release from linux-image-$debarch's Depends: '$dep'"
  kernel=/boot/vmlinuz-$kver modroot=/ headers=/usr/src/linux-headers-$kver
else
  # A foreign kernel, unpacked (not installed) from the .debs install.sh fetched.
  kroot=$work/guest-kernel
  kver=$(bash "$here/guest-kernel.sh" unpack "$debarch" "${VBOARD_DEB_CACHE:-/var/cache/talkface-vboard}" "$kroot") ||
    fail "no $debarch guest kernel (see above)"
  kernel=$kroot/boot/vmlinuz-$kver modroot=$kroot headers=$kroot/usr/src/linux-headers-$kver
  export VBOARD_BUSYBOX=$kroot/busybox/bin/busybox
  file -L "$VBOARD_BUSYBOX" | grep -q 'statically linked' || fail "$VBOARD_BUSYBOX is not a static busybox"
fi
[ -r "$kernel" ] || fail "no $kernel (package linux-image-$kver)"
[ -d "$headers" ] || fail "no headers for $kver at $headers (install linux-headers-$kver)"

talkface=$build/firmware_app/talkface
[ -x "$talkface" ] || fail "no $talkface (build the talkface target in $build)"
machine=$(readelf -h "$talkface" | sed -n 's/^ *Machine: *//p')
case $arch/$machine in
  x86_64/*X86-64*|aarch64/AArch64) ;;
  *) fail "$talkface is built for '$machine', not for the $arch board (BUILD_DIR must be a $debarch build)" ;;
esac
face=$(dirname "$(find "$build/assets/faces" -name face.json -path '*default*' 2>/dev/null | head -n 1)")
[ -d "$face" ] && [ "$face" != . ] || fail "no default face under $build/assets/faces (build talkface_default_face)"

step "board $arch, kernel $kver, talkface from $build"

# Modules: rebuilt when the kernel changed (the stamp names the release they were built for).
if [ "$(cat "$work/modules/kver" 2>/dev/null)" != "$kver" ] || [ ! -f "$work/modules/vkms.ko" ]; then
  rm -f "$work/modules/kver"
  bash "$here/build-modules.sh" "$kver" "$work/modules" "$kmake" "$headers"
  echo "$kver" >"$work/modules/kver"
fi
step "modules ready"
mkdir -p "$work/helpers"
for h in uhid-kbd notify-sink; do
  $cc -static -O2 -Wall -Wextra -Werror -o "$work/helpers/$h" "$here/$h.c" || fail "$h did not build"
done
# The loopback recorder needs alsa-lib (Debian has no static one): linked against its library.
$cc -O2 -Wall -Wextra -Werror -o "$work/helpers/loop-rec" "$here/loop-rec.c" -lasound ||
  fail "loop-rec did not build (install libasound2-dev$([ $debarch = amd64 ] || echo :$debarch))"
bash "$here/make-initramfs.sh" "$work/initramfs.cpio" "$triple" "$modroot" "$kver" "$work/modules" "$work/helpers" \
  "$talkface" "$build/assets" "$face"
step "initramfs ready"

# The board boots once per modesetting API (VBOARD_KMS_APIS, default "atomic legacy"): the same
# script, `talkface run --kms-api API`, so the one frame loop is proven on both KMS paths.
# boot API: one qemu run; results in $work/results/API, the console in $work/console-API.log.
boot() {
  local api=$1 res=$work/results/$1 con=$work/console-$1.log
  # Results come back as a tar archive written onto a raw virtio disk.
  rm -rf "$res" "$work/results.img"
  mkdir -p "$res"
  truncate -s 768M "$work/results.img"
  local append="console=$console $kargs panic=-1 loglevel=4 VBOARD_MODE=${VBOARD_MODE:-640x480} VBOARD_WPM=${VBOARD_WPM:-120}"
  append+=" VBOARD_DUMP_EVERY=${VBOARD_DUMP_EVERY:-1} VBOARD_KEY_MS=${VBOARD_KEY_MS:-600}"
  append+=" VBOARD_EXIT_S=${VBOARD_EXIT_S:-30} VBOARD_WATCHDOG_S=${VBOARD_WATCHDOG_S:-20} VBOARD_KMS_API=$api"
  append+=" VBOARD_SOUND=$sound"
  step "$api: booting qemu (TCG)"
  rm -f "$con"
  local boot0 boot qpid qrc
  boot0=$(date +%s.%N)
  timeout "${VBOARD_TIMEOUT:-1200}" $qemu "${qemu_args[@]}" -smp "${VBOARD_SMP:-2}" -m "${VBOARD_MEM:-2048}" \
    -nographic "${display[@]}" -nic none -no-reboot -serial mon:stdio \
    -kernel "$kernel" -initrd "$work/initramfs.cpio" -append "$append" \
    "${disk[@]}" </dev/null >"$con" 2>&1 &
  qpid=$!
  # Boot to the test shell: host wall time from qemu's start to /init's first line.
  while kill -0 $qpid 2>/dev/null && ! grep -aq 'vboard: kernel .* up at' "$con" 2>/dev/null; do sleep 0.05; done
  if grep -aq 'vboard: kernel .* up at' "$con"; then
    boot=$(awk -v a="$boot0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
    step "$api: boot to the test shell (/init): $boot s host wall time$(awk -v t="$boot" 'BEGIN { if (t > 10) print " (over the 10 s aimed at)" }')"
  fi
  set +e
  wait $qpid
  qrc=$?
  set -e
  grep -a '^vboard:' "$con" || true
  step "$api: qemu exited ($qrc)"
  [ $qrc -eq 124 ] && fail "$api: qemu timed out after ${VBOARD_TIMEOUT:-1200} s (console: $con)"
  grep -aq '^vboard: done rc=' "$con" || {
    tail -n 40 "$con" >&2
    fail "$api: the board did not finish its script (console: $con)"
  }
  tar -xf "$work/results.img" -C "$res" || fail "$api: no results archive on the virtio disk"
  echo "--- talkface.log (guest, kms_api $api)"; cat "$res/talkface.log" || true
  # Both checkers run, so a failed run shows all that went wrong.
  local frames_rc=0 kms_rc=0 sync_rc=0
  python3 "$here/check_frames.py" "$res" "$api" || frames_rc=$?
  python3 "$here/check_kms_state.py" "$res" || kms_rc=$?
  [ "$sound" = 0 ] || python3 "$here/check_sync.py" "$res" || sync_rc=$?
  [ $frames_rc -eq 0 ] || fail "$api: frame checks failed (frames: $res/frames)"
  [ $sync_rc -eq 0 ] || fail "$api: the sound checks failed (lip sync, card loss: $res/loop.raw, frames.tsv)"
  [ $kms_rc -eq 0 ] || fail "$api: the display was not restored after SIGTERM (states: $res/kms-state-*.txt)"
  step "$api: PASS"
}
rm -rf "$work/results"
# The sound and agent steps (lip sync, the card's loss, keyboard -> agent -> face) on the first
# boot only: they do not depend on the KMS API, and they make a boot about twice as long.
sound=1
for api in ${VBOARD_KMS_APIS:-atomic legacy}; do
  case $api in atomic|legacy) ;; *) fail "VBOARD_KMS_APIS: '$api' is not atomic or legacy" ;; esac
  boot "$api"
  sound=0
done
step "PASS"
