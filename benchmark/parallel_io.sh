#!/bin/sh
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
#
# The checker and the writers at 1 and 2 threads (issue #14): builds cleave3
# and benchmark/parallel_io.cpp in BUILD_DIR (Release, -DLC3_BUILD_BENCHMARKS=ON),
# meshes ../shared/data/mcx_colin27.nrrd at the default settings once, runs
# parallel_io on it (REPEATS runs per thread count, medians) and rewrites the
# generated blocks "parallel_io_checker" of doc/mesh_checker.md and
# "parallel_io_writers" of doc/io_formats.md. Exits 1 (docs untouched) if an
# output differs between the thread counts.
#
#   benchmark/parallel_io.sh [BUILD_DIR [REPEATS]]

set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
repeats=${2:-5}
work=${TMPDIR:-/tmp}/lc3_parallel_io
mkdir -p "$work"

cmake --build "$build" --target cleave3 parallel_io -j1 >/dev/null
mesh=$work/mcx_colin27.mesh
if [ ! -f "$mesh" ]; then
  "$build/bin/cleave3" "$root/../shared/data/mcx_colin27.nrrd" -o "$mesh" --quiet
fi

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
started=$(date -u '+%Y-%m-%d %H:%M UTC')
nice -n 10 "$build/bin/parallel_io" "$mesh" "$repeats" 1,2 >"$work/table.md"
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
commit=$(git -C "$root" rev-parse --short HEAD)
cores=$(nproc)

/usr/bin/python3 - "$root" "$work/table.md" "$started" "$commit" "$cores" "$load_before" "$load_after" \
  "$repeats" <<'EOF'
import re, sys
root, table, started, commit, cores, before, after, repeats = sys.argv[1:]
lines = open(table).read().splitlines()
summary = lines[0]
rows = [l for l in lines if l.startswith('|')]
header, rule, body = rows[0], rows[1], rows[2:]
head = (f"Run of {started}, library commit `{commit}`, `benchmark/parallel_io.sh build {repeats}` on "
        f"`mcx_colin27.nrrd` meshed by `cleave3` at the default settings ({cores} cores; load average "
        f"{before} before, {after} after: a speed-up needs the second core idle, which the other "
        f"work on this shared machine does not guarantee).\n\n{summary}\n\n")
def block(name, selected):
    return head + "\n".join([header, rule] + selected) + "\n"
calibration = [r for r in body if r.startswith('| calibration ')]
checker = calibration + [r for r in body if r.startswith('| check_mesh ')]
writers = calibration + [r for r in body if not r.startswith('| check_mesh ') and r not in calibration]
for doc, name, selected in (("doc/mesh_checker.md", "parallel_io_checker", checker),
                            ("doc/io_formats.md", "parallel_io_writers", writers)):
    path = f"{root}/{doc}"
    text = open(path).read()
    begin, end = f"<!-- BEGIN GENERATED: {name} -->", f"<!-- END GENERATED: {name} -->"
    if begin not in text or end not in text:
        sys.exit(f"{doc}: no generated block {name}")
    text = re.sub(re.escape(begin) + ".*?" + re.escape(end),
                  lambda m: begin + "\n" + block(name, selected) + end, text, flags=re.S)
    open(path, "w").write(text)
    print(f"parallel_io.sh: rewrote {doc} ({name})")
EOF
cat "$work/table.md"
