#!/usr/bin/env bash
# Accuracy against size (issue #9): Mesh_3 default, today's graded release
# and the current mesher on the benchmark volumes, every mesh measured by
# benchmark/mesh_accuracy (octant-sampled Dice, volumes, labels lost,
# dihedral range). Writes benchmark/results/accuracy/runs/*.json (one cached
# file per mesh: reruns only mesh what is missing), doc/fig/accuracy_*.png and
# the "accuracy_vs_size" section of doc/benchmarks.md.
#
#   scripts/benchmark_accuracy.sh              everything missing, then the report (hours when cold:
#                                              Mesh_3 needs minutes per mesh)
#   scripts/benchmark_accuracy.sh report       the document from the cache only (seconds)
#   scripts/benchmark_accuracy.sh run CURVES   only these curves (comma list of mesh3, baseline,
#                                              adaptive, matched, defaults, scale), then the report
#
# Builds, like scripts/benchmark.sh, the library as committed (git archive
# HEAD): cleave3 and mesh_accuracy, and peer_mesh3 when Mesh_3 runs are
# needed; today's release is cleave3 built from LC3_BASELINE_REF. Environment:
#   LC3_ACCURACY_BUILD_DIR  build directory (default /tmp/lc3-accuracy-build)
#   LC3_BASELINE_REF        the release measured as "today" (default b462f9b, main at the start of issue #9)
#   LC3_DATA_DIR            the shared volumes (default ../shared/data)
#   LC3_ACCURACY_VOLUMES    comma list (default: the six volumes of issue #9)
#   LC3_ADAPTIVE_PARAM / LC3_ADAPTIVE_VALUES   the swept parameter of the current cleave3 and its values
#                           (default max-tetrahedra: the budget, 100000,500000; cell-factor: --cell-size F x
#                           voxel, F = 16 ... 1.5; or a flag name, e.g. feature-scale)
#   LC3_MATCHED_BY          budget (default: the current cleave3 matched to each Mesh_3 mesh by
#                           --max-tetrahedra = its tet count, corrected until within 4%) or sweep (secant
#                           steps on the swept parameter)
#   LC3_SKIP_MATCHED        comma list of baseline, adaptive: matched runs not made (baseline: today's
#                           release is then not built for the matched curve)
#   LC3_ACCURACY_NICE       nice level of the meshing runs (default 10)
#   LC3_ACCURACY_TIMEOUT    wall seconds per mesher run (default 5400); a run that times out is recorded
#                           as such and not retried
#   LC3_CLEAVE3, LC3_MESH_ACCURACY, LC3_PEER_MESH3, LC3_BASELINE_CLEAVE3
#                           use these binaries instead of building them
#   LC3_BUILD_NOTE          what the binaries are, stored in each new run (default: built from HEAD); give
#                           it with prebuilt binaries
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
mode="${1:-all}"
curves="${2:-mesh3,baseline,adaptive,matched,defaults,scale}"
case "$mode" in
  all|run|report) ;;
  *) echo "usage: scripts/benchmark_accuracy.sh [all|run CURVES|report]" >&2; exit 2;;
esac
build_dir="${LC3_ACCURACY_BUILD_DIR:-/tmp/lc3-accuracy-build}"
data_dir="${LC3_DATA_DIR:-$(cd .. && pwd)/shared/data}"
baseline_ref="${LC3_BASELINE_REF:-b462f9b}"
python=/usr/bin/python3
driver=(benchmark/accuracy_vs_size.py --data "$data_dir" --generated "$build_dir/volumes"
        --command-line "scripts/benchmark_accuracy.sh")

if [ "$mode" = report ]; then
  exec "$python" "${driver[@]}" report
fi

# Sources as committed, copied over the previous ones only where they differ
# (unchanged files keep their times: nothing is rebuilt for nothing).
sync_sources() {  # git-ref destination
  rm -rf "$2.new"; mkdir -p "$2.new" "$2"
  git archive "$1" | tar -x -C "$2.new"
  (cd "$2.new" && find . -type f) | while read -r f; do
    if ! cmp -s "$2.new/$f" "$2/$f"; then mkdir -p "$(dirname "$2/$f")"; cp -p "$2.new/$f" "$2/$f"; fi
  done
  rm -rf "$2.new"
}
configure() {  # source build
  cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DLC3_BUILD_TESTS=OFF -DLC3_BUILD_EXAMPLES=OFF \
    -DLC3_BUILD_BENCHMARKS=ON -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
}
need() { case ",$curves," in *,"$1",*) return 0;; esac; return 1; }
bin="$build_dir/build/bin"
cleave3="${LC3_CLEAVE3:-$bin/cleave3}"
accuracy="${LC3_MESH_ACCURACY:-$bin/mesh_accuracy}"
mesh3="${LC3_PEER_MESH3:-$bin/peer_mesh3}"
baseline="${LC3_BASELINE_CLEAVE3:-$build_dir/baseline/bin/cleave3}"
if [ -z "${LC3_CLEAVE3:-}" ] || [ -z "${LC3_MESH_ACCURACY:-}" ] || { need mesh3 && [ -z "${LC3_PEER_MESH3:-}" ]; }; then
  sync_sources HEAD "$build_dir/src-HEAD"
  configure "$build_dir/src-HEAD" "$build_dir/build"
  targets="cleave3 mesh_accuracy"
  # peer_mesh3 is one heavy translation unit (~45 s, 3.3 GB to compile): only when Mesh_3 runs are wanted.
  if need mesh3 && [ -z "${LC3_PEER_MESH3:-}" ]; then targets="$targets peer_mesh3"; fi
  for t in $targets; do cmake --build "$build_dir/build" --target "$t" -j 1 >/dev/null; done
fi
matched_baseline=1
case ",${LC3_SKIP_MATCHED:-}," in *,baseline,*) matched_baseline=0;; esac
if { need baseline || { need matched && [ $matched_baseline = 1 ]; }; } && [ -z "${LC3_BASELINE_CLEAVE3:-}" ]; then
  sync_sources "$baseline_ref" "$build_dir/src-baseline"
  cmake -S "$build_dir/src-baseline" -B "$build_dir/baseline" -DCMAKE_BUILD_TYPE=Release -DLC3_BUILD_TESTS=OFF \
    -DLC3_BUILD_EXAMPLES=OFF -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
  cmake --build "$build_dir/baseline" --target cleave3 -j 1 >/dev/null
fi

# Generated volumes: the thin-layer phantom and the 512^3 upsample of brain_aseg.
mkdir -p "$build_dir/volumes"
[ -f "$build_dir/volumes/thin_layers.nrrd" ] ||
  "$python" benchmark/make_thin_layers.py "$build_dir/volumes/thin_layers.nrrd"
if need scale && [ ! -f "$build_dir/volumes/iso2mesh_brain_aseg_512.nrrd" ]; then
  "$python" benchmark/upsample_volume.py "$data_dir/iso2mesh_brain_aseg.nrrd" 2 "$build_dir/volumes/iso2mesh_brain_aseg_512.nrrd"
fi

"$python" "${driver[@]}" run --curves "$curves" --build-note "${LC3_BUILD_NOTE:-cleave3 and mesh_accuracy: $(git rev-parse --short=12 HEAD); today: $baseline_ref}" ${LC3_ACCURACY_VOLUMES:+--volumes "$LC3_ACCURACY_VOLUMES"} \
  --mesh3-bin "$mesh3" --cleave3-bin "$cleave3" --accuracy-bin "$accuracy" --baseline-bin "$baseline" \
  ${LC3_ADAPTIVE_PARAM:+--adaptive-param "$LC3_ADAPTIVE_PARAM"} \
  ${LC3_ADAPTIVE_VALUES:+--adaptive-values "$LC3_ADAPTIVE_VALUES"} \
  ${LC3_MATCHED_BY:+--matched-by "$LC3_MATCHED_BY"} ${LC3_SKIP_MATCHED:+--skip-matched "$LC3_SKIP_MATCHED"} \
  ${LC3_ACCURACY_TIMEOUT:+--timeout "$LC3_ACCURACY_TIMEOUT"}
exec "$python" "${driver[@]}" report
