#!/usr/bin/env bash
# Peer benchmark (issue #6): our mesher, CGAL Mesh_3 (default, seeded from
# the image, seeded + ODT) and TetGen (on our interface triangles) on the
# same label images, all three from one program (benchmark/peers.cpp),
# every mesh measured by the same checker (benchmark/mesh_report.cpp) and
# the same FEM problem (benchmark/fem_compare.cpp). Writes
#   benchmark/results/peers.csv, benchmark/results/peers/<case>_<mesher>.csv
#   (1-degree dihedral histograms), doc/fig/peers_<case>.png, and the section
#   between the "benchmark_peers" markers of doc/benchmarks.md.
#
#   scripts/benchmark_peers.sh            all cases (about 20-30 minutes)
#   scripts/benchmark_peers.sh --smoke    one small analytic case (seconds;
#                                         results in $LC3_PEERS_BUILD_DIR/smoke,
#                                         the repository is not touched)
#   scripts/benchmark_peers.sh --quality  issue #11: our mesh before and after
#                                         the quality pass (improve_quality, as
#                                         `cleave3 --improve`) next to Mesh_3
#                                         default and default+ODT at matched
#                                         counts, histograms + FEM CG; writes
#                                         doc/fig/peers_quality_<case>.png and
#                                         the "peers_quality" section of
#                                         doc/benchmarks.md (~15-20 minutes)
#   scripts/benchmark_peers.sh --parallel [REPEAT]
#                                         issue #14: wall seconds of the meshing
#                                         call, ours at 1 and 2 threads against
#                                         Mesh_3 default Sequential_tag and
#                                         Parallel_tag at 2 threads, matched
#                                         counts (Mesh_3 calibrated to within 5%
#                                         of ours), medians of REPEAT (default 3)
#                                         interleaved runs, the 1-minute load
#                                         average before every run; writes the
#                                         "parallel_peers" section of
#                                         doc/parallel.md (~15 minutes)
# (--quality and --parallel: work files and CSV in $LC3_PEERS_BUILD_DIR/quality
# or /parallel; cases: LC3_PEERS_CASES, default "mcx_colin27 totalseg_torso
# iso2mesh_brain_aseg".)
#
# Like scripts/benchmark.sh it measures the library as committed (git
# archive HEAD) with this folder's benchmark/ sources. Environment:
# LC3_PEERS_BUILD_DIR (default /tmp/lc3-peers-build), LC3_DATA_DIR (default
# ../shared/data), LC3_PEERS_CASES (default all: "spheres mcx_colin27
# totalseg_torso iso2mesh_brain_aseg vtk_frog_tissue"), PYTHON.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
smoke=0 kind=suite repeat=3
case "${1:-}" in
  "") ;;
  --smoke) smoke=1 ;;
  --quality) kind=quality ;;
  --parallel) kind=parallel; repeat="${2:-3}" ;;
  *) echo "usage: scripts/benchmark_peers.sh [--smoke | --quality | --parallel [REPEAT]]" >&2; exit 2 ;;
esac
case "$repeat" in ''|*[!0-9]*|0) echo "scripts/benchmark_peers.sh: REPEAT must be a positive integer" >&2; exit 2 ;; esac
build_dir="${LC3_PEERS_BUILD_DIR:-/tmp/lc3-peers-build}"
data_dir="${LC3_DATA_DIR:-$(cd .. && pwd)/shared/data}"
python="${PYTHON:-/usr/bin/python3}"

commit="$(git rev-parse --short=12 HEAD)"
src="$build_dir/src-HEAD"
# Fresh sources in src-new, copied over src-HEAD only where they differ, so
# that unchanged files keep their times and nothing is recompiled for nothing.
rm -rf "$build_dir/src-new"
mkdir -p "$build_dir/src-new/benchmark" "$src"
git archive HEAD | tar -x -C "$build_dir/src-new"
cp benchmark/CMakeLists.txt benchmark/*.cpp benchmark/*.h "$build_dir/src-new/benchmark/"
(cd "$build_dir/src-new" && find . -type f) | while read -r f; do
  if ! cmp -s "$build_dir/src-new/$f" "$src/$f"; then mkdir -p "$(dirname "$src/$f")"; cp -p "$build_dir/src-new/$f" "$src/$f"; fi
done
(cd "$src" && find . -type f) | while read -r f; do  # files gone from HEAD (e.g. a renamed program)
  [ -e "$build_dir/src-new/$f" ] || rm -f "$src/$f"
done
rm -rf "$build_dir/src-new"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$src" -B "$build_dir/build" -DCMAKE_BUILD_TYPE=Release -DLC3_BUILD_BENCHMARKS=ON -DLC3_BUILD_TESTS=OFF \
  -DLC3_BUILD_EXAMPLES=OFF "${launcher[@]}" >/dev/null
# One at a time: peers (our mesher, Mesh_3 and TetGen in one program) alone
# needs ~3.3 GB and 45 s to compile.
for t in mesh_report fem_compare peers; do
  cmake --build "$build_dir/build" --target "$t" -j 1 >/dev/null
done
bin="$build_dir/build/bin"

# The cell size of our mesher per case, in voxels (the peers are calibrated to our tet count).
cell_factors() {
  for c in "$@"; do case "$c" in
    *:*) echo "$c";; spheres) echo spheres:2;; mcx_colin27) echo mcx_colin27:4;; totalseg_torso) echo totalseg_torso:2;;
    iso2mesh_brain_aseg) echo iso2mesh_brain_aseg:4;; vtk_frog_tissue) echo vtk_frog_tissue:5;; *) echo "$c:3";; esac; done
}
with_improve=0 with_tetgen=1 mesh3_modes="default seeded odt" fig_prefix=peers_ section=benchmark_peers
if [ "$smoke" = 1 ]; then
  work="$build_dir/smoke"
  out_csv="$work/peers.csv"; hist_dir="$work/histograms"; fig_dir="$work/fig"; md="$work/peers.md"
  cases="spheres:2"
  spheres_n=32
  with_improve=1
elif [ "$kind" != suite ]; then
  work="$build_dir/$kind"
  out_csv="$work/peers_$kind.csv"; hist_dir="$work/histograms"; fig_dir="doc/fig"; md="doc/benchmarks.md"
  # shellcheck disable=SC2086
  cases="$(cell_factors ${LC3_PEERS_CASES:-mcx_colin27 totalseg_torso iso2mesh_brain_aseg})"
  spheres_n=96
  with_improve=1 with_tetgen=0 mesh3_modes="default odt" fig_prefix=peers_quality_ section=peers_quality
  [ "$kind" = parallel ] && md="doc/parallel.md" section=parallel_peers
else
  work="$build_dir/work"
  out_csv="benchmark/results/peers.csv"; hist_dir="benchmark/results/peers"; fig_dir="doc/fig"; md="doc/benchmarks.md"
  # case:cell size in voxels for our mesher (the peers are calibrated to our tet count)
  # shellcheck disable=SC2086
  cases="$(cell_factors ${LC3_PEERS_CASES:-spheres mcx_colin27 totalseg_torso iso2mesh_brain_aseg vtk_frog_tissue})"
  spheres_n=96  # our graded mesh at cell 2: ~0.5M tets
fi
rm -rf "$work" "$hist_dir"
mkdir -p "$work" "$hist_dir" "$fig_dir"
started="$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
load_start="$(cut -d' ' -f1-3 /proc/loadavg)"

status=0
# The case's image, voxel size ($voxel), our cell size ($h) and the FEM plane tolerance ($tol).
setup_case() {  # name factor
  name="$1"
  if [ "$name" = spheres ]; then
    image="$work/spheres.nrrd"
    "$python" benchmark/make_spheres.py "$image" "$spheres_n"
    voxel=1
  else
    image="$data_dir/$name.nrrd"
    voxel="$("$python" - "$image" <<'PY'
import re, sys, gzip
h = open(sys.argv[1], "rb").read(4096).split(b"\n\n")[0].decode("ascii", "replace")
m = re.search(r"space directions:\s*(.*)", h) or re.search(r"spacings:\s*(.*)", h)
nums = [abs(float(x)) for x in re.findall(r"-?[0-9.eE+-]+", m.group(1))]
print(min(x for x in nums if x > 0))
PY
)"
  fi
  h="$("$python" -c "print($voxel * $2)")"
  tol="$("$python" -c "print(0.25 * $voxel)")"
  echo "== $name: voxel $voxel, our cell size $h" >&2
}
load1() { cut -d' ' -f1 /proc/loadavg; }

if [ "$kind" = parallel ]; then
  # Issue #14: the meshing call's wall seconds; runs interleaved (repeat r of
  # every configuration before repeat r+1), the 1-minute load average before
  # each run recorded in its result file.
  for entry in $cases; do
    setup_case "${entry%%:*}" "${entry##*:}"
    factor="${entry##*:}"
    for r in $(seq 1 "$repeat"); do
      for t in 1 2; do
        res="$work/${name}_cleaving_t${t}_r$r.txt"
        printf 'case %s\nkind cleaving\nthreads %s\nrepeat %s\ncell_factor %s\nload_before %s\n' \
          "$name" "$t" "$r" "$factor" "$(load1)" > "$res"
        "$bin/peers" --mesher cleave --threads "$t" --input "$image" --cell-size "$h" \
          --out "$work/${name}_cleaving_t$t.mesh" --result "$res" || status=1
      done
      # The bytes do not depend on the thread count (issue #14): checked on every repeat.
      if cmp -s "$work/${name}_cleaving_t1.mesh" "$work/${name}_cleaving_t2.mesh"; then same=1; else same=0; status=1; fi
      echo "same_bytes_1_2_threads $same" >> "$work/${name}_cleaving_t2_r$r.txt"
    done
    target="$(awk '$1=="tets"{print $2}' "$work/${name}_cleaving_t1_r1.txt")"
    rm -f "$work/${name}"_cleaving_t*.mesh
    cal="$work/${name}_mesh3_calibration.txt"
    : > "$cal"
    # A first guess from the size the --quality run calibrated, when there is one (saves
    # the calibration runs far from the target: a 4M-tet Mesh_3 run takes minutes).
    hint=()
    prev="$build_dir/quality/${name}_mesh3_calibration.txt"
    if [ -s "$prev" ]; then hint=(--size "$(awk '$1=="size"{print $2}' "$prev")"); fi
    "$bin/peers" --mesher mesh3 --input "$image" --mode calibrate --target-tets "$target" --tolerance 1.05 \
      "${hint[@]}" --result "$cal" || { status=1; continue; }
    size="$(awk '$1=="size"{print $2}' "$cal")"
    for r in $(seq 1 "$repeat"); do
      for t in 1 2; do
        res="$work/${name}_mesh3_t${t}_r$r.txt"
        printf 'case %s\nkind mesh3_default\nthreads %s\nrepeat %s\nload_before %s\n' "$name" "$t" "$r" "$(load1)" > "$res"
        cat "$cal" >> "$res"
        timeout 900 "$bin/peers" --mesher mesh3 --threads "$t" --input "$image" --mode default --size "$size" \
          --out "$work/${name}_mesh3.mesh" --result "$res" || status=1
        rm -f "$work/${name}_mesh3.mesh"
      done
    done
  done
  "$python" benchmark/peers_report.py --kind parallel --work "$work" --out-csv "$out_csv" --md "$md" \
    --command "scripts/benchmark_peers.sh --parallel $repeat" --commit "$commit" --started "$started" \
    --load-start "$load_start" --load-end "$(cut -d' ' -f1-3 /proc/loadavg)" || status=1
  exit "$status"
fi

for entry in $cases; do
  setup_case "${entry%%:*}" "${entry##*:}"
  factor="${entry##*:}"
  run_one() {  # mesher-name mesh-file result-file
    "$bin/mesh_report" --mesh "$2" --image "$image" --result "$3" --histogram "$hist_dir/${name}_$1.csv" || status=1
    "$bin/fem_compare" --mesh "$2" --result "$3" --tol "$tol" || status=1
  }
  res="$work/${name}_cleaving.txt"
  echo "case $name" > "$res"; echo "cell_factor $factor" >> "$res"
  improve=()
  if [ "$with_improve" = 1 ]; then
    ires="$work/${name}_cleaving_improved.txt"
    echo "case $name" > "$ires"; echo "cell_factor $factor" >> "$ires"
    improve=(--improve-out "$work/${name}_cleaving_improved.mesh" --improve-result "$ires")
  fi
  "$bin/peers" --mesher cleave --input "$image" --cell-size "$h" --out "$work/${name}_cleaving.mesh" --result "$res" \
    "${improve[@]}" || { status=1; continue; }
  run_one cleaving "$work/${name}_cleaving.mesh" "$res"
  if [ "$with_improve" = 1 ]; then
    run_one cleaving_improved "$work/${name}_cleaving_improved.mesh" "$ires"
    rm -f "$work/${name}_cleaving_improved.mesh"
  fi
  target="$(awk '$1=="tets"{print $2}' "$res")"

  if [ "$with_tetgen" = 1 ]; then
    res="$work/${name}_tetgen.txt"
    echo "case $name" > "$res"
    if "$bin/peers" --mesher tetgen --input "$work/${name}_cleaving.mesh" --out "$work/${name}_tetgen.mesh" --result "$res"; then
      run_one tetgen "$work/${name}_tetgen.mesh" "$res"
    else status=1; fi
  fi

  cal="$work/${name}_mesh3_calibration.txt"
  : > "$cal"
  "$bin/peers" --mesher mesh3 --input "$image" --mode calibrate --target-tets "$target" --result "$cal" || { status=1; continue; }
  size="$(awk '$1=="size"{print $2}' "$cal")"
  for mode in $mesh3_modes; do
    res="$work/${name}_mesh3_$mode.txt"
    echo "case $name" > "$res"; cat "$cal" >> "$res"
    # A guard against runaway runs (10 minutes); a timeout shows as a missing row.
    if timeout 600 "$bin/peers" --mesher mesh3 --input "$image" --mode "$mode" --size "$size" --out "$work/${name}_mesh3_$mode.mesh" --result "$res"; then
      run_one "mesh3_$mode" "$work/${name}_mesh3_$mode.mesh" "$res"
    else status=1; fi
    rm -f "$work/${name}_mesh3_$mode.mesh"
  done
  rm -f "$work/${name}_cleaving.mesh" "$work/${name}_tetgen.mesh"
done

"$python" benchmark/peers_report.py --kind "$kind" --work "$work" --out-csv "$out_csv" --histograms "$hist_dir" \
  --fig "$fig_dir" --fig-prefix "$fig_prefix" --section "$section" --md "$md" \
  --command "scripts/benchmark_peers.sh${1:+ $1}" --commit "$commit" --started "$started" \
  --load-start "$load_start" --load-end "$(cut -d' ' -f1-3 /proc/loadavg)" || status=1
exit "$status"
