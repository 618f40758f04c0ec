#!/usr/bin/env bash
# Issue #10's benchmark columns on the shared label volumes: the old (bspline2) and the new
# (faithful) label-image indicators side by side, per-label volume error and octant-sampled Dice
# (benchmark/indicator_accuracy, label_accuracy()), at cell = voxel and at 2x cells. Appends to
# benchmark/results/indicators/shared_partial.csv (one line per label and run; summary lines and
# each run's peak memory in shared_partial.txt), then regenerates the tables of
# doc/label_images.md and doc/benchmarks.md from the CSV files (benchmark/indicator_accuracy_table.py).
#
#   benchmark/indicator_accuracy_shared.sh [run [VOLUME ...]]   runs what the CSV lacks, then report
#   benchmark/indicator_accuracy_shared.sh lattice [VOLUME ...] cell = voxel, uniform lattice against
#                                                               graded-fs1e6 (default: the small volumes)
#   benchmark/indicator_accuracy_shared.sh phantoms             the phantoms of test/label_phantoms.h, every
#                                                               indicator choice of LC3_PHANTOM_INDICATORS at
#                                                               cells 1 and 2 on the uniform lattice, the
#                                                               adaptive one (default sizing) and graded-fs1e6:
#                                                               phantoms.csv and phantoms.txt rewritten
#   benchmark/indicator_accuracy_shared.sh times VOLUME CELL N  N more runs of each indicator choice,
#                                                               logged only (no CSV rows): the labelling
#                                                               time table takes the median of the runs
#   benchmark/indicator_accuracy_shared.sh report               the tables from the CSV files only
#
# The lattice: the uniform BCC lattice at cell = voxel does not fit in memory on the 256^3-class
# volumes (doc/benchmarks.md, cleaving table: 100-520M tetrahedra estimated at 110-150 bytes each),
# so the runs are graded with --feature-scale 1e6: the data's sizing field divided by 1e6 puts every
# interface in octree leaves of the finest size (the cell given), while the homogeneous regions grow
# (the mode column reads graded-fs1e6). Its tetrahedra at the interfaces are not those of the uniform
# lattice, and neither is its accuracy: the lattice mode measures both at cell = voxel on the volumes
# small enough for the uniform lattice (lattice_check.csv). The runs of earlier revisions of the
# post-hoc graded mesher (mode "graded"; that mesher no longer exists) are in posthoc_graded.csv.
# Where a run at cell = voxel fails (memory caps, LC3_INDICATOR_RSS_KB and _MEMORY_KB), the next cell
# of LC3_INDICATOR_FALLBACK_CELLS is tried and its row is labelled with its cell.
#
# Do not check out other versions of the results files while a run appends to them (git rebase,
# checkout): the run keeps writing to the replaced file, and its rows are lost.
#
# Builds benchmark/indicator_accuracy from git archive HEAD into LC3_INDICATOR_BUILD_DIR (default
# /tmp/lc3-indicator-build; -j1, ccache), unless LC3_INDICATOR_ACCURACY names a binary. Environment:
#   LC3_DATA_DIR                  the shared volumes (default ../shared/data)
#   LC3_INDICATORS                comma list (default faithful,bspline2)
#   LC3_INDICATOR_FEATURE_SCALE   default 1e6
#   LC3_INDICATOR_MEMORY_KB       address-space cap of one run (ulimit -v, default 16000000)
#   LC3_INDICATOR_RSS_KB          resident-set cap of one run (default 8000000): a watchdog polls the
#                                 run's RSS every 0.25 s and stops it above the cap (a run's address
#                                 space is well above its RSS: under an 8 GB ulimit -v, mcx_colin27 failed
#                                 with bad_alloc at 4.2 GB resident)
#   LC3_INDICATOR_FALLBACK_CELLS  cells tried after 1 when it fails (default 1.25,1.5)
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-run}"
[ $# -gt 0 ] && shift
case "$mode" in run|lattice|phantoms|times|report) ;;
  *) echo "usage: $0 [run [VOLUME ...]|lattice [VOLUME ...]|phantoms|times VOLUME CELL N|report]" >&2; exit 2;; esac
[ "$mode" != times ] || [ $# = 3 ] || { echo "usage: $0 times VOLUME CELL N" >&2; exit 2; }
csv=benchmark/results/indicators/shared_partial.csv
txt=benchmark/results/indicators/shared_partial.txt
if [ "$mode" = lattice ]; then
  csv=benchmark/results/indicators/lattice_check.csv
  txt=benchmark/results/indicators/lattice_check.txt
elif [ "$mode" = phantoms ]; then
  csv=benchmark/results/indicators/phantoms.csv
  txt=benchmark/results/indicators/phantoms.txt
fi
err="${TMPDIR:-/tmp}/indicator_accuracy_shared.$$.err"  # each run's stderr (its last line goes to $txt on failure)

if [ "$mode" != report ]; then
  data_dir="${LC3_DATA_DIR:-$(cd .. && pwd)/shared/data}"
  fs="${LC3_INDICATOR_FEATURE_SCALE:-1e6}"
  mem_kb="${LC3_INDICATOR_MEMORY_KB:-16000000}"
  rss_kb="${LC3_INDICATOR_RSS_KB:-8000000}"
  fallback="${LC3_INDICATOR_FALLBACK_CELLS:-1.25,1.5}"
  volumes=("$@")
  [ ${#volumes[@]} -gt 0 ] || [ "$mode" != lattice ] || volumes=(cleaver_mickey itksnap_mricrop_seg)
  [ ${#volumes[@]} -gt 0 ] || volumes=(mcx_colin27 mcx_usc195_head mcx_digimouse iso2mesh_head3
                                        iso2mesh_brain_aseg vtk_frog_tissue)
  bin="${LC3_INDICATOR_ACCURACY:-}"
  built="$bin"
  if [ -z "$bin" ]; then
    built="built from $(git rev-parse --short=12 HEAD)"
    build_dir="${LC3_INDICATOR_BUILD_DIR:-/tmp/lc3-indicator-build}"
    rm -rf "$build_dir/src.new"; mkdir -p "$build_dir/src.new" "$build_dir/src"
    git archive HEAD | tar -x -C "$build_dir/src.new"
    (cd "$build_dir/src.new" && find . -type f) | while read -r f; do
      if ! cmp -s "$build_dir/src.new/$f" "$build_dir/src/$f"; then
        mkdir -p "$(dirname "$build_dir/src/$f")"; cp -p "$build_dir/src.new/$f" "$build_dir/src/$f"
      fi
    done
    rm -rf "$build_dir/src.new"
    cmake -S "$build_dir/src" -B "$build_dir/build" -DCMAKE_BUILD_TYPE=Release -DLC3_BUILD_TESTS=OFF \
      -DLC3_BUILD_EXAMPLES=OFF -DLC3_BUILD_BENCHMARKS=ON -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
    nice -n 10 cmake --build "$build_dir/build" --target indicator_accuracy -j 1 >/dev/null
    bin="$build_dir/build/bin/indicator_accuracy"
  fi
  csv_args=(--csv "$csv")
  [ "$mode" != times ] || csv_args=()
  lattice=(--feature-scale "$fs")  # the lattice flags of indicator_accuracy, and its mode column
  grading="graded-fs$fs"
  have() {  # volume indicators cell: the CSV holds that run in this mode
    [ -f "$csv" ] && grep -q "^$1,$2,$3,$grading," "$csv"
  }
  one() {  # volume indicators cell -> exit status of the run
    local st=0
    echo "# $(date -u '+%F %T') UTC, $built: $bin --indicators $2 --cells $3" \
      "${lattice[*]} --threads 1 $1.nrrd (ulimit -v $mem_kb, RSS watchdog $rss_kb KB, nice 10;" \
      "load $(cut -d' ' -f1-3 /proc/loadavg))" >> "$txt"
    ( ulimit -v "$mem_kb"
      exec nice -n 10 /usr/bin/time -f "# peak RSS %M KB, wall %e s, CPU %U+%S s" -a -o "$txt" \
        "$bin" --indicators "$2" --cells "$3" "${lattice[@]}" --threads 1 "${csv_args[@]}" \
        "$data_dir/$1.nrrd" ) >> "$txt" 2>> "$err" &
    local pid=$! over=0 rss
    # the watchdog: /usr/bin/time is $pid, the measured binary its child; stop it when its RSS passes the cap
    while kill -0 "$pid" 2>/dev/null; do
      rss=$(ps -o rss= --ppid "$pid" 2>/dev/null | awk '{s += $1} END {print s + 0}')
      if [ "$rss" -gt "$rss_kb" ]; then
        over=$rss
        pkill -TERM -P "$pid" 2>/dev/null || true
        break
      fi
      sleep 0.25
    done
    wait "$pid" || st=$?
    if [ $over != 0 ]; then
      echo "# exit $st (RSS watchdog: resident set $over KB over the cap of $rss_kb KB, stopped)" >> "$txt"
    elif [ $st != 0 ]; then
      echo "# exit $st ($(tail -1 "$err" 2>/dev/null))" >> "$txt"
    fi
    return $st
  }
  if [ "$mode" = phantoms ]; then  # small (24^3): one run per phantom and lattice, every choice and both cells
    inds="${LC3_PHANTOM_INDICATORS:-faithful,faithful:4,faithful:32,bspline1,bspline2,bspline3}"
    rm -f "$csv" "$txt"
    for p in axis_sheet oblique_sheet tube speck cube3 edge_contact; do
      for g in uniform graded "graded-fs$fs"; do
        case "$g" in uniform) flags=(--uniform);; graded) flags=();; *) flags=(--feature-scale "$fs");; esac
        echo "[indicators] phantom:$p $g" >&2
        echo "# $(date -u '+%F %T') UTC, $built: $bin --indicators $inds --cells 1,2 ${flags[*]} --threads 1" \
          "phantom:$p (nice 10; load $(cut -d' ' -f1-3 /proc/loadavg))" >> "$txt"
        nice -n 10 "$bin" --indicators "$inds" --cells 1,2 "${flags[@]}" --threads 1 --csv "$csv" "phantom:$p" >> "$txt"
      done
    done
  fi
  if [ "$mode" = times ]; then
    IFS=, read -r -a inds <<< "${LC3_INDICATORS:-faithful,bspline2}"
    for ((r = 0; r < $3; ++r)); do
      for ind in "${inds[@]}"; do
        echo "[indicators] $1 $ind cell ${2}x voxel, timing run $((r + 1)) of $3" >&2
        one "$1" "$ind" "$2" || true
      done
    done
  fi
  lattice_volumes=() run_volumes=()
  [ "$mode" != lattice ] || lattice_volumes=("${volumes[@]}")
  [ "$mode" != run ] || run_volumes=("${volumes[@]}")
  for v in "${lattice_volumes[@]}"; do  # lattice: faithful (LC3_INDICATORS), cell = voxel
    IFS=, read -r -a inds <<< "${LC3_INDICATORS:-faithful}"
    for g in uniform "graded-fs$fs"; do
      if [ "$g" = uniform ]; then lattice=(--uniform); else lattice=(--feature-scale "$fs"); fi
      grading="$g"
      for ind in "${inds[@]}"; do
        have "$v" "$ind" 1 || { echo "[indicators] $v $ind $g cell 1x voxel" >&2; one "$v" "$ind" 1 || true; }
      done
    done
  done
  for v in "${run_volumes[@]}"; do
    IFS=, read -r -a inds <<< "${LC3_INDICATORS:-faithful,bspline2}"
    for ind in "${inds[@]}"; do
      # cell = voxel, or the smallest fallback cell that fits
      done_fine=0
      for c in 1 ${fallback//,/ }; do
        if have "$v" "$ind" "$c"; then done_fine=1; break; fi
      done
      if [ $done_fine = 0 ]; then
        for c in 1 ${fallback//,/ }; do
          echo "[indicators] $v $ind cell ${c}x voxel" >&2
          if one "$v" "$ind" "$c"; then break; fi
          echo "[indicators] $v $ind cell ${c}x voxel failed" >&2
        done
      fi
      have "$v" "$ind" 2 || { echo "[indicators] $v $ind cell 2x voxel" >&2; one "$v" "$ind" 2 || true; }
    done
  done
  rm -f "$err"
fi

exec /usr/bin/python3 - <<'PY'
import os, subprocess, sys
sys.path.insert(0, "benchmark")
import accuracy_report

def table(csv):
    import accuracy_vs_size
    expect = ["--expect", ",".join(accuracy_vs_size.SHARED)] if "shared" in csv else []
    txt = csv[:-len(".csv")] + ".txt"
    runs = ["--runs", txt] if "shared" in csv and os.path.exists(txt) else []  # labelling time, peak memory, failures
    out = subprocess.run(["/usr/bin/python3", "benchmark/indicator_accuracy_table.py", csv, "--compact"] + expect + runs,
                         stdout=subprocess.PIPE, text=True, check=True)
    return out.stdout.strip()

def put(path, name, text):
    begin, end = "<!-- BEGIN GENERATED: %s -->" % name, "<!-- END GENERATED: %s -->" % name
    with open(path) as f:
        doc = f.read()
    if begin not in doc or end not in doc:
        sys.exit("%s: no %s markers" % (path, name))
    doc = doc[:doc.index(begin)] + begin + "\n" + text + "\n" + doc[doc.index(end):]
    with open(path, "w") as f:
        f.write(doc)

note = ("Generated by `benchmark/indicator_accuracy_shared.sh report` from `%s` (do not edit between the "
        "markers).\n\n")
for name, csv in (("indicator_phantoms", "benchmark/results/indicators/phantoms.csv"),
                  ("indicator_shared", "benchmark/results/indicators/shared_partial.csv"),
                  ("indicator_lattice", "benchmark/results/indicators/lattice_check.csv")):
    if not os.path.exists(csv):
        continue
    put("doc/label_images.md", name, note % csv + table(csv))
with open("doc/benchmarks.md") as f:
    doc = accuracy_report.indicator_section(f.read())
with open("doc/benchmarks.md", "w") as f:
    f.write(doc)
PY
