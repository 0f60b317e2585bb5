#!/bin/bash
# Packs the virtual board's initramfs (an uncompressed newc cpio): busybox as the shell, init.sh
# as /init, the kernel modules the test loads (with their dependencies from the kernel's own
# tree), talkface with every shared library it needs, Mesa's software driver (kms_swrast) behind
# GBM/EGL/GLES2, the default face, the lexicon and letter-to-sound model, the caption font and
# the XKB data.
#
#   make-initramfs.sh OUT.cpio TRIPLE MODROOT KVER EXTRA_KO_DIR HELPERS_DIR TALKFACE DATA_DIR FACE_DIR
#
# HELPERS_DIR: the board's helper programs, put in /usr/bin: uhid-kbd, notify-sink (static) and
# loop-rec (linked against alsa-lib, whose library and configuration come along).
#
# TRIPLE: x86_64-linux-gnu or aarch64-linux-gnu (libraries come from /usr/lib/TRIPLE, Debian's
# multiarch, so the arm64 board uses the arm64 packages installed for the cross build).
# MODROOT: the root holding lib/modules/KVER ("/" for the installed amd64 kernel).
# Shared libraries are resolved with readelf (DT_NEEDED), not ldd, so that a foreign
# architecture resolves the same way.
set -euo pipefail
out=$1 triple=$2 modroot=$3 kver=$4 extra=$5 helpers=$6 talkface=$7 data=$8 face=$9
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "vboard: make-initramfs: $*" >&2; exit 1; }
# The packages to name when a library is missing: the foreign architecture's, as NAME:ARCH.
case $triple in
  x86_64-linux-gnu) pkgarch= ;;
  aarch64-linux-gnu) pkgarch=:arm64 ;;
  arm-linux-gnueabihf) pkgarch=:armhf ;;
  *) fail "unknown TRIPLE '$triple'" ;;
esac
root=$(mktemp -d "${out%.cpio}.root.XXXXXX")
trap 'rm -rf "$root"' EXIT

# Debian 12's merged /usr: /bin, /lib and /lib64 are links into /usr.
mkdir -p "$root"/usr/{bin,lib/"$triple",lib64} "$root"/{proc,sys,dev,tmp,run,etc,talkface}
ln -s usr/bin "$root/bin"; ln -s usr/lib "$root/lib"; ln -s usr/lib64 "$root/lib64"; ln -s bin "$root/usr/sbin"; ln -s usr/bin "$root/sbin"

busybox=/bin/busybox
[ -x "$busybox" ] && file -L "$busybox" | grep -q 'statically linked' || fail "$busybox is not the static busybox (install busybox-static)"
if [ "$triple" != x86_64-linux-gnu ]; then
  busybox=${VBOARD_BUSYBOX:-}  # a static busybox of the guest's architecture (busybox-static:arm64, unpacked)
  [ -n "$busybox" ] && [ -x "$busybox" ] || fail "set VBOARD_BUSYBOX to a static busybox for $triple"
fi
cp "$busybox" "$root/usr/bin/busybox"
cp "$here/init.sh" "$root/init"
chmod +x "$root/init"
for h in uhid-kbd notify-sink loop-rec; do
  [ -x "$helpers/$h" ] || fail "no helper $helpers/$h"
  cp "$helpers/$h" "$root/usr/bin/$h"
done
cp "$talkface" "$root/usr/bin/talkface"

# --- shared libraries --------------------------------------------------------------------
libdirs=(/usr/lib/"$triple" /lib/"$triple" /usr/lib/"$triple"/dri)
declare -A seen=()
find_lib() {
  for d in "${libdirs[@]}"; do [ -e "$d/$1" ] && { echo "$d/$1"; return 0; }; done
  return 1
}
add_elf() {  # add_elf FILE: the ELF's DT_NEEDED, recursively, into usr/lib/TRIPLE
  local f=$1 n p
  for n in $(readelf -d "$f" 2>/dev/null | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    [ -n "${seen[$n]:-}" ] && continue
    seen[$n]=1
    p=$(find_lib "$n") || fail "$(basename "$f") needs $n, which is not in ${libdirs[*]} (install the package that has it${pkgarch:+, as NAME$pkgarch})"
    cp -L "$p" "$root/usr/lib/$triple/$n"
    add_elf "$p"
  done
}
interp=$(readelf -l "$talkface" | sed -n 's/.*Requesting program interpreter: \(.*\)]/\1/p')
[ -n "$interp" ] || fail "$talkface has no program interpreter"
mkdir -p "$root$(dirname "$interp")"
cp -L "$interp" "$root$interp" 2>/dev/null || cp -L "/usr/lib/$triple/$(basename "$interp")" "$root$interp"
add_elf "$talkface"
add_elf "$helpers/loop-rec"
# What Mesa and glvnd dlopen rather than link: the EGL vendor library and the DRI drivers.
mkdir -p "$root/usr/lib/$triple/dri" "$root/usr/share/glvnd/egl_vendor.d"
for n in libEGL_mesa.so.0; do
  p=$(find_lib $n) || fail "no $n (install libegl-mesa0$pkgarch)"
  cp -L "$p" "$root/usr/lib/$triple/$n"; seen[$n]=1; add_elf "$p"
done
cp /usr/share/glvnd/egl_vendor.d/50_mesa.json "$root/usr/share/glvnd/egl_vendor.d/"
dri=/usr/lib/$triple/dri
[ -e "$dri/kms_swrast_dri.so" ] || fail "no $dri/kms_swrast_dri.so (install libgl1-mesa-dri$pkgarch)"
# Debian's Mesa ships one driver under many hard-linked names: keep one copy, link the two used.
cp -L "$dri/kms_swrast_dri.so" "$root$dri/kms_swrast_dri.so"
ln "$root$dri/kms_swrast_dri.so" "$root$dri/swrast_dri.so"
add_elf "$dri/kms_swrast_dri.so"
# What talkface dlopens: Flite's default voice (platform/speech/flite_voice.cpp opens a voice's
# library when it is chosen). The boards speak with slt, the default; the other voices are left
# out to keep the image small.
for n in libflite_cmu_us_slt.so.1; do
  p=$(find_lib $n) || fail "no $n (install libflite1$pkgarch)"
  cp -L "$p" "$root/usr/lib/$triple/$n"; seen[$n]=1; add_elf "$p"
done

# --- data --------------------------------------------------------------------------------
mkdir -p "$root/talkface/data" "$root/usr/share/fonts/truetype/dejavu" "$root/usr/share/X11"
for f in lexicon.bin lts.bin; do
  [ -f "$data/$f" ] || fail "no $data/$f (build the talkface_lexicon and talkface_lts_assets targets)"
  cp "$data/$f" "$root/talkface/data/"
done
[ -f "$face/face.json" ] || [ -n "$(ls "$face" 2>/dev/null)" ] || fail "no face in $face (build talkface_default_face)"
cp -r "$face" "$root/talkface/face"
cp /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf "$root/usr/share/fonts/truetype/dejavu/" ||
  fail "no DejaVuSans.ttf (install fonts-dejavu-core)"
cp -r /usr/share/X11/xkb "$root/usr/share/X11/" || fail "no /usr/share/X11/xkb (install xkb-data)"
# alsa-lib's configuration: alsa.conf defines hw: and plughw:, which talkface and loop-rec open.
cp -r /usr/share/alsa "$root/usr/share/" || fail "no /usr/share/alsa (install libasound2-data)"

# --- kernel modules ----------------------------------------------------------------------
mods=$modroot/lib/modules/$kver
[ -d "$mods" ] || fail "no $mods"
mkdir -p "$root/lib/modules/$kver/extra"
cp "$mods"/modules.builtin* "$mods/modules.order" "$root/lib/modules/$kver/"
cp "$extra/vkms.ko" "$extra/gpio-sim.ko" "$root/lib/modules/$kver/extra/"
wanted=(configfs virtio_pci virtio_blk uhid hid_generic snd-aloop)
for ko in "$extra/vkms.ko" "$extra/gpio-sim.ko"; do
  deps=$(modinfo -F depends "$ko")
  wanted+=(${deps//,/ })
done
for m in "${wanted[@]}"; do
  lines=$(modprobe -d "$modroot" -S "$kver" --show-depends "$m" 2>&1) || fail "modprobe --show-depends $m: $lines"
  while read -r kind path _; do
    [ "$kind" = insmod ] || continue  # "builtin NAME" needs nothing
    rel=${path#"$modroot"}; rel=/${rel#/}; rel=${rel#/usr}
    mkdir -p "$root$(dirname "$rel")"
    cp "$path" "$root$rel"
  done <<<"$lines"
done
depmod -b "$root" "$kver" || fail "depmod failed"

(cd "$root" && find . -mindepth 1 | LC_ALL=C sort | cpio --quiet -o -H newc) >"$out"
echo "vboard: initramfs $out: $(du -m "$out" | cut -f1) MB, $(find "$root" -type f | wc -l) files"
