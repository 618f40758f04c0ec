#!/usr/bin/python3
# Numbers quoted in the documentation (tetrahedron counts, angles, messages,
# times) come from this script: it runs the built cleave3 on the bundled
# inputs (test/data) and rewrites the text between
#
#   <!-- BEGIN GENERATED: name -->...<!-- END GENERATED: name -->
#
# in README.md, doc/user_manual.md and doc/python.md. With --check it
# rewrites nothing and fails (exit 1) when a block differs from what the
# current cleave3 gives; times are not compared (any number matches where
# the block quotes a time), everything else must be identical. CTest runs
# `--check` as `doc_numbers` (test/CMakeLists.txt), so a change of the mesher
# that changes a quoted count turns CI red until this script is re-run:
#
#   /usr/bin/python3 scripts/regenerate_doc_numbers.py [--cleave3 build/bin/cleave3]
#   /usr/bin/python3 scripts/regenerate_doc_numbers.py --check
#
# Options: --only NAME[,NAME] (some blocks), --fast (skip the blocks marked
# slow: the CTest test uses it to stay under a minute), --list. Only the blocks below
# are generated; every other number in those files is either a parameter
# (e.g. the default budget) or cites the measured table it comes from.
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MICKEY = "test/data/cleaver_mickey.nrrd"
ABDOMEN = "test/data/totalseg_abdomen_small.nrrd"
TIME = "@@TIME@@"  # stands for a time in --check mode


class Run:
    """One cleave3 run: its stderr lines and its --report JSON (if asked)."""

    def __init__(self, cleave3, tmp, name, args, report):
        self.load = os.getloadavg()[0]
        out = os.path.join(tmp, name)
        cmd = [cleave3, *[os.path.join(ROOT, a) if a.startswith("test/data/") else a for a in args]]
        if "--info" not in args:
            cmd += ["-o", out + ".mesh"]
        if report:
            cmd += ["--report", out + ".json"]
        r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
        if r.returncode not in (0, 1):  # 1: invalid mesh, still a result to quote
            sys.exit(f"regenerate_doc_numbers: {' '.join(cmd)} exited {r.returncode}:\n{r.stderr}")
        self.stderr = r.stderr.splitlines()
        self.stdout = r.stdout.splitlines()
        self.report = json.load(open(out + ".json")) if report else None

    def line(self, prefix):
        for l in self.stderr:
            if l.startswith(prefix):
                return l
        sys.exit(f"regenerate_doc_numbers: no stderr line starting with {prefix!r} in:\n" + "\n".join(self.stderr))


def count(n):
    return f"{n:,}"


def angles(report):
    return f"{report['dihedral_min']:.2f} / {report['dihedral_max']:.2f}"


# Each block: the file it is in, the runs it needs (name -> cleave3
# arguments, report?), and render(runs, t), which returns the block's text;
# t(seconds) formats a time (in --check mode it returns the TIME token).
RUNS = {
    "mickey_lost": ([MICKEY, "--cell-size", "1e9", "--quiet"], False),
    "mickey_cell4": ([MICKEY, "--cell-size", "4", "--threads", "1", "--quiet"], True),
    "mickey_default": ([MICKEY, "--threads", "1", "--quiet"], True),
    "mickey_info": (["--info", MICKEY], False),
    "abdomen_default": ([ABDOMEN, "--quiet"], True),
    "abdomen_improve": ([ABDOMEN, "--threads", "1", "--improve"], True),
}


def render_lost(runs, t):
    return "\n```\n" + runs["mickey_lost"].line("cleave3: warning: label 2 is lost") + "\n```\n"


def render_improve(runs, t):
    run = runs["abdomen_improve"]
    line = run.line("cleave3: --improve:")
    m = re.fullmatch(r"(.*), ([0-9.]+) s", line)
    if not m:
        sys.exit(f"regenerate_doc_numbers: unexpected --improve line: {line}")
    return (f"\n```\n{m.group(1)}, {t(float(m.group(2)))} s\n```\n\n"
            f"(`{os.path.basename(ABDOMEN)} --threads 1 --improve`: {count(run.report['tetrahedra'])} tetrahedra "
            f"after the pass; meshing took {t(run.report['meshing_seconds'])} s and the pass the time above, wall "
            f"times on the shared 2-core machine at load average {t(run.load)}: only indicative.)\n")


def render_quickstart(runs, t):
    r = runs["abdomen_default"].report
    return (f"{count(r['tetrahedra'])} tetrahedra, {count(r['vertices'])} vertices, "
            f"{'valid' if r['valid'] else 'INVALID'}, dihedral angles {angles(r)} degrees")


def render_abdomen_count(runs, t):
    return count(runs["abdomen_default"].report["tetrahedra"])


def render_mickey_label2(runs, t):
    # Relative volume error of label 2 at the defaults against its voxels
    # (voxel count and spacing from --info).
    info = runs["mickey_info"].stdout
    spacing = [float(v) for l in info if l.strip().startswith("spacing:") for v in l.split()[1:4]]
    voxels = [int(l.split(":")[1]) for l in info if re.fullmatch(r"\s+2: \d+", l)]
    if len(spacing) != 3 or len(voxels) != 1:
        sys.exit("regenerate_doc_numbers: unexpected cleave3 --info output:\n" + "\n".join(info))
    voxel_volume = voxels[0] * spacing[0] * spacing[1] * spacing[2]
    volume = runs["mickey_default"].report["materials"]["2"]["volume"]
    return f"{100 * abs(volume - voxel_volume) / voxel_volume:.1f}%"


def render_mickey_cell4(runs, t):
    r = runs["mickey_cell4"].report
    return f"{r['vertices']} vertices, {r['tetrahedra']} tetrahedra"


BLOCKS = {
    "user_manual_lost_label": ("doc/user_manual.md", ["mickey_lost"], render_lost),
    "readme_quickstart": ("README.md", ["abdomen_default"], render_quickstart),
    "readme_mickey_label2": ("README.md", ["mickey_default", "mickey_info"], render_mickey_label2),
    "python_abdomen_default": ("doc/python.md", ["abdomen_default"], render_abdomen_count),
    "python_mickey_cell4": ("doc/python.md", ["mickey_cell4"], render_mickey_cell4),
    # Slow (the quality pass on 2M tetrahedra: about 15 CPU seconds): not in --fast.
    "user_manual_improve": ("doc/user_manual.md", ["abdomen_improve"], render_improve),
}
SLOW = {"user_manual_improve"}


def block_pattern(name):
    return re.compile(r"(<!-- BEGIN GENERATED: " + re.escape(name) + r" -->)(.*?)(<!-- END GENERATED: "
                      + re.escape(name) + r" -->)", re.S)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cleave3", default=os.path.join(ROOT, "build", "bin", "cleave3"))
    ap.add_argument("--check", action="store_true", help="compare instead of rewriting (times not compared)")
    ap.add_argument("--only", default="", help="comma-separated block names")
    ap.add_argument("--fast", action="store_true", help="skip the slow blocks (" + ", ".join(sorted(SLOW)) + ")")
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args()
    if args.list:
        for name, (path, runs, _) in BLOCKS.items():
            print(f"{name}{' (slow)' if name in SLOW else ''}: {path}; cleave3 "
                  + "; cleave3 ".join(" ".join(RUNS[r][0]) for r in runs))
        return 0
    names = [n for n in args.only.split(",") if n] or [n for n in BLOCKS if not (args.fast and n in SLOW)]
    unknown = [n for n in names if n not in BLOCKS]
    if unknown:
        sys.exit(f"regenerate_doc_numbers: unknown block(s) {unknown}; --list shows them")
    if not os.access(args.cleave3, os.X_OK):
        sys.exit(f"regenerate_doc_numbers: no cleave3 at {args.cleave3} (build it, or give --cleave3)")

    with tempfile.TemporaryDirectory(prefix="doc_numbers_") as tmp:
        needed = sorted({r for n in names for r in BLOCKS[n][1]})
        runs = {r: Run(args.cleave3, tmp, r, *RUNS[r]) for r in needed}

    if args.check:
        t = lambda seconds: TIME  # noqa: E731
    else:
        t = lambda seconds: f"{seconds:.1f}"  # noqa: E731
    stale = []
    texts = {}
    for name in names:
        path, _, render = BLOCKS[name]
        full = os.path.join(ROOT, path)
        text = texts.setdefault(path, open(full).read())
        pattern = block_pattern(name)
        found = pattern.findall(text)
        if len(found) != 1:
            stale.append(f"{path}: block '{name}' appears {len(found)} times (expected once)")
            continue
        new = render(runs, t)
        if args.check:
            want = re.escape(new).replace(re.escape(TIME), r"[0-9]+(?:\.[0-9]+)?")
            if not re.fullmatch(want, found[0][1]):
                stale.append(f"{path}: block '{name}' is stale; cleave3 now gives:\n"
                             + new.replace(TIME, "<time>"))
        else:
            texts[path] = pattern.sub(lambda m: m.group(1) + new + m.group(3), text)
    if not args.check:
        for path, text in texts.items():
            full = os.path.join(ROOT, path)
            if open(full).read() != text:
                open(full, "w").write(text)
                print(f"rewrote {path}")
    if stale:
        print("FAIL: numbers quoted in the docs differ from what cleave3 gives now "
              "(run scripts/regenerate_doc_numbers.py):\n" + "\n".join(stale))
        return 1
    print(("checked " if args.check else "generated ") + ", ".join(names))
    return 0


if __name__ == "__main__":
    sys.exit(main())
