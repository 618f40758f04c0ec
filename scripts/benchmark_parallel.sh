#!/usr/bin/env bash
# Parallel speed-up (issue #14): the whole make_cleaved_mesh_3 call and each
# stage at 1 and 2 threads on the five largest shared label volumes at the
# default criteria, in one run; fails when a mesh depends on the thread count.
# Rewrites the "parallel_speedup" section of doc/parallel.md and writes
# benchmark/results/parallel_speedup.csv.
#
#   scripts/benchmark_parallel.sh [REPEAT]      (default 3 runs per thread count)
#
# Builds benchmark/parallel_speedup.cpp from the sources as committed
# (git archive HEAD) in Release. Environment:
#   LC3_PARALLEL_BUILD_DIR  build directory (default /tmp/lc3-parallel-build)
#   LC3_DATA_DIR            the shared volumes (default ../shared/data)
#   LC3_PARALLEL_VOLUMES    comma list (default: the five largest by voxel count)
#   LC3_PARALLEL_THREADS    thread counts (default 1,2)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
repeat="${1:-3}"
build_dir="${LC3_PARALLEL_BUILD_DIR:-/tmp/lc3-parallel-build}"
data_dir="${LC3_DATA_DIR:-$(cd .. && pwd)/shared/data}"
volumes="${LC3_PARALLEL_VOLUMES:-vtk_frog_tissue,iso2mesh_brain_aseg,iso2mesh_head3,mcx_digimouse,mcx_usc195_head}"
threads="${LC3_PARALLEL_THREADS:-1,2}"

rm -rf "$build_dir/src" && mkdir -p "$build_dir/src"
git archive HEAD | tar -x -C "$build_dir/src"
cmake -S "$build_dir/src" -B "$build_dir/build" -DCMAKE_BUILD_TYPE=Release -DLC3_BUILD_TESTS=OFF \
  -DLC3_BUILD_EXAMPLES=OFF -DLC3_BUILD_BENCHMARKS=ON -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
cmake --build "$build_dir/build" --target parallel_speedup -j2 >/dev/null

out_md="$build_dir/parallel_speedup.md"
mkdir -p benchmark/results
started="$(date -u '+%Y-%m-%d %H:%M UTC')"
"$build_dir/build/bin/parallel_speedup" --data "$data_dir" --volumes "$volumes" --threads "$threads" \
  --repeat "$repeat" --out-md "$out_md" --out-csv benchmark/results/parallel_speedup.csv
/usr/bin/python3 - "$out_md" doc/parallel.md "$started" "$(git rev-parse --short HEAD)" "$repeat" "$threads" \
  "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import sys
table, doc, started, commit, repeat, threads, cores, load = sys.argv[1:]
body = open(table).read()
head = (f"Run of {started}, library commit `{commit}`, `scripts/benchmark_parallel.sh {repeat}` "
        f"(threads {threads}, {cores} cores, load average at the end {load}; the machine is shared: "
        f"a speed-up needs the second core idle, which other work on it does not guarantee).\n\n")
text = open(doc).read()
b, e = "<!-- BEGIN GENERATED: parallel_speedup -->", "<!-- END GENERATED: parallel_speedup -->"
i, j = text.index(b) + len(b), text.index(e)
open(doc, "w").write(text[:i] + "\n" + head + body + text[j:])
PY
echo "doc/parallel.md updated"
