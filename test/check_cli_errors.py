#!/usr/bin/python3
# Bad input gets a clear error and nothing else: for each case, cleave3
# exits with code 2, prints exactly ONE error line on stderr (prefixed
# "cleave3: ", naming the file and matching the expected problem; progress
# lines such as "cleave3: reading ..." may precede it), prints nothing on
# stdout, does not crash, and leaves no output file and no temporary file.
# With --quiet, stderr is that one line and nothing else.
#
# Usage: check_cli_errors.py CLEAVE3 WORK_DIR CASE   (or "all")
# Standard library only.
import gzip
import os
import re
import shutil
import struct
import subprocess
import sys
import zlib

cleave3, work, which = sys.argv[1], sys.argv[2], sys.argv[3]
PROGRESS = re.compile(r"^cleave3: (reading |\[[0-9.]+ s\] |warning: |[0-9]+x[0-9]+x[0-9]+ voxels)")


def nrrd(path, sizes, tname, data, encoding="raw", extra=""):
    with open(path, "wb") as f:
        f.write(f"NRRD0004\ntype: {tname}\ndimension: 3\nsizes: {sizes}\nendian: little\n"
                f"encoding: {encoding}\n{extra}\n".encode())
        f.write(data)


def u8_volume(n=6, labels=(0, 1)):
    """n^3 uint8 voxels: label 1 in a central cube (or a single label)."""
    out = bytearray()
    for k in range(n):
        for j in range(n):
            for i in range(n):
                inside = all(n // 3 <= c < n - n // 3 for c in (i, j, k))
                out.append(labels[-1] if inside else labels[0])
    return bytes(out)


def physical_memory():
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError):
        return 0


def case_setup(name, d):
    """Returns (args, regex, file named in the message or None, env)."""
    p = lambda f: os.path.join(d, f)
    good = p("good.nrrd")
    nrrd(good, "6 6 6", "uchar", u8_volume())
    env = None
    if name == "missing_file":
        return [p("nothere.nrrd")], r"cannot open input .*: No such file", p("nothere.nrrd"), env
    if name == "directory":
        os.mkdir(p("adir.nrrd"))
        return [p("adir.nrrd")], r"directory", p("adir.nrrd"), env
    if name == "unknown_extension":
        with open(p("volume.xyz"), "wb") as f:
            f.write(b"\x00\x01garbage that is no image" * 10)
        return [p("volume.xyz")], r"unknown image format", p("volume.xyz"), env
    if name == "truncated_nrrd":
        nrrd(p("trunc.nrrd"), "6 6 6", "uchar", u8_volume()[:100])
        return [p("trunc.nrrd")], r"truncated data: expected 216 bytes, got 100", p("trunc.nrrd"), env
    if name == "corrupt_gzip":
        raw = bytearray(gzip.compress(b"\0" * 352 + u8_volume()))
        raw[20:40] = b"\xff" * 20
        with open(p("corrupt.nii.gz"), "wb") as f:
            f.write(raw)
        return [p("corrupt.nii.gz")], r"(corrupt|truncated|not a NIfTI)", p("corrupt.nii.gz"), env
    if name == "truncated_gzip":
        data = gzip.compress(u8_volume(12))
        nrrd(p("tgz.nrrd"), "12 12 12", "uchar", data[: len(data) // 2], encoding="gzip")
        return [p("tgz.nrrd")], r"truncated", p("tgz.nrrd"), env
    if name == "corrupt_metaimage_zlib":
        data = bytearray(zlib.compress(u8_volume()))
        data[5:15] = b"\x00" * 10
        with open(p("bad.mha"), "wb") as f:
            f.write(b"ObjectType = Image\nNDims = 3\nDimSize = 6 6 6\nElementType = MET_UCHAR\n"
                    b"CompressedData = True\nElementDataFile = LOCAL\n" + bytes(data))
        return [p("bad.mha")], r"(corrupt|truncated)", p("bad.mha"), env
    if name == "dims_disagree_vtk":
        with open(p("bad.vtk"), "wb") as f:
            f.write(b"# vtk DataFile Version 3.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 6 6 6\n"
                    b"SPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 200\nSCALARS l unsigned_char 1\nLOOKUP_TABLE default\n"
                    + u8_volume())
        return [p("bad.vtk")], r"POINT_DATA is 200 but DIMENSIONS 6 6 6 need 216", p("bad.vtk"), env
    if name == "dims_disagree_mhd":
        with open(p("short.mhd"), "wb") as f:
            f.write(b"NDims = 3\nDimSize = 6 6 7\nElementType = MET_UCHAR\nElementDataFile = short.raw\n")
        with open(p("short.raw"), "wb") as f:
            f.write(u8_volume())
        return [p("short.mhd")], r"truncated data: expected 252 bytes, got 216", p("short.raw"), env
    if name == "too_large_for_memory":
        # 1290^3 doubles (< 2^31 voxels) need ~25.8 GB decoded + labels.
        need = 1290 ** 3 * 12
        nrrd(p("huge.nrrd"), "1290 1290 1290", "double", b"\0" * 64)
        have = physical_memory()
        regex = r"too large for memory: 1290x1290x1290 voxels of double need" if have < need else r"truncated"
        return [p("huge.nrrd")], regex, p("huge.nrrd"), env
    if name == "too_many_voxels":
        nrrd(p("vast.nrrd"), "4000 4000 4000", "uchar", b"\0" * 64)
        return [p("vast.nrrd")], r"too large for memory: 4000x4000x4000", p("vast.nrrd"), env
    if name == "float_labels":
        vals = b"".join(struct.pack("<f", 0.5 if i % 7 == 0 else 1.0) for i in range(216))
        nrrd(p("float.nrrd"), "6 6 6", "float", vals)
        return [p("float.nrrd")], r"non-integer values.*-I", p("float.nrrd"), env
    if name == "unsupported_type":
        hdr = bytearray(352)
        struct.pack_into("<i", hdr, 0, 348)
        struct.pack_into("<8h", hdr, 40, 3, 6, 6, 6, 1, 1, 1, 1)
        struct.pack_into("<hh", hdr, 70, 32, 64)  # complex64
        struct.pack_into("<f", hdr, 108, 352)
        hdr[344:348] = b"n+1\0"
        with open(p("complex.nii"), "wb") as f:
            f.write(bytes(hdr) + b"\0" * 216 * 8)
        return [p("complex.nii")], r"unsupported NIfTI datatype 32", p("complex.nii"), env
    if name == "nan_indicator":
        a = [struct.pack("<f", 0.2)] * 216
        b = [struct.pack("<f", 0.8 if i < 100 else 0.1) for i in range(216)]
        b[2 + 6 * (3 + 6 * 4)] = struct.pack("<f", float("nan"))
        nrrd(p("ind_a.nrrd"), "6 6 6", "float", b"".join(a))
        nrrd(p("ind_b.nrrd"), "6 6 6", "float", b"".join(b))
        return ["-I", p("ind_a.nrrd"), p("ind_b.nrrd")], r"voxel \(2, 3, 4\) has the value NaN", p("ind_b.nrrd"), env
    if name == "inf_indicator":
        a = [struct.pack("<f", 0.2)] * 216
        a[0] = struct.pack("<f", float("inf"))
        nrrd(p("inf_a.nrrd"), "6 6 6", "float", b"".join(a))
        nrrd(p("inf_b.nrrd"), "6 6 6", "float", b"".join([struct.pack("<f", 0.5)] * 216))
        return ["-I", p("inf_a.nrrd"), p("inf_b.nrrd")], r"voxel \(0, 0, 0\) has the value \+Inf", p("inf_a.nrrd"), env
    if name == "mismatched_indicator_dims":
        nrrd(p("m_a.nrrd"), "6 6 6", "float", struct.pack("<f", 0.2) * 216)
        nrrd(p("m_b.nrrd"), "6 6 5", "float", struct.pack("<f", 0.2) * 180)
        return (["-I", p("m_a.nrrd"), p("m_b.nrrd")], r"'.*m_a.nrrd' \(6x6x6 voxels\) and '.*m_b.nrrd' \(6x6x5 voxels\) differ in size",
                p("m_b.nrrd"), env)
    if name == "single_indicator":
        nrrd(p("only.nrrd"), "6 6 6", "float", struct.pack("<f", 0.2) * 216)
        return ["-I", p("only.nrrd")], r"single indicator volume", p("only.nrrd"), env
    if name == "single_label":
        nrrd(p("single.nrrd"), "6 6 6", "uchar", u8_volume(labels=(4, 4)))
        return [p("single.nrrd")], r"a single label \(4\).*nothing to mesh", p("single.nrrd"), env
    if name == "empty_volume":
        nrrd(p("empty.nrrd"), "6 0 6", "uchar", b"")
        return [p("empty.nrrd")], r"zero image dimension", p("empty.nrrd"), env
    if name == "cell_size_zero":
        return [good, "--cell-size", "0"], r"--cell-size: 0 must be positive", None, env
    if name == "cell_size_negative":
        return [good, "--cell-size", "-2"], r"--cell-size: -2 must be positive", None, env
    if name == "cell_size_too_small":
        return [good, "--cell-size", "1e-5"], r"lattice", good, env
    if name == "unknown_output_extension":
        return [good, "-o", p("out.stl")], r"unknown output format '.*out.stl'", p("out.stl"), env
    if name == "output_directory_missing":
        return [good, "-o", p("nodir/out.mesh")], r"directory '.*nodir' does not exist", p("nodir/out.mesh"), env
    if name == "output_unwritable":
        # access() says yes to root here; only creating a file tells.
        return [good, "-o", "/proc/lc3-out.mesh"], r"cannot write output '/proc/lc3-out.mesh': ", \
            "/proc/lc3-out.mesh", env
    if name == "plot_without_python":
        env = dict(os.environ, CLEAVE3_PYTHON=p("no-such-python3"))
        return [good, "--plot", p("out.png")], r"--plot .*cannot run the Python interpreter", p("out.png"), env
    if name == "plot_without_matplotlib":
        # The real interpreter without site-packages: no matplotlib.
        wrapper = p("python3-without-site")
        with open(wrapper, "w") as f:
            f.write(f"#!/bin/sh\nexec {sys.executable} -S \"$@\"\n")
        os.chmod(wrapper, 0o755)
        env = dict(os.environ, CLEAVE3_PYTHON=wrapper)
        return [good, "--plot", p("out.png")], r"--plot .*matplotlib is not available", p("out.png"), env
    raise SystemExit(f"unknown case {name}")


CASES = ["missing_file", "directory", "unknown_extension", "truncated_nrrd", "corrupt_gzip", "truncated_gzip",
         "corrupt_metaimage_zlib", "dims_disagree_vtk", "dims_disagree_mhd", "too_large_for_memory",
         "too_many_voxels", "float_labels", "unsupported_type", "nan_indicator", "inf_indicator",
         "mismatched_indicator_dims", "single_indicator", "single_label", "empty_volume", "cell_size_zero",
         "cell_size_negative", "cell_size_too_small", "unknown_output_extension", "output_directory_missing",
         "output_unwritable", "plot_without_python", "plot_without_matplotlib"]
# Errors found before the input is even read: not a single progress line.
BEFORE_READING = {"unknown_output_extension", "output_directory_missing", "output_unwritable",
                  "plot_without_python", "plot_without_matplotlib"}


def check(name):
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    args, regex, named, env = case_setup(name, d)
    out = os.path.join(d, "out")
    outputs = ["-o", out + ".mesh", "-o", out + ".vtu", "-o", out + ".msh", "--report", out + ".json",
               "--histogram", out + ".csv", "--surfaces", out + "_surfaces"]
    before = set(os.listdir(d))
    problems = []
    for quiet in (False, True):
        cmd = [cleave3, *args, *outputs] + (["--quiet"] if quiet else [])
        r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)
        lines = r.stderr.splitlines()
        errors = [l for l in lines if not PROGRESS.match(l)]
        tag = "--quiet" if quiet else "default"
        if r.returncode != 2:
            problems.append(f"[{tag}] exit code {r.returncode}, expected 2")
        if len(errors) != 1:
            problems.append(f"[{tag}] {len(errors)} error lines on stderr, expected exactly one:\n" + r.stderr)
        elif not errors[0].startswith("cleave3: "):
            problems.append(f"[{tag}] the error line lacks the 'cleave3: ' prefix: {errors[0]}")
        else:
            if not re.search(regex, errors[0]):
                problems.append(f"[{tag}] the error line does not match /{regex}/: {errors[0]}")
            if named and os.path.basename(named) not in errors[0]:
                problems.append(f"[{tag}] the error line does not name {os.path.basename(named)}: {errors[0]}")
        if quiet and len(lines) != 1:
            problems.append(f"[{tag}] stderr has {len(lines)} lines with --quiet, expected 1:\n" + r.stderr)
        if lines and errors and lines[-1] != errors[-1]:
            problems.append(f"[{tag}] the error is not the last line of stderr")
        if name in BEFORE_READING and len(lines) != 1:
            problems.append(f"[{tag}] work done before the error (it must come before reading):\n" + r.stderr)
        if r.stdout:
            problems.append(f"[{tag}] unexpected output on stdout:\n{r.stdout}")
        left = sorted(set(os.listdir(d)) - before)
        if left:
            problems.append(f"[{tag}] files left behind: {left}")
    if problems:
        print(f"FAIL {name}: cleave3 {' '.join(args)}\n  " + "\n  ".join(problems))
        return False
    print(f"ok {name}: {errors[0]}")
    return True


names = CASES if which == "all" else [which]
ok = all([check(n) for n in names])
sys.exit(0 if ok else 1)
