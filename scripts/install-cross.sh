#!/bin/bash
# Installs what cross-building talkface for ARM boards needs on a Debian 12 amd64 machine:
# the foreign architectures (dpkg --add-architecture), the cross compilers, qemu-user, lintian
# and the target architectures' -dev packages listed in scripts/cross-packages.txt.
#
#   bash scripts/install-cross.sh            # arm64 and armhf
#   bash scripts/install-cross.sh arm64      # one target
#
# Runs as root; does nothing (and needs no network) when everything is present. Installing the
# :arm64/:armhf set can upgrade some amd64 packages to the same version (Multi-Arch: same
# packages must match across architectures): that is expected.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
list=$here/cross-packages.txt
archs=("$@")
[ ${#archs[@]} -gt 0 ] || archs=(arm64 armhf)

triplet() {
  case $1 in
    arm64) echo aarch64-linux-gnu ;;
    armhf) echo arm-linux-gnueabihf ;;
    *) echo "install-cross: unknown target architecture '$1' (arm64 or armhf)" >&2; exit 2 ;;
  esac
}

# section NAME: the package names of one section of the list, comments and blanks dropped.
section() {
  sed -e 's/#.*//' -e 's/[[:space:]]//g' "$list" |
    awk -v want="[$1]" '/^\[/{on=($0==want); next} on && NF'
}

# The target list, plus the native list's architecture-specific libraries it lacks.
mapfile -t targets < <(section target)
while read -r p; do
  case " ${targets[*]} " in *" $p "*) continue ;; esac
  if apt-cache show --no-all-versions "$p" 2>/dev/null | grep -qx 'Multi-Arch: same'; then
    echo "install-cross: $p (scripts/debian-packages.txt) is not in $(basename "$list"): installing it too"
    targets+=("$p")
  fi
done < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$here/debian-packages.txt" | grep '^lib')

wanted=()
for arch in "${archs[@]}"; do
  t=$(triplet "$arch")
  while read -r p; do wanted+=("${p//@/$t}"); done < <(section host)
  for p in "${targets[@]}"; do wanted+=("$p:$arch"); done
done
# Unique, keeping order.
mapfile -t wanted < <(printf '%s\n' "${wanted[@]}" | awk '!seen[$0]++')

installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q '^install ok installed$'
}
missing=()
for p in "${wanted[@]}"; do installed "$p" || missing+=("$p"); done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-cross: all ${#wanted[@]} packages for ${archs[*]} are installed"
  exit 0
fi
echo "install-cross: installing ${#missing[@]} missing packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-cross: must run as root to install packages (try: sudo $0 ${archs[*]})" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
for arch in "${archs[@]}"; do
  dpkg --print-foreign-architectures | grep -qx "$arch" || dpkg --add-architecture "$arch"
done
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
