"""Benchmark 'cost': the performance targets of the project, measured on the
30-disk compaction (prm/compaction.prm) at the paper's settings
(Time step 1e-7 s, eps1 = 1e-1, eps2 = 1e-3), one core:

 (i)   seconds per time step per degree of freedom, against the target
       2.5e-6 s, issue 21's 1.0e-6 s and the paper's 2.5e-5 s, with the split between the phases
       of a step from the TimerOutput table, for each 'Solver/Tangent
       update' in MODES (Newton's method, and the tangent kept while it
       holds);
 (ii)  cost per step against the number of material points at 1x, 4x and
       16x, for each mode: the same scene with the cell size halved each time (2x2 points
       per cell, so the points and the nodes both grow 4x), the slope of
       log(cost) against log(points) fitted by least squares, target <= 1.15;
 (iii) the background grid's extent doubled in each direction around the
       same bodies (Grid/Lower corner, Upper corner moved out by whole
       cells, so that the cells the bodies see are the same): the cost per
       step must change by less than 10%.

The cost of a step is the time of the timer sections 1-5 of mpmcd
(transfer to grid, contact detection, assembly and factorisation, linear
solve, contact compliance, contact solve, transfer to points) over the steps
of the run: the setup before the first step and the output (section 6) are
left out. The machine (two cores) may be busy with other work, which
inflates a timing: each timing is repeated (the repetitions of different
settings interleaved) and the median repetition kept; each run's load
average at its start and the share of its wall time it had the CPU (CPU
time of the process over its wall time) are recorded.
"""

import glob
import math
import os
import re

import numpy as np

import benchlib as bl
from benchlib import fmt, pct, seconds

NAME = "cost"
SCENE = "prm/compaction.prm"
R_MEAN = 5e-4
H0 = 1e-4                        # the scene's cell size
LOWER = (-3e-4, -3e-4)           # the scene's grid
UPPER = (5.3e-3, 6.6e-3)
PAPER = [("Time/Time step", "1e-7"),
         ("Solver/Displacement tolerance", "1e-1"),
         ("Solver/Energy tolerance", "1e-3")]
TARGET_PER_DOF = 2.5e-6
TARGET_PER_DOF_21 = 1.0e-6      # issue 21's target (with 'when needed')
PAPER_PER_DOF = 2.5e-5
PAPER_NEWTON = 7
TARGET_SLOPE = 1.15
TARGET_EXTENT = 0.10
# 'Solver/Tangent update' of (i) and (ii); (iii) runs the first
MODES = ["every iteration", "when needed"]

STEPS_I = 40           # (i): a run of 40 steps
REPEAT = 5             # repetitions of (i) and (iii)
REPEAT_II = 3          # repetitions of (ii)
SCALING = [1e-4, 5e-5, 2.5e-5]   # (ii): 1x, 4x, 16x points
STEPS_II = 10
EXTENTS = [1, 2, 4]    # (iii): grid extent factors per direction (target: 2)
STEPS_III = 20
QUICK = {"STEPS_I": 5, "REPEAT": 1, "REPEAT_II": 1, "SCALING": [2e-4, 1e-4],
         "STEPS_II": 3,
         "EXTENTS": [1, 2], "STEPS_III": 5}

CSV_COLUMNS = ["group", "cell_size", "extent", "repeat", "dt", "status",
               "message", "wall_s", "cpu_s", "steps", "newton_mean", "newton_max",
               "sweeps_mean", "dofs_mean", "points", "grid_cells",
               "step_compute_s", "per_step_s", "per_step_per_dof",
               "per_iteration_per_dof", "t_transfer_to_grid",
               "t_contact_detection", "t_assembly_and_factorisation",
               "t_linear_solve", "t_contact_compliance", "t_contact_solve",
               "t_transfer_to_points", "t_output", "timer_total_s", "load",
               "exe_time", "mode", "settings"]


def grid_corners(h, extent):
    """Corners of the scene's grid scaled by `extent` in each direction
    around the same box, moved by whole cells of the scene's grid."""
    lo, hi = list(LOWER), list(UPPER)
    for d in range(2):
        cells = int(round((UPPER[d] - LOWER[d]) / H0))
        add = (extent - 1) * cells
        lo[d] = LOWER[d] - (add // 2) * H0
        hi[d] = UPPER[d] + (add - add // 2) * H0
    return lo, hi


def make_run(group, h, extent, steps, repeat, count_points=False,
             mode=MODES[0]):
    lo, hi = grid_corners(h, extent)
    sets = [("Solver/Tangent update", mode),
            ("Grid/Cell size", "%.6g" % h),
            ("Grid/Lower corner", "%.6g, %.6g" % tuple(lo)),
            ("Grid/Upper corner", "%.6g, %.6g" % tuple(hi))] + PAPER + \
        [("Time/End time", "%.6g" % (steps * 1e-7 * (1 + 1e-6)))]
    if count_points:
        # field output at the start (and the end) only, to count the points
        sets.append(("Output/Interval", "1000000000"))
    params = {"cell_size": h, "extent": extent, "repeat": repeat, "dt": 1e-7,
              "mode": mode,
              "grid_cells": int(round((hi[0] - lo[0]) / h)) *
              int(math.ceil((hi[1] - lo[1]) / h - 1e-9))}
    return bl.Run("%s_h%g_x%d_r%d%s" % (group.split()[0], h, extent, repeat,
                                        "" if mode == MODES[0] else
                                        "_" + mode.split()[0]),
                  SCENE, sets, params, group)


def count_points(run_dir):
    """Material points at step 0: NumberOfPoints summed over the pieces of
    particles-00000; NaN without field output."""
    total = 0
    files = [f for f in glob.glob(os.path.join(run_dir, "particles-00000*.vtu"))]
    for f in files:
        with open(f, "rb") as fh:
            head = fh.read(4096).decode("latin-1")
        total += sum(int(x) for x in re.findall(r'NumberOfPoints="(\d+)"', head))
    return total if files else float("nan")


def finish(rec):
    """Per-step figures of a cost run."""
    steps = rec["steps"]
    rec["points"] = count_points(rec["dir"])
    if rec["status"] == "ok" and steps > 0 and math.isfinite(rec["step_compute_s"]):
        # the wall time of the steps, from the timer table
        rec["per_step_s"] = rec["step_compute_s"] / steps
        rec["per_step_per_dof"] = rec["per_step_s"] / rec["dofs_mean"]
        rec["per_iteration_per_dof"] = rec["per_step_per_dof"] / rec["newton_mean"]
    else:
        rec["per_step_s"] = rec["per_step_per_dof"] = float("nan")
        rec["per_iteration_per_dof"] = float("nan")
    return rec


def grid_phases(r):
    """Seconds per step of the timer sections that walk the grid or the
    points' cells: transfer to grid, contact detection, transfer to
    points."""
    return (r["t_transfer_to_grid"] + r["t_contact_detection"]
            + r["t_transfer_to_points"]) / r["steps"]


def median_run(records):
    """The repetition whose time per step is the median of the
    repetitions' (the lower of the two middle ones for an even number):
    robust against both a slow spell of the machine and a lucky run."""
    good = sorted([r for r in records if r["status"] == "ok"
                   and math.isfinite(r["per_step_s"])],
                  key=lambda r: r["per_step_s"])
    return good[(len(good) - 1) // 2] if good else None


def main(ctx):
    cfg = dict(STEPS_I=STEPS_I, REPEAT=REPEAT, REPEAT_II=REPEAT_II,
               SCALING=SCALING,
               STEPS_II=STEPS_II, EXTENTS=EXTENTS, STEPS_III=STEPS_III)
    if ctx.quick:
        cfg.update(QUICK)
    runner = ctx.runner(NAME)
    runner.expected = (cfg["REPEAT"] * (len(MODES) + len(cfg["EXTENTS"]))
                       + cfg["REPEAT_II"] * len(cfg["SCALING"]) * len(MODES))
    records = []
    # (i) the paper's settings at the scene's resolution, the modes
    # interleaved
    paper_runs = []
    for k in range(cfg["REPEAT"]):
        for mode in MODES:
            paper_runs.append(finish(runner.run(make_run(
                "paper settings", H0, 1, cfg["STEPS_I"], k, mode=mode))))
    records += paper_runs
    # (ii) points: 1x, 4x, 16x
    scaling_runs = []
    for k in range(cfg["REPEAT_II"]):
        for mode in MODES:
            for h in cfg["SCALING"]:
                scaling_runs.append(finish(runner.run(make_run(
                    "points scaling", h, 1, cfg["STEPS_II"], k,
                    count_points=True, mode=mode))))
    records += scaling_runs
    # (iii) grid extent; the repetitions interleaved, so that a slow spell
    # of the machine does not favour one extent
    extent_runs = []
    for k in range(cfg["REPEAT"]):
        for x in cfg["EXTENTS"]:
            extent_runs.append(finish(runner.run(make_run(
                "grid extent", H0, x, cfg["STEPS_III"], k))))
    records += extent_runs
    ctx.n_runs[NAME] = len(records)
    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    results = evaluate(paper_runs, scaling_runs, extent_runs, cfg)
    figures = make_figures(ctx, results)
    ctx.write_section(NAME, report(ctx, records, results, cfg, figures))


def evaluate(paper_runs, scaling_runs, extent_runs, cfg):
    """The figures of the first mode in res, those of every mode in
    res["modes"][mode]."""
    res = {"modes": {}}
    for mode in MODES:
        res["modes"][mode] = evaluate_mode(
            [r for r in paper_runs if r["mode"] == mode],
            [r for r in scaling_runs if r["mode"] == mode], extent_runs, cfg)
    res.update(res["modes"][MODES[0]])
    return res


def evaluate_mode(paper_runs, scaling_runs, extent_runs, cfg):
    res = {"paper": median_run(paper_runs), "scaling": [], "slope": None,
           "slope_iteration": None, "extent": {}, "extent_ratio": None}
    # the median repetition of each cell size
    pts = [median_run([r for r in scaling_runs if r["cell_size"] == h])
           for h in cfg["SCALING"]]
    pts = [r for r in pts if r is not None and math.isfinite(r["points"])]
    res["scaling"] = sorted(pts, key=lambda r: r["points"])
    if len(pts) >= 2:
        x = np.log([r["points"] for r in pts])
        res["slope"] = float(np.polyfit(x, np.log([r["per_step_s"] for r in pts]),
                                        1)[0])
        res["slope_iteration"] = float(np.polyfit(
            x, np.log([r["per_step_s"] / r["newton_mean"] for r in pts]), 1)[0])
        res["slope_dofs"] = float(np.polyfit(
            np.log([r["dofs_mean"] for r in pts]),
            np.log([r["per_step_s"] for r in pts]), 1)[0])
    for x in cfg["EXTENTS"]:
        res["extent"][x] = median_run([r for r in extent_runs if r["extent"] == x])
    if res["extent"].get(1) and res["extent"].get(2):
        res["extent_ratio"] = (res["extent"][2]["per_step_s"]
                               / res["extent"][1]["per_step_s"])
    # the same physics at every extent? (compare the statistics)
    res["extent_same"] = None
    base = res["extent"].get(1)
    if base:
        diffs = []
        for x, r in res["extent"].items():
            if r is None or r is base:
                continue
            a, b = base["stats"], r["stats"]
            n = min(a["step"].size, b["step"].size)
            same_int = all(np.array_equal(a[c][:n], b[c][:n]) for c in
                           ("newton_iterations", "dofs", "contact_nodes"))
            ts = np.max(np.abs(a["top_stress"][:n] - b["top_stress"][:n])) / \
                max(np.max(np.abs(a["top_stress"][:n])), 1e-300)
            diffs.append((x, same_int, float(ts)))
        res["extent_same"] = diffs
    return res


def make_figures(ctx, res):
    import matplotlib.pyplot as plt
    files = {"scaling": ctx.figure("cost_scaling.png"),
             "phases": ctx.figure("cost_phases.png")}
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    title = []
    for k, mode in enumerate(MODES):
        m = res["modes"][mode]
        pts = m["scaling"]
        if not pts:
            continue
        x = np.array([r["points"] for r in pts], dtype=float)
        y = np.array([r["per_step_s"] for r in pts])
        ax.loglog(x, y, "o-", color="C%d" % (2 * k),
                  label="%s, per step" % mode)
        ax.loglog(x, [r["per_step_s"] / r["newton_mean"] for r in pts], "s--",
                  color="C%d" % (2 * k + 1),
                  label="%s, per Newton iteration" % mode)
        if k == 0:
            ax.loglog(x, y[0] * (x / x[0]), "k:", label="slope 1")
            ax.loglog(x, y[0] * (x / x[0]) ** TARGET_SLOPE, "k--",
                      linewidth=0.8,
                      label="slope %.2f (target)" % TARGET_SLOPE)
            for r in pts:
                ax.annotate("h = %g" % r["cell_size"],
                            (r["points"], r["per_step_s"]),
                            textcoords="offset points", xytext=(5, -10),
                            fontsize=7)
        if m["slope"] is not None:
            title.append("%.2f (%s)" % (m["slope"], mode))
    if title:
        ax.set_title("Cost per step against points: slope " + ", ".join(title),
                     fontsize=9)
    ax.set_xlabel("material points")
    ax.set_ylabel("time per step [s] (timer sections 1-5)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(files["scaling"], dpi=130)
    plt.close(fig)

    # the phases of a step, for the paper-settings run and each scaling run
    runs = [("paper settings\n%s" % mode, res["modes"][mode]["paper"])
            for mode in MODES if res["modes"][mode]["paper"]] + \
        [("h = %g\n%s" % (r["cell_size"], mode), r) for mode in MODES
         for r in res["modes"][mode]["scaling"]]
    fig, ax = plt.subplots(figsize=(9, 4.8))
    bottom = np.zeros(len(runs))
    for k, s in enumerate(bl.TIMER_SECTIONS[:-1]):
        frac = np.array([r[bl.timer_key(s)] / r["step_compute_s"]
                         if math.isfinite(r[bl.timer_key(s)]) else 0.0
                         for _, r in runs])
        ax.bar(range(len(runs)), 100 * frac, bottom=100 * bottom,
               color="C%d" % k, label=s)
        bottom += frac
    ax.set_xticks(range(len(runs)))
    ax.set_xticklabels([n for n, _ in runs], fontsize=6)
    ax.set_ylabel("share of the step's compute time [%]")
    ax.set_title("Where a step's time goes")
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(files["phases"], dpi=130)
    plt.close(fig)
    return files


def met(ok):
    return "**met**" if ok else "**not met**"


def report(ctx, records, res, cfg, figures):
    lines = ["## cost: the performance targets (prm/compaction.prm, the "
             "paper's settings)", "", ctx.header(NAME, records), ""]
    used = next((bl.run_parameters(r) for r in records
                 if r["status"] == "ok"), {})
    lines += [
        "**What was run.** The 30-disk compaction, `prm/compaction.prm`, "
        "with the paper's %s (the scene's contact tolerance %s, %s shape "
        "functions, %s grains, `%s` linear solver), from its start, serial: "
        "(i) %d steps at h = %g m (R/%.3g), %d repetitions; (ii) %d "
        "steps at h = %s (the cell size halved each time, 2x2 points per "
        "cell: 4x the points, and about 4x the nodes, at each refinement), "
        "%d repetitions; "
        "(iii) %d steps at h = %g m with the grid's extent %s times the "
        "scene's in each direction around the same box, %d repetitions each, "
        "interleaved. The cost of a step: the wall-clock time of timer "
        "sections 1-5 over the run (the setup before the first step and the "
        "output left out) divided by its steps; the median repetition "
        "counts. Other work on this two-core machine can inflate it: each "
        "run's load average at its start and its CPU share (the process's "
        "CPU time over its wall time, setup included) are listed." % (
            ", ".join("`%s` = %s" % kv for kv in PAPER),
            used.get("Contact/Tolerance", "?"),
            used.get("Grid/Shape functions", "?"),
            used.get("Packing/Grains/Material", "?"),
            used.get("Solver/Linear solver", "?"),
            cfg["STEPS_I"], H0, R_MEAN / H0, cfg["REPEAT"], cfg["STEPS_II"],
            ", ".join("%g" % h for h in cfg["SCALING"]), cfg["REPEAT_II"],
            cfg["STEPS_III"], H0,
            ", ".join("%d" % x for x in cfg["EXTENTS"]), cfg["REPEAT"]), ""]

    # the targets, for each mode
    rows = []
    for mode in MODES:
        m = res["modes"][mode]
        p = m["paper"]
        label = " (`Tangent update` = %s)" % mode
        if p:
            rows.append(["(i) seconds per step per dof, one core" + label,
                         "%.3g s (%s s a step, %s dofs, %s Newton iterations "
                         "a step)" % (p["per_step_per_dof"],
                                      fmt(p["per_step_s"]),
                                      fmt(p["dofs_mean"], 4),
                                      fmt(p["newton_mean"])),
                         "<= %g s (the paper: %g s); issue 21: <= %g s"
                         % (TARGET_PER_DOF, PAPER_PER_DOF,
                            TARGET_PER_DOF_21),
                         met(p["per_step_per_dof"] <= TARGET_PER_DOF) +
                         "; issue 21: " +
                         met(p["per_step_per_dof"] <= TARGET_PER_DOF_21)])
        else:
            rows.append(["(i) seconds per step per dof" + label,
                         "no run succeeded", "<= %g s" % TARGET_PER_DOF,
                         "not measured"])
    for mode in MODES:
        m = res["modes"][mode]
        label = " (`Tangent update` = %s)" % mode
        if m["slope"] is not None:
            rows.append(["(ii) slope of log(cost per step) against "
                         "log(points), %s" % " -> ".join(
                             "%d" % r["points"] for r in m["scaling"]) + label,
                         "%.3f" % m["slope"], "<= %.2f" % TARGET_SLOPE,
                         met(m["slope"] <= TARGET_SLOPE)])
        else:
            rows.append(["(ii) slope against points" + label,
                         "fewer than two runs", "<= %.2f" % TARGET_SLOPE,
                         "not measured"])
    if res["extent_ratio"] is not None:
        rows.append(["(iii) cost per step, grid extent 2x / 1x",
                     "%.3f (%s)" % (res["extent_ratio"],
                                    pct(res["extent_ratio"] - 1)),
                     "change < %s" % pct(TARGET_EXTENT, 2),
                     met(abs(res["extent_ratio"] - 1) < TARGET_EXTENT)])
    else:
        rows.append(["(iii) grid extent", "not measured", "< 10%",
                     "not measured"])
    lines += ["### The targets", "", bl.markdown_table(
        ["target", "measured", "target value", ""], rows), ""]
    lines += ["`Solver/Tangent update = every iteration` is Newton's method "
              "(the default); `when needed` keeps each body's factorised "
              "tangent over the steps while the body covers the same nodes, "
              "the time step is the same and its mass term has drifted by "
              "less than `Solver/Tangent drift` (a kept tangent is renewed at a "
              "step's third Newton iteration, every tangent at each one from "
              "the fourth). Both stop on the same "
              "criteria C1 < eps1, C2 < eps2; their statistics differ by "
              "the Newton tolerance, not by round-off.", ""]

    # (i) in detail
    lines += ["### (i) Cost per step per degree of freedom", ""]
    for mode in MODES:
        p = res["modes"][mode]["paper"]
        if not p:
            continue
        per_iter = p["per_iteration_per_dof"]
        lines += ["**`Tangent update` = %s.** The median of the %d runs: %d "
                  "steps, %s s in the steps "
                  "by the timer (%s wall time for the run, setup included; "
                  "load %s at its start, CPU share %s), %s dofs "
                  "on average, %s Newton iterations and %s Gauss-Seidel "
                  "sweeps a step: **%.3g s per step per dof**, %.2g times the "
                  "target %g s and %.2g times the paper's %g s. Per Newton "
                  "iteration: %.3g s per dof (the paper: %g s over about %d "
                  "iterations, %.2g s per iteration)." % (
                      mode, cfg["REPEAT"], p["steps"],
                      fmt(p["step_compute_s"]),
                      seconds(p["wall_s"]), fmt(p["load"], 2),
                      pct(p["cpu_s"] / p["wall_s"]), fmt(p["dofs_mean"], 4),
                      fmt(p["newton_mean"]), fmt(p["sweeps_mean"]),
                      p["per_step_per_dof"],
                      p["per_step_per_dof"] / TARGET_PER_DOF, TARGET_PER_DOF,
                      p["per_step_per_dof"] / PAPER_PER_DOF, PAPER_PER_DOF,
                      per_iter, PAPER_PER_DOF, PAPER_NEWTON,
                      PAPER_PER_DOF / PAPER_NEWTON), ""]
        others = [r for r in records if r["group"] == "paper settings"
                  and r["mode"] == mode]
        if len(others) > 1:
            lines += ["Repetitions: %s s per step (load %s at their "
                      "starts, CPU shares %s)."
                      % (", ".join(fmt(r["per_step_s"]) for r in others),
                         ", ".join(fmt(r["load"], 2) for r in others),
                         ", ".join(pct(r["cpu_s"] / r["wall_s"])
                                   for r in others)), ""]
        rows = []
        for sec in bl.TIMER_SECTIONS:
            t = p[bl.timer_key(sec)]
            rows.append([sec, fmt(t), fmt(t / p["steps"]),
                         pct(t / p["step_compute_s"], 3) if sec != "6 output"
                         else "(not counted)"])
        other = p["timer_total_s"] - sum(
            p[bl.timer_key(sec)] for sec in bl.TIMER_SECTIONS
            if math.isfinite(p[bl.timer_key(sec)]))
        rows.append(["setup and untimed", fmt(other), "-", "(not counted)"])
        lines += [bl.markdown_table(["phase (timer section)", "seconds",
                                     "per step", "share of a step"], rows),
                  ""]
    lines += ["![Phases](%s)" % ctx.figure_link(figures["phases"]), ""]

    # (ii)
    lines += ["### (ii) Cost against the number of material points", ""]
    rows = []
    for r in [r for mode in MODES for r in res["modes"][mode]["scaling"]]:
        rows.append([r["mode"], fmt(r["cell_size"]),
                     "R/%.3g" % (R_MEAN / r["cell_size"]),
                     "%d" % r["points"], fmt(r["dofs_mean"], 5),
                     fmt(r["newton_mean"]), fmt(r["sweeps_mean"]),
                     fmt(r["per_step_s"]),
                     "%.3g" % (r["per_step_s"] / r["points"]),
                     "%.3g" % r["per_step_per_dof"],
                     pct(r["t_assembly_and_factorisation"] / r["step_compute_s"]),
                     pct(r["t_contact_compliance"] / r["step_compute_s"]),
                     seconds(r["wall_s"]), fmt(r["load"], 2),
                     pct(r["cpu_s"] / r["wall_s"])])
    lines += [bl.markdown_table(
        ["tangent update", "h [m]", "h", "points", "dofs", "Newton/step",
         "sweeps/step",
         "s/step", "s/step/point", "s/step/dof",
         "assembly+factorisation", "contact compliance", "wall", "load",
         "CPU share"],
        rows), ""]
    reps = [r for r in records if r["group"] == "points scaling"]
    if len(reps) > len(MODES) * len(res["scaling"]):
        lines += ["All repetitions, s per step: %s." % "; ".join(
            "%s, h = %g: %s" % (mode, h, ", ".join(
                fmt(r["per_step_s"]) for r in reps
                if r["cell_size"] == h and r["mode"] == mode))
            for mode in MODES for h in cfg["SCALING"]), ""]
    for r in records:
        if r["group"] == "points scaling" and r["status"] != "ok":
            lines.append("- h = %g failed: \"%s\"." % (r["cell_size"],
                                                      r["message"][:160]))
    for mode in MODES:
        m = res["modes"][mode]
        if m["slope"] is None:
            continue
        lines += ["`%s`: least-squares slope of log(s/step) against "
                  "log(points): "
                  "**%.3f** (target <= %.2f: %s); per Newton iteration "
                  "%.3f; against the dofs %.3f. Between the two finest runs "
                  "alone: %.3f." % (
                      mode, m["slope"], TARGET_SLOPE,
                      "met" if m["slope"] <= TARGET_SLOPE else "not met",
                      m["slope_iteration"], m["slope_dofs"],
                      math.log(m["scaling"][-1]["per_step_s"] /
                               m["scaling"][-2]["per_step_s"]) /
                      math.log(m["scaling"][-1]["points"] /
                               m["scaling"][-2]["points"])), ""]
    lines += ["![Scaling](%s)" % ctx.figure_link(figures["scaling"]), ""]

    # (iii)
    lines += ["### (iii) Cost against the extent of the background grid", ""]
    rows = []
    base = res["extent"].get(1)
    for r in [r for r in records if r["group"] == "grid extent"]:
        rows.append(["%dx" % r["extent"], "%d" % r["grid_cells"],
                     "%d" % (r["repeat"] + 1),
                     "ok" if r["status"] == "ok" else "failed: " + r["message"][:80],
                     fmt(r["dofs_mean"], 5), fmt(r["newton_mean"]),
                     fmt(r["per_step_s"]),
                     fmt(r["per_step_s"] / base["per_step_s"])
                     if base and math.isfinite(r["per_step_s"]) else "-",
                     fmt(r["t_transfer_to_grid"]), fmt(r["t_contact_detection"]),
                     seconds(r["wall_s"]), fmt(r["load"], 2),
                     pct(r["cpu_s"] / r["wall_s"])])
    lines += [bl.markdown_table(
        ["extent", "grid cells", "repetition", "status", "dofs",
         "Newton/step", "s/step", "against 1x (median)",
         "transfer to grid [s]", "contact detection [s]", "wall (with setup)",
         "load", "CPU share"], rows), ""]
    if res["extent_ratio"] is not None:
        text = ("Median repetitions: %s per step. Doubling the extent "
                "(4x the cells) changes the cost per step by %s (target: "
                "less than 10%%, %s)." % (
                    ", ".join("%s s at %dx" % (fmt(r["per_step_s"]), x)
                              for x, r in res["extent"].items() if r),
                    pct(res["extent_ratio"] - 1),
                    "met" if abs(res["extent_ratio"] - 1) < TARGET_EXTENT
                    else "not met"))
        # how much the repetitions of one setting differ: the resolution of
        # the measurement on this machine at the time
        spreads = []
        for x in res["extent"]:
            v = [r["per_step_s"] for r in records if r["group"] == "grid extent"
                 and r["extent"] == x and math.isfinite(r["per_step_s"])]
            if len(v) >= 2:
                spreads.append((x, max(v) / min(v) - 1))
        if spreads:
            worst = max(s for _, s in spreads)
            text += (" The repetitions of one setting differ by up to %s "
                     "(slowest over fastest: %s)%s." % (
                         pct(worst), ", ".join("%s at %dx" % (pct(s), x)
                                               for x, s in spreads),
                         ": the measured change is within that noise, so "
                         "the test says that the extent has no effect "
                         "larger than the noise, not that it has none"
                         if abs(res["extent_ratio"] - 1) <= worst else
                         ": the measured change is larger than that noise"))
        # the phases that walk the grid or the points' cells: transfer to
        # grid, contact detection, transfer to points (medians over the
        # repetitions)
        grid = {}
        for x in res["extent"]:
            v = sorted(grid_phases(r) for r in records
                       if r["group"] == "grid extent" and r["extent"] == x
                       and r["status"] == "ok")
            if v:
                grid[x] = v[(len(v) - 1) // 2]
        if 1 in grid and 2 in grid:
            text += (" The phases that could depend on the grid (transfer to "
                     "grid, contact detection, transfer to points) take %s "
                     "per step (medians), %s at 2x against 1x." % (
                         ", ".join("%s s at %dx" % (fmt(v), x)
                                   for x, v in grid.items()),
                         pct(grid[2] / grid[1] - 1)))
        wall = {x: r["wall_s"] for x, r in res["extent"].items() if r}
        text += (" The whole runs, setup included, took %s." % ", ".join(
            "%s at %dx" % (seconds(w), x) for x, w in wall.items()))
        if res["extent_same"]:
            text += " Same physics: %s." % "; ".join(
                "%dx: Newton iterations, dofs and contact counts %s the 1x "
                "run's, top stress within %.2g of its largest" % (
                    x, "equal to" if same else "DIFFERENT from", ts)
                for x, same, ts in res["extent_same"])
        lines += [text, ""]
    return "\n".join(lines)
