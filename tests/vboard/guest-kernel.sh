#!/bin/bash
# A foreign architecture's Debian kernel for the virtual board, without installing it: the
# arm64 board boots Debian's arm64 kernel on an amd64 machine. Installing linux-image-*:arm64
# with dpkg would run its postinst hooks (initramfs, bootloader) on the host, so the packages are
# fetched with `apt-get download` and unpacked with `dpkg-deb -x` into a folder of their own.
#
#   guest-kernel.sh download DEBARCH CACHE      # tests/vboard/install.sh: the registry, once
#   guest-kernel.sh unpack DEBARCH CACHE ROOT   # tests/vboard/run.sh: offline, from CACHE
#
# download resolves the current kernel through apt (linux-image-DEBARCH's Depends, no release
# hard-coded) and fetches, at that exact version: linux-image-KVER, linux-headers-KVER (both
# :DEBARCH), linux-headers-ABI-common (all) and busybox-static:DEBARCH (the guest's shell). The
# header tree's build tools (scripts/, tools/) are the host's linux-kbuild-6.1, which must be of
# the same version: kbuild's programs run on the build machine, so the amd64 package serves an
# arm64 kernel. CACHE/DEBARCH.manifest records "KVER VERSION" for unpack.
# unpack writes ROOT/{boot,lib/modules/KVER,usr/src/linux-headers-KVER,busybox} (once per
# version, stamped), runs depmod on the modules and prints KVER on stdout.
set -euo pipefail
cmd=${1:?usage: guest-kernel.sh download|unpack DEBARCH CACHE [ROOT]}
debarch=${2:?DEBARCH (arm64)} cache=${3:?CACHE folder}
fail() { echo "vboard: guest-kernel: $*" >&2; exit 1; }
kbuild_version() { dpkg-query -W -f='${Version}' linux-kbuild-6.1 2>/dev/null || true; }

download() {
  command -v apt-cache >/dev/null && command -v apt-get >/dev/null || fail "apt is needed to fetch the $debarch kernel"
  [[ " $(dpkg --print-foreign-architectures | tr "\n" " ") " == *" "$debarch" "* ]] ||
    fail "dpkg does not know $debarch (dpkg --add-architecture $debarch && apt-get update; scripts/install-cross.sh does it)"
  local kpkg kver ver hver abi kb
  kpkg=$(apt-cache depends "linux-image-$debarch:$debarch" 2>/dev/null |
    sed -n 's/^ *Depends: \(linux-image-[^:]*\)\(:'"$debarch"'\)\{0,1\}$/\1/p' | head -n 1)
  [ -n "$kpkg" ] || fail "apt does not know linux-image-$debarch:$debarch (apt-get update?)"
  kver=${kpkg#linux-image-}
  ver=$(apt-cache show --no-all-versions "$kpkg:$debarch" | sed -n 's/^Version: //p' | head -n 1)
  hver=$(apt-cache show --no-all-versions "linux-headers-$kver:$debarch" 2>/dev/null | sed -n 's/^Version: //p' | head -n 1)
  [ -n "$ver" ] && [ "$ver" = "$hver" ] || fail "$kpkg:$debarch is '$ver' but linux-headers-$kver:$debarch is '$hver'"
  kb=$(kbuild_version)
  [ "$kb" = "$ver" ] || fail "the host's linux-kbuild-6.1 is '$kb', the $debarch kernel $ver: they must match (apt-get install linux-kbuild-6.1=$ver, or upgrade linux-headers-amd64)"
  abi=${kver%-"$debarch"}
  if [ "$(cat "$cache/$debarch.manifest" 2>/dev/null)" = "$kver $ver" ]; then
    echo "vboard: guest-kernel: $kpkg:$debarch $ver is in $cache already"
    return 0
  fi
  mkdir -p "$cache"
  rm -f "$cache/$debarch.manifest" "$cache"/*_"$debarch".deb "$cache"/linux-headers-*-common_*_all.deb
  # apt's download user (_apt) may not write into CACHE; as root apt then downloads unsandboxed
  # and says so: harmless.
  (cd "$cache" && apt-get download -q "$kpkg:$debarch=$ver" "linux-headers-$kver:$debarch=$ver" \
    "linux-headers-$abi-common=$ver" "busybox-static:$debarch" 2>&1 | grep -v 'unsandboxed as root' || true)
  for p in "${kpkg}_${ver}_$debarch" "linux-headers-${kver}_${ver}_$debarch" "linux-headers-$abi-common_${ver}_all"; do
    [ -s "$cache/$p.deb" ] || fail "apt-get download did not give $cache/$p.deb"
  done
  ls "$cache"/busybox-static_*_"$debarch".deb >/dev/null 2>&1 || fail "apt-get download did not give busybox-static:$debarch"
  echo "$kver $ver" >"$cache/$debarch.manifest"
  echo "vboard: guest-kernel: $kpkg:$debarch $ver and its headers, busybox-static:$debarch in $cache"
}

unpack() {
  local root=${1:?ROOT folder} kver ver kb hdr abi bb
  [ -f "$cache/$debarch.manifest" ] ||
    fail "no $debarch kernel in $cache (run tests/vboard/install.sh as root; it fetches the packages from Debian)"
  read -r kver ver <"$cache/$debarch.manifest"
  kb=$(kbuild_version)
  [ "$kb" = "$ver" ] || fail "the host's linux-kbuild-6.1 is '$kb' but the cached $debarch kernel is $ver (rerun tests/vboard/install.sh)"
  if [ "$(cat "$root/stamp" 2>/dev/null)" != "$kver $ver" ]; then
    rm -rf "$root" && mkdir -p "$root"
    abi=${kver%-"$debarch"}
    for p in "linux-image-${kver}_${ver}_$debarch" "linux-headers-${kver}_${ver}_$debarch" "linux-headers-$abi-common_${ver}_all"; do
      [ -s "$cache/$p.deb" ] || fail "no $cache/$p.deb (rerun tests/vboard/install.sh)"
      dpkg-deb -x "$cache/$p.deb" "$root" || fail "dpkg-deb -x $p.deb failed"
    done
    hdr=$root/usr/src/linux-headers-$kver
    # The packaged Makefile includes /usr/src/linux-headers-ABI-common/Makefile by absolute
    # path, and scripts/ and tools/ point at ../../lib/linux-kbuild-6.1: point both at what is
    # here (the unpacked common headers, the host's kbuild).
    [ -f "$hdr/Makefile" ] || fail "linux-headers-$kver has no Makefile"
    echo "include $root/usr/src/linux-headers-$abi-common/Makefile" >"$hdr/Makefile"
    [ -d /usr/lib/linux-kbuild-6.1/scripts ] || fail "no /usr/lib/linux-kbuild-6.1 (install linux-kbuild-6.1=$ver)"
    mkdir -p "$root/usr/lib"
    ln -sfn /usr/lib/linux-kbuild-6.1 "$root/usr/lib/linux-kbuild-6.1"
    # The image package leaves modules.dep to its postinst.
    depmod -b "$root" "$kver" || fail "depmod -b $root $kver failed"
    bb=$(ls "$cache"/busybox-static_*_"$debarch".deb | tail -n 1)
    mkdir -p "$root/busybox"
    dpkg-deb -x "$bb" "$root/busybox" || fail "dpkg-deb -x $bb failed"
    echo "$kver $ver" >"$root/stamp"
  fi
  [ -r "$root/boot/vmlinuz-$kver" ] || fail "no $root/boot/vmlinuz-$kver"
  echo "$kver"
}

case $cmd in
  download) download ;;
  unpack) unpack "${4:-}" ;;
  *) fail "unknown command '$cmd' (download or unpack)" ;;
esac
