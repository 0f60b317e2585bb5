#!/bin/bash
# Soak run (tests/soak/soak.py, docs/reliability.md): builds the release preset's talkface and
# runs the kiosk headless for FRAMES frames (default 100000, 160x120 gles2 at 30 fps: about an
# hour of wall time here), checking resident memory, GL errors and GL objects. Not part of CI.
#   scripts/soak.sh [FRAMES] [extra soak.py options]     TALKFACE_SOAK_BUILD: build folder
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-100000}
shift || true
build=${TALKFACE_SOAK_BUILD:-build/release}
if [ "$build" = build/release ]; then
  cmake --preset release >/dev/null
  cmake --build --preset release --target talkface
else
  cmake --build "$build" --target talkface
fi
exec python3 tests/soak/soak.py "$build/firmware_app/talkface" "$build/assets" --frames "$frames" "$@"
