# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Tables, curves and target verdicts of the accuracy-against-size benchmark
(issue #9) from the cached runs of benchmark/accuracy_vs_size.py. Writes the
section between the "accuracy_vs_size" markers of doc/benchmarks.md and
doc/fig/accuracy_<volume>.png. Never meshes anything."""

import glob
import math
import os
import re
import subprocess

BEGIN = "<!-- BEGIN GENERATED: accuracy_vs_size -->"
END = "<!-- END GENERATED: accuracy_vs_size -->"
CURVE_NAMES = {
    "mesh3": "Mesh_3 default",
    "baseline": "today (graded release)",
    "baseline_matched": "today, matched to Mesh_3",
    "adaptive": "adaptive (current)",
    "adaptive_matched": "adaptive, matched to Mesh_3",
    "defaults": "current defaults",
    "scale": "current defaults",
}
STYLE = {"mesh3": ("tab:red", "s"), "baseline": ("tab:gray", "o"), "adaptive": ("tab:blue", "^"),
         "defaults": ("black", "*")}


def ok(r):
    return r is not None and "failed" not in r


def mb(b):
    return "%.0f" % (b / 2 ** 20) if b else "-"


def fmt_tets(n):
    return "%.2fM" % (n / 1e6) if n >= 1e5 else "%.0fk" % (n / 1e3)


def lost_of(r):
    return r["accuracy"]["labels_lost"]


def param_text(r):
    if r["curve"] in ("defaults", "scale"):
        return "defaults"
    if r["param"] == "max_tetrahedra":
        return "--max-tetrahedra %d" % r["value"]
    names = {"size": "s=%g mm", "cell_factor": "cell %gx voxel"}
    return names.get(r["param"], r["param"].replace("_", "-") + " %g") % r["value"]


def row(r):
    a = r["accuracy"]
    lost = lost_of(r)
    return "| %s | %s | %s | %.1f (%s) | %s | %.3f (%s) | %.3f | %.1f%% (%s) | %s | %.2f / %.1f |" % (
        CURVE_NAMES.get(r["curve"], r["curve"]), param_text(r), fmt_tets(r["tets"]), r["seconds"], sec(cpu_seconds(r)),
        mb(r["peak_rss_bytes"]), a["min_dice"], a["min_dice_label"], a["mean_dice"], 100 * a["max_volume_error"],
        a["max_volume_error_label"], ",".join(str(x) for x in lost) if lost else "0", a["dihedral_min"],
        a["dihedral_max"])


HEADER = ("| mesher | parameter | tets | seconds wall (CPU-equivalent) | peak RSS MB | min Dice (label) | mean Dice | "
          "max volume error (label) | labels lost | dihedral min / max |\n|---|---|---|---|---|---|---|---|---|---|")


def interp(points, tets):
    """Min Dice of a curve at a tet count, linear in log(tets) between its runs; None outside."""
    pts = sorted((p["tets"], p["accuracy"]["min_dice"]) for p in points)
    for (n0, d0), (n1, d1) in zip(pts, pts[1:]):
        if n0 <= tets <= n1 and n1 > n0:
            t = math.log(tets / n0) / math.log(n1 / n0)
            return d0 + t * (d1 - d0)
    for n, d in pts:
        if n == tets:
            return d
    return None


def cpu_seconds(r):
    """The mesher's seconds scaled by the process's CPU share (its wall seconds under no load); None
    for a run recorded without the process's CPU time."""
    if r.get("process_cpu_seconds") and r.get("process_wall_seconds"):
        return r["seconds"] * min(1.0, r["process_cpu_seconds"] / r["process_wall_seconds"])
    return None


def sec(x):
    return "-" if x is None else ("%.2f" % x if x < 10 else "%.1f" % x)


def dihedral_range(r):
    a = r["accuracy"]
    return "%.2f-%.2f" % (a["dihedral_min"], a["dihedral_max"]) if "dihedral_min" in a else "-"


def nearest(pool, target, tol=0.10):
    c = [r for r in pool if abs(r["tets"] / target - 1) <= tol]
    return min(c, key=lambda r: abs(r["tets"] / target - 1)) if c else None


def plot(volume, runs, fig_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, key, title in ((axes[0], "min_dice", "min Dice (labels >= 1000 voxels)"),
                           (axes[1], "mean_dice", "mean Dice (labels >= 1000 voxels)")):
        for curve in ("mesh3", "baseline", "adaptive", "defaults"):
            pts = [r for r in runs if r["curve"] in (curve, curve + "_matched")]
            if not pts:
                continue
            pts.sort(key=lambda r: r["tets"])
            color, marker = STYLE[curve]
            ax.plot([r["tets"] for r in pts], [r["accuracy"][key] for r in pts],
                    linestyle="none" if curve == "defaults" else "-", marker=marker, color=color,
                    markersize=11 if curve == "defaults" else 5, label=CURVE_NAMES[curve])
        ax.set_xscale("log")
        ax.set_xlabel("tetrahedra")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        for t in (0.2e6, 1e6, 3e6):
            ax.axvline(t, color="k", alpha=0.15, linewidth=0.8)
    axes[0].legend(loc="lower right", fontsize=8)
    fig.suptitle(volume)
    fig.tight_layout()
    os.makedirs(fig_dir, exist_ok=True)
    path = os.path.join(fig_dir, "accuracy_%s.png" % volume)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def verdict(flag, complete=True, note=""):
    """flag: all measured cases pass (True), some fail (False), none measured (None). A pass on an
    incomplete set of cases is not a pass."""
    if flag is False:
        return "**not met**" + note
    if flag is None:
        return "**not measured**" + note
    return "**met**" + note if complete else "**not established** (passes on the cases measured, but not all " \
                                             "cases were measured)" + note


def combine(flags):
    """(all-pass-or-None, complete) of a list of True/False/None."""
    measured = [f for f in flags if f is not None]
    if not measured:
        return None, False
    return (False if not all(measured) else True), len(measured) == len(flags)


def targets(opts, by_volume, defaults, scale):
    out = ["### Targets of issue #9", ""]
    volumes = list(by_volume)

    # 1. Accuracy at equal size.
    lines, flags = [], []
    for v in volumes:
        runs = by_volume[v]
        adaptive = [r for r in runs if r["curve"] in ("adaptive", "adaptive_matched")]
        for m in sorted((r for r in runs if r["curve"] == "mesh3"), key=lambda r: r["tets"]):
            a = nearest(adaptive, m["tets"])
            if a is None:
                lines.append("| %s | %s | %.3f | - (no adaptive mesh within 10%%) | - | - | %s / - |" % (
                    v, fmt_tets(m["tets"]), m["accuracy"]["min_dice"], dihedral_range(m)))
                flags.append(None)
                continue
            kept_by_m3 = set(lost_of(a)) - set(lost_of(m))
            good = a["accuracy"]["min_dice"] > m["accuracy"]["min_dice"] and not kept_by_m3
            flags.append(good)
            lines.append("| %s | %s | %.3f | %.3f (%s, %+.1f%% tets) | %s | %s | %s / %s |" % (
                v, fmt_tets(m["tets"]), m["accuracy"]["min_dice"], a["accuracy"]["min_dice"], fmt_tets(a["tets"]),
                100 * (a["tets"] / m["tets"] - 1), ",".join(map(str, sorted(kept_by_m3))) or "none",
                "yes" if good else "no", dihedral_range(m), dihedral_range(a)))
    expected = len(volumes) * 3
    flags += [None] * max(0, expected - len(flags))  # Mesh_3 meshes not made count as unmeasured cases
    overall, complete = combine(flags)
    out += ["1. **Accuracy at equal size** (adaptive min Dice above Mesh_3 default's at a tet count within 10%%, "
            "no label lost that Mesh_3 keeps; 3 sizes x %d volumes): %s" % (len(volumes), verdict(overall, complete)),
            "",
            "The last column is each mesh's dihedral range in degrees (the quality target is [4, 172]): where Mesh_3 "
            "keeps a layer thinner than its elements, it does so with flat tetrahedra that the angle bound rules out "
            "for ours.", "",
            "| volume | Mesh_3 tets | Mesh_3 min Dice | adaptive min Dice (tets, difference) | labels lost by us, kept by "
            "Mesh_3 | better | dihedral min-max, Mesh_3 / ours |", "|---|---|---|---|---|---|---|"] + lines + [""]

    # 2. Better than today at every size.
    lines, flags = [], []
    for v in volumes:
        runs = by_volume[v]
        base = [r for r in runs if r["curve"] in ("baseline", "baseline_matched")]
        for a in sorted((r for r in runs if r["curve"] in ("adaptive", "adaptive_matched")), key=lambda r: r["tets"]):
            b = interp(base, a["tets"])
            if b is None:
                continue
            good = a["accuracy"]["min_dice"] > b
            flags.append(good)
            lines.append("| %s | %s | %.3f | %.3f | %s |" % (v, fmt_tets(a["tets"]), a["accuracy"]["min_dice"], b,
                                                           "yes" if good else "no"))
    covered = {l.split(" | ")[0] for l in lines}
    overall, complete = combine(flags + [None] * len([v for v in volumes if "| " + v not in covered]))
    out += ["2. **Better than today at every size** (adaptive min Dice above today's graded release at the same "
            "tet count; today's value interpolated in log(tets) between its runs; every volume): %s" % verdict(overall, complete),
            "",
            "| volume | adaptive tets | adaptive min Dice | today's min Dice at that count | better |",
            "|---|---|---|---|---|"] + lines + [""]

    # 3. FEM-sized defaults and 6. quality at defaults.
    lines, f3, f6 = [], [], []
    for r in sorted(defaults, key=lambda r: r["volume"]):
        a = r["accuracy"]
        small = r["tets"] <= 3e6
        angles = a["dihedral_min"] >= 4 and a["dihedral_max"] <= 172 and a["inverted_tetrahedra"] == 0 and \
            a["flat_tetrahedra"] == 0
        f3.append(small)
        f6.append(angles)
        lines.append("| %s | %s | %.1f | %s | %.3f (%s) | %.2f / %.1f | %d / %d | %s | %s |" % (
            r["volume"], fmt_tets(r["tets"]), r["seconds"], mb(r["peak_rss_bytes"]), a["min_dice"],
            a["min_dice_label"], a["dihedral_min"], a["dihedral_max"], a["inverted_tetrahedra"],
            a["flat_tetrahedra"], "yes" if small else "no", "yes" if angles else "no"))
    from accuracy_vs_size import SHARED
    missing = [v for v in SHARED if v not in {r["volume"] for r in defaults}]
    note = " (not run: %s)" % ", ".join(missing) if missing else ""
    o3, c3 = combine(f3 + [None] * len(missing))
    o6, c6 = combine(f6 + [None] * len(missing))
    out += ["3. **FEM-sized defaults** (at most 3M tets at the default settings on every shared volume): %s" %
            verdict(o3, c3, note),
            "6. **Quality at defaults** (0 inverted or flat, dihedral angles within [4, 172], every shared volume): %s"
            % verdict(o6, c6, note), "",
            "| volume | default tets | seconds | peak RSS MB | min Dice (label) | dihedral min / max | "
            "inverted / flat | <= 3M | in [4, 172] |", "|---|---|---|---|---|---|---|---|---|"] + lines + [""]

    # 4. Cost at matched counts. The machine is shared: wall clock carries the others' load, so the
    # verdict uses CPU-equivalent seconds = the mesher's wall seconds x (process CPU / process wall).
    lines, flags = [], []
    for v in volumes:
        runs = by_volume[v]
        adaptive = [r for r in runs if r["curve"] in ("adaptive", "adaptive_matched")]
        for m in sorted((r for r in runs if r["curve"] == "mesh3"), key=lambda r: r["tets"]):
            a = nearest(adaptive, m["tets"])
            if a is None:
                continue
            speed_wall = m["seconds"] / a["seconds"]
            if cpu_seconds(m) is None or cpu_seconds(a) is None:
                speed = speed_wall  # a run without the process's CPU time: wall clock only
            else:
                speed = cpu_seconds(m) / cpu_seconds(a)
            mem = a["peak_rss_bytes"] / m["peak_rss_bytes"]
            good = speed >= 20 and mem <= 1 / 3
            flags.append(good)
            lines.append("| %s | %s / %s | %s / %s | %.1fx | %.1f / %.2f | %.1fx | %s / %s | %.2f | %s |" % (
                v, fmt_tets(m["tets"]), fmt_tets(a["tets"]), sec(cpu_seconds(m)), sec(cpu_seconds(a)), speed,
                m["seconds"],
                a["seconds"], speed_wall, mb(m["peak_rss_bytes"]), mb(a["peak_rss_bytes"]), mem,
                "yes" if good else "no"))
    o4, c4 = combine(flags + [None] * max(0, len(volumes) * 3 - len(flags)))
    out += ["4. **Cost** (at least 20x faster than Mesh_3 default and at most 1/3 of its peak memory at matched "
            "counts, single-threaded, the whole meshing call; speed-up from CPU-equivalent seconds, from wall "
            "seconds where a run has no CPU time): %s" % verdict(o4, c4), "",
            "| volume | tets Mesh_3 / ours | CPU-equivalent s Mesh_3 / ours | speed-up | wall s Mesh_3 / ours | "
            "wall speed-up | peak MB Mesh_3 / ours | memory ratio | met |",
            "|---|---|---|---|---|---|---|---|---|"] + lines + [""]

    # 5. Scale.
    if scale:
        r = scale[0]
        good = r["peak_rss_bytes"] <= 8e9 and r["seconds"] <= 180
        out += ["5. **Scale** (512^3 brain_aseg upsample at defaults within 8 GB and 3 minutes): %s: %s tets, "
                "%.1f s meshing (%.1f s for the whole process), peak RSS %s MB, min Dice %.3f, dihedral %.2f / %.1f."
                % (verdict(good), fmt_tets(r["tets"]), r["seconds"], r["process_wall_seconds"],
                   mb(r["peak_rss_bytes"]), r["accuracy"]["min_dice"], r["accuracy"]["dihedral_min"],
                   r["accuracy"]["dihedral_max"]), ""]
    else:
        out += ["5. **Scale** (512^3 at defaults within 8 GB and 3 minutes): %s (no run)." % verdict(None), ""]
    return out


def budget_anomalies(runs):
    """The current mesher's runs with a tetrahedron budget (--max-tetrahedra, or the default 2M) whose mesh
    has fewer than half the budget's tetrahedra or lost a label of at least 1000 voxels: the budget search
    went wrong there (an interface floor larger than the volume means no interface was refined)."""
    out = []
    for r in sorted(runs, key=lambda r: (r["volume"], r["tets"])):
        if r["curve"] not in ("adaptive", "adaptive_matched", "defaults", "scale"):
            continue
        budget = r["value"] if r.get("param") == "max_tetrahedra" else 2e6 if r["curve"] in ("defaults", "scale") \
            else None
        if budget is None:
            continue
        big_lost = [l["label"] for l in r["accuracy"].get("labels", []) if l["voxels"] >= 1000 and l["tetrahedra"] == 0]
        if r["tets"] >= 0.5 * budget and not big_lost:
            continue
        floor = r.get("interface_floor")
        out.append("| %s | %s | %d | %d (%.2f) | %s | %s | %s | %.1f |" % (
            r["volume"], CURVE_NAMES.get(r["curve"], r["curve"]), budget, r["tets"], r["tets"] / budget,
            "%.4g" % floor if floor is not None else "-", ",".join(map(str, lost_of(r))) or "0",
            ",".join(map(str, big_lost)) or "0", r["seconds"]))
    if not out:
        return []
    return ["### Budget runs that went wrong", "",
            "Runs of the current mesher whose mesh has fewer than half the tetrahedra of its budget "
            "(`--max-tetrahedra`, 2M at the defaults) or lost a label of at least 1000 voxels; "
            "`interface_floor` is the smallest interface cell the budget search chose (`cleave3 --report`; "
            "larger than the volume: no interface refined). Reported to the mesher's owner, not worked around.",
            "", "| volume | curve | budget | tets (fraction of the budget) | interface floor | labels lost | "
            "of them >= 1000 voxels | seconds |", "|---|---|---|---|---|---|---|---|"] + out + [""]


def git(*args):
    try:
        return subprocess.run(["git"] + list(args), stdout=subprocess.PIPE, text=True, check=True,
                              cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__)))).stdout.strip()
    except Exception:
        return "?"


def report(opts, load_runs):
    import glob
    import json
    runs, failed = [], []
    for p in sorted(glob.glob(os.path.join(opts.results, "runs", "*.json"))):
        with open(p) as f:
            r = json.load(f)
        (runs if ok(r) else failed).append(r)
    by_volume = {}
    for r in runs:
        if r["curve"] in ("defaults", "scale"):
            continue
        by_volume.setdefault(r["volume"], []).append(r)
    for r in runs:
        if r["curve"] == "defaults" and r["volume"] in by_volume:
            by_volume[r["volume"]].append(r)
    order = [v for v in ("mcx_colin27", "mcx_usc195_head", "iso2mesh_brain_aseg", "totalseg_torso",
                         "vtk_frog_tissue", "thin_layers") if v in by_volume]
    order += sorted(v for v in by_volume if v not in order)
    by_volume = {v: by_volume[v] for v in order}
    defaults = [r for r in runs if r["curve"] == "defaults"]
    scale = [r for r in runs if r["curve"] == "scale"]
    dates = sorted(r["date"] for r in runs if "date" in r)

    md = [BEGIN, "Generated by `benchmark/accuracy_vs_size.py report` from the cached runs in "
          "`benchmark/results/accuracy/runs/` (do not edit between the markers; rerun `%s`)." % opts.command_line, ""]
    if dates:
        md += ["- runs from %s to %s; every mesher single-threaded, under `nice -n 10` on the shared 2-core machine "
               "(each run's load average is in its JSON file)" % (dates[0], dates[-1])]
    commands = {}
    for r in runs:
        commands.setdefault(r["curve"].replace("_matched", ""), r.get("command", ""))
    builds = {}
    for r in runs:
        if r.get("build"):
            builds.setdefault(r["curve"].replace("_matched", ""), set()).add(r["build"])
    for c, cmd in sorted(commands.items()):
        md.append("- %s, e.g.: `%s`%s" % (CURVE_NAMES.get(c, c), re.sub(r"/tmp/[^ ]*/", "", cmd),
                                          " (%s)" % "; ".join(sorted(builds[c])) if c in builds else ""))
    md += ["- measured by `benchmark/mesh_accuracy` (`CGAL::Lattice_cleaving_3::label_accuracy`): min and mean "
           "Dice over labels of at least 1000 voxels (label 0 included), voxels sampled at their 8 octant centres; "
           "volume error = |mesh - voxel volume| / voxel volume, largest over those labels; labels lost = image "
           "labels without a tetrahedron (any size); seconds and peak RSS: the meshing call as reported by the "
           "mesher (Mesh_3: `make_mesh_3`; ours: `meshing_seconds` and `peak_rss_bytes` of `cleave3 --report`)", ""]
    if failed:
        md += ["Runs that failed or timed out: " + "; ".join(
            "%s %s %s=%s (%s)" % (r["curve"], r["volume"], r["param"], r["value"], r["failed"]) for r in failed), ""]
    md += budget_anomalies(runs)
    md += targets(opts, by_volume, defaults, scale)
    md += ["### Curves and tables per volume", ""]
    for v, rs in by_volume.items():
        path = plot(v, rs, opts.fig)
        md += ["#### %s" % v, "", "![%s](fig/%s)" % (v, os.path.basename(path)), "", HEADER]
        key = {"mesh3": 0, "baseline": 1, "baseline_matched": 1, "adaptive": 2, "adaptive_matched": 2, "defaults": 3}
        for r in sorted(rs, key=lambda r: (key.get(r["curve"], 9), r["tets"])):
            md.append(row(r))
        md.append("")
    md.append(END)

    with open(opts.doc) as f:
        doc = f.read()
    text = "\n".join(md)
    doc = indicator_section(doc)
    if BEGIN in doc and END in doc:
        doc = doc[:doc.index(BEGIN)] + text + doc[doc.index(END) + len(END):]
    else:
        doc = doc.rstrip("\n") + "\n\n## Accuracy against size (issue #9)\n\n" + text + "\n"
    with open(opts.doc, "w") as f:
        f.write(doc)


IND_BEGIN = "<!-- BEGIN GENERATED: indicator_accuracy -->"
IND_END = "<!-- END GENERATED: indicator_accuracy -->"


def indicator_section(doc):
    """Issue #10's columns: old and new label-image indicators side by side, as measured by the
    faithful-indicator work (benchmark/results/indicators/*.csv, tables by
    benchmark/indicator_accuracy_table.py). Left alone when those files are not there."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    script = os.path.join(root, "benchmark", "indicator_accuracy_table.py")
    csvs = sorted(glob.glob(os.path.join(root, "benchmark", "results", "indicators", "*.csv")))
    if not os.path.exists(script) or not csvs:
        return doc
    parts = [IND_BEGIN, "Generated by `benchmark/indicator_accuracy_table.py --compact` from "
             "`benchmark/results/indicators/` (issue #10; do not edit between the markers).", ""]
    for c in csvs:
        from accuracy_vs_size import SHARED
        expect = ["--expect", ",".join(SHARED)] if "shared" in os.path.basename(c) else []
        txt = c[:-len(".csv")] + ".txt"
        if "shared" in os.path.basename(c) and os.path.exists(txt):
            expect += ["--runs", os.path.relpath(txt, root)]  # labelling time, peak memory, failed runs
        out = subprocess.run(["/usr/bin/python3", script, c, "--compact"] + expect, stdout=subprocess.PIPE, text=True,
                             cwd=root)
        if out.returncode == 0:
            parts += ["#### `%s`" % os.path.relpath(c, root), "", out.stdout.strip(), ""]
    parts.append(IND_END)
    text = "\n".join(parts)
    if IND_BEGIN in doc and IND_END in doc:
        return doc[:doc.index(IND_BEGIN)] + text + doc[doc.index(IND_END) + len(IND_END):]
    return doc.rstrip("\n") + "\n\n## Label-image indicators, old and new (issue #10)\n\n" + text + "\n"


GRADING_BEGIN = "<!-- BEGIN GENERATED: measured_defaults -->"
GRADING_END = "<!-- END GENERATED: measured_defaults -->"


def grading_table(opts, shared):
    """doc/grading.md's table of the default meshes: one row per shared label volume from the cached
    "defaults" runs (`cleave3 VOLUME -o out.mesh --threads 1`, plus --report and -q, which do not change
    the mesh), measured by benchmark/mesh_accuracy. Written between the measured_defaults markers of
    opts.grading_doc. Never meshes anything."""
    import json
    runs = {}
    for p in sorted(glob.glob(os.path.join(opts.results, "runs", "defaults__*.json"))):
        with open(p) as f:
            r = json.load(f)
        if r.get("curve") == "defaults":
            runs[r["volume"]] = r
    done = [runs[v] for v in shared if v in runs and ok(runs[v])]
    md = [GRADING_BEGIN, "Generated by `scripts/adaptive_quality.sh defaults` from the cached runs "
          "`benchmark/results/accuracy/runs/defaults__*.json` (do not edit between the markers).", ""]
    if done:
        dates = sorted(r["date"] for r in done if "date" in r)
        loads = sorted(float(x) for r in done for x in (r.get("load_start", [None])[:1] + r.get("load_end", [None])[:1])
                       if x is not None)
        hashes = sorted({m for r in done for m in re.findall(r"cleave3 and mesh_accuracy: ([0-9a-f]+)", r.get("build", ""))})
        trees = {(git("rev-parse", h + ":include"), git("rev-parse", h + ":tools")) for h in hashes}
        builds = ["cleave3 and mesh_accuracy built from commit%s %s (git archive%s)" % (
            "s" if len(hashes) > 1 else "", ", ".join(h[:7] for h in hashes),
            "; the same include/ and tools/ trees" if len(hashes) > 1 and len(trees) == 1 else "")]
        md += ["Measured at the default settings (`cleave3 VOLUME.nrrd -o out.mesh --threads 1`: faithful "
               "indicators, budget 2,000,000), %s to %s, %s; Dice and volume error by "
               "`benchmark/mesh_accuracy` (octant sampling, labels of at least 1000 voxels); seconds and peak "
               "memory of the whole meshing call (`meshing_seconds`, `peak_rss_bytes` of `--report`), under "
               "`nice -n 10` on the 2-core machine shared with other builds (load average %.1f-%.1f):" % (
                   dates[0] if dates else "?", dates[-1] if dates else "?", "; ".join(b for b in builds if b) or "?",
                   loads[0] if loads else float("nan"), loads[-1] if loads else float("nan")), ""]
    md += ["| volume | tetrahedra | min Dice (label) | mean Dice | largest volume error (label) | labels lost | "
           "dihedral min / max | inverted / flat | seconds | peak MB |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    missing, failed = [], []
    for v in shared:
        r = runs.get(v)
        if r is None:
            missing.append(v)
            continue
        if not ok(r):
            failed.append("%s (%s)" % (v, r["failed"]))
            continue
        a = r["accuracy"]
        lost = lost_of(r)
        md.append("| %s | %d | %.3f (%s) | %.3f | %.1f%% (%s) | %s | %.2f / %.2f | %d / %d | %.1f | %s |" % (
            v, r["tets"], a["min_dice"], a["min_dice_label"], a["mean_dice"], 100 * a["max_volume_error"],
            a["max_volume_error_label"], ",".join(map(str, lost)) if lost else "0", a["dihedral_min"],
            a["dihedral_max"], a["inverted_tetrahedra"], a["flat_tetrahedra"], r["seconds"], mb(r["peak_rss_bytes"])))
    md.append("")
    big = [r for r in done if r["tets"] > 3e6]
    bad = [r for r in done if not (r["accuracy"]["dihedral_min"] >= 4 and r["accuracy"]["dihedral_max"] <= 172 and
                                   r["accuracy"]["inverted_tetrahedra"] == 0 and r["accuracy"]["flat_tetrahedra"] == 0)]
    incomplete = missing or failed
    md.append("- at most 3M tetrahedra (issue 9, FEM-sized defaults): %s" % (
        "**not met** (%s)" % ", ".join("%s %d" % (r["volume"], r["tets"]) for r in big) if big else
        ("**not established** (met on the %d volumes measured)" % len(done) if incomplete else
         "**met** (largest: %s, %d)" % (max(done, key=lambda r: r["tets"])["volume"],
                                        max(r["tets"] for r in done)) if done else "**not measured**")))
    md.append("- dihedral angles within [4, 172] degrees, 0 inverted or flat (issue 9, quality at defaults): %s" % (
        "**not met** (%s)" % ", ".join("%s %.2f / %.2f" % (r["volume"], r["accuracy"]["dihedral_min"],
                                                        r["accuracy"]["dihedral_max"]) for r in bad) if bad else
        ("**not established** (met on the %d volumes measured)" % len(done) if incomplete else
         "**met**" if done else "**not measured**")))
    if missing:
        md.append("- not measured: %s" % ", ".join(missing))
    if failed:
        md.append("- failed: %s" % "; ".join(failed))
    md.append(GRADING_END)
    text = "\n".join(md)
    with open(opts.grading_doc) as f:
        doc = f.read()
    if GRADING_BEGIN in doc and GRADING_END in doc:
        doc = doc[:doc.index(GRADING_BEGIN)] + text + doc[doc.index(GRADING_END) + len(GRADING_END):]
    else:
        doc = doc.rstrip("\n") + "\n\n" + text + "\n"
    with open(opts.grading_doc, "w") as f:
        f.write(doc)
