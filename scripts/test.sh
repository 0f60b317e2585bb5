#!/bin/bash
# The whole test suite: installs what is missing, builds the release preset (tests included)
# and runs every test through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
# The virtual board (label vboard, tests/vboard) runs on its own: it boots qemu for minutes.
ctest --preset release --output-on-failure -j2 -LE vboard
