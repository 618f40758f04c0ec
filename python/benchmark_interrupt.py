#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Ctrl-C latency of lattice_cleaving: a child process meshes INPUT and
writes a .mesh; the parent sends SIGINT after each of DELAYS seconds (one
child per delay) and measures the time until the child has raised
KeyboardInterrupt, and checks that no file was left behind.

    /usr/bin/python3 python/benchmark_interrupt.py [--build build] [INPUT] [--delays 0.5 1 2 4 8]

Default INPUT: the quick-start abdomen, default criteria, one thread.
"""
import argparse
import os
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

root = Path(__file__).resolve().parents[1]
parser = argparse.ArgumentParser()
parser.add_argument("input", nargs="?", default=str(root / "test" / "data" / "totalseg_abdomen_small.nrrd"))
parser.add_argument("--build", default=str(root / "build"))
parser.add_argument("--delays", type=float, nargs="+", default=[0.5, 1, 2, 4, 6, 8])
args = parser.parse_args()

with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "out.mesh")
    script = textwrap.dedent(f"""
        import sys, time
        sys.path.insert(0, {str(Path(args.build) / 'python')!r})
        import lattice_cleaving as lc
        stage = ["reading"]
        def progress(s, f):
            if stage[0] == "reading":
                print("started", flush=True)
            stage[0] = s
        try:
            lc.mesh_file({args.input!r}, threads=1, progress=progress).write({out!r})
            print("finished", flush=True)
        except KeyboardInterrupt:
            print("interrupted during " + stage[0], flush=True)
    """)
    for delay in args.delays:
        p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
        assert p.stdout.readline().strip() == "started"
        time.sleep(delay)
        t0 = time.perf_counter()
        p.send_signal(signal.SIGINT)
        rest = p.communicate()[0].strip()
        latency = time.perf_counter() - t0
        left = os.listdir(tmp)
        print(f"SIGINT after {delay:4.1f} s: {rest}; latency {latency:.2f} s; files left: {left}")
        for f in left:
            os.remove(os.path.join(tmp, f))
