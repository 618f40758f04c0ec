# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Tests of the Python package lattice_cleaving (run by CTest:
python_lattice_cleaving). Every comparison with cleave3 runs the real
binary on the same input."""
import gzip
import json
import math
import os
import signal
import struct
import subprocess
import sys
import textwrap
import threading
import time
import warnings

import numpy as np
import pytest

from conftest import BUILD_PYTHON, MICKEY, SOURCE_DIR

import lattice_cleaving as lc

ABDOMEN = SOURCE_DIR / "test" / "data" / "totalseg_abdomen_small.nrrd"


def small_labels():
    """A 14x11x9 volume, x != y != z so that an axis mix-up changes the
    mesh: background 0, a box of label 7 and a ball of label 300."""
    x, y, z = np.meshgrid(np.arange(14), np.arange(11), np.arange(9), indexing="ij")
    a = np.zeros((14, 11, 9), dtype=np.int32)
    a[(x >= 2) & (x < 7) & (y >= 1) & (y < 5)] = 7
    a[(x - 9.5) ** 2 + (y - 6) ** 2 + (z - 4) ** 2 < 9] = 300
    return np.asfortranarray(a)


def same_mesh(m1, m2):
    return (
        np.array_equal(m1.points, m2.points)
        and np.array_equal(m1.tetrahedra, m2.tetrahedra)
        and np.array_equal(m1.materials, m2.materials)
        and np.array_equal(m1.triangles, m2.triangles)
        and np.array_equal(m1.triangle_materials, m2.triangle_materials)
    )


@pytest.fixture(scope="module")
def reference():
    return lc.mesh_labels(small_labels(), (1.0, 1.5, 2.0), (3.0, -1.0, 0.5))


# ------------------------------------------------------------ basics


def test_module_is_the_build_tree_one():
    assert os.path.dirname(lc.__file__) == str(BUILD_PYTHON / "lattice_cleaving")
    assert lc.__version__
    assert "cell_size" in lc.criteria_keywords


def test_mesh_arrays_are_read_only_views(reference):
    m = reference
    assert m.points.dtype == np.float64 and m.points.shape[1] == 3
    assert m.tetrahedra.dtype == np.uint32 and m.tetrahedra.shape == (len(m), 4)
    assert m.materials.dtype == np.int32 and m.materials.shape == (len(m),)
    assert m.triangles.shape[1] == 3 and m.triangle_materials.shape == (m.triangles.shape[0], 2)
    # Views of the C++ arrays, not copies: two accesses share memory.
    assert np.shares_memory(m.points, m.points)
    assert np.shares_memory(m.tetrahedra, m.tetrahedra)
    assert not m.points.flags.writeable
    with pytest.raises(ValueError):
        m.points[0, 0] = 1.0
    # A view keeps the mesh alive.
    pts = lc.mesh_labels(small_labels()).points
    assert np.isfinite(pts).all()
    assert set(np.unique(m.materials)) == {0, 7, 300}
    assert set(np.unique(m.triangle_materials)) <= {-1, 0, 7, 300}


def test_geometry_follows_spacing_and_origin(reference):
    p = reference.points
    lo, hi = p.min(axis=0), p.max(axis=0)
    # Domain box: origin - s/2 .. origin + (dims - 1/2) s.
    np.testing.assert_allclose(lo, [3.0 - 0.5, -1.0 - 0.75, 0.5 - 1.0])
    np.testing.assert_allclose(hi, [3.0 + 13.5, -1.0 + 10.5 * 1.5, 0.5 + 8.5 * 2.0])
    c = reference.check()
    assert c["valid"] and c["triangles_valid"]
    # Volume of label 7: the box of 5 x 4 x 9 voxels of 1 x 1.5 x 2.
    assert c["materials"]["7"]["volume"] == pytest.approx(5 * 4 * 9 * 3.0, rel=0.1)


# ----------------------------------------------------- array layouts and dtypes


def test_c_and_fortran_order_and_strided_views_give_one_mesh(reference):
    a = small_labels()
    sp, org = (1.0, 1.5, 2.0), (3.0, -1.0, 0.5)
    c_order = np.ascontiguousarray(a)
    assert c_order.flags.c_contiguous and not c_order.flags.f_contiguous
    big = np.zeros((28, 11, 18), dtype=np.int32)
    big[::2, :, ::2] = a
    strided = big[::2, :, ::2]
    assert not strided.flags.c_contiguous and not strided.flags.f_contiguous
    # SimpleITK's [z, y, x] array, transposed back to [x, y, z] (a view).
    zyx = np.ascontiguousarray(a.transpose(2, 1, 0))
    for arr in (c_order, strided, zyx.transpose(2, 1, 0), a[:, :, :]):
        assert same_mesh(lc.mesh_labels(arr, sp, org), reference)


@pytest.mark.parametrize(
    "dtype", ["int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", ">i2", ">u4", ">i8"]
)
def test_every_integer_dtype(dtype):
    a = small_labels()
    a[a == 300] = 100  # fits int8
    ref = lc.mesh_labels(a)
    for order in ("F", "C"):
        assert same_mesh(lc.mesh_labels(a.astype(dtype, order=order)), ref), (dtype, order)


def test_integer_valued_floats_are_accepted_with_a_warning(reference):
    for dtype in (np.float32, np.float64):
        with pytest.warns(UserWarning, match="holding integers"):
            m = lc.mesh_labels(small_labels().astype(dtype), (1.0, 1.5, 2.0), (3.0, -1.0, 0.5))
        assert same_mesh(m, reference)


@pytest.mark.parametrize("bad", [0.5, np.nan, np.inf, 3e9])
def test_other_floats_are_rejected(bad):
    a = small_labels().astype(np.float64)
    a[3, 4, 5] = bad
    with pytest.raises(ValueError, match="labels: value"):
        lc.mesh_labels(a)


def test_non_numeric_labels_are_rejected():
    with pytest.raises(TypeError, match="integer array"):
        lc.mesh_labels(small_labels() > 3)
    with pytest.raises(TypeError, match="integer array"):
        lc.mesh_labels(small_labels().astype(np.complex128))
    with pytest.raises(ValueError, match="3D array"):
        lc.mesh_labels(np.zeros((4, 4), dtype=np.uint8))
    with pytest.raises(ValueError, match="empty"):
        lc.mesh_labels(np.zeros((4, 0, 4), dtype=np.uint8))
    with pytest.raises(ValueError, match="does not fit in int32"):
        lc.mesh_labels(np.full((3, 3, 3), 2**40, dtype=np.int64))


# ---------------------------------------------------- the same files as cleave3


@pytest.mark.parametrize("extension,flags", [
    (".mesh", []), (".meshb", []), (".vtu", []), (".vtu", ["--ascii"]), (".vtu", ["--vtu-compression", "zlib"]),
    (".vtu", ["--vtu-compression", "zlib-fast"]), (".vtm", []), (".vtm", ["--ascii"]),
    (".vtm", ["--vtu-compression", "zlib-fast"]), (".msh", []), (".msh", ["--ascii"]), (".node", [])])
def test_same_bytes_as_cleave3(tmp_path, cleave3, extension, flags):
    out_c = tmp_path / ("c3" + extension)
    out_p = tmp_path / ("py" + extension)
    subprocess.run([cleave3, str(MICKEY), "-o", str(out_c), "--cell-size", "2", "--quiet", *flags], check=True)
    m = lc.mesh_file(MICKEY, cell_size=2.0)
    kwargs = {}
    if "--ascii" in flags:
        kwargs["ascii"] = True
    if "--vtu-compression" in flags:
        kwargs["vtu_compression"] = flags[flags.index("--vtu-compression") + 1]
    written = m.write(out_p, **kwargs)
    if extension == ".node":
        assert written == [str(tmp_path / "py.node"), str(tmp_path / "py.ele")]
        pairs = [("c3.node", "py.node"), ("c3.ele", "py.ele")]
    elif extension == ".vtm":
        assert written == [str(tmp_path / "py_tetrahedra.vtu"), str(tmp_path / "py_interfaces.vtu"), str(out_p)]
        pairs = [("c3_tetrahedra.vtu", "py_tetrahedra.vtu"), ("c3_interfaces.vtu", "py_interfaces.vtu")]
        # The .vtm names its blocks after its own stem.
        assert out_c.read_bytes().replace(b'"c3_', b'"py_') == out_p.read_bytes()
    else:
        assert written == [str(out_p)]
        pairs = [(out_c.name, out_p.name)]
    for c, p in pairs:
        assert (tmp_path / c).read_bytes() == (tmp_path / p).read_bytes(), c


def test_write_vtu_compression_is_checked(tmp_path):
    m = lc.mesh_file(MICKEY, cell_size=4.0)
    with pytest.raises(ValueError, match="vtu_compression must be 'none', 'zlib' or 'zlib-fast'"):
        m.write(tmp_path / "x.vtu", vtu_compression="lz4")
    assert not (tmp_path / "x.vtu").exists()
    # The three choices are three different files.
    sizes = {c: os.path.getsize(m.write(tmp_path / f"{c}.vtu", vtu_compression=c)[0])
             for c in ("none", "zlib", "zlib-fast")}
    assert sizes["zlib"] < sizes["zlib-fast"] < sizes["none"], sizes


def _thin_sheet_labels(n=48):
    """A ball and a two-voxel sheet (test_adaptive.cpp's BudgetKeepsAThinSheet
    at half its size): under a budget, thin_label_floors changes the mesh."""
    i, j, k = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    s = n / 96
    a = np.zeros((n, n, n), dtype=np.uint8)
    a[(i - 48 * s) ** 2 + (j - 48 * s) ** 2 + (k - 36 * s) ** 2 <= (24 * s) ** 2] = 1
    k0, lo, hi = int(70 * s), int(8 * s), int(88 * s)
    a[(k >= k0) & (k < k0 + 2) & (i >= lo) & (i < hi) & (j >= lo) & (j < hi)] = 2
    return a


def test_thin_label_floors_as_cleave3(tmp_path, cleave3):
    """thin_label_floors=False is cleave3 --no-thin-label-floors (the same
    bytes), True is the default, and it changes the mesh under a budget (so
    the keyword is not ignored)."""
    a = _thin_sheet_labels()
    n = a.shape[0]
    volume = tmp_path / "sheet.nrrd"
    volume.write_bytes((f"NRRD0004\ntype: uint8\ndimension: 3\nsizes: {n} {n} {n}\n"
                        "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (0,0,0)\n"
                        "encoding: raw\n\n").encode() + np.asfortranarray(a).tobytes(order="F"))
    budget = 50000
    files = {}
    for floors in (False, True):
        out_c, out_p = tmp_path / f"c{floors}.mesh", tmp_path / f"p{floors}.mesh"
        flags = [] if floors else ["--no-thin-label-floors"]
        subprocess.run([cleave3, str(volume), "-o", str(out_c), "--quiet", "--max-tetrahedra", str(budget), *flags],
                       check=True, stderr=subprocess.DEVNULL)
        lc.mesh_labels(a, (1, 1, 1), (0, 0, 0), max_tetrahedra=budget, thin_label_floors=floors,
                       threads=2).write(out_p)
        assert out_c.read_bytes() == out_p.read_bytes(), flags
        files[floors] = out_p.read_bytes()
    assert files[False] != files[True]
    assert "thin_label_floors" in lc.criteria_keywords
    with pytest.raises(TypeError, match="thin_label_floors must be True or False"):
        lc.mesh_labels(a, thin_label_floors=1)


def test_same_bytes_as_cleave3_from_numpy_and_with_criteria(tmp_path, cleave3):
    """read_image -> mesh_labels (a numpy array) gives cleave3's file too,
    graded and uniform, with the criteria as keywords."""
    labels, spacing, origin = lc.read_image(ABDOMEN)
    cases = [
        (["--cell-size", "6", "--grading-rate", "0.5"], dict(cell_size=6.0, grading_rate=0.5)),
        (["--uniform", "--cell-size", "5", "--alpha-short", "0.3"], dict(grading=False, cell_size=5, alpha_short=0.3)),
        (["--cell-size", "6", "--label-indicators", "bspline2"], dict(cell_size=6.0, label_indicators="bspline2")),
    ]
    for i, (flags, kw) in enumerate(cases):
        out_c, out_p = tmp_path / f"c{i}.mesh", tmp_path / f"p{i}.mesh"
        subprocess.run([cleave3, str(ABDOMEN), "-o", str(out_c), "--quiet", *flags], check=True)
        lc.mesh_labels(np.ascontiguousarray(labels), spacing, origin, threads=2, **kw).write(out_p)
        assert out_c.read_bytes() == out_p.read_bytes(), flags


def test_sliver_pass_as_cleave3(tmp_path, cleave3):
    """sliver_pass=False is cleave3 --no-sliver-pass (the same bytes); the
    default pass moves vertices only (the same tetrahedra), and on the
    abdomen under a 200k budget (default floors, as test_adaptive.cpp's
    DefaultSliverPassMovesVerticesOnly) it changes the mesh (so the keyword
    is not ignored) and lifts the smallest angle to at least 8 degrees."""
    files = {}
    for on in (True, False):
        out_c, out_p = tmp_path / f"c{on}.mesh", tmp_path / f"p{on}.mesh"
        flags = [] if on else ["--no-sliver-pass"]
        subprocess.run([cleave3, str(ABDOMEN), "-o", str(out_c), "--quiet", "--max-tetrahedra", "200000", *flags],
                       check=True)
        m = lc.mesh_file(ABDOMEN, max_tetrahedra=200000, sliver_pass=on, threads=2)
        m.write(out_p)
        assert out_c.read_bytes() == out_p.read_bytes(), flags
        files[on] = (out_p.read_bytes(), np.array(m.tetrahedra), m.check()["dihedral_min"])
    assert files[True][0] != files[False][0]
    assert np.array_equal(files[True][1], files[False][1])
    assert files[True][2] >= 8.0 > files[False][2]
    assert "sliver_pass" in lc.criteria_keywords
    with pytest.raises(TypeError, match="sliver_pass must be True or False"):
        lc.mesh_file(ABDOMEN, sliver_pass=0)


def test_surfaces_as_cleave3(tmp_path, cleave3):
    subprocess.run([cleave3, str(MICKEY), "--surfaces", str(tmp_path / "c"), "--cell-size", "3", "--quiet"],
                   check=True)
    names = lc.mesh_file(MICKEY, cell_size=3).write_surfaces(tmp_path / "p")
    assert len(names) > 0
    for f in sorted(os.listdir(tmp_path / "c")):
        assert (tmp_path / "c" / f).read_bytes() == (tmp_path / "p" / f).read_bytes(), f


def test_check_is_cleave3_check_json(tmp_path, cleave3):
    m = lc.mesh_file(MICKEY, cell_size=2.5)
    m.write(tmp_path / "m.mesh")
    out = subprocess.run([cleave3, "--check", str(tmp_path / "m.mesh"), "--json"], check=True,
                         capture_output=True, text=True).stdout
    assert m.check() == json.loads(out)
    h = m.dihedral_histogram()
    assert h.shape == (180,) and h.dtype == np.uint64
    assert h.tolist() == m.check()["histogram"]
    assert int(h.sum()) == 6 * len(m)


# ------------------------------------------------------------- read_image


def _write_formats(tmp_path, a, spacing, origin):
    """The same uint8 volume in each format cleave3 reads."""
    nx, ny, nz = a.shape
    raw = np.asfortranarray(a).tobytes(order="F")
    sx, sy, sz = spacing
    ox, oy, oz = origin
    files = {}
    p = tmp_path / "v.nrrd"
    p.write_bytes(
        (f"NRRD0004\ntype: uint8\ndimension: 3\nsizes: {nx} {ny} {nz}\nspace: left-posterior-superior\n"
         f"space directions: ({sx},0,0) (0,{sy},0) (0,0,{sz})\nspace origin: ({ox},{oy},{oz})\n"
         "encoding: gzip\n\n").encode() + gzip.compress(raw))
    files["nrrd"] = p
    p = tmp_path / "v.mha"
    p.write_bytes((f"ObjectType = Image\nNDims = 3\nDimSize = {nx} {ny} {nz}\nElementSpacing = {sx} {sy} {sz}\n"
                   f"Offset = {ox} {oy} {oz}\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n").encode() + raw)
    files["mha"] = p
    p = tmp_path / "v.vtk"
    p.write_bytes((f"# vtk DataFile Version 3.0\nlabels\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS {nx} {ny} {nz}\n"
                   f"SPACING {sx} {sy} {sz}\nORIGIN {ox} {oy} {oz}\nPOINT_DATA {a.size}\n"
                   "SCALARS labels unsigned_char 1\nLOOKUP_TABLE default\n").encode() + raw)
    files["vtk"] = p
    header = (f"#INRIMAGE-4#{{\nXDIM={nx}\nYDIM={ny}\nZDIM={nz}\nVDIM=1\nTYPE=unsigned fixed\nPIXSIZE=8 bits\n"
              f"CPU=decm\nVX={sx}\nVY={sy}\nVZ={sz}\nTX={ox}\nTY={oy}\nTZ={oz}\n")
    header = header + "\n" * (256 - len(header) - 4) + "##}\n"
    p = tmp_path / "v.inr.gz"
    p.write_bytes(gzip.compress(header.encode() + raw))
    files["inr.gz"] = p
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, nx, ny, nz, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 2, 8)  # DT_UNSIGNED_CHAR, 8 bits
    struct.pack_into("<8f", h, 76, 1, sx, sy, sz, 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, 352)
    struct.pack_into("<ff", h, 112, 1, 0)
    struct.pack_into("<hh", h, 252, 0, 1)  # sform_code 1
    struct.pack_into("<4f", h, 280, sx, 0, 0, ox)
    struct.pack_into("<4f", h, 296, 0, sy, 0, oy)
    struct.pack_into("<4f", h, 312, 0, 0, sz, oz)
    h[344:348] = b"n+1\0"
    p = tmp_path / "v.nii.gz"
    p.write_bytes(gzip.compress(bytes(h) + raw))
    files["nii.gz"] = p
    return files


def test_read_image_every_format(tmp_path, cleave3):
    a = small_labels().astype(np.uint8)
    a[a == 44] = 9  # 300 -> 44 in uint8
    spacing, origin = (0.5, 0.75, 1.25), (1.5, -2.0, 4.0)
    for fmt, path in _write_formats(tmp_path, a, spacing, origin).items():
        labels, sp, org = lc.read_image(path)
        assert labels.dtype == np.int32 and labels.shape == a.shape, fmt
        assert np.array_equal(labels, a), fmt
        assert labels.flags.f_contiguous
        np.testing.assert_allclose(sp, spacing, err_msg=fmt)
        np.testing.assert_allclose(org, origin, err_msg=fmt)
        # and mesh_file on that file is cleave3's mesh
        subprocess.run([cleave3, str(path), "-o", str(tmp_path / "c.mesh"), "--quiet"], check=True)
        lc.mesh_file(path).write(tmp_path / "p.mesh")
        assert (tmp_path / "c.mesh").read_bytes() == (tmp_path / "p.mesh").read_bytes(), fmt


# ------------------------------------------------------------------ meshio


def test_meshio_round_trip(tmp_path, reference):
    import meshio

    mm = reference.to_meshio()
    assert isinstance(mm, meshio.Mesh)
    assert np.array_equal(mm.points, reference.points)
    assert np.array_equal(mm.cells_dict["tetra"], reference.tetrahedra)
    assert np.array_equal(mm.cell_data["material"][0], reference.materials)
    mm.write(tmp_path / "via_meshio.vtu")
    back = meshio.read(tmp_path / "via_meshio.vtu")
    assert np.array_equal(back.points, reference.points)
    assert np.array_equal(back.cells_dict["tetra"], reference.tetrahedra)
    assert np.array_equal(back.cell_data["material"][0], reference.materials)
    # and meshio reads our own writer's files
    reference.write(tmp_path / "ours.vtu")
    ours = meshio.read(tmp_path / "ours.vtu")
    assert np.array_equal(ours.points, reference.points)
    assert np.array_equal(ours.cells_dict["tetra"], reference.tetrahedra)
    assert np.array_equal(np.concatenate(ours.cell_data["material"]), reference.materials)


# ---------------------------------------------------------- indicators, implicit


def test_mesh_indicators_same_as_cleave3_dash_i(tmp_path, cleave3):
    a = small_labels()
    fields = [((a == v).astype(np.float32)) for v in (0, 7, 300)]
    sp, org = (1.0, 1.5, 2.0), (0.0, 0.0, 0.0)
    paths = []
    for i, f in enumerate(fields):
        p = tmp_path / f"f{i}.mha"
        p.write_bytes((f"ObjectType = Image\nNDims = 3\nDimSize = {a.shape[0]} {a.shape[1]} {a.shape[2]}\n"
                       f"ElementSpacing = {sp[0]} {sp[1]} {sp[2]}\nOffset = 0 0 0\nElementType = MET_FLOAT\n"
                       "ElementDataFile = LOCAL\n").encode() + f.tobytes(order="F"))
        paths.append(str(p))
    subprocess.run([cleave3, "-I", *paths, "-o", str(tmp_path / "c.mesh"), "--quiet"], check=True)
    m = lc.mesh_indicators([np.ascontiguousarray(f) for f in fields], sp, org)
    m.write(tmp_path / "p.mesh")
    assert (tmp_path / "c.mesh").read_bytes() == (tmp_path / "p.mesh").read_bytes()
    assert set(np.unique(m.materials)) == {1, 2, 3}
    m2 = lc.mesh_indicators(fields, sp, org, labels=[10, 20, 30])
    assert set(np.unique(m2.materials)) == {10, 20, 30}
    with pytest.raises(ValueError, match="shape"):
        lc.mesh_indicators([fields[0], fields[1][:-1]])


def two_balls():
    c1, r1 = np.array([-0.45, 0.0, 0.0]), 0.4
    c2, r2 = np.array([0.5, 0.1, 0.0]), 0.3
    calls = []

    def ball(c, r):
        def f(p):
            calls.append(len(p))
            return r - np.linalg.norm(p - c, axis=1)

        return f

    f1, f2 = ball(c1, r1), ball(c2, r2)

    def outside(p):
        return -np.maximum(f1(p), f2(p))

    return [outside, f1, f2], (r1, r2), calls


def test_mesh_implicit_two_balls_analytic_volumes():
    functions, (r1, r2), calls = two_balls()
    bbox = ((-1.0, -0.6, -0.5), (1.0, 0.6, 0.5))
    m = lc.mesh_implicit(functions, bbox, cell_size=0.04, labels=[0, 1, 2])
    c = m.check()
    assert c["valid"] and c["triangles_valid"]
    assert c["volume"] == pytest.approx(2.0 * 1.2 * 1.0, rel=1e-12)
    v1, v2 = 4 / 3 * math.pi * r1**3, 4 / 3 * math.pi * r2**3
    assert c["materials"]["1"]["volume"] == pytest.approx(v1, rel=0.01)
    assert c["materials"]["2"]["volume"] == pytest.approx(v2, rel=0.01)
    s = m.statistics
    # Every lattice vertex and the root search on every cut edge were
    # evaluated in batches; single points only for cuts moved by warps.
    # Every background vertex is labelled in batches; the adaptive octree also
    # samples the domain in batches to find its homogeneous blocks.
    assert s["implicit_lattice_points"] >= s["lattice_vertices"]
    assert max(calls) == 65536
    assert s["implicit_root_search_points"] > 3 * s["cuts"]
    # Adaptive background mesh (default): 11.9% measured on 2026-12-15.
    assert s["implicit_single_point_calls"] < 0.15 * (s["implicit_lattice_points"] + s["implicit_root_search_points"])
    # Same mesh with a small batch size: batching does not change the result.
    m2 = lc.mesh_implicit(two_balls()[0], bbox, cell_size=0.04, labels=[0, 1, 2], batch_size=1000)
    assert same_mesh(m, m2)


def test_mesh_implicit_errors():
    bbox = ((0, 0, 0), (1, 1, 1))
    good = lambda p: p[:, 0]  # noqa: E731
    with pytest.raises(ValueError, match="cell_size"):
        lc.mesh_implicit([good, lambda p: 1 - p[:, 0]], bbox)
    with pytest.raises(ValueError, match=r"returned \(3,\) for 1000 points|shape \(n,\)"):
        lc.mesh_implicit([good, lambda p: np.zeros(3)], bbox, cell_size=0.1, batch_size=1000)
    with pytest.raises(ValueError, match="returned nan"):
        lc.mesh_implicit([good, lambda p: np.full(len(p), np.nan)], bbox, cell_size=0.1)
    with pytest.raises(ZeroDivisionError):
        lc.mesh_implicit([good, lambda p: 1 / 0], bbox, cell_size=0.1)
    with pytest.raises(ValueError, match="empty or flat"):
        lc.mesh_implicit([good, good], ((0, 0, 0), (1, 0, 1)), cell_size=0.1)
    with pytest.raises(MemoryError, match="too small"):
        lc.mesh_implicit([good, good], bbox, cell_size=1e-5)


# ------------------------------------------------------------------ errors


def test_error_types_carry_the_cpp_message(tmp_path):
    a = small_labels()
    with pytest.raises(ValueError, match="alpha_short must be in"):
        lc.mesh_labels(a, alpha_short=0.7)
    with pytest.raises(ValueError, match=r"cell_size \(min_cell_size\) must be a positive"):
        lc.mesh_labels(a, cell_size=-1)
    with pytest.raises(ValueError, match="grading_rate must be a positive"):
        lc.mesh_labels(a, grading_rate=0)
    with pytest.raises(ValueError, match="voxel spacing must be positive"):
        lc.mesh_labels(a, spacing=(1, 0, 1))
    with pytest.raises(TypeError, match="unknown keyword argument 'cellsize'"):
        lc.mesh_labels(a, cellsize=1)
    with pytest.raises(TypeError, match="must be a number"):
        lc.mesh_labels(a, cell_size="1")
    with pytest.raises(MemoryError, match="too small for memory"):
        lc.mesh_labels(a, cell_size=1e-3)
    with pytest.raises(MemoryError, match="too small for memory"):
        lc.mesh_labels(a, max_lattice_vertices=1000)
    with pytest.raises(ValueError, match="unknown indicators 'cubic'"):
        lc.mesh_labels(a, label_indicators="cubic")
    with pytest.raises(ValueError, match="indicator_sharpness must be in"):
        lc.mesh_labels(a, indicator_sharpness=100)
    with pytest.raises(ValueError, match="a single label"):
        lc.mesh_labels(np.ones((4, 4, 4), dtype=np.uint8))
    with pytest.raises(OSError, match="no such file"):
        lc.mesh_file(tmp_path / "missing.nrrd")
    with pytest.raises(OSError, match="no such file"):
        lc.read_image(tmp_path / "missing.nii.gz")
    (tmp_path / "junk.nrrd").write_bytes(b"NRRD0004\ntype: banana\n\n")
    with pytest.raises(OSError, match="junk.nrrd"):
        lc.read_image(tmp_path / "junk.nrrd")
    m = lc.mesh_labels(a)
    with pytest.raises(OSError, match="does not exist"):
        m.write(tmp_path / "no" / "such" / "dir.mesh")
    with pytest.raises(ValueError, match="unknown output format"):
        m.write(tmp_path / "m.stl")
    assert os.listdir(tmp_path) == ["junk.nrrd"]


def test_sizing_field_callable_and_volume(tmp_path, cleave3):
    a = small_labels()
    coarse = lc.mesh_labels(a, cell_size=0.5, sizing_field=lambda x, y, z: 100.0)
    fine = lc.mesh_labels(a, cell_size=0.5, sizing_field=lambda x, y, z: 0.5)
    assert len(fine) > len(coarse)
    with pytest.raises(ZeroDivisionError):
        lc.mesh_labels(a, cell_size=0.5, sizing_field=lambda x, y, z: 1 / 0)
    with pytest.raises(TypeError, match="sizing_field"):
        lc.mesh_labels(a, sizing_field=3)


# ------------------------------------------------- progress, GIL, Ctrl-C


def test_progress_callback():
    seen = []
    lc.mesh_labels(small_labels(), progress=lambda stage, f: seen.append((stage, f)))
    assert seen[-1] == ("done", 1.0)
    assert all(0.0 <= f <= 1.0 for _, f in seen)
    # (the labelling stage reports per chunk of the calling thread: on a small
    # lattice another thread may take the only chunk)
    assert {"placing interface points", "snapping and warping", "writing tetrahedra"} <= {s for s, _ in seen}

    def stop(stage, f):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        lc.mesh_labels(small_labels(), progress=stop)
    with pytest.raises(TypeError, match="progress must be callable"):
        lc.mesh_labels(small_labels(), progress=3)


def test_gil_is_released_while_meshing():
    stamps = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.002)

    t = threading.Thread(target=tick)
    t.start()
    time.sleep(0.05)
    start = time.perf_counter()
    m = lc.mesh_file(MICKEY, cell_size=1.0, threads=1)
    end = time.perf_counter()
    done.set()
    t.join()
    assert len(m) > 0
    # With the GIL held during the call the thread could not run inside it.
    inside = [s for s in stamps if start + 0.05 < s < end - 0.05]
    assert len(inside) >= 10, (len(inside), end - start)


def test_ctrl_c_raises_keyboard_interrupt_and_writes_nothing(tmp_path):
    out = tmp_path / "big.mesh"
    script = textwrap.dedent(f"""
        import sys, time
        sys.path.insert(0, {str(BUILD_PYTHON)!r})
        import lattice_cleaving as lc
        started = [False]
        def progress(stage, f):
            if not started[0]:
                started[0] = True
                print("started", flush=True)
        t0 = None
        try:
            lc.mesh_file({str(MICKEY)!r}, cell_size=0.4, grading=False, threads=1,
                         progress=progress).write({str(out)!r})
            print("finished", flush=True)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
    """)
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(0.5)
    t0 = time.perf_counter()
    p.send_signal(signal.SIGINT)
    rest = p.communicate(timeout=120)[0]
    latency = time.perf_counter() - t0
    assert rest.strip() == "interrupted", rest
    assert latency < 30, latency
    print(f"Ctrl-C latency {latency:.2f} s")
    assert os.listdir(tmp_path) == []


def test_tetrahedron_budget():
    """max_tetrahedra keeps an adaptive mesh near its budget (the finest
    cell grows); 0 turns the budget off; negative values are a ValueError."""
    full = lc.mesh_file(str(ABDOMEN), max_tetrahedra=0, threads=1)
    budget = len(full.tetrahedra) // 4
    small = lc.mesh_file(str(ABDOMEN), max_tetrahedra=budget, threads=1)
    assert len(small.tetrahedra) < 0.5 * len(full.tetrahedra)
    assert len(small.tetrahedra) <= 1.2 * budget
    assert small.check()["valid"]
    assert set(np.unique(small.materials)) == set(np.unique(full.materials))
    with pytest.raises(ValueError, match="max_tetrahedra must be >= 0"):
        lc.mesh_file(str(ABDOMEN), max_tetrahedra=-1)
