#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Conductance of the conduction problem on one mesh by three solvers: the
fem_compare binary (benchmark/fem_compare.cpp, Eigen, Jacobi-PCG to 1e-8),
DOLFINx (examples/python/conduction.py, PETSc CG + GAMG to 1e-10) and the
numpy/scipy reimplementation of fem_compare used as the test reference
(python/tests/test_conduction.py, direct solve).

    /usr/bin/python3 python/compare_fem.py --build build --fem-compare build-bench/bin/fem_compare \\
        [INPUT] [--cell-size 4]

fem_compare needs -DLC3_BUILD_BENCHMARKS=ON (target fem_compare).
"""
import argparse
import importlib.util
import subprocess
import sys
import tempfile
from pathlib import Path

root = Path(__file__).resolve().parents[1]
parser = argparse.ArgumentParser()
parser.add_argument("input", nargs="?", default=str(root / "test" / "data" / "cleaver_mickey.nrrd"))
parser.add_argument("--build", default=str(root / "build"))
parser.add_argument("--fem-compare", required=True)
parser.add_argument("--cell-size", type=float, default=4.0)
args = parser.parse_args()
sys.path.insert(0, str(Path(args.build) / "python"))
sys.path.insert(0, str(root / "python" / "tests"))
import lattice_cleaving as lc  # noqa: E402


def load(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


conduction = load("conduction", root / "examples" / "python" / "conduction.py")
reference = load("test_conduction", root / "python" / "tests" / "test_conduction.py")
mesh = lc.mesh_file(args.input, cell_size=args.cell_size)
with tempfile.TemporaryDirectory() as tmp:
    mesh.write(f"{tmp}/m.mesh")
    subprocess.run([args.fem_compare, "--mesh", f"{tmp}/m.mesh", "--result", f"{tmp}/r.txt"], check=True,
                   capture_output=True)
    result = dict(line.split(" ", 1) for line in Path(f"{tmp}/r.txt").read_text().splitlines())
g_bin = float(result["fem_conductance"])
g_dolfinx, unknowns, _ = conduction.solve_conduction(mesh)
g_numpy, _ = reference.fem_compare_conductance(mesh, conduction)
print(f"mesh: {args.input} at cell size {args.cell_size}: {len(mesh.points)} vertices, {len(mesh)} tetrahedra, "
      f"{unknowns} unknowns (fem_compare: {result['fem_unknowns']})")
print(f"fem_compare binary: {g_bin:.8g}")
print(f"DOLFINx:            {g_dolfinx:.8g}  (relative difference {g_dolfinx / g_bin - 1:+.2e})")
print(f"numpy reference:    {g_numpy:.8g}  (relative difference {g_numpy / g_bin - 1:+.2e})")
