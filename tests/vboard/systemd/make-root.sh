#!/bin/bash
# The systemd board's Debian 12 root (tests/vboard/systemd/run.sh), made once and cached: a
# debootstrap of bookworm from the mirror the host's apt uses, with systemd as PID 1, the
# packaged talkface's dependencies already installed (so that the board installs the .deb
# offline, as a user's apt would once they are there), the host kernel's modules and an initrd
# made by the root's own initramfs-tools. The root never changes after it is made: qemu boots
# it with snapshot=on, so every run starts from the same clean system.
#
#   make-root.sh CACHE KVER DEPENDS      # prints the folder holding root.img and initrd.img
#
# CACHE: the folder of cached roots (run.sh: VBOARD_DEB_CACHE/systemd-root); KVER: the host's
# kernel release, whose /lib/modules and /boot/config the root gets; DEPENDS: the .deb's Depends
# field. The cache key is a hash of this script, KVER and DEPENDS: a change to any of them makes
# a new root (the old ones are removed). Needs root (debootstrap, chroot) and the network to
# Debian, the first time only.
set -euo pipefail
usage="usage: make-root.sh CACHE KVER DEPENDS"
cache=${1:?$usage} kver=${2:?$usage} depends=${3:?$usage}
fail() { echo "vboard: systemd: make-root: $*" >&2; exit 1; }
note() { echo "vboard: systemd: make-root: $*" >&2; }
suite=bookworm

# The .deb's Depends as package names: the first of each set of alternatives, versions dropped
# (bookworm's versions are the ones the package was built against).
deps=$(tr ',' '\n' <<<"$depends" | sed 's/|.*//; s/(.*)//; s/:any//; s/[[:space:]]//g' | grep -v '^$' | sort -u | tr '\n' ' ')
[ -n "$deps" ] || fail "no package names in the Depends field '$depends'"
key=$( (cat "$0"; echo "$kver"; echo "$deps") | sha256sum | cut -c1-16)
dir=$cache/$key
if [ -f "$dir/done" ] && [ -s "$dir/root.img" ] && [ -s "$dir/initrd.img" ]; then
  note "cached root $dir"
  echo "$dir"
  exit 0
fi

[ "$(id -u)" -eq 0 ] || fail "making the root needs root (debootstrap, chroot); run the test as root once"
command -v debootstrap >/dev/null || fail "debootstrap not found (tests/vboard/install.sh installs it)"
command -v mkfs.ext4 >/dev/null || fail "mkfs.ext4 not found (e2fsprogs)"
[ -d "/lib/modules/$kver" ] || fail "no /lib/modules/$kver (linux-image-$kver)"
[ -r "/boot/config-$kver" ] || fail "no /boot/config-$kver (linux-image-$kver)"
# The mirror: the host apt's first Debian source (deb822 or one-line form), so the root comes
# from wherever this machine's packages come from.
mirror=$(cat /etc/apt/sources.list.d/*.sources 2>/dev/null | sed -n 's/^URIs: *\([^ ]*\).*/\1/p' | grep -v security | head -n 1)
[ -n "$mirror" ] || mirror=$(sed -n 's/^deb \(\[[^]]*\] \)\{0,1\}\([^ ]*\) .*/\2/p' /etc/apt/sources.list 2>/dev/null | grep -v security | head -n 1)
[ -n "$mirror" ] || fail "no Debian mirror in /etc/apt/sources.list{,.d} to debootstrap from"

# Two levels: the debootstrap of the base (the slow part: minutes of downloads) is kept as a
# tarball keyed on its package list alone, so that a change to talkface's Depends, the kernel or
# this script only reinstalls on top of it. Older roots and bases are removed.
base="systemd,systemd-sysv,udev,dbus,kmod,initramfs-tools,adduser,procps"
basetar=$cache/base-$( (echo "$suite $base") | sha256sum | cut -c1-16).tar
mkdir -p "$cache"
find "$cache" -mindepth 1 -maxdepth 1 ! -name "$(basename "$basetar")" ! -name "$key" -exec rm -rf {} +
rm -rf "$dir" && mkdir -p "$dir"
root=$dir/root
t0=$SECONDS
if [ ! -s "$basetar" ]; then
  note "debootstrap $suite from $mirror (once: the result is cached in $basetar)"
  # The base: systemd as PID 1 and udev, what the package's maintainer scripts use (adduser;
  # deb-systemd-helper comes with init-system-helpers), kmod for vkms, initramfs-tools for the
  # initrd. The rest of talkface's dependencies come from its Depends, below.
  debootstrap --variant=minbase --include="$base" "$suite" "$root" "$mirror" >"$dir/debootstrap.log" 2>&1 ||
    { tail -n 20 "$dir/debootstrap.log" >&2; fail "debootstrap failed (log: $dir/debootstrap.log)"; }
  tar -cf "$basetar.part" -C "$root" . && mv "$basetar.part" "$basetar"
  note "debootstrap: $((SECONDS - t0)) s"
else
  mkdir -p "$root" && tar -xf "$basetar" -C "$root"
  note "base unpacked from $basetar ($((SECONDS - t0)) s)"
fi
cp /etc/resolv.conf "$root/etc/resolv.conf"
# The host's apt sources (with its security and updates suites), so the root gets the library
# versions the package was built against.
rm -f "$root/etc/apt/sources.list"
cp /etc/apt/sources.list.d/*.sources "$root/etc/apt/sources.list.d/" 2>/dev/null || true
[ -f /etc/apt/sources.list ] && cp /etc/apt/sources.list "$root/etc/apt/sources.list"
mount -t proc proc "$root/proc"
trap 'umount "$root/proc" 2>/dev/null || true' EXIT
chroot "$root" apt-get update -q >"$dir/update.log" 2>&1 ||
  { tail -n 20 "$dir/update.log" >&2; fail "apt-get update in the root failed (log: $dir/update.log)"; }
# shellcheck disable=SC2086 # deps is a list of names
chroot "$root" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $deps \
  >"$dir/deps.log" 2>&1 || { tail -n 20 "$dir/deps.log" >&2; fail "installing talkface's dependencies failed (log: $dir/deps.log)"; }
chroot "$root" apt-get clean
note "talkface's dependencies installed: $deps($((SECONDS - t0)) s)"

# The host's kernel: its modules (vkms is built against its headers) and its config (mkinitramfs
# reads it), then the initrd, made by the root's initramfs-tools (virtio and ext4 for /).
mkdir -p "$root/lib/modules" && cp -a "/lib/modules/$kver" "$root/lib/modules/"
cp "/boot/config-$kver" "$root/boot/"
chroot "$root" depmod "$kver"
# Only what mounts / on this board (MODULES=most takes minutes and gives a 36 MB initrd).
echo MODULES=list >"$root/etc/initramfs-tools/conf.d/vboard"
printf '%s\n' virtio_pci virtio_blk crc32c_generic ext4 >>"$root/etc/initramfs-tools/modules"
chroot "$root" mkinitramfs -o "/boot/initrd.img-$kver" "$kver" >"$dir/initrd.log" 2>&1 ||
  { tail -n 20 "$dir/initrd.log" >&2; fail "mkinitramfs failed (log: $dir/initrd.log)"; }
mv "$root/boot/initrd.img-$kver" "$dir/initrd.img"
umount "$root/proc"
trap - EXIT

# The board's own setup: / from the first virtio disk, a host name, no password for root on the
# console (nobody logs in: the board runs vboard.service and powers off), and vboard.service,
# which runs the test's guest.sh from the second disk (a tar archive the host writes per run).
echo "/dev/vda / ext4 rw,errors=remount-ro 0 1" >"$root/etc/fstab"
echo vboard >"$root/etc/hostname"
chroot "$root" passwd -d root >/dev/null
: >"$root/etc/resolv.conf"
cat >"$root/etc/systemd/system/vboard.service" <<'UNIT'
[Unit]
Description=talkface's systemd virtual board: the test (tests/vboard/systemd/guest.sh)
After=multi-user.target

[Service]
Type=oneshot
ExecStart=/bin/sh -c 'mkdir -p /vboard && tar -xf /dev/vdb -C /vboard && exec /bin/bash /vboard/guest.sh'
StandardOutput=journal+console
StandardError=journal+console

[Install]
WantedBy=multi-user.target
UNIT
chroot "$root" systemctl enable vboard.service >/dev/null 2>&1
# Nothing to wait for at boot on this board: no network, no timers.
chroot "$root" systemctl mask apt-daily.timer apt-daily-upgrade.timer systemd-timesyncd.service >/dev/null 2>&1 || true

size=$(( $(du -sm "$root" | cut -f1) * 5 / 4 + 512 ))
mkfs.ext4 -q -F -L vboard-root -d "$root" "$dir/root.img" "${size}M" >&2 || fail "mkfs.ext4 -d $root failed"
rm -rf "$root"
touch "$dir/done"
note "root made in $((SECONDS - t0)) s: $dir/root.img (${size} MB)"
echo "$dir"
