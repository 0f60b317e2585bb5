#!/bin/bash
# CI job for the ARM boards: cross-builds arm64 (or the architecture given), runs every test of
# that build under qemu-user, builds the Debian package and checks it with lintian. Prints how
# long each step took.
#
#   bash scripts/ci-cross.sh [arm64|armhf]
#   TALKFACE_HOST_TOOLS_DIR=build/release/tools bash scripts/ci-cross.sh   # after scripts/test.sh:
#                                                    # reuse its native tools (saves their build)
set -euo pipefail
cd "$(dirname "$0")/.."
arch=${1:-arm64}
start=$SECONDS
mark=$SECONDS
step() {
  echo "ci-cross: $1: $((SECONDS - mark)) s (total $((SECONDS - start)) s)"
  mark=$SECONDS
}

bash scripts/cross-build.sh "$arch"
step "build ($arch, host tools included)"

# Tests run through CMAKE_CROSSCOMPILING_EMULATOR (qemu-aarch64 / qemu-arm), about 35 times
# slower than native for the GL tests on llvmpipe. The virtual board (label vboard) is a stage
# of its own in scripts/test.sh.
ctest --preset "$arch" -j2 -LE vboard
step "tests under qemu"

cpack --preset "$arch"
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' build/"$arch"/CMakeCache.txt)
deb=build/$arch/talkface_${version}_$arch.deb
step "package $deb"

lintian --fail-on error --tag-display-limit 0 "$deb"
step "lintian"
ls -l "$deb"
