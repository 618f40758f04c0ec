#!/usr/bin/env bash
# Builds benchmark_cleaving (Release) and meshes every label volume of the
# shared data folder with it (issues #3, #4): uniform rows (grading = false)
# and graded rows (default criteria, finest cell = voxel size). Writes
#   benchmark/results/cleaving.csv, benchmark/results/histograms/<input>_<mode>_x<factor>.csv,
#   doc/benchmarks.md (only the generated section between its markers is
#   replaced; the prose around it is kept), doc/fig/dihedral_*.png.
#
# What is measured: the library as committed (HEAD), not the working tree:
# the sources are exported with `git archive HEAD` into a scratch folder
# (others may be editing include/ while this runs); only benchmark/ and
# this script's own files are taken from the working tree. Set
# LC3_BENCH_SOURCE=worktree to build the working tree instead.
#
# Environment: LC3_BENCH_BUILD_DIR (default /tmp/lc3-bench-build),
# LC3_DATA_DIR (default ../shared/data), LC3_JOBS (default 1),
# LC3_REPEAT (default 3), LC3_THREADS (default 1: the single-threaded
# figure; passed as CGAL::parameters::threads), LC3_BENCH_ARGS (extra
# arguments, e.g. "--only mcx_colin27", "--modes graded" or
# "--repeat-large 1 --large-tets 30e6", the defaults),
# PYTHON (default /usr/bin/python3, needs numpy and matplotlib).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
build_dir="${LC3_BENCH_BUILD_DIR:-/tmp/lc3-bench-build}"
data_dir="${LC3_DATA_DIR:-$(cd .. && pwd)/shared/data}"
jobs="${LC3_JOBS:-1}"
repeat="${LC3_REPEAT:-3}"
threads="${LC3_THREADS:-1}"
python="${PYTHON:-/usr/bin/python3}"
source_mode="${LC3_BENCH_SOURCE:-head}"

commit="$(git rev-parse --short=12 HEAD)"
if [ "$source_mode" = head ]; then
  src="$build_dir/src-HEAD"
  rm -rf "$src"
  mkdir -p "$src"
  git archive HEAD | tar -x -C "$src"
  mkdir -p "$src/benchmark"
  cp benchmark/CMakeLists.txt benchmark/*.cpp benchmark/*.h "$src/benchmark/"
  dirty="$(git status --porcelain -- include tools CMakeLists.txt | wc -l)"
  note="library sources: commit $commit (git archive HEAD; $dirty uncommitted change(s) to include/, tools/ or CMakeLists.txt in the working tree were not measured); built in Release, -O3"
else
  src="$root"
  note="library sources: working tree at commit $commit ($(git status --porcelain -- include | wc -l) uncommitted change(s) in include/); built in Release, -O3"
fi

cmake -S "$src" -B "$build_dir/build" -DCMAKE_BUILD_TYPE=Release -DLC3_BUILD_BENCHMARKS=ON -DLC3_BUILD_TESTS=OFF \
  -DLC3_BUILD_EXAMPLES=OFF >/dev/null
cmake --build "$build_dir/build" --target benchmark_cleaving -j "$jobs"

rm -rf benchmark/results/histograms
mkdir -p benchmark/results/histograms doc/fig
status=0
# shellcheck disable=SC2086
"$build_dir/build/bin/benchmark_cleaving" --data "$data_dir" --repeat "$repeat" --threads "$threads" \
  --out-csv benchmark/results/cleaving.csv --out-md doc/benchmarks.md \
  --histograms benchmark/results/histograms --note "$note" ${LC3_BENCH_ARGS:-} || status=$?
"$python" benchmark/plot_histograms.py --csv benchmark/results/cleaving.csv \
  --histograms benchmark/results/histograms --out doc/fig
# 1: some case failed or was invalid (reported in the CSV and the doc).
exit "$status"
