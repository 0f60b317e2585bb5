#!/bin/bash
# The main job on the default face: installs what is missing, builds the release preset, and
# runs talkface on a demo sentence. Until the renderer lands this prints the timed viseme track.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
text=${TALKFACE_DEMO_TEXT:-"Hello! I am talkface, a talking face for kiosks. Type, and I will say it."}
./build/release/firmware_app/talkface phonemes "$text"
./build/release/firmware_app/talkface track --format tsv "$text"
