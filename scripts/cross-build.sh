#!/bin/bash
# Cross-builds talkface for an ARM board over Debian multiarch.
#
#   bash scripts/cross-build.sh [arm64|armhf]      # default arm64; build/<arch>
#
# 1. installs what is missing (scripts/install-deps.sh, scripts/install-cross.sh);
# 2. builds the native build-time tools (lexicon compiler, letter-to-sound trainer, face
#    generator) with the host-tools preset into build/host-tools, unless TALKFACE_HOST_TOOLS_DIR
#    names the tools/ folder of an existing native build (e.g. build/release/tools);
# 3. configures and builds the target with the arm64/armhf preset. The generated assets are
#    made in the cross build by those native tools: same tools, same input, same bytes as a
#    native build's, so nothing architecture-specific can creep into them.
# Then: ctest --preset <arch> (tests under qemu-user), cpack --preset <arch> (the .deb).
set -euo pipefail
cd "$(dirname "$0")/.."
arch=${1:-arm64}
case $arch in arm64|armhf) ;; *) echo "cross-build: arm64 or armhf, not '$arch'" >&2; exit 2 ;; esac
jobs=${TALKFACE_JOBS:-2}

bash scripts/install-deps.sh
bash scripts/install-cross.sh "$arch"

if [ -n "${TALKFACE_HOST_TOOLS_DIR:-}" ]; then
  tools=$(cd "$TALKFACE_HOST_TOOLS_DIR" && pwd)
  echo "cross-build: using the native tools in $tools"
else
  cmake --preset host-tools >/dev/null
  cmake --build --preset host-tools -j "$jobs"
  tools=$PWD/build/host-tools/tools
fi

cmake --preset "$arch" -DTALKFACE_HOST_TOOLS_DIR="$tools" >/dev/null
cmake --build --preset "$arch" -j "$jobs"
