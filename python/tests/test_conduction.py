# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""The DOLFINx example (examples/python/conduction.py) on a small case: its
conductance must agree within 1% with fem_compare's. The reference here is
fem_compare's computation reimplemented with numpy/scipy (same P1 stiffness,
same conductivities, same Dirichlet vertices, u^T K u), solved directly; it
is independent of DOLFINx. doc/python.md compares it with the fem_compare
binary itself."""
import importlib.util
import subprocess
import sys

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

from conftest import BUILD_PYTHON, MICKEY, SOURCE_DIR

import lattice_cleaving as lc

EXAMPLE = SOURCE_DIR / "examples" / "python" / "conduction.py"


def load_example():
    spec = importlib.util.spec_from_file_location("conduction", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def fem_compare_conductance(mesh, conduction):
    """benchmark/fem_compare.cpp in numpy: P1 stiffness sigma |T| G^T G per
    tetrahedron, u = 0 / 1 on the Dirichlet vertices, solve, u^T K u."""
    P = np.asarray(mesh.points)
    T = np.asarray(mesh.tetrahedra, dtype=np.int64)
    M = np.ones((len(T), 4, 4))
    M[:, :, 1:] = P[T]
    vol = np.abs(np.linalg.det(M)) / 6.0
    G = np.linalg.inv(M)[:, 1:, :]  # gradients of the barycentric functions
    Ke = (conduction.conductivity(mesh.materials) * vol)[:, None, None] * np.einsum("tki,tkj->tij", G, G)
    rows = np.repeat(T, 4, axis=1).ravel()
    cols = np.tile(T, (1, 4)).ravel()
    n = len(P)
    K = scipy.sparse.csr_matrix((Ke.ravel(), (rows, cols)), shape=(n, n))
    kind = conduction.dirichlet_vertices(P, T)
    u = (kind == 2).astype(float)
    free = np.flatnonzero(kind == 0)
    b = -(K @ u)[free]
    u[free] = scipy.sparse.linalg.spsolve(K[free][:, free].tocsc(), b)
    return float(u @ (K @ u)), len(free)


def test_numpy_reference_on_a_layered_slab():
    """Sanity of the reference itself: two layers normal to x in series
    (labels 1 and 2: conductivities 8 and 5) have conductance
    A / (l1/s1 + l2/s2), exact for P1 on a mesh with the interface plane."""
    conduction = load_example()
    a = np.ones((8, 4, 4), dtype=np.uint8)
    a[4:] = 2
    m = lc.mesh_labels(a, cell_size=0.5, grading=False)
    g, _ = fem_compare_conductance(m, conduction)
    # (to the root search's tolerance: interface points are placed to 1e-7
    # of the lattice edge)
    assert g == pytest.approx(4 * 4 / (4 / 8.0 + 4 / 5.0), rel=1e-6)


def test_dolfinx_conductance_agrees_with_fem_compare():
    conduction = load_example()
    mesh = lc.mesh_file(MICKEY, cell_size=4.0)
    assert mesh.check()["valid"]
    ref, unknowns_ref = fem_compare_conductance(mesh, conduction)
    g, unknowns, _ = conduction.solve_conduction(mesh)
    assert unknowns == unknowns_ref
    assert g == pytest.approx(ref, rel=0.01)
    # CG to 1e-10 on the same P1 system: in fact far closer than 1%.
    assert g == pytest.approx(ref, rel=1e-6)


def test_example_runs_as_a_program():
    out = subprocess.run([sys.executable, str(EXAMPLE), str(MICKEY), "--cell-size", "5"], check=True,
                         capture_output=True, text=True,
                         env={"PYTHONPATH": str(BUILD_PYTHON), "PATH": "/usr/bin:/bin"}).stdout
    line = [l for l in out.splitlines() if l.startswith("conductance: ")]
    assert len(line) == 1 and float(line[0].split()[1]) > 0, out
