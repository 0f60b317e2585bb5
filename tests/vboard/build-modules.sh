#!/bin/bash
# Builds vkms.ko and gpio-sim.ko out of tree from linux-source-6.1 against the headers of the
# installed Debian kernel (Debian's kernel does not build either).
#
#   build-modules.sh KVER OUTDIR [ARCH [HEADERS]]
#
# KVER is the kernel release (as /lib/modules/KVER, /usr/src/linux-headers-KVER); ARCH the
# kernel's ARCH (x86 or arm64; arm64 cross-compiles with aarch64-linux-gnu-gcc); HEADERS the
# kernel's header tree (default /usr/src/linux-headers-KVER; the arm64 board passes the one
# unpacked by fetch-kernel.sh, whose build tools are the amd64 linux-kbuild-6.1). The modules
# land in OUTDIR/{vkms.ko,gpio-sim.ko}. The extracted sources are cached in OUTDIR/src.
set -euo pipefail
kver=$1 out=$(mkdir -p "$2" && cd "$2" && pwd) arch=${3:-x86}
fail() { echo "vboard: build-modules: $*" >&2; exit 1; }
headers=${4:-/usr/src/linux-headers-$kver}
[ -d "$headers" ] || fail "no kernel headers at $headers (install linux-headers-$kver)"
tarball=$(ls /usr/src/linux-source-6.1.tar.xz 2>/dev/null) || fail "no /usr/src/linux-source-6.1.tar.xz (install linux-source-6.1)"
mkdir -p "$out/src"
src=$out/src/linux-source-6.1
if [ ! -f "$src/kernel/irq/irq_sim.c" ]; then
  # Only the few files we need: xz still decompresses the whole tarball (about 15 s).
  tar -C "$out/src" -xJf "$tarball" linux-source-6.1/drivers/gpu/drm/vkms linux-source-6.1/drivers/gpio/gpio-sim.c \
    linux-source-6.1/drivers/gpio/gpiolib.h linux-source-6.1/kernel/irq/irq_sim.c
fi

makeargs=(-C "$headers" ARCH="$arch")
[ "$arch" = arm64 ] && makeargs+=(CROSS_COMPILE=aarch64-linux-gnu-)
jobs=-j2

# vkms: its own Kbuild file, enabled by CONFIG_DRM_VKMS=m on the command line.
vk=$out/build-$arch/vkms
rm -rf "$vk" && mkdir -p "$vk" && cp "$src"/drivers/gpu/drm/vkms/* "$vk"/
make "${makeargs[@]}" M="$vk" CONFIG_DRM_VKMS=m $jobs modules >"$out/vkms-build.log" 2>&1 ||
  { tail -30 "$out/vkms-build.log" >&2; fail "vkms did not build (log: $out/vkms-build.log)"; }

# gpio-sim: needs the irq simulator, which Debian's kernel does not build (CONFIG_IRQ_SIM off),
# so irq_sim.c is linked into the module. irq_to_desc() is not exported to modules:
# generic_handle_irq(irq) does the same lookup and call.
gs=$out/build-$arch/gpio-sim
rm -rf "$gs" && mkdir -p "$gs"
cp "$src/drivers/gpio/gpio-sim.c" "$gs/gpio-sim-main.c"
cp "$src/drivers/gpio/gpiolib.h" "$gs/"
sed 's/handle_simple_irq(irq_to_desc(irqnum))/generic_handle_irq(irqnum)/' "$src/kernel/irq/irq_sim.c" >"$gs/irq_sim.c"
grep -q 'generic_handle_irq(irqnum)' "$gs/irq_sim.c" || fail "irq_sim.c: the irq_to_desc call to patch was not found"
printf 'obj-m := gpio-sim.o\ngpio-sim-y := gpio-sim-main.o irq_sim.o\n' >"$gs/Kbuild"
make "${makeargs[@]}" M="$gs" $jobs modules >"$out/gpio-sim-build.log" 2>&1 ||
  { tail -30 "$out/gpio-sim-build.log" >&2; fail "gpio-sim did not build (log: $out/gpio-sim-build.log)"; }

cp "$vk/vkms.ko" "$gs/gpio-sim.ko" "$out/"
# The modules must load into KVER: their vermagic starts with it.
for ko in "$out/vkms.ko" "$out/gpio-sim.ko"; do
  vm=$(modinfo -F vermagic "$ko")
  [ "${vm%% *}" = "$kver" ] || fail "$(basename "$ko"): vermagic '$vm' is not for $kver"
done
echo "vboard: built vkms.ko and gpio-sim.ko for $kver"
