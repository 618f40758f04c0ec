#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Steady conduction on a Lattice Cleaving mesh with DOLFINx.

The problem of benchmark/fem_compare.cpp: -div(sigma grad u) = 0 with one
conductivity per material, sigma(label) = 1 + (7 label mod 10) (as
lc3_bench::conductivity), u = 0 on the box face x = min, u = 1 on x = max,
zero flux elsewhere, P1 elements. Prints the conductance
G = integral of sigma |grad u|^2 (= u^T K u, fem_compare's fem_conductance).

    /usr/bin/python3 examples/python/conduction.py test/data/cleaver_mickey.nrrd --cell-size 2

The mesh goes to DOLFINx through its own constructor
(dolfinx.mesh.create_mesh) with the arrays of lattice_cleaving.Mesh; the
material of each DOLFINx cell comes back through
mesh.topology.original_cell_index. Serial (one MPI process).
"""
import argparse
import sys
import time

import numpy as np


def conductivity(labels):
    """benchmark/peer_common.h: 1 + (7 label mod 10), on an int array."""
    return 1.0 + np.mod(np.asarray(labels, dtype=np.int64) * 7, 10)


def dirichlet_vertices(points, tetrahedra, tol=None):
    """fem_compare's Dirichlet nodes: vertices of boundary faces (faces of one
    tetrahedron) lying within tol of the plane x = min (kind 1) or x = max
    (kind 2); tol defaults to 1e-6 of the x extent."""
    x = points[:, 0]
    xmin, xmax = x.min(), x.max()
    if tol is None:
        tol = 1e-6 * (xmax - xmin)
    faces = np.concatenate([tetrahedra[:, [1, 2, 3]], tetrahedra[:, [0, 2, 3]], tetrahedra[:, [0, 1, 3]],
                            tetrahedra[:, [0, 1, 2]]])
    faces = np.sort(faces, axis=1)
    uniq, counts = np.unique(faces, axis=0, return_counts=True)
    boundary = uniq[counts == 1]
    kind = np.zeros(len(points), dtype=np.int8)
    lo = np.all(x[boundary] <= xmin + tol, axis=1)
    hi = np.all(x[boundary] >= xmax - tol, axis=1)
    kind[boundary[lo].ravel()] = 1
    high = boundary[hi].ravel()
    kind[high[kind[high] == 0]] = 2
    return kind


def solve_conduction(mesh, petsc_options=None):
    """Solves the conduction problem on a lattice_cleaving.Mesh with DOLFINx;
    returns (conductance, number of unknowns, seconds)."""
    from mpi4py import MPI
    import ufl
    from dolfinx import fem
    from dolfinx import mesh as dmesh
    from dolfinx.fem.petsc import LinearProblem
    from petsc4py import PETSc

    comm = MPI.COMM_WORLD
    if comm.size != 1:
        raise SystemExit("conduction.py runs on one MPI process")
    t0 = time.perf_counter()
    points = np.array(mesh.points)
    tets = np.array(mesh.tetrahedra, dtype=np.int64)
    domain = ufl.Mesh(ufl.VectorElement("Lagrange", "tetrahedron", 1))
    msh = dmesh.create_mesh(comm, tets, points, domain)

    # One conductivity per cell (DG0), through DOLFINx's cell reordering.
    Q = fem.FunctionSpace(msh, ("DG", 0))
    sigma = fem.Function(Q)
    cells = msh.topology.index_map(msh.topology.dim).size_local
    original = np.asarray(msh.topology.original_cell_index)[:cells]
    dofs = Q.dofmap.list.array.reshape(-1)[:cells]
    sigma.x.array[dofs] = conductivity(np.asarray(mesh.materials)[original])

    # Dirichlet dofs: the P1 dofs at fem_compare's Dirichlet vertices. The
    # DOLFINx geometry keeps our vertices (reordered); match them by
    # input_global_indices.
    V = fem.FunctionSpace(msh, ("Lagrange", 1))
    kind = dirichlet_vertices(points, tets)
    geometry_input = np.asarray(msh.geometry.input_global_indices)
    geometry_kind = kind[geometry_input]
    # P1 dof of geometry node: same cell-local numbering for P1 on a P1 mesh.
    node_to_dof = np.empty(len(geometry_input), dtype=np.int32)
    gdofmap = msh.geometry.dofmap.array.reshape(-1)
    vdofmap = V.dofmap.list.array.reshape(-1)
    node_to_dof[gdofmap] = vdofmap
    zero = fem.Constant(msh, PETSc.ScalarType(0.0))
    one = fem.Constant(msh, PETSc.ScalarType(1.0))
    bc0 = fem.dirichletbc(zero, node_to_dof[geometry_kind == 1].astype(np.int32), V)
    bc1 = fem.dirichletbc(one, node_to_dof[geometry_kind == 2].astype(np.int32), V)

    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    a = sigma * ufl.inner(ufl.grad(u), ufl.grad(v)) * ufl.dx
    L = zero * v * ufl.dx
    options = petsc_options or {"ksp_type": "cg", "pc_type": "gamg", "ksp_rtol": 1e-10}
    uh = LinearProblem(a, L, bcs=[bc0, bc1], petsc_options=options).solve()
    energy = fem.form(sigma * ufl.inner(ufl.grad(uh), ufl.grad(uh)) * ufl.dx)
    conductance = comm.allreduce(fem.assemble_scalar(energy), op=MPI.SUM)
    unknowns = V.dofmap.index_map.size_global - int(np.count_nonzero(geometry_kind))
    return conductance, unknowns, time.perf_counter() - t0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("input", help="label volume (any format cleave3 reads)")
    parser.add_argument("--cell-size", type=float, default=None, help="lattice cell size (default: voxel spacing)")
    parser.add_argument("--uniform", action="store_true", help="no grading")
    parser.add_argument("--solver", choices=["cg", "lu"], default="cg",
                        help="PETSc CG + GAMG (rtol 1e-10) or a direct LU solve")
    args = parser.parse_args(argv)

    import lattice_cleaving as lc

    criteria = {}
    if args.cell_size:
        criteria["cell_size"] = args.cell_size
    if args.uniform:
        criteria["grading"] = False
    t0 = time.perf_counter()
    mesh = lc.mesh_file(args.input, **criteria)
    t_mesh = time.perf_counter() - t0
    options = {"ksp_type": "preonly", "pc_type": "lu"} if args.solver == "lu" else None
    conductance, unknowns, t_solve = solve_conduction(mesh, options)
    print(f"mesh: {len(mesh.points)} vertices, {len(mesh)} tetrahedra ({t_mesh:.2f} s)")
    print(f"unknowns: {unknowns} ({t_solve:.2f} s including DOLFINx set-up and form compilation)")
    print(f"conductance: {conductance:.8g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
