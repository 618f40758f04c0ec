#!/usr/bin/python3
# Writes small valid seed inputs for the reader fuzzers into DIR/<format>/:
# every encoding and voxel type variant the readers know, a few bytes each.
# Usage: make_seeds.py DIR
import gzip
import os
import struct
import sys
import zlib

out = sys.argv[1]
dims = (3, 2, 2)
n = dims[0] * dims[1] * dims[2]
vals = [i % 5 for i in range(n)]


def put(fmt, name, data):
    d = os.path.join(out, fmt)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def pack(code, big=False):
    return struct.pack(("<" if not big else ">") + code * n, *vals)


# NRRD
for t, c in [("uchar", "B"), ("short", "h"), ("float", "f"), ("double", "d"), ("uint", "I")]:
    for enc in ["raw", "gzip", "ascii"]:
        h = (f"NRRD0004\ntype: {t}\ndimension: 3\nsizes: 3 2 2\nendian: little\nencoding: {enc}\n"
             f"space directions: (0.5,0,0) (0,2,0) (0,0,1)\nspace origin: (1,2,3)\n\n").encode()
        body = pack(c)
        if enc == "gzip":
            body = gzip.compress(body)
        elif enc == "ascii":
            body = (" ".join(str(v) for v in vals) + "\n").encode()
        put("nrrd", f"{t}_{enc}.nrrd", h + body)


# NIfTI-1
def nifti(datatype, bitpix, code, big=False, sform=True):
    e = ">" if big else "<"
    h = bytearray(352)
    struct.pack_into(e + "i", h, 0, 348)
    struct.pack_into(e + "8h", h, 40, 3, *dims, 1, 1, 1, 1)
    struct.pack_into(e + "hh", h, 70, datatype, bitpix)
    struct.pack_into(e + "8f", h, 76, 1, 0.5, 2, 1, 0, 0, 0, 0)
    struct.pack_into(e + "f", h, 108, 352)
    struct.pack_into(e + "ff", h, 112, 1, 0)
    struct.pack_into(e + "hh", h, 252, 1, 1 if sform else 0)
    struct.pack_into(e + "3f", h, 268, 1, 2, 3)
    for r in range(3):
        row = [0.0] * 4
        row[r] = (0.5, 2, 1)[r]
        row[3] = r + 1.0
        struct.pack_into(e + "4f", h, 280 + 16 * r, *row)
    h[344:348] = b"n+1\0"
    return bytes(h) + pack(code, big)


put("nifti", "u8.nii", nifti(2, 8, "B"))
put("nifti", "i16_be.nii", nifti(4, 16, "h", big=True))
put("nifti", "f32_qform.nii", nifti(16, 32, "f", sform=False))
put("nifti", "u8.nii.gz", gzip.compress(nifti(2, 8, "B")))


# INR
def inr(t, bits, code, cpu="decm"):
    h = f"#INRIMAGE-4#{{\nXDIM=3\nYDIM=2\nZDIM=2\nVDIM=1\nTYPE={t}\nPIXSIZE={bits} bits\nCPU={cpu}\nVX=0.5\nVY=2\nVZ=1\n"
    h = h.encode()
    h += b"\n" * (256 - 4 - len(h)) + b"##}\n"
    return h + pack(code, cpu == "sun")


put("inr", "u8.inr", inr("unsigned fixed", 8, "B"))
put("inr", "i16_sun.inr", inr("signed fixed", 16, "h", "sun"))
put("inr", "f32.inr.gz", gzip.compress(inr("float", 32, "f")))


# MetaImage
def mha(t, code, msb=False, compressed=False, binary=True):
    body = pack(code, msb) if binary else (" ".join(str(v) for v in vals) + "\n").encode()
    if compressed:
        body = zlib.compress(body)
    h = (f"ObjectType = Image\nNDims = 3\nBinaryData = {binary}\nBinaryDataByteOrderMSB = {msb}\n"
         f"CompressedData = {compressed}\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = 1 2 3\n"
         f"ElementSpacing = 0.5 2 1\nDimSize = 3 2 2\nElementType = {t}\nElementDataFile = LOCAL\n").encode()
    return h + body


put("metaimage", "uchar.mha", mha("MET_UCHAR", "B"))
put("metaimage", "short_msb.mha", mha("MET_SHORT", "h", msb=True))
put("metaimage", "float_zlib.mha", mha("MET_FLOAT", "f", compressed=True))
put("metaimage", "int_ascii.mha", mha("MET_INT", "i", binary=False))


# VTK legacy
def vtk(t, code, binary):
    h = (f"# vtk DataFile Version 3.0\nseed\n{'BINARY' if binary else 'ASCII'}\nDATASET STRUCTURED_POINTS\n"
         f"DIMENSIONS 3 2 2\nSPACING 0.5 2 1\nORIGIN 1 2 3\nPOINT_DATA {n}\nSCALARS s {t} 1\nLOOKUP_TABLE default\n").encode()
    return h + (pack(code, True) if binary else (" ".join(str(v) for v in vals) + "\n").encode())


for t, c in [("unsigned_char", "B"), ("short", "h"), ("int", "i"), ("float", "f"), ("double", "d")]:
    put("vtk", f"{t}_bin.vtk", vtk(t, c, True))
    put("vtk", f"{t}_ascii.vtk", vtk(t, c, False))
print(f"make_seeds: wrote seeds to {out}")
