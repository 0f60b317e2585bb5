#!/bin/bash
# The main job on the default face: installs what is missing, builds the release preset, then
# runs talkface. With a KMS display (a /dev/dri card with a connected connector) it runs the
# kiosk full screen; otherwise it renders headless into out/demo.mp4 (the face and its voice in
# one file) and a contact sheet out/demo-sheet.png; a build without the MP4 encoder
# (TALKFACE_ENCODER=off) writes out/demo.y4m and out/demo.wav instead.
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
status=0
"$bin" render --text "$text" --out out/demo.mp4 --contact-sheet out/demo-sheet.png || status=$?
if [ "$status" -eq 0 ]; then
  echo "demo: wrote out/demo.mp4 (H.264 and the voice in AAC: plays in any player or browser) and out/demo-sheet.png"
  exit 0
fi
# Exit 5 is an output talkface cannot write, which for .mp4 is first of all a build without
# the encoder (it says so above); anything else is a real failure.
[ "$status" -eq 5 ] || exit "$status"
echo "demo: no MP4 from this build: writing YUV4MPEG2 and the voice beside it instead"
"$bin" render --text "$text" --out out/demo.y4m --contact-sheet out/demo-sheet.png
echo "demo: wrote out/demo.y4m and out/demo.wav (play them with mpv or ffplay) and out/demo-sheet.png"
