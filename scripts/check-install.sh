#!/bin/bash
# The core as a library, checked as a user would use it: `cmake --install` of a build into a
# scratch prefix, then the two programs in examples/ built from outside the tree against the
# installed package (find_package(talkface)), one of them also through pkg-config, and run on
# the installed data; their output is checked.
#
#   bash scripts/check-install.sh [BUILD_DIR]     # default build/release (built already)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
work=$(mktemp -d /tmp/talkface-install.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" >/dev/null
for f in include/talkface/core/result.hpp include/talkface/core/text/track.hpp \
         include/talkface/core/warp/cpu_renderer.hpp lib/libtalkface_core.a \
         lib/cmake/talkface/talkfaceConfig.cmake lib/pkgconfig/talkface.pc share/talkface/lexicon.bin; do
  [ -e "$prefix/$f" ] || { echo "check-install: $f not installed" >&2; exit 1; }
done
data=$prefix/share/talkface

for ex in text_to_cues face_to_frames; do
  cmake -S "examples/$ex" -B "$work/$ex" -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
  cmake --build "$work/$ex" >/dev/null
done

# 1. text -> Rhubarb-shaped JSON cues.
"$work/text_to_cues/text_to_cues" "$data" "Hello there, Dr. Smith." > "$work/cues.json"
python3 - "$work/cues.json" <<'PY'
import json, sys
names = set("CH K T P F TH W HH Y NG EH EY ER UH AA AO AW AY UW OW OY IY IH AE AH CM".split())
d = json.load(open(sys.argv[1]))
cues = d["mouthCues"]
assert len(cues) >= 10, f"only {len(cues)} cues"
assert cues[0]["start"] == 0 and abs(cues[-1]["end"] - d["metadata"]["duration"]) < 1e-6
for a, b in zip(cues, cues[1:]):
    assert a["end"] == b["start"] and a["start"] < a["end"], (a, b)
assert all(c["value"] in names for c in cues)
assert {"P", "K", "EH"} <= {c["value"] for c in cues}, "missing the visemes of 'Hello ... Smith'"
print(f"check-install: text_to_cues: {len(cues)} cues over {d['metadata']['duration']} s")
PY

# The same program through pkg-config instead of CMake.
PKG_CONFIG_PATH=$prefix/lib/pkgconfig g++ -std=c++20 -O1 -o "$work/cues-pc" \
  examples/text_to_cues/main.cpp $(PKG_CONFIG_PATH=$prefix/lib/pkgconfig pkg-config --cflags --libs talkface)
"$work/cues-pc" "$data" "Hello there, Dr. Smith." | cmp - "$work/cues.json"
echo "check-install: pkg-config build gives the same cues"

# 2. face folder + text -> PNG frames (CPU renderer), at 10 fps to keep it short.
mkdir "$work/frames"
"$work/face_to_frames/face_to_frames" "$data/faces/default" "$data" "Hello there." "$work/frames" 10
python3 - "$work/frames" <<'PY'
import sys, zlib, struct, pathlib
frames = sorted(pathlib.Path(sys.argv[1]).glob("frame-*.png"))
assert len(frames) >= 8, f"only {len(frames)} frames"
def pixels(p):
    b = p.read_bytes(); assert b[:8] == b"\x89PNG\r\n\x1a\n", p
    i, idat = 8, b""
    while i < len(b):
        n, t = struct.unpack(">I4s", b[i:i+8]); idat += b[i+8:i+8+n] if t == b"IDAT" else b""; i += 12 + n
    return zlib.decompress(idat)
first, *rest = [pixels(p) for p in frames]
moving = sum(1 for r in rest if r != first)
assert moving >= len(rest) // 2, f"only {moving} of {len(rest)} frames differ from the first"
print(f"check-install: face_to_frames: {len(frames)} frames, {moving} differ from the first")
PY
echo "check-install: ok"
