# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Lattice Cleaving 3: conforming multi-material tetrahedral meshes.

    import lattice_cleaving as lc
    labels, spacing, origin = lc.read_image("labels.nii.gz")
    lc.mesh_labels(labels, spacing, origin, cell_size=2.0).write("labels.mesh")

Arrays are indexed ``labels[x, y, z]`` (axis 0 is x), as nibabel's
``img.get_fdata()`` / ``np.asanyarray(img.dataobj)``; SimpleITK's
``sitk.GetArrayFromImage(img)`` is ``[z, y, x]``: pass ``arr.transpose(2, 1, 0)``
(a view) and ``img.GetSpacing()`` / ``img.GetOrigin()`` unchanged.
``spacing`` and ``origin`` are (x, y, z) in physical units; voxel ``(i, j, k)``
is centred at ``origin + (i, j, k) * spacing``.

The criteria are keyword arguments named as in C++ (``cell_size``,
``max_cell_size``, ``grading_rate``, ``sizing_field``, ``grading``,
``alpha_short``, ``alpha_long``, ``warp_guard_angle``, ``max_lattice_vertices``,
``max_tetrahedra``, ``thin_label_floors``, ``threads``); ``progress=lambda stage, fraction: ...`` reports progress.
Bad values raise ValueError, memory failures MemoryError, file problems
OSError, each with the C++ message. The GIL is released while meshing;
Ctrl-C raises KeyboardInterrupt. Reference: doc/python.md.
"""

import json as _json
import warnings as _warnings

# numpy is imported where arrays are made, so that mesh_file(...).check()
# and .write() work in an interpreter without numpy.
from . import _core
from ._core import Mesh, __version__, criteria_keywords, read_image

__all__ = [
    "Mesh",
    "read_image",
    "mesh_labels",
    "mesh_file",
    "mesh_indicators",
    "mesh_implicit",
    "criteria_keywords",
    "__version__",
]


def _integer_labels(labels):
    """Float arrays are accepted only when they hold integers (with a
    warning); anything else goes to the C++ checks unchanged."""
    import numpy as _np

    a = _np.asanyarray(labels)
    if a.dtype.kind != "f":
        return a
    finite = _np.isfinite(a)
    bad = ~finite | (a != _np.floor(_np.where(finite, a, 0)))
    if bad.any():
        where = tuple(int(i) for i in _np.argwhere(bad)[0])
        raise ValueError(
            f"labels: value {a[where]!r} at {where} is not an integer (labels are material ids; "
            f"a {a.dtype} array is accepted only when every value is an integer)"
        )
    lo, hi = (a.min(), a.max()) if a.size else (0, 0)
    if lo < -(2**31) or hi > 2**31 - 1:
        raise ValueError(f"labels: value {hi if hi > 2**31 - 1 else lo} does not fit in int32")
    _warnings.warn(
        f"labels: {a.dtype} array holding integers, converted to int32 labels", UserWarning, stacklevel=3
    )
    return a.astype(_np.int32, order="F")


def mesh_labels(labels, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), *, progress=None, **criteria):
    """Meshes a 3D label array indexed ``[x, y, z]`` (every distinct value is
    a material). Any integer dtype, any memory order or strides; a
    Fortran-ordered (x fastest) array of <= 32-bit integers is used without a
    copy. Floats holding integers are accepted with a warning. Returns a Mesh.
    """
    return _core.mesh_labels(_integer_labels(labels), spacing, origin, progress=progress, **criteria)


def mesh_file(path, *, progress=None, **criteria):
    """Reads a label volume (every format cleave3 reads: NRRD, NIfTI-1, INR,
    MetaImage, VTK) and meshes it: the mesh cleave3 writes for the same file
    and criteria."""
    return _core.mesh_file(path, progress=progress, **criteria)


def mesh_indicators(arrays, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), *, labels=None, progress=None,
                    **criteria):
    """Meshes one indicator array per material (same shape, indexed
    ``[x, y, z]``, converted to float32 as cleave3 -I stores volumes):
    material i is where array i is largest (trilinear interpolation between
    voxel centres). Material labels 1..n (as cleave3 -I) unless ``labels``."""
    return _core.mesh_indicators(list(arrays), spacing, origin, labels=labels, progress=progress, **criteria)


def mesh_implicit(functions, bbox, *, labels=None, batch_size=65536, progress=None, **criteria):
    """Meshes the domain of indicator functions inside ``bbox = ((xmin, ymin,
    zmin), (xmax, ymax, zmax))``: material i is where ``functions[i]`` is
    largest. Each function is vectorised: it takes an ``(n, 3)`` float64
    array of points and returns ``(n,)`` values; it is called on the whole
    lattice in batches of ``batch_size`` points, then once per point for the
    root search along cut edges (see doc/python.md for the cost).
    ``cell_size`` is required. Labels 0..n-1 unless ``labels``."""
    return _core.mesh_implicit(list(functions), bbox, labels=labels, batch_size=batch_size, progress=progress,
                               **criteria)


def _check(self, open_boundary=False):
    """The exact-predicate check of the mesh as a dict: the same content as
    ``cleave3 --check MESH.mesh --json`` on the written .mesh file
    (``open_boundary`` as ``--open-boundary``)."""
    return _json.loads(self._check_json(open_boundary))


def _to_meshio(self):
    """A ``meshio.Mesh`` with one "tetra" block and cell data ``material``
    (int32); the points and cells are copies (meshio keeps its own arrays)."""
    import meshio
    import numpy as _np

    return meshio.Mesh(
        _np.array(self.points),
        [("tetra", _np.array(self.tetrahedra, dtype=_np.int64))],
        cell_data={"material": [_np.array(self.materials)]},
    )


Mesh.check = _check
Mesh.to_meshio = _to_meshio
