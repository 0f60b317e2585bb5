#!/bin/bash
# Installs the Debian packages listed in scripts/debian-packages.txt that are not installed yet.
# Runs as root on Debian 12; does nothing (and needs no network) when everything is present.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
list=${1:-$here/debian-packages.txt}
mapfile -t wanted < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$list" | grep -v '^$')
# With multiarch (the cross builds add :arm64 and :armhf packages) a name can match several
# architectures, so ask for the native one first, then for an Architecture: all package.
native=$(dpkg --print-architecture)
installed() {
  dpkg-query -W -f='${Status}\n' "$1:$native" 2>/dev/null | grep -qx 'install ok installed' ||
    dpkg-query -W -f='${Status}\n' "$1" 2>/dev/null | grep -qx 'install ok installed'
}
missing=()
for p in "${wanted[@]}"; do
  installed "$p" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#wanted[@]} packages of $(basename "$list") are installed"
  exit 0
fi
echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: must run as root to install packages (try: sudo $0)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
