#!/bin/bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) and runs each for SECONDS
# (default 30), one a core at a time (TALKFACE_FUZZ_JOBS), on its committed seeds
# (fuzz/corpus/<target>/) plus a working corpus in the build folder. Prints executions and
# coverage per target; exits 1 when any found something, its input left in <build>/artifacts/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]      TALKFACE_FUZZ_BUILD: build folder (build/fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
build=${TALKFACE_FUZZ_BUILD:-build/fuzz}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(text_phonemize lexicon lts face_manifest labelme image_decode hid_report
                                     config input_script control_line flite_phones pronunciations)

if [ ! -f "$build/build.ninja" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTALKFACE_FUZZ=ON -DTALKFACE_BUILD_TESTS=OFF -DTALKFACE_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build" --target talkface_fuzzers -j2

mkdir -p "$build/artifacts"
# One fuzzer a core at a time (TALKFACE_FUZZ_JOBS, default nproc): each is single-threaded, so
# on 2 cores the 12 targets take half the wall time at the same SECONDS each.
jobs=${TALKFACE_FUZZ_JOBS:-$(nproc)}
run_one() {
  local t=$1 work="$build/corpus/$1" log="$build/$1.log"
  mkdir -p "$work"
  # -rss_limit_mb: an image header may ask for up to 16384x16384 RGBA (1 GiB) before its data
  # is found short; that is the documented bound, not a leak.
  if "$build/fuzz/${t}_fuzz" -max_total_time="$seconds" -rss_limit_mb=3072 -print_final_stats=1 \
       -artifact_prefix="$build/artifacts/$t-" "$work" "fuzz/corpus/$t" >"$log" 2>&1; then
    echo ok >"$build/$t.result"
  else
    echo FINDING >"$build/$t.result"
  fi
}
for t in "${targets[@]}"; do
  rm -f "$build/$t.result"
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_one "$t" &
done
wait
status=0
for t in "${targets[@]}"; do
  log="$build/$t.log"
  result=$(cat "$build/$t.result" 2>/dev/null || echo "NO RESULT")
  [ "$result" = ok ] || status=1
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  cov=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' || true)
  printf 'fuzz %-15s %-7s %ss  execs %-10s %s\n' "$t" "$result" "$seconds" "${execs:-?}" "$cov"
  if [ "$result" != ok ]; then grep -E 'ERROR|SUMMARY|invariant|artifact' "$log" | head -5; fi
done
exit $status
