#!/usr/bin/env bash
# Builds the libFuzzer targets of the image readers with Clang
# (-DLC3_BUILD_FUZZERS=ON) and runs each for a bounded time on seeds from
# fuzz/make_seeds.py. Skips (exit 0, with a message) when clang++ is absent.
# Environment: LC3_FUZZ_BUILD_DIR (default build-fuzz), LC3_FUZZ_SECONDS
# (default 20 per reader), LC3_JOBS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
clang="$(command -v clang++ || command -v clang++-14 || true)"
if [ -z "$clang" ]; then
  echo "fuzz: skipped (clang++ not found; Debian packages clang-14 libclang-rt-14-dev)"
  exit 0
fi
build="${LC3_FUZZ_BUILD_DIR:-build-fuzz}"
seconds="${LC3_FUZZ_SECONDS:-20}"
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$clang" -DCMAKE_BUILD_TYPE=Release -DLC3_BUILD_FUZZERS=ON \
  -DLC3_BUILD_TESTS=OFF -DLC3_BUILD_EXAMPLES=OFF >/dev/null
cmake --build "$build" --target lc3_fuzzers -j "${LC3_JOBS:-2}"
seeds="$build/fuzz-seeds"
/usr/bin/python3 fuzz/make_seeds.py "$seeds"
for format in nrrd nifti inr metaimage vtk; do
  corpus="$build/fuzz-corpus/$format"
  mkdir -p "$corpus"
  # Run in an empty directory: detached-data fields of the inputs name
  # files relative to it.
  mkdir -p "$build/fuzz-cwd"
  (cd "$build/fuzz-cwd" &&
    "../bin/fuzz_read_$format" -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=4096 -print_final_stats=0 \
      -artifact_prefix="../fuzz-crash-$format-" "../fuzz-corpus/$format" "../fuzz-seeds/$format" 2>"../fuzz-$format.log") || {
    echo "fuzz: fuzz_read_$format FAILED (log: $build/fuzz-$format.log)"
    tail -40 "$build/fuzz-$format.log"
    exit 1
  }
  echo "fuzz: fuzz_read_$format ran ${seconds} s: $(grep -o 'Done [0-9]* runs' "$build/fuzz-$format.log" | tail -1), corpus $(ls "$corpus" | wc -l) inputs"
done
echo "fuzz: all readers passed"
