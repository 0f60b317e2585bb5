#!/bin/bash
# The virtual board: boots Debian's kernel under qemu-system (TCG, no KVM) with vkms, gpio-sim
# and uhid, runs `talkface run --display kms` inside (tests/vboard/init.sh) and checks the
# frames it drew (tests/vboard/check_frames.py). docs/virtual-board.md explains it.
#
#   run.sh x86_64 BUILD_DIR [WORK_DIR]
#
# BUILD_DIR: a talkface build tree of the guest's architecture (firmware_app/talkface, assets/).
# WORK_DIR (default BUILD_DIR/vboard-ARCH): modules, initramfs, console log, results.
# Anything missing (qemu, the kernel package, headers, a build output) is an error that names
# what to install: this test never skips.
# Environment: VBOARD_TIMEOUT (s, default 1200), VBOARD_MODE (640x480), VBOARD_WPM (120),
# VBOARD_DUMP_EVERY (1), VBOARD_KEY_MS (600), VBOARD_SMP (2), VBOARD_MEM (2048 MB), VBOARD_CPU
# (Nehalem: no AVX, so llvmpipe's 128-bit code, which TCG runs about twice as fast as AVX2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
arch=${1:?usage: run.sh x86_64 BUILD_DIR [WORK_DIR]}
build=$(cd "${2:?usage: run.sh x86_64 BUILD_DIR [WORK_DIR]}" && pwd)
work=${3:-$build/vboard-$arch}
fail() { echo "vboard: FAIL: $*" >&2; exit 1; }
start=$(date +%s.%N)
step() { printf 'vboard: [%6.1f s] %s\n' "$(echo "$(date +%s.%N) - $start" | bc 2>/dev/null || echo 0)" "$*"; }

case $arch in
  x86_64)
    debarch=amd64 triple=x86_64-linux-gnu kmake=x86 qemu=qemu-system-x86_64
    qemu_args=(-M q35 -cpu "${VBOARD_CPU:-Nehalem}" -accel tcg,thread=multi)
    console=ttyS0
    ;;
  *) fail "unknown board '$arch' (x86_64)" ;;
esac
command -v $qemu >/dev/null || fail "$qemu not found (install qemu-system-x86: tests/vboard/install.sh)"
for t in readelf modinfo modprobe depmod cpio gcc make python3 tar; do
  command -v $t >/dev/null || fail "$t not found (tests/vboard/install.sh installs what the board needs)"
done

# The kernel: whatever linux-image-$debarch (the meta package) depends on now.
dep=$(dpkg-query -W -f='${Depends}' "linux-image-$debarch" 2>/dev/null) ||
  fail "linux-image-$debarch is not installed (tests/vboard/install.sh)"
kver=$(sed -n 's/^linux-image-\([^ ,]*\).*/\1/p' <<<"$dep")
[ -n "$kver" ] || fail "cannot read the kernel release from linux-image-$debarch's Depends: '$dep'"
kernel=/boot/vmlinuz-$kver
[ -r "$kernel" ] || fail "no $kernel (package linux-image-$kver)"
[ -d "/usr/src/linux-headers-$kver" ] || fail "no headers for $kver (install linux-headers-$kver)"

talkface=$build/firmware_app/talkface
[ -x "$talkface" ] || fail "no $talkface (build the talkface target in $build)"
face=$(dirname "$(find "$build/assets/faces" -name face.json -path '*default*' 2>/dev/null | head -n 1)")
[ -d "$face" ] && [ "$face" != . ] || fail "no default face under $build/assets/faces (build talkface_default_face)"

mkdir -p "$work"
step "board $arch, kernel $kver, talkface from $build"

# Modules: rebuilt when the kernel changed (the stamp names the release they were built for).
if [ "$(cat "$work/modules/kver" 2>/dev/null)" != "$kver" ] || [ ! -f "$work/modules/vkms.ko" ]; then
  rm -f "$work/modules/kver"
  bash "$here/build-modules.sh" "$kver" "$work/modules" "$kmake"
  echo "$kver" >"$work/modules/kver"
fi
step "modules ready"
gcc -static -O2 -Wall -Wextra -Werror -o "$work/uhid-kbd" "$here/uhid-kbd.c" || fail "uhid-kbd did not build"
bash "$here/make-initramfs.sh" "$work/initramfs.cpio" "$triple" / "$kver" "$work/modules" "$work/uhid-kbd" \
  "$talkface" "$build/assets" "$face"
step "initramfs ready"

# Results come back as a tar archive written onto a raw virtio disk.
rm -rf "$work/results" "$work/results.img"
mkdir -p "$work/results"
truncate -s 768M "$work/results.img"
append="console=$console panic=-1 loglevel=4 VBOARD_MODE=${VBOARD_MODE:-640x480} VBOARD_WPM=${VBOARD_WPM:-120}"
append+=" VBOARD_DUMP_EVERY=${VBOARD_DUMP_EVERY:-1} VBOARD_KEY_MS=${VBOARD_KEY_MS:-600}"
step "booting qemu (TCG)"
set +e
timeout "${VBOARD_TIMEOUT:-1200}" $qemu "${qemu_args[@]}" -smp "${VBOARD_SMP:-2}" -m "${VBOARD_MEM:-2048}" \
  -nographic -vga none -nic none -no-reboot -serial mon:stdio \
  -kernel "$kernel" -initrd "$work/initramfs.cpio" -append "$append" \
  -drive "file=$work/results.img,format=raw,if=virtio" </dev/null >"$work/console.log" 2>&1
qrc=$?
set -e
grep -a '^vboard:' "$work/console.log" || true
step "qemu exited ($qrc)"
[ $qrc -eq 124 ] && fail "qemu timed out after ${VBOARD_TIMEOUT:-1200} s (console: $work/console.log)"
grep -aq '^vboard: done rc=' "$work/console.log" || {
  tail -n 40 "$work/console.log" >&2
  fail "the board did not finish its script (console: $work/console.log)"
}
tar -xf "$work/results.img" -C "$work/results" || fail "no results archive on the virtio disk"
echo "--- talkface.log (guest)"; cat "$work/results/talkface.log" || true
python3 "$here/check_frames.py" "$work/results" || fail "frame checks failed (frames: $work/results/frames)"
step "PASS"
