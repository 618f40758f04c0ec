#!/usr/bin/env python3
"""Tables and figures of the peer benchmark (issue #6) from the result files
of scripts/benchmark_peers.sh (<case>_<mesher>.txt, "key value" lines).

Writes the CSV, one PNG per case overlaying the meshers' dihedral-angle
histograms (fraction of angles per 1-degree bin, log scale), and the
markdown section between "<!-- BEGIN GENERATED: benchmark_peers -->" and
"<!-- END GENERATED: benchmark_peers -->" of --md (appended if absent).

--kind quality (scripts/benchmark_peers.sh --quality, issue #11): our mesh
before and after the quality pass next to Mesh_3; figures with the
histogram and both tails, tables of the tails and of the FEM CG, in the
section --section (peers_quality). --kind parallel (--parallel, issue #14):
medians of the meshing call's wall seconds, ours and Mesh_3 at 1 and 2
threads, the ratio against the 20x target, in the section parallel_peers.
"""
import argparse
import csv
import glob
import os
import platform

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ORDER = ["cleaving", "cleaving_improved", "tetgen", "mesh3_default", "mesh3_seeded", "mesh3_odt"]
NAMES = {"cleaving": "ours (graded)", "cleaving_improved": "ours + improve_quality", "tetgen": "TetGen on our surface",
         "mesh3_default": "Mesh_3 default", "mesh3_seeded": "Mesh_3 seeded", "mesh3_odt": "Mesh_3 default+ODT"}
COLOURS = {"cleaving": "tab:blue", "cleaving_improved": "black", "tetgen": "tab:green", "mesh3_default": "tab:red",
           "mesh3_seeded": "tab:orange", "mesh3_odt": "tab:purple"}
# Issue #11's targets of the quality pass: every dihedral angle within [10, 165] degrees.
TARGET_MIN, TARGET_MAX = 10.0, 165.0
CASES = ["spheres", "mcx_colin27", "totalseg_torso", "iso2mesh_brain_aseg", "vtk_frog_tissue"]


def read_kv(path):
    r = {}
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line:
                continue
            k, _, v = line.partition(" ")
            r[k] = v
    return r


def f(x, p=2):
    try:
        return ("%." + str(p) + "f") % float(x)
    except (TypeError, ValueError):
        return "-"


def mill(x):
    try:
        return "%.3fM" % (float(x) / 1e6)
    except (TypeError, ValueError):
        return "-"


def replace_section(path, name, section):
    begin, end = "<!-- BEGIN GENERATED: %s -->" % name, "<!-- END GENERATED: %s -->" % name
    text = open(path).read() if os.path.exists(path) else ""
    b = text.find(begin)
    e = text.find(end, b) if b >= 0 else -1
    if b >= 0 and e >= 0:
        text = text[:b + len(begin)] + "\n" + section + "\n" + text[e:]
    else:
        text = text + ("\n" if text else "") + begin + "\n" + section + "\n" + end + "\n"
    with open(path + ".tmp", "w") as fo:
        fo.write(text)
    os.replace(path + ".tmp", path)


def read_histogram(path):
    counts = np.zeros(180)
    with open(path) as fh:
        for h in csv.DictReader(fh):
            counts[int(h["bin_lo_degrees"])] = float(h["count"])
    return counts


def pct(x, p=3):
    try:
        return ("%." + str(p) + "f") % (100.0 * float(x))
    except (TypeError, ValueError):
        return "-"


COLS = ["case", "mesher", "settings", "seconds", "cpu_seconds", "peak_rss_bytes", "vertices", "tets", "dihedral_min",
        "dihedral_max", "pct_lt10", "inverted", "flat", "open_faces", "valid", "max_volume_error",
        "max_volume_error_label", "max_volume_error_nonzero_labels", "labels_checked", "labels_without_tets",
        "total_volume_error", "volume_errors", "fem_unknowns", "fem_dirichlet_nodes", "fem_iterations",
        "fem_relative_residual", "fem_lambda_min", "fem_lambda_max", "fem_condition", "fem_conductance",
        "fem_seconds_solve", "size", "calibration_steps", "calibration_tets", "octree_levels", "pass_seconds",
        "pass_vertices_moved", "pass_flips", "pass_work_limit_reached", "pass_max_relative_volume_change"]


def read_rows(work):
    """The result files <case>_<mesher>.txt of a run, in table order."""
    rows = []
    for path in glob.glob(os.path.join(work, "*.txt")):
        base = os.path.basename(path)[:-4]
        if base.endswith("_calibration"):
            continue
        r = read_kv(path)
        if "case" not in r:
            continue
        r["mesher"] = base[len(r["case"]) + 1:]
        rows.append(r)
    rows.sort(key=lambda r: (CASES.index(r["case"]) if r["case"] in CASES else 99, r["case"],
                             ORDER.index(r["mesher"]) if r["mesher"] in ORDER else 99))
    return rows


def write_csv(path, rows, cols):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w", newline="") as fo:
        w = csv.writer(fo)
        w.writerow(cols)
        for r in rows:
            w.writerow([r.get(c, "") for c in cols])


def run_header(a, what):
    return ("- library sources: commit %s (git archive HEAD), Release; %s; started %s; load average at start %s, "
            "at end %s; %s, %d cores" % (a.commit, what, a.started, a.load_start, a.load_end, platform.machine(),
                                         os.cpu_count()))


def tails(counts):
    """Fractions of all dihedral angles below 10 and 20 and above 160 and 165 degrees (1-degree bins)."""
    total = max(1.0, counts.sum())
    return {"lt10": counts[:10].sum() / total, "lt20": counts[:20].sum() / total,
            "gt160": counts[160:].sum() / total, "gt165": counts[165:].sum() / total,
            "n_lt10": int(counts[:10].sum()), "n_gt165": int(counts[165:].sum())}


def quality_report(a):
    """Issue #11: our mesh before/after improve_quality next to Mesh_3 (default, default+ODT)."""
    rows = read_rows(a.work)
    write_csv(a.out_csv, rows, COLS)
    hist = {}
    for r in rows:
        hp = os.path.join(a.histograms, "%s_%s.csv" % (r["case"], r["mesher"]))
        if os.path.exists(hp):
            hist[(r["case"], r["mesher"])] = read_histogram(hp)
            r.update({"tail_" + k: v for k, v in tails(hist[(r["case"], r["mesher"])]).items()})
    cases = []
    for r in rows:
        if r["case"] not in cases:
            cases.append(r["case"])

    centres = np.arange(180) + 0.5
    for c in cases:
        fig, axes = plt.subplots(1, 3, figsize=(11, 4.4), gridspec_kw={"width_ratios": [2.2, 1, 1]})
        for r in rows:
            counts = hist.get((c, r["mesher"]))
            if r["case"] != c or counts is None:
                continue
            frac = counts / max(1.0, counts.sum())
            colour = COLOURS.get(r["mesher"], "k")
            label = "%s: %s tets [%s, %s]" % (NAMES.get(r["mesher"], r["mesher"]), mill(r.get("tets")),
                                               f(r.get("dihedral_min")), f(r.get("dihedral_max")))
            # "Before" wide and light under the thin "after" curve: where they coincide both show.
            lw, alpha = (2.6, 0.55) if r["mesher"] == "cleaving" else (0.9, 1.0)
            axes[0].step(centres, np.where(frac > 0, frac, np.nan), where="mid", color=colour, linewidth=lw,
                         alpha=alpha, label=label)
            # Tails: fraction of the angles below x (x = 1..30) and above x (x = 150..179).
            lo = np.cumsum(frac)[:30]
            hi = np.cumsum(frac[::-1])[::-1][150:]
            axes[1].step(np.arange(1, 31), np.where(lo > 0, lo, np.nan), where="post", color=colour, linewidth=lw,
                         alpha=alpha)
            axes[2].step(np.arange(150, 180), np.where(hi > 0, hi, np.nan), where="pre", color=colour,
                         linewidth=lw, alpha=alpha)
        axes[0].set_yscale("log")
        axes[0].set_xlim(0, 180)
        axes[0].set_xticks(range(0, 181, 30))
        axes[0].set_xlabel("dihedral angle (degrees, 1-degree bins)")
        axes[0].set_ylabel("fraction of all dihedral angles")
        axes[0].set_title("%s: histogram" % c, fontsize=9)
        for ax, x, title in ((axes[1], TARGET_MIN, "low tail: fraction of angles < x"),
                             (axes[2], TARGET_MAX, "high tail: fraction of angles > x")):
            ax.set_yscale("log")
            ax.axvline(x, color="grey", linestyle="--", linewidth=0.8)
            ax.set_title(title, fontsize=9)
            ax.set_xlabel("x (degrees); dashed: target bound")
        axes[1].set_xlim(0, 30)
        axes[2].set_xlim(150, 180)
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=7.5,
                   title="mesh: tets [min, max dihedral angle]", title_fontsize=7.5)
        fig.tight_layout(rect=(0, 0.17, 1, 1))
        fig.savefig(os.path.join(a.fig, "%s%s.png" % (a.fig_prefix, c)), dpi=90)
        plt.close(fig)

    md = []
    md.append("Generated by `benchmark/peers_report.py --kind quality` from `%s` (do not edit between the markers)."
              % a.command)
    md.append("")
    md.append(run_header(a, "ours: `make_cleaved_mesh_3`, default criteria at the cell size below, threads(1), then "
                            "`improve_quality` with the default `Quality_options` (what `cleave3 --improve` runs) on "
                            "the same mesh; Mesh_3: CGAL 5.5.1, Sequential_tag, calibrated to our tet count"))
    md.append("")
    md.append("#### Dihedral angles: extremes and tails")
    md.append("")
    md.append("Percentages of **all** dihedral angles (six per tet) in the tails, from the 1-degree histograms; "
              "target of the pass: every angle within [%g, %g]." % (TARGET_MIN, TARGET_MAX))
    md.append("")
    md.append("| case | mesh | tets | seconds | dihedral min | dihedral max | within [%g, %g] | %% angles < 10 (count) "
              "| %% < 20 | %% > 160 | %% > 165 (count) | %% tets min < 10 | max volume error, labels != 0 |"
              % (TARGET_MIN, TARGET_MAX))
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        secs = f(r.get("seconds"))
        if r.get("pass_seconds"):
            secs += " (pass %s)" % f(r.get("pass_seconds"))
        try:
            within = "yes" if float(r["dihedral_min"]) >= TARGET_MIN and float(r["dihedral_max"]) <= TARGET_MAX \
                else "no"
        except (KeyError, ValueError):
            within = "-"
        md.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s%% |" % (
            r["case"], NAMES.get(r["mesher"], r["mesher"]), mill(r.get("tets")), secs, f(r.get("dihedral_min")),
            f(r.get("dihedral_max")), within, "%s (%s)" % (pct(r.get("tail_lt10"), 4), r.get("tail_n_lt10", "-")),
            pct(r.get("tail_lt20")), pct(r.get("tail_gt160")),
            "%s (%s)" % (pct(r.get("tail_gt165"), 4), r.get("tail_n_gt165", "-")), f(r.get("pct_lt10"), 4),
            f(100 * float(r.get("max_volume_error_nonzero_labels", "nan")))))
    md.append("")
    md.append("#### FEM on the same meshes: conduction x = min to x = max, Jacobi-PCG to 1e-8")
    md.append("")
    md.append("| case | mesh | unknowns | CG iterations | lambda min / max (Lanczos) | condition estimate | "
              "conductance u'Ku |")
    md.append("|---|---|---|---|---|---|---|")
    for r in rows:
        md.append("| %s | %s | %s | %s | %s / %s | %s | %s |" % (
            r["case"], NAMES.get(r["mesher"], r["mesher"]), r.get("fem_unknowns", "-"), r.get("fem_iterations", "-"),
            r.get("fem_lambda_min", "-"), r.get("fem_lambda_max", "-"), f(r.get("fem_condition"), 0),
            r.get("fem_conductance", "-")))
    md.append("")
    md.append("#### What the pass changed, per case")
    md.append("")
    md.append("| case | min angle before -> after (Mesh_3 default, +ODT) | max angle | % angles < 20 | % angles > 160 "
              "| CG iterations | condition estimate | vertices moved / flips | max material volume change |")
    md.append("|---|---|---|---|---|---|---|---|---|")
    by = {(r["case"], r["mesher"]): r for r in rows}

    def change(c, key, fmt):
        b, i = by.get((c, "cleaving"), {}), by.get((c, "cleaving_improved"), {})
        m = [by.get((c, k), {}).get(key) for k in ("mesh3_default", "mesh3_odt")]
        return "%s -> %s (%s, %s)" % (fmt(b.get(key)), fmt(i.get(key)), fmt(m[0]), fmt(m[1]))

    for c in cases:
        i = by.get((c, "cleaving_improved"), {})
        md.append("| %s | %s | %s | %s | %s | %s | %s | %s / %s | %s%% |" % (
            c, change(c, "dihedral_min", f), change(c, "dihedral_max", f), change(c, "tail_lt20", pct),
            change(c, "tail_gt160", pct), change(c, "fem_iterations", lambda x: x if x else "-"),
            change(c, "fem_condition", lambda x: f(x, 0)), i.get("pass_vertices_moved", "-"),
            i.get("pass_flips", "-"), f(100 * float(i.get("pass_max_relative_volume_change", "nan")), 3)))
    md.append("")

    def ratio(c, key, k0="cleaving", k1="cleaving_improved"):
        try:
            return float(by[(c, k1)][key]) / float(by[(c, k0)][key])
        except (KeyError, ValueError, ZeroDivisionError):
            return float("nan")

    inside = [c for c in cases if by.get((c, "cleaving_improved"), {}).get("dihedral_min") and
              float(by[(c, "cleaving_improved")]["dihedral_min"]) >= TARGET_MIN and
              float(by[(c, "cleaving_improved")]["dihedral_max"]) <= TARGET_MAX]
    md.append("Summary of this run: after the pass every angle is within [%g, %g] on %d of %d cases (%s); "
              "the pass changes the CG iteration count by %s and the condition estimate by %s (after / before - 1, "
              "per case); Mesh_3 default needs %s and Mesh_3 + ODT %s of our iterations before the pass." % (
                  TARGET_MIN, TARGET_MAX, len(inside), len(cases), ", ".join(inside) if inside else "none",
                  ", ".join("%s %+.1f%%" % (c, 100 * (ratio(c, "fem_iterations") - 1)) for c in cases),
                  ", ".join("%s %+.1f%%" % (c, 100 * (ratio(c, "fem_condition") - 1)) for c in cases),
                  ", ".join("%s %.2fx" % (c, ratio(c, "fem_iterations", k1="mesh3_default")) for c in cases),
                  ", ".join("%s %.2fx" % (c, ratio(c, "fem_iterations", k1="mesh3_odt")) for c in cases)))
    md.append("")
    md.append("#### Settings actually used")
    md.append("")
    md.append("| case | mesh | settings |")
    md.append("|---|---|---|")
    for r in rows:
        md.append("| %s | %s | %s |" % (r["case"], NAMES.get(r["mesher"], r["mesher"]), r.get("settings", "-")))
    md.append("")
    for c in cases:
        md.append("![%s](fig/%s%s.png)" % (c, a.fig_prefix, c))
    md.append("")
    replace_section(a.md, a.section or "peers_quality", "\n".join(md))
    print("peers_report.py --kind quality: %d rows, %d figures" % (len(rows), len(cases)))


def parallel_report(a):
    """Issue #14: ours and Mesh_3 default at 1 and 2 threads, medians of the meshing call's wall seconds."""
    TARGET = 20.0
    runs = []
    for path in sorted(glob.glob(os.path.join(a.work, "*.txt"))):
        if path.endswith("_calibration.txt"):
            continue
        r = read_kv(path)
        if "case" in r and "kind" in r and "seconds" in r:
            runs.append(r)
    cols = ["case", "kind", "threads", "repeat", "load_before", "seconds", "cpu_seconds", "tets", "peak_rss_bytes",
            "same_bytes_1_2_threads", "size", "calibration_steps", "calibration_tets", "settings"]
    write_csv(a.out_csv, runs, cols)
    cases = []
    for r in runs:
        if r["case"] not in cases:
            cases.append(r["case"])
    cases.sort(key=lambda c: CASES.index(c) if c in CASES else 99)
    group = {}
    for r in runs:
        group.setdefault((r["case"], r["kind"], r["threads"]), []).append(r)

    def med(rs, key):
        v = [float(r[key]) for r in rs if r.get(key)]
        return float(np.median(v)) if v else float("nan")

    loads = [float(r["load_before"]) for r in runs if r.get("load_before")]
    md = []
    md.append("Generated by `benchmark/peers_report.py --kind parallel` from `%s` (do not edit between the markers)."
              % a.command)
    md.append("")
    md.append(run_header(a, "ours: `make_cleaved_mesh_3` (`peers --mesher cleave`, default criteria, cell size of "
                            "the peer suite) with `threads = 1` and `2`; Mesh_3: CGAL 5.5.1 `make_mesh_3` default "
                            "(perturb + exude) with `Sequential_tag` and with `Parallel_tag` limited to 2 TBB "
                            "threads, at the size calibrated (refinement only, Sequential_tag) to our tet count"))
    md.append("- seconds: wall time of the meshing call only (no file I/O), median of the runs; CPU / wall: user + "
              "system CPU seconds of the process over the call divided by its wall seconds (near 2 when both cores "
              "worked for it)")
    if loads:
        md.append("- 1-minute load average before each run: min %.2f, median %.2f, max %.2f; %d of %d runs started "
                  "above 2 (it includes this benchmark's own previous run: up to 1 after a sequential run, up to 2 "
                  "after a 2-thread one)" % (min(loads), float(np.median(loads)), max(loads),
                                             sum(1 for x in loads if x > 2), len(loads)))
    starved = [r for r in runs if r.get("cpu_seconds") and
               float(r["cpu_seconds"]) < 0.8 * float(r["threads"]) * float(r["seconds"])]
    md.append("- runs that did not get their cores (CPU / wall below 0.8 x threads): %d of %d%s" % (
        len(starved), len(runs), "; **with that many, these are timings of a loaded machine, not a measurement of "
        "parallel speed-up: rerun on a quiet machine**" if 2 * len(starved) > len(runs) else ""))
    md.append("- Mesh_3's perturb and exude run with time limits equal to its refinement time (CGAL's default in "
              "`make_mesh_3`): a faster parallel refinement also shortens them, so the Parallel_tag run can do less "
              "optimisation work (compare the CPU seconds below) and its speed-up over Sequential_tag can exceed "
              "the thread count")
    md.append("")
    md.append("| case | ours tets | Mesh_3 tets seq / par (vs ours) | ours 1 thread s (CPU / wall) | ours 2 threads s "
              "(CPU / wall) | ours speed-up | Mesh_3 seq s (CPU / wall) | Mesh_3 Parallel_tag 2 threads s (CPU / wall) "
              "| Mesh_3 speed-up | "
              "Mesh_3 par 2 / ours 2 | target >= %gx | same bytes 1/2 threads |" % TARGET)
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    verdicts = []
    for c in cases:
        o1, o2 = group.get((c, "cleaving", "1"), []), group.get((c, "cleaving", "2"), [])
        m1, m2 = group.get((c, "mesh3_default", "1"), []), group.get((c, "mesh3_default", "2"), [])
        ours_tets = med(o1, "tets")
        t_o1, t_o2, t_m1, t_m2 = med(o1, "seconds"), med(o2, "seconds"), med(m1, "seconds"), med(m2, "seconds")
        cw = lambda rs: med(rs, "cpu_seconds") / med(rs, "seconds") if rs else float("nan")
        ratio = t_m2 / t_o2
        matched = []
        for rs in (m1, m2):
            dev = max(abs(float(r["tets"]) / ours_tets - 1) for r in rs) if rs else float("nan")
            matched.append(dev)
        match_ok = all(x <= 0.10 for x in matched)
        ok = ratio >= TARGET and match_ok
        verdicts.append((c, ratio, ok, match_ok))
        same = [r.get("same_bytes_1_2_threads") for r in o2]
        md.append("| %s | %s | %s / %s (max deviation %s%% / %s%%%s) | %s (%s) | %s (%s) | %.2fx | %s (%s) | %s (%s) "
                  "| %.2fx | %.1fx | %s | %s |" % (
                      c, mill(ours_tets), mill(med(m1, "tets")), mill(med(m2, "tets")), f(100 * matched[0], 1),
                      f(100 * matched[1], 1), "" if match_ok else ", **not matched within 10%**", f(t_o1, 3),
                      f(cw(o1)), f(t_o2, 3), f(cw(o2)), t_o1 / t_o2, f(t_m1), f(cw(m1)), f(t_m2), f(cw(m2)),
                      t_m1 / t_m2, ratio,
                      "**met**" if ok else "**not met**",
                      "yes (%d runs)" % len(same) if same and all(x == "1" for x in same) else "**no**"))
    md.append("")
    # A bound that does not depend on the load: on a quiet machine a 2-thread call keeps at least one core
    # busy, so its wall time is between CPU / 2 and CPU; the wall ratio Mesh_3 par / ours is therefore at most
    # 2 x (Mesh_3 par CPU / ours 2-thread CPU), whatever the load was during this run (assuming the CPU seconds
    # themselves hardly depend on the load).
    md.append("Load-independent bound: on a quiet machine a 2-thread call keeps at least one core busy (wall between "
              "CPU / 2 and CPU), so the wall ratio Mesh_3 Parallel_tag / ours at 2 threads is at most 2 x the ratio "
              "of their CPU seconds (medians), assuming CPU seconds hardly depend on the load: " + "; ".join(
                  "%s CPU ratio %.1fx, bound %.1fx (%s)" % (
                      c, med(group.get((c, "mesh3_default", "2"), []), "cpu_seconds") /
                      med(group.get((c, "cleaving", "2"), []), "cpu_seconds"),
                      2 * med(group.get((c, "mesh3_default", "2"), []), "cpu_seconds") /
                      med(group.get((c, "cleaving", "2"), []), "cpu_seconds"),
                      "below %gx: not met whatever the load" % TARGET
                      if 2 * med(group.get((c, "mesh3_default", "2"), []), "cpu_seconds") /
                      med(group.get((c, "cleaving", "2"), []), "cpu_seconds") < TARGET else "the run decides")
                  for c in cases) + ".")
    md.append("")
    met = [v for v in verdicts if v[2]]
    md.append("Target of issue #14, \"at least %gx faster than Mesh_3 Parallel_tag at 2 threads, at matched counts\": "
              "**%s** (%s)." % (TARGET, "met on every case" if len(met) == len(verdicts) and verdicts else
                                "met on %d of %d cases" % (len(met), len(verdicts)),
                                "; ".join("%s %.1fx" % (c, ratio) for c, ratio, _, _ in verdicts)))
    md.append("")
    md.append("Every run, in order (wall seconds, CPU seconds, tets, 1-minute load average before the run):")
    md.append("")
    md.append("| case | mesher | threads | runs: seconds | CPU seconds | tets | load before |")
    md.append("|---|---|---|---|---|---|---|")
    for c in cases:
        for kind in ("cleaving", "mesh3_default"):
            for t in ("1", "2"):
                rs = sorted(group.get((c, kind, t), []), key=lambda r: int(r.get("repeat", 0)))
                if not rs:
                    continue
                md.append("| %s | %s | %s | %s | %s | %s | %s |" % (
                    c, "ours" if kind == "cleaving" else "Mesh_3 default" + (" Parallel_tag" if t != "1" else ""), t,
                    ", ".join(f(r["seconds"], 3) for r in rs), ", ".join(f(r.get("cpu_seconds"), 3) for r in rs),
                    ", ".join(r.get("tets", "-") for r in rs),
                    ", ".join(r.get("load_before", "-") for r in rs)))
    md.append("")
    sizes = {}
    for r in runs:
        if r["kind"] == "mesh3_default" and r.get("size"):
            sizes[r["case"]] = (r["size"], r.get("calibration_steps"), r.get("calibration_tets"))
    md.append("Mesh_3 sizes (mm; calibration steps, refinement-only tets): " + "; ".join(
        "%s %s (%s, %s)" % (c, f(v[0], 3), v[1], mill(v[2])) for c, v in sizes.items()) + ".")
    replace_section(a.md, a.section or "parallel_peers", "\n".join(md))
    print("peers_report.py --kind parallel: %d runs, %d cases" % (len(runs), len(cases)))


def main():
    ap = argparse.ArgumentParser()
    for k in ("work", "out-csv", "md", "command", "commit", "started", "load-start", "load-end"):
        ap.add_argument("--" + k, required=True)
    ap.add_argument("--histograms")
    ap.add_argument("--fig")
    ap.add_argument("--kind", default="suite", choices=["suite", "quality", "parallel"])
    ap.add_argument("--fig-prefix", default="peers_")
    ap.add_argument("--section", default="")
    a = ap.parse_args()
    if a.kind == "parallel":
        return parallel_report(a)
    if not a.histograms or not a.fig:
        ap.error("--histograms and --fig are needed")
    if a.kind == "quality":
        return quality_report(a)

    rows = read_rows(a.work)
    write_csv(a.out_csv, rows, COLS)

    # Figures.
    centres = np.arange(180) + 0.5
    cases = []
    for r in rows:
        if r["case"] not in cases:
            cases.append(r["case"])
    for c in cases:
        fig, ax = plt.subplots(figsize=(8, 4.2))
        for r in rows:
            if r["case"] != c:
                continue
            hp = os.path.join(a.histograms, "%s_%s.csv" % (c, r["mesher"]))
            if not os.path.exists(hp):
                continue
            counts = np.zeros(180)
            with open(hp) as fh:
                for h in csv.DictReader(fh):
                    counts[int(h["bin_lo_degrees"])] = float(h["count"])
            frac = counts / max(1.0, counts.sum())
            ax.step(centres, np.where(frac > 0, frac, np.nan), where="mid", color=COLOURS.get(r["mesher"], "k"),
                    linewidth=1.1, label="%s: %s tets [%s, %s]" % (NAMES.get(r["mesher"], r["mesher"]),
                                                                   mill(r.get("tets")), f(r.get("dihedral_min")),
                                                                   f(r.get("dihedral_max"))))
        ax.set_yscale("log")
        ax.set_xlim(0, 180)
        ax.set_xticks(range(0, 181, 15))
        ax.set_xlabel("dihedral angle (degrees, 1-degree bins, same formula for every mesh)")
        ax.set_ylabel("fraction of all dihedral angles")
        ax.set_title("%s: dihedral angles per mesher (legend: tets [min, max])" % c, fontsize=10)
        ax.legend(fontsize=7, loc="lower center")
        fig.tight_layout()
        fig.savefig(os.path.join(a.fig, "peers_%s.png" % c), dpi=110)
        plt.close(fig)

    # Markdown.
    md = []
    md.append("Generated by `benchmark/peers_report.py` from `%s` (do not edit between the markers)." % a.command)
    md.append("")
    md.append("- library sources: commit %s (git archive HEAD), Release; peers: CGAL 5.5.1 Mesh_3 "
              "(Sequential_tag), TetGen 1.5 (libtet1.5-dev); started %s; load average at start %s, at end %s; "
              "%s, %d cores" % (a.commit, a.started, a.load_start, a.load_end, platform.machine(), os.cpu_count()))
    md.append("")
    md.append("### Size, time, memory, quality, volumes")
    md.append("")
    md.append("| case | mesher | vertices | tets | seconds | peak RSS MB | dihedral min | dihedral max | "
              "% tets min < 10 | inverted / flat / open faces | max volume error vs image (label) | "
              "max error, labels != 0 | labels without tets |")
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        md.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s / %s / %s | %s%% (%s) | %s%% | %s |" % (
            r["case"], NAMES.get(r["mesher"], r["mesher"]), mill(r.get("vertices")), mill(r.get("tets")),
            f(r.get("seconds")), f(float(r.get("peak_rss_bytes", "nan")) / 1e6, 0), f(r.get("dihedral_min")),
            f(r.get("dihedral_max")), f(r.get("pct_lt10"), 3), r.get("inverted", "-"), r.get("flat", "-"),
            r.get("open_faces", "-"), f(100 * float(r.get("max_volume_error", "nan"))),
            r.get("max_volume_error_label", "-"), f(100 * float(r.get("max_volume_error_nonzero_labels", "nan"))),
            r.get("labels_without_tets", "-")))
    md.append("")
    md.append("### FEM: conduction between the box faces x = min and x = max, Jacobi-PCG to 1e-8")
    md.append("")
    md.append("| case | mesher | unknowns | Dirichlet nodes | CG iterations | lambda min / max (Lanczos) | "
              "condition estimate | conductance u'Ku | solve s |")
    md.append("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        md.append("| %s | %s | %s | %s | %s | %s / %s | %s | %s | %s |" % (
            r["case"], NAMES.get(r["mesher"], r["mesher"]), r.get("fem_unknowns", "-"),
            r.get("fem_dirichlet_nodes", "-"), r.get("fem_iterations", "-"), r.get("fem_lambda_min", "-"),
            r.get("fem_lambda_max", "-"), f(r.get("fem_condition"), 0), r.get("fem_conductance", "-"),
            f(r.get("fem_seconds_solve"))))
    md.append("")
    md.append("### Settings actually used (calibration)")
    md.append("")
    md.append("| case | mesher | settings | calibration steps (refinement-only tets at the chosen size) |")
    md.append("|---|---|---|---|")
    for r in rows:
        cal = ""
        if r.get("calibration_steps"):
            cal = "%s (%s)" % (r["calibration_steps"], mill(r.get("calibration_tets")))
        md.append("| %s | %s | %s | %s |" % (r["case"], NAMES.get(r["mesher"], r["mesher"]),
                                             r.get("settings", "-"), cal or "-"))
    md.append("")
    for c in cases:
        md.append("![%s](fig/peers_%s.png)" % (c, c))
    md.append("")
    section = "\n".join(md)

    replace_section(a.md, a.section or "benchmark_peers", section)
    print("peers_report.py: %d rows, %d figures" % (len(rows), len(cases)))


if __name__ == "__main__":
    main()
