#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Python overhead of lattice_cleaving.mesh_file over the same work in C++
(read_label_image + Labeled_image_cleaving_domain_3 + make_cleaved_mesh_3,
timed inside the module with no Python callback: _core._mesh_file_cpp_seconds).
Runs alternate between the two, in one process; prints the medians of wall
time and of process CPU time (the shared machine's load moves wall times by
+-20%; CPU time of one thread does not see other processes) and their ratios.

    /usr/bin/python3 python/benchmark_overhead.py [--build build] [--repeat 7] [--threads 0] [INPUT]

Default INPUT: the quick-start abdomen (test/data/totalseg_abdomen_small.nrrd).
Target (issue 12): overhead <= 5% of the meshing time.
"""
import argparse
import statistics
import sys
import time
from pathlib import Path

root = Path(__file__).resolve().parents[1]
parser = argparse.ArgumentParser()
parser.add_argument("input", nargs="?", default=str(root / "test" / "data" / "totalseg_abdomen_small.nrrd"))
parser.add_argument("--build", default=str(root / "build"))
parser.add_argument("--repeat", type=int, default=7)
parser.add_argument("--threads", type=int, default=1, help="0: library default (all hardware threads)")
args = parser.parse_args()
sys.path.insert(0, str(Path(args.build) / "python"))
import lattice_cleaving as lc  # noqa: E402

kw = {"threads": args.threads}
cpp, py, cpp_cpu, py_cpu = [], [], [], []
lc.mesh_file(args.input, **kw)  # warm-up (page cache, allocator)
for i in range(args.repeat):
    order = (0, 1) if i % 2 == 0 else (1, 0)
    for which in order:
        c0 = time.process_time()
        if which == 0:
            seconds, tets_cpp = lc._core._mesh_file_cpp_seconds(args.input, **kw)
            cpp.append(seconds)
            cpp_cpu.append(time.process_time() - c0)
        else:
            t0 = time.perf_counter()
            m = lc.mesh_file(args.input, **kw)
            tets_py = len(m)
            del m
            py.append(time.perf_counter() - t0)
            py_cpu.append(time.process_time() - c0)
assert tets_cpp == tets_py, (tets_cpp, tets_py)


def show(name, xs):
    return f"{name} median {statistics.median(xs):.4f} s  [{', '.join(f'{x:.3f}' for x in xs)}]"


print(f"input: {args.input} ({tets_py} tetrahedra), threads: {args.threads or 'default'}, runs: {args.repeat} each")
print(show("C++ (read + domain + make_cleaved_mesh_3), wall:", cpp))
print(show("Python lc.mesh_file,                       wall:", py))
print(show("C++,    CPU:", cpp_cpu))
print(show("Python, CPU:", py_cpu))
mc, mp = statistics.median(cpp), statistics.median(py)
cc, cp = statistics.median(cpp_cpu), statistics.median(py_cpu)
print(f"overhead: wall {100 * (mp / mc - 1):+.2f}%, CPU {100 * (cp / cc - 1):+.2f}% (target <= 5%)")

# ---- mesh_implicit: where the time goes (cost per point of the callables)
import numpy as np  # noqa: E402

spent = {"batched": 0.0, "single": 0.0}
calls = {"batched": 0, "single": 0}


def timed(f):
    def g(p):
        t0 = time.perf_counter()
        r = f(p)
        kind = "single" if len(p) == 1 else "batched"
        spent[kind] += time.perf_counter() - t0
        calls[kind] += len(p)
        return r

    return g


c1, c2 = np.array([-0.45, 0.0, 0.0]), np.array([0.5, 0.1, 0.0])
b1 = timed(lambda p: 0.4 - np.linalg.norm(p - c1, axis=1))
b2 = timed(lambda p: 0.3 - np.linalg.norm(p - c2, axis=1))
out = timed(lambda p: -np.maximum(0.4 - np.linalg.norm(p - c1, axis=1), 0.3 - np.linalg.norm(p - c2, axis=1)))
t0 = time.perf_counter()
m = lc.mesh_implicit([out, b1, b2], ((-1.0, -0.6, -0.5), (1.0, 0.6, 0.5)), cell_size=0.02, **kw)
wall = time.perf_counter() - t0
s = m.statistics
print(f"mesh_implicit, two balls, cell_size 0.02: {len(m)} tetrahedra, {wall:.3f} s wall "
      f"(make_cleaved_mesh_3 {s['seconds_total']:.3f} s of it)")
print(f"  batched: {s['implicit_lattice_points']} lattice + {s['implicit_root_search_points']} root-search points, "
      f"{1e9 * spent['batched'] / max(1, calls['batched']):.0f} ns per point and function inside the callables")
print(f"  single points: {s['implicit_single_point_calls']}, "
      f"{1e6 * spent['single'] / max(1, calls['single']):.1f} us per call inside the callables")
