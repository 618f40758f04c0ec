#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Accuracy against size (issue #9, deliverable 6).

Meshes the benchmark volumes with CGAL Mesh_3 (default: perturb + exude) at
sizes giving about 0.2M, 1M and 3M tetrahedra, with today's graded release
(a --cell-size sweep of the baseline cleave3) and with the current cleave3
(a sweep of its sizing parameters, and its defaults), measures every mesh with
benchmark/mesh_accuracy (octant-sampled Dice per label, volumes, labels lost,
dihedral range), and writes the tables, the curves (doc/fig/accuracy_*.png)
and the targets of issue #9 into doc/benchmarks.md.

Every run is cached as one JSON file under benchmark/results/accuracy/runs/
(key: curve, volume, parameter): a rerun only meshes what is missing, and
`report` regenerates the document from the cache without meshing at all.

  accuracy_vs_size.py run [--curves mesh3,baseline,adaptive,matched,defaults,scale] [--volumes a,b]
                          [--adaptive-param max-tetrahedra|cell-factor|NAME] [--matched-by budget|sweep]
  accuracy_vs_size.py report
  accuracy_vs_size.py invalidate --curves adaptive   (drop cached runs of a curve)
  accuracy_vs_size.py grading      (doc/grading.md's table of the default meshes, from the "defaults" runs)

Binaries and directories come from the options below (scripts/benchmark_accuracy.sh sets them).
"""

import argparse
import datetime
import glob
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Every label volume of ../shared/data (the FEM-sized-defaults and quality targets cover them all).
SHARED = ["cleaver_mickey", "itksnap_mricrop_seg", "vtk_frog_tissue", "iso2mesh_brain_aseg", "iso2mesh_head3",
          "mcx_colin27", "mcx_usc195_head", "mcx_digimouse", "totalseg_torso", "totalseg_abdomen_small"]
VOLUMES = ["mcx_colin27", "mcx_usc195_head", "iso2mesh_brain_aseg", "totalseg_torso", "vtk_frog_tissue",
           "thin_layers"]
TARGETS = [0.2e6, 1e6, 3e6]
MIN_VOXELS = 1000
# Baseline --cell-size factors (x voxel size), tried from coarse to fine until a mesh exceeds 4M tets.
BASELINE_FACTORS = [16, 11, 8, 6, 4.5, 3.5, 3, 2.5, 2, 1.5]
# Tetrahedron budgets (--max-tetrahedra) of the current mesher's sweep; its defaults (budget 2M) and the runs
# matched to Mesh_3 (budget = Mesh_3's count) add the other points of its curve.
ADAPTIVE_BUDGETS = "100000,500000"
MESH3_SLOPE = -2.76  # log(tets) / log(size) of Mesh_3 here (Colin27: 0.256M at 5.58 mm, 4.34M at 2 mm)


def log(*a):
    print("[accuracy]", *a, file=sys.stderr, flush=True)


def image_path(opts, volume):
    for d in (opts.data, opts.generated):
        for ext in (".nrrd", ".nii.gz", ".nhdr"):
            p = os.path.join(d, volume + ext)
            if os.path.exists(p):
                return p
    return None


def nrrd_geometry(path):
    """(dims, spacing) from a NRRD header (our volumes and the generated ones are NRRD)."""
    with open(path, "rb") as f:
        head = f.read(8192).split(b"\n\n")[0].decode("ascii", "replace")
    sizes = [int(x) for x in re.search(r"sizes:\s*(.*)", head).group(1).split()]
    m = re.search(r"space directions:\s*(.*)", head)
    if m:
        vecs = re.findall(r"\(([^)]*)\)", m.group(1))
        spacing = [math.sqrt(sum(float(c) ** 2 for c in v.split(","))) for v in vecs]
    else:
        m = re.search(r"spacings:\s*(.*)", head)
        spacing = [float(x) for x in m.group(1).split()] if m else [1.0, 1.0, 1.0]
    return sizes, spacing


def run_key(curve, volume, param, value):
    v = ("%.6g" % value) if isinstance(value, (int, float)) else str(value)
    return "%s__%s__%s_%s" % (curve, volume, param, v)


def cached(opts, key):
    p = os.path.join(opts.results, "runs", key + ".json")
    if os.path.exists(p):
        with open(p) as f:
            return json.load(f)
    return None


def store(opts, key, record):
    d = os.path.join(opts.results, "runs")
    os.makedirs(d, exist_ok=True)
    tmp = os.path.join(d, key + ".json.tmp")
    with open(tmp, "w") as f:
        json.dump(record, f, indent=1, sort_keys=True)
    os.replace(tmp, os.path.join(d, key + ".json"))


def measure(opts, mesh, image):
    out = subprocess.run(nice(os.environ.get("LC3_MEASURE_NICE", "10")) + [opts.accuracy_bin, "--mesh", mesh, "--image", image, "--min-voxels", str(MIN_VOXELS)],
                         check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(out)


def nice(level=None):
    """The meshers run at niceness LC3_ACCURACY_NICE (default 10), whatever ours is."""
    level = os.environ.get("LC3_ACCURACY_NICE", "10") if level is None else level
    return ["nice", "-n", str(max(0, int(level) - os.nice(0)))]


def mesh_once(opts, curve, volume, param, value, command_for, parse):
    """Runs one mesher (cached), measures its mesh, deletes it, returns the record."""
    key = run_key(curve, volume, param, value)
    rec = cached(opts, key)
    if rec is not None and not ("failed" in rec and not rec["failed"].startswith("timeout")):
        return rec  # a cached mesh, or a timeout (not worth repeating); other failures are retried
    # Several drivers may run at once (one per core): a lock per run keeps them off each other's runs.
    os.makedirs(os.path.join(opts.results, "runs"), exist_ok=True)
    lock = os.path.join(opts.results, "runs", key + ".lock")
    try:
        os.close(os.open(lock, os.O_CREAT | os.O_EXCL))
    except FileExistsError:
        log(key, "is being run by another driver (remove %s if not)" % lock)
        return None
    try:
        return run_unlocked(opts, key, curve, volume, param, value, command_for, parse)
    finally:
        os.remove(lock)


def run_unlocked(opts, key, curve, volume, param, value, command_for, parse):
    image = image_path(opts, volume)
    os.makedirs(opts.work, exist_ok=True)
    mesh = os.path.join(opts.work, key + ".mesh")
    side = os.path.join(opts.work, key + ".txt")
    for p in (mesh, side):
        if os.path.exists(p):
            os.remove(p)
    cmd = command_for(image, mesh, side)
    log(key, ":", " ".join(cmd))
    t0 = time.time()
    load0 = open("/proc/loadavg").read().split()[:3]
    # Its own process group, so that a timeout ends the mesher too, not only /usr/bin/time.
    child = subprocess.Popen(nice() + ["/usr/bin/time", "-f", "maxrss_kb %M cpu_s %U %S"] + cmd,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = child.communicate(timeout=opts.timeout)
        proc = subprocess.CompletedProcess(cmd, child.returncode, out, err)
    except subprocess.TimeoutExpired:
        os.killpg(child.pid, 9)
        child.communicate()
        log(key, "timed out after", opts.timeout, "s")
        rec = {"curve": curve, "volume": volume, "param": param, "value": value, "failed": "timeout %d s" % opts.timeout}
        store(opts, key, rec)
        return rec
    wall = time.time() - t0
    if proc.returncode != 0:
        log(key, "failed:", proc.stderr[-2000:])
        rec = {"curve": curve, "volume": volume, "param": param, "value": value,
               "failed": "exit %d: %s" % (proc.returncode, proc.stderr.strip().splitlines()[-1:] if proc.stderr else "")}
        store(opts, key, rec)
        return rec
    m = re.search(r"maxrss_kb (\d+)", proc.stderr)
    cpu = re.search(r"cpu_s ([0-9.]+) ([0-9.]+)", proc.stderr)
    rec = {"curve": curve, "volume": volume, "param": param, "value": value, "command": " ".join(cmd),
           "process_wall_seconds": wall,
           "process_cpu_seconds": float(cpu.group(1)) + float(cpu.group(2)) if cpu else None, "process_peak_rss_bytes": int(m.group(1)) * 1024 if m else None,
           "load_start": load0, "load_end": open("/proc/loadavg").read().split()[:3],
           "date": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M:%S UTC"), "build": opts.build_note}
    rec.update(parse(side, proc))
    acc = measure(opts, mesh, image)
    acc.pop("mesh", None)
    rec["accuracy"] = acc
    rec["tets"] = acc["tetrahedra"]
    os.remove(mesh)
    if os.path.exists(side):
        os.remove(side)
    store(opts, key, rec)
    log(key, "-> %d tets, %.1f s, min Dice %.4f" % (rec["tets"], rec["seconds"], acc["min_dice"]))
    return rec


def parse_key_value(side, proc):
    r = {}
    with open(side) as f:
        for line in f:
            k, _, v = line.strip().partition(" ")
            r[k] = v
    return {"seconds": float(r["seconds"]), "peak_rss_bytes": int(r["peak_rss_bytes"]),
            "settings": r.get("settings", "")}


def parse_cleave3_report(side, proc):
    with open(side) as f:
        r = json.load(f)
    return {"seconds": float(r["meshing_seconds"]), "peak_rss_bytes": int(r["peak_rss_bytes"]),
            "total_seconds": float(r.get("seconds", 0)), "octree_levels": r.get("octree_levels"),
            "cleave3_dihedral": [r.get("dihedral_min"), r.get("dihedral_max")], "valid": r.get("valid"),
            "interface_floor": r.get("interface_floor"), "predicted_tetrahedra": r.get("predicted_tetrahedra"),
            "budget_predictions": r.get("budget_predictions")}


def mesh3(opts, volume, size):
    return mesh_once(opts, "mesh3", volume, "size", size,
                     lambda img, mesh, side: [opts.mesh3_bin, "--input", img, "--mode", "default", "--size",
                                              "%.6g" % size, "--out", mesh, "--result", side],
                     parse_key_value)


def cleave3(opts, curve, binary, volume, flags, param, value, threads=1):
    """Our mesher: cleave3, or benchmark/peer_cleave (one translation unit, quicker to build; it takes
    --cell-size and --uniform only) when the binary's name says so."""
    if os.path.basename(binary).startswith("peer_cleave"):
        def command(img, mesh, side):
            return [binary, "--input", img, "--out", mesh, "--result", side, "--threads", str(threads)] + flags

        return mesh_once(opts, curve, volume, param, value, command, parse_key_value)

    def command(img, mesh, side):
        return [binary, img, "-o", mesh, "--threads", str(threads), "--report", side, "-q"] + flags

    return mesh_once(opts, curve, volume, param, value, command, parse_cleave3_report)


def ok(rec):
    return rec is not None and "failed" not in rec


# ---------------------------------------------------------------- curves

def run_mesh3(opts, volume):
    """Mesh_3 default at about 0.2M, 1M, 3M tets: a size guess from the box volume, then
    log-log corrections from the runs so far until within 30% (at most 3 runs per target)."""
    dims, spacing = nrrd_geometry(image_path(opts, volume))
    box = dims[0] * dims[1] * dims[2] * spacing[0] * spacing[1] * spacing[2]
    done = [r for r in load_runs(opts, "mesh3", volume) if ok(r)]
    for target in opts.mesh3_targets:
        for _ in range(3):
            if any(abs(math.log(r["tets"] / target)) < math.log(1.3) for r in done):
                break
            if not done:
                size = (4.9 * box / target) ** (1 / 3)  # Colin27: 4.34M tets at 2 mm
            else:
                pts = sorted(done, key=lambda r: abs(math.log(r["tets"] / target)))[:2]
                slope = MESH3_SLOPE
                if len(pts) == 2 and pts[0]["value"] != pts[1]["value"]:
                    s = math.log(pts[0]["tets"] / pts[1]["tets"]) / math.log(pts[0]["value"] / pts[1]["value"])
                    if -4 < s < -1.5:
                        slope = s
                size = pts[0]["value"] * (target / pts[0]["tets"]) ** (1 / slope)
            size = float("%.3g" % size)
            r = mesh3(opts, volume, size)
            if not ok(r):
                break
            done.append(r)


def voxel_size(opts, volume):
    return min(nrrd_geometry(image_path(opts, volume))[1])


def run_sweep(opts, curve, binary, volume, param, values, flags_for):
    """Coarse to fine until a mesh exceeds 4M tets."""
    for v in values:
        r = cleave3(opts, curve, binary, volume, flags_for(v), param, v)
        if not ok(r) or r["tets"] > 4e6:
            break


def run_baseline(opts, volume):
    vx = voxel_size(opts, volume)
    run_sweep(opts, "baseline", opts.baseline_bin, volume, "cell_factor", BASELINE_FACTORS,
              lambda f: ["--cell-size", "%.6g" % (f * vx)])


def adaptive_flags(opts, volume, value, param=None):
    """cell-factor F: --cell-size F x voxel (the finest cell); max-tetrahedra N: --max-tetrahedra N (the
    budget, an integer); any other NAME: --NAME value."""
    param = param or opts.adaptive_param
    if param == "cell-factor":
        return ["--cell-size", "%.6g" % (value * voxel_size(opts, volume))] + opts.adaptive_extra.split()
    if param == "max-tetrahedra":
        return ["--max-tetrahedra", "%d" % round(value)] + opts.adaptive_extra.split()
    return ["--" + param, "%.6g" % value] + opts.adaptive_extra.split()


def run_adaptive(opts, volume):
    vals = [float(x) for x in opts.adaptive_values.split(",")]
    run_sweep(opts, "adaptive", opts.cleave3_bin, volume, opts.adaptive_param.replace("-", "_"), vals,
              lambda v: adaptive_flags(opts, volume, v))


def run_matched_budget(opts, volume, target):
    """The current mesher matched to a Mesh_3 mesh by its own knob: --max-tetrahedra = Mesh_3's tet count,
    then (if the mesh is not within 4% of it) the budget scaled by target / tets of the closest run so far,
    at most 5 runs. Runs with a budget from the sweep count too. 4%, not the report's 10%: the budget
    search lands its mesh at 85-100% of the budget, and a mesh 8% smaller than Mesh_3's is compared at a
    handicap the target does not intend."""
    pool = [r for r in load_runs(opts, "adaptive", volume) + load_runs(opts, "adaptive_matched", volume)
            if ok(r) and r["param"] == "max_tetrahedra"]
    for attempt in range(6):
        exact = float(round(target))
        if attempt == 0 and not any(r["value"] == exact for r in pool):
            v = exact  # first the budget a user would give: Mesh_3's count
        elif any(abs(r["tets"] / target - 1) <= 0.04 for r in pool):
            return
        else:
            below = [r for r in pool if r["tets"] < target]
            above = [r for r in pool if r["tets"] > target]
            # the closest runs on either side; of equal counts, the budget nearest the other side
            lo = max(below, key=lambda r: (r["tets"], r["value"])) if below else None
            hi = min(above, key=lambda r: (r["tets"], -r["value"])) if above else None
            if lo and hi and lo["value"] < hi["value"]:
                # bracketed: log-log interpolation between the two runs around the target
                t = math.log(target / lo["tets"]) / math.log(hi["tets"] / lo["tets"])
                v = float(round(math.exp(math.log(lo["value"]) + t * math.log(hi["value"] / lo["value"]))))
            else:
                # Scale the budget of the run closest in count; where that budget was run already (the
                # search landed two budgets on one floor: Colin27 at 3.25M and 3.77M both gave 2.80M),
                # the next closest run's, so that the budget keeps moving towards the target.
                v = None
                for a in sorted(pool, key=lambda r: (abs(math.log(r["tets"] / target)), -r["value"])):
                    v = float(round(a["value"] * target / a["tets"]))
                    if not any(r["value"] == v for r in pool):
                        break
            if any(r["value"] == v for r in pool):
                return
        r = cleave3(opts, "adaptive_matched", opts.cleave3_bin, volume,
                    adaptive_flags(opts, volume, v, "max-tetrahedra"), "max_tetrahedra", v)
        if not ok(r):
            return
        pool.append(r)


def run_matched(opts, volume):
    """For every Mesh_3 run: our baseline and adaptive meshes within 10% of its tet count. The baseline:
    secant steps on log tets against log parameter, from the sweep (at most 4 runs); the current mesher:
    its tetrahedron budget set to Mesh_3's count (run_matched_budget), or with --matched-by sweep the
    same secant steps on the swept parameter."""
    m3 = [r for r in load_runs(opts, "mesh3", volume) if ok(r)]
    vx = voxel_size(opts, volume)
    kinds = [("baseline", opts.baseline_bin, "cell_factor", lambda f: ["--cell-size", "%.6g" % (f * vx)], -1),
             ("adaptive", opts.cleave3_bin, opts.adaptive_param.replace("-", "_"),
              lambda v: adaptive_flags(opts, volume, v), opts.adaptive_direction)]
    for ref in m3:
        target = ref["tets"]
        for curve, binary, param, flags_for, direction in kinds:
            if curve in opts.skip_matched.split(","):
                continue
            if curve == "adaptive" and opts.matched_by == "budget":
                run_matched_budget(opts, volume, target)
                continue
            pool = [r for r in load_runs(opts, curve, volume) + load_runs(opts, curve + "_matched", volume) if ok(r)]
            for _ in range(4):
                if any(abs(r["tets"] / target - 1) <= 0.08 for r in pool):
                    break
                if len(pool) < 2:
                    break
                pts = sorted(pool, key=lambda r: abs(math.log(r["tets"] / target)))[:2]
                (a, b) = pts
                if a["value"] == b["value"] or a["tets"] == b["tets"]:
                    break
                slope = math.log(a["tets"] / b["tets"]) / math.log(a["value"] / b["value"])
                if slope * direction >= 0 or not math.isfinite(slope):
                    slope = 2.5 * direction  # tets grow as the parameter shrinks (direction -1) or grows (+1)
                v = float("%.4g" % (a["value"] * (target / a["tets"]) ** (1 / slope)))
                r = cleave3(opts, curve + "_matched", binary, volume, flags_for(v), param, v)
                if not ok(r):
                    break
                pool.append(r)


def run_defaults(opts, volume):
    cleave3(opts, "defaults", opts.cleave3_bin, volume, [], "default", 0)


def run_scale(opts):
    """The 512^3 volume (brain_aseg upsampled 2x) at default settings."""
    if image_path(opts, opts.scale_volume) is None:
        log("no", opts.scale_volume, "volume: skipping the scale run")
        return
    cleave3(opts, "scale", opts.cleave3_bin, opts.scale_volume, [], "default", 0)


def load_runs(opts, curve, volume=None):
    out = []
    for p in sorted(glob.glob(os.path.join(opts.results, "runs", curve + "__*.json"))):
        with open(p) as f:
            r = json.load(f)
        if r.get("curve") == curve and (volume is None or r.get("volume") == volume):
            out.append(r)
    return out


def cmd_run(opts):
    curves = opts.curves.split(",")
    volumes = [v for v in opts.volumes.split(",") if v]
    for v in volumes:
        if image_path(opts, v) is None:
            log("missing volume", v, "(skipped)")
    volumes = [v for v in volumes if image_path(opts, v) is not None]
    everything = [v for v in SHARED + ["thin_layers"] if image_path(opts, v) is not None]
    for c in curves:
        # The defaults cover every shared volume unless volumes were named.
        for v in {"scale": [None], "defaults": everything if opts.volumes == ",".join(VOLUMES) else volumes}.get(
                c, volumes):
            if c == "mesh3":
                run_mesh3(opts, v)
            elif c == "baseline":
                run_baseline(opts, v)
            elif c == "adaptive":
                run_adaptive(opts, v)
            elif c == "matched":
                run_matched(opts, v)
            elif c == "defaults":
                run_defaults(opts, v)
            elif c == "scale":
                run_scale(opts)
            else:
                sys.exit("unknown curve " + c)


def cmd_invalidate(opts):
    for c in opts.curves.split(","):
        for p in glob.glob(os.path.join(opts.results, "runs", c + "__*.json")):
            os.remove(p)
            log("removed", p)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("command", choices=["run", "report", "invalidate", "grading"])
    ap.add_argument("--curves", default="mesh3,baseline,adaptive,matched,defaults,scale")
    ap.add_argument("--volumes", default=",".join(VOLUMES))
    ap.add_argument("--data", default=os.path.join(os.path.dirname(ROOT), "shared", "data"))
    ap.add_argument("--generated", default=os.path.join(ROOT, "benchmark", "results", "accuracy", "volumes"),
                    help="directory of the generated volumes (thin_layers, the 512^3 upsample)")
    ap.add_argument("--results", default=os.path.join(ROOT, "benchmark", "results", "accuracy"))
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "lc3-accuracy-work"))
    ap.add_argument("--mesh3-bin")
    ap.add_argument("--baseline-bin")
    ap.add_argument("--cleave3-bin")
    ap.add_argument("--accuracy-bin")
    ap.add_argument("--adaptive-param", default="max-tetrahedra",
                    help="the swept flag of the current cleave3: max-tetrahedra (the budget, the default), "
                         "cell-factor (--cell-size F x voxel) or a flag name such as feature-scale")
    ap.add_argument("--matched-by", choices=["budget", "sweep"], default="budget",
                    help="how the current mesher is matched to Mesh_3's counts: --max-tetrahedra = its count "
                         "(budget), or secant steps on the swept parameter (sweep)")
    ap.add_argument("--adaptive-values", help="comma list, in the order to run (coarse meshes first)")
    ap.add_argument("--adaptive-direction", type=int,
                    help="+1 if tets grow with the parameter (feature-scale), -1 if they shrink (cell-factor)")
    ap.add_argument("--adaptive-extra", default="", help="extra cleave3 flags for the adaptive curve")
    ap.add_argument("--skip-matched", default="")
    ap.add_argument("--build-note", default="", help="stored in each new run: which sources the binaries are")
    ap.add_argument("--scale-volume", default="iso2mesh_brain_aseg_512")
    ap.add_argument("--timeout", type=int, default=5400, help="seconds of wall clock per mesher run")
    ap.add_argument("--mesh3-targets", default="0.2e6,1e6,3e6", help="tet counts of the Mesh_3 meshes")
    ap.add_argument("--doc", default=os.path.join(ROOT, "doc", "benchmarks.md"))
    ap.add_argument("--grading-doc", default=os.path.join(ROOT, "doc", "grading.md"),
                    help="the document whose measured_defaults section `grading` writes")
    ap.add_argument("--fig", default=os.path.join(ROOT, "doc", "fig"))
    ap.add_argument("--command-line", default="scripts/benchmark_accuracy.sh")
    opts = ap.parse_args()
    opts.mesh3_targets = [float(x) for x in opts.mesh3_targets.split(",")]
    if opts.adaptive_values is None:
        opts.adaptive_values = {"cell-factor": ",".join("%g" % f for f in BASELINE_FACTORS),
                                "max-tetrahedra": ADAPTIVE_BUDGETS}.get(opts.adaptive_param,
                                                                        "0.25,0.35,0.5,0.7,1,1.4,2,3,4")
    if opts.adaptive_direction is None:
        opts.adaptive_direction = -1 if opts.adaptive_param in ("cell-factor", "cell-size", "min-cell-size") else 1
    if opts.command == "run":
        cmd_run(opts)
    elif opts.command == "invalidate":
        cmd_invalidate(opts)
    elif opts.command == "grading":
        import accuracy_report  # noqa: E402
        accuracy_report.grading_table(opts, SHARED)
    else:
        import accuracy_report  # noqa: E402 (benchmark/accuracy_report.py)
        accuracy_report.report(opts, load_runs)


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    main()
