#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Nearest-neighbour upsampling of a NRRD label volume (issue #9, scale target).

    upsample_volume.py IN.nrrd FACTOR OUT.nrrd

Every voxel becomes FACTOR^3 voxels of spacing / FACTOR; the box stays the same
(the new voxel centres are shifted so that the volume covers the same region).
Reads raw or gzip NRRD (uint8/uint16/int16/int32, little endian); writes raw.
"""
import gzip
import re
import sys

import numpy as np

TYPES = {"uint8": np.uint8, "uchar": np.uint8, "unsigned char": np.uint8, "uint16": np.uint16,
         "ushort": np.uint16, "int16": np.int16, "short": np.int16, "int32": np.int32, "int": np.int32}


def read_nrrd(path):
    with open(path, "rb") as f:
        blob = f.read()
    head, _, data = blob.partition(b"\n\n")
    h = head.decode("ascii")
    field = lambda k: re.search(r"^%s:\s*(.*)$" % k, h, re.M)
    sizes = [int(x) for x in field("sizes").group(1).split()]
    dtype = TYPES[field("type").group(1).strip()]
    if field("encoding").group(1).strip() in ("gzip", "gz"):
        data = gzip.decompress(data)
    dirs = [[float(c) for c in v.split(",")] for v in re.findall(r"\(([^)]*)\)", field("space directions").group(1))]
    spacing = [float(np.linalg.norm(d)) for d in dirs]
    m = field("space origin")
    origin = [float(c) for c in re.findall(r"\(([^)]*)\)", m.group(1))[0].split(",")] if m else [0.0, 0.0, 0.0]
    arr = np.frombuffer(data, dtype=dtype).reshape(sizes[::-1])  # [z, y, x]
    return arr, spacing, origin


def main():
    src, factor, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    arr, spacing, origin = read_nrrd(src)
    up = arr.repeat(factor, axis=0).repeat(factor, axis=1).repeat(factor, axis=2)
    sp = [s / factor for s in spacing]
    # The old voxel 0 spanned origin - s/2 .. origin + s/2; its first sub-voxel centre is at origin - s/2 + s'/2.
    org = [o - s / 2 + t / 2 for o, s, t in zip(origin, spacing, sp)]
    nz, ny, nx = up.shape
    header = ("NRRD0004\ntype: %s\ndimension: 3\nsizes: %d %d %d\nspace dimension: 3\n"
              "space directions: (%r,0,0) (0,%r,0) (0,0,%r)\nspace origin: (%r,%r,%r)\nendian: little\n"
              "encoding: raw\n\n" % ({np.uint8: "uint8", np.uint16: "uint16", np.int16: "int16", np.int32: "int32"}[
                  up.dtype.type], nx, ny, nz, sp[0], sp[1], sp[2], org[0], org[1], org[2]))
    with open(out + ".tmp", "wb") as f:
        f.write(header.encode("ascii"))
        f.write(np.ascontiguousarray(up).tobytes())
    import os
    os.replace(out + ".tmp", out)


if __name__ == "__main__":
    main()
