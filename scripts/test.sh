#!/bin/bash
# The whole test suite, as CI runs it (.ci/run): installs what is missing, then runs each stage
# and prints how long each took. A failed stage does not stop the others; the exit status is 1
# when any failed, and the last lines list them.
#
#   bash scripts/test.sh               # every stage, in this order:
#     native     release build (tests included), every CTest case but the virtual boards, the
#                core installed and examples/ built and run against it, the clang-format check
#     soak       100,000 frames of scripted typing and speech on GLES2: RSS growth <= 1 MB,
#                no GL error, no leaked GL object (tests/soak/soak.py)
#     sanitize   the debug-asan preset (ASan + UBSan, LeakSanitizer on), the same CTest cases
#     fuzz       each libFuzzer target for TALKFACE_FUZZ_SECONDS (default 20) on its seeds
#     arm64      cross build, every test under qemu-aarch64, the .deb and lintian
#     vboard     the virtual boards: x86-64 (native build), aarch64 (arm64 build), and the .deb
#                on a systemd Debian 12 root (x86-64), in qemu
#   bash scripts/test.sh native soak   # just these stages (quick local runs)
set -uo pipefail
cd "$(dirname "$0")/.."
all=(native soak sanitize fuzz arm64 vboard)
stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=("${all[@]}")
for s in "${stages[@]}"; do
  case " ${all[*]} " in *" $s "*) ;; *) echo "test.sh: unknown stage '$s' (${all[*]})" >&2; exit 2 ;; esac
done
has() { case " ${stages[*]} " in *" $1 "*) return 0 ;; esac; return 1; }

start=$SECONDS
summary=()
failed=()
run_stage() {
  local name=$1 t0=$SECONDS rc
  shift
  echo "=== test.sh: stage $name"
  ( set -e; "$@" )
  rc=$?
  local line
  line=$(printf '%-9s %-5s %4d s' "$name" "$([ $rc -eq 0 ] && echo ok || echo FAIL)" $((SECONDS - t0)))
  summary+=("$line")
  [ $rc -eq 0 ] || failed+=("$name")
  echo "=== test.sh: $line"
}

release() { cmake --preset release >/dev/null && cmake --build --preset release "$@"; }

# The code's formatting (.clang-format) over the three C++ trees, as clang-format-14 sees it.
format_check() {
  git ls-files -z 'core/*.cpp' 'core/*.hpp' 'platform/*.cpp' 'platform/*.hpp' \
    'firmware_app/*.cpp' 'firmware_app/*.hpp' | xargs -0 clang-format-14 --dry-run -Werror
  echo "format: clean"
}
native() {
  release
  ctest --preset release --output-on-failure -j2 -LE vboard
  bash scripts/check-install.sh build/release
  format_check
}
soak() {
  release --target talkface talkface_default_face talkface_lexicon talkface_lts_assets
  python3 tests/soak/soak.py build/release/firmware_app/talkface build/release/assets --frames 100000
}
sanitize() {
  # Build-time tools come from the release build (the preset's TALKFACE_HOST_TOOLS_DIR).
  release --target tools/all
  cmake --preset debug-asan >/dev/null
  cmake --build --preset debug-asan
  ctest --preset debug-asan --output-on-failure -j2 -LE vboard
}
fuzz() {
  bash scripts/fuzz.sh "${TALKFACE_FUZZ_SECONDS:-20}"
}
arm64() {
  release --target tools/all
  TALKFACE_HOST_TOOLS_DIR=build/release/tools bash scripts/ci-cross.sh arm64
}
vboard() {
  bash tests/vboard/install.sh aarch64
  release
  # vboard_systemd_x86_64 installs the package as shipped: the pkg preset's .deb in build/pkg.
  cmake --preset pkg >/dev/null && cmake --build --preset pkg && cpack --preset pkg
  TALKFACE_HOST_TOOLS_DIR=build/release/tools bash scripts/cross-build.sh arm64
  ctest --test-dir build/release -L vboard --output-on-failure
  ctest --test-dir build/arm64 -L vboard --output-on-failure
}

# Packages first, all of them, so that no stage installs behind another's back.
bash scripts/install-deps.sh || exit 1
if has arm64 || has vboard; then bash scripts/install-cross.sh arm64 || exit 1; fi

for s in "${all[@]}"; do
  has "$s" && run_stage "$s" "$s"
done

echo "=== test.sh: summary ($((SECONDS - start)) s in all)"
printf '  %s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "test.sh: FAILED: ${failed[*]}"
  exit 1
fi
echo "test.sh: all stages passed"
