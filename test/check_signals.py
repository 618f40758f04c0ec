#!/usr/bin/python3
# Files are complete or absent, whatever happens (issue 13):
#  - SIGINT, SIGTERM and SIGHUP sent while cleave3 writes a mesh: the
#    process ends killed by that signal (the handler removes the temporary,
#    then re-raises) and no file is left in the output directory;
#  - a write that fails with a system error (RLIMIT_FSIZE makes write()
#    fail with EFBIG, the way a full disk fails with ENOSPC): exit code 2,
#    one error line naming the file and the system error, no file left.
# The mesh (about 900k tetrahedra, a 29 MB .mesh) takes long enough to write
# that the signal arrives mid-write: it is sent as soon as the temporary
# holds data (the writer flushes every MiB), and the test fails if cleave3
# finished first.
#
# Usage: check_signals.py CLEAVE3 INPUT.nrrd WORK_DIR     Standard library only.
import errno
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

cleave3, volume, work = sys.argv[1], sys.argv[2], sys.argv[3]
MESH_ARGS = ["--cell-size", "1.5", "--uniform", "--quiet"]
problems = []


def fresh_dir(name):
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def default_signals():
    # Whoever runs the tests (nohup, a CI runner) may ignore some of them;
    # ignored dispositions survive exec.
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, signal.SIG_DFL)


def temporary_with_data(d):
    for f in os.listdir(d):
        if ".tmp-" in f:
            try:
                if os.path.getsize(os.path.join(d, f)) > 0:
                    return f
            except FileNotFoundError:
                pass
    return None


def check_signal(sig):
    d = fresh_dir(sig.name)
    out = os.path.join(d, "out.mesh")
    p = subprocess.Popen([cleave3, volume, "-o", out, *MESH_ARGS], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, preexec_fn=default_signals)
    tmp = None
    deadline = time.monotonic() + 300
    while p.poll() is None and time.monotonic() < deadline:
        tmp = temporary_with_data(d)
        if tmp:
            p.send_signal(sig)
            break
        time.sleep(0.001)
    _, err = p.communicate(timeout=300)
    left = sorted(os.listdir(d))
    if not tmp:
        problems.append(f"{sig.name}: cleave3 ended (exit {p.returncode}) before writing started: "
                        f"the mesh is too small to interrupt\n{err.decode()}")
    elif p.returncode != -sig:
        problems.append(f"{sig.name}: exit status {p.returncode}, expected killed by {sig.name} ({-sig})")
    if left:
        problems.append(f"{sig.name}: files left in {d}: {left} (the signal came while {tmp} was written)")
    if tmp and p.returncode == -sig and not left:
        print(f"ok {sig.name}: sent while {tmp} was written; killed by {sig.name}, nothing left")


def check_write_error():
    d = fresh_dir("file_too_large")
    out = os.path.join(d, "out.mesh")
    limit = 4 << 20

    def limit_file_size():
        default_signals()
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # write() fails with EFBIG instead
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    r = subprocess.run([cleave3, volume, "-o", out, *MESH_ARGS], capture_output=True, text=True,
                       preexec_fn=limit_file_size, timeout=300)
    lines = [l for l in r.stderr.splitlines() if not l.startswith("cleave3: warning: ")]
    want = f"cleave3: cannot write '{out}': {os.strerror(errno.EFBIG)}"
    left = sorted(os.listdir(d))
    if r.returncode != 2 or lines != [want] or left:
        problems.append(f"write error: exit {r.returncode} (expected 2), stderr {lines} (expected [{want!r}]), "
                        f"files left: {left}")
    else:
        print(f"ok write error: {lines[0]}")


for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
    check_signal(s)
check_write_error()
for p in problems:
    print("FAIL " + p)
sys.exit(1 if problems else 0)
