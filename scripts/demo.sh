#!/bin/bash
# The main job on the default face: installs what is missing, builds the release preset, then
# runs talkface. With a KMS display (a /dev/dri card with a connected connector) it runs the
# kiosk full screen; otherwise it renders headless into out/demo.y4m and a contact sheet
# out/demo-sheet.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
bin=./build/release/firmware_app/talkface
text=${TALKFACE_DEMO_TEXT:-"Hello! I am talkface, a talking face for kiosks. Type something, and I will say it."}

connected_display() {
  for s in /sys/class/drm/card*-*/status; do
    [ -e "$s" ] && [ "$(cat "$s")" = connected ] && return 0
  done
  return 1
}

if connected_display && "$bin" --help | grep -q '^  run '; then
  echo "demo: a connected display was found: running the kiosk full screen (Ctrl+C stops it)"
  exec "$bin" run --display kms --input hid,gpio,stdin
fi
mkdir -p out
echo "demo: no KMS display here: rendering headless"
"$bin" phonemes "$text"
"$bin" render --text "$text" --out out/demo.y4m --contact-sheet out/demo-sheet.png
echo "demo: wrote out/demo.y4m (play it with mpv or ffplay) and out/demo-sheet.png"
