#!/bin/bash
# Installs the host packages of the virtual board (tests/vboard/packages.txt), as root, and
# fetches the arm64 board's guest kernel from Debian (tests/vboard/guest-kernel.sh: the arm64
# kernel, headers and busybox are downloaded and unpacked, never installed on the host).
#
#   sudo tests/vboard/install.sh              # packages; the arm64 kernel too if dpkg has arm64
#   sudo tests/vboard/install.sh aarch64      # the arm64 kernel is required (fails without it)
#
# The aarch64 board also needs the arm64 cross build's packages (cross compiler, Mesa :arm64):
# scripts/install-cross.sh arm64. VBOARD_DEB_CACHE (default /var/cache/talkface-vboard) is where
# the downloaded .debs go; tests/vboard/run.sh reads them from there.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bash "$here/../../scripts/install-deps.sh" "$here/packages.txt"
cache=${VBOARD_DEB_CACHE:-/var/cache/talkface-vboard}
if [ "${1:-}" = aarch64 ] || [[ " $(dpkg --print-foreign-architectures | tr "\n" " ") " == *" arm64 "* ]]; then
  bash "$here/guest-kernel.sh" download arm64 "$cache"
else
  echo "vboard: install: dpkg has no arm64 architecture, so no arm64 guest kernel was fetched" \
    "(the aarch64 board needs scripts/install-cross.sh arm64, then tests/vboard/install.sh aarch64)"
fi
