"""Benchmark 'three_d': the per-body solver in 3D and the cost of a 3D step
per degree of freedom against 2D's (issue 22).

(a) solvers: prm/compaction-3d.prm on the eight spheres of
    prm/packings/spheres-8.txt (two layers of 2 x 2 in a box 2.04 mm wide,
    h = R/4, the scene's settings), STEPS steps, one thread, with each
    per-body solver of SOLVERS: the band Cholesky built in and LAPACK's,
    UMFPACK, and conjugate gradients with Trilinos ML (cg-amg); each run's
    statistics against the first's (the same physics).
(b) the cost of a step per dof: the fastest solver's 3D step against the 2D
    compaction's (prm/compaction.prm at its own settings, STEPS_2D steps).
The cost of a step: timer sections 1-5 (output and setup left out) over
the steps; the fastest of REPEAT repetitions.
"""

import math
import os

import numpy as np

import benchlib as bl
from benchlib import fmt

NAME = "three_d"
SCENE = "prm/compaction-3d.prm"
EIGHT = [("Time/End time", "4e-5"),
         ("Grid/Upper corner", "2.29e-3, 2.29e-3, 2.29e-3"),
         ("Packing/File", "packings/spheres-8.txt"),
         ("Walls/right/Point", "2.04e-3, 0, 0"),
         ("Walls/front/Point", "0, 2.04e-3, 0"),
         ("Walls/top/Point", "0, 0, 2.2e-3")]
SOLVERS = [("band built-in", [("Solver/Linear solver", "direct"),
                              ("Solver/Band factorisation", "built-in")]),
           ("band LAPACK", [("Solver/Linear solver", "direct"),
                            ("Solver/Band factorisation", "LAPACK")]),
           ("UMFPACK", [("Solver/Linear solver", "umfpack")]),
           ("cg-amg", [("Solver/Linear solver", "cg-amg")])]
SCENE_2D = "prm/compaction.prm"
STEPS_2D = 40
REPEAT = 2
QUICK = {"REPEAT": 1}
COMPARED = ["packing_fraction", "top_stress", "kinetic_energy",
            "strain_energy", "overlap_area"]


def per_step(rec):
    ok = rec["status"] == "ok" and rec["steps"] > 0
    rec["per_step_s"] = rec["step_compute_s"] / rec["steps"] if ok \
        else float("nan")
    rec["per_dof_s"] = rec["per_step_s"] / rec["dofs_mean"] if ok \
        else float("nan")
    return rec


def difference(a, b):
    """Largest relative difference of the COMPARED columns of two runs."""
    worst = 0.0
    for c in COMPARED:
        x, y = a["stats"][c], b["stats"][c]
        if x.shape != y.shape:
            return float("inf")
        scale = max(np.max(np.abs(x)), 1e-300)
        worst = max(worst, float(np.max(np.abs(x - y))) / scale)
    return worst


def main(ctx):
    repeat = QUICK["REPEAT"] if ctx.quick else REPEAT
    runner = ctx.runner(NAME)
    runner.expected = repeat * (len(SOLVERS) + 1)
    records = []
    for r in range(repeat):
        for label, sets in SOLVERS:
            run = bl.Run("%s_r%d" % (label, r), SCENE, EIGHT + sets,
                         {"case": "3D, 8 spheres", "solver": label,
                          "repeat": r}, "3d")
            records.append(per_step(runner.run(run)))
        dt_2d = float(bl.read_prm(os.path.join(bl.TOP, SCENE_2D))
                      .get("Time/Time step", "1e-6"))
        run = bl.Run("2d_r%d" % r, SCENE_2D,
                     [("Time/End time", "%.6g" % (STEPS_2D * dt_2d)),
                      ("Time/Adaptive", "false")],
                     {"case": "2D, 30 disks", "solver": "band built-in",
                      "repeat": r}, "2d")
        records.append(per_step(runner.run(run)))
    ctx.n_runs[NAME] = len(records)
    bl.write_csv(ctx.results_csv(NAME), records,
                 ["case", "solver", "repeat", "status", "message", "wall_s",
                  "steps", "newton_mean", "dofs_mean", "per_step_s",
                  "per_dof_s", "load", "exe_time", "settings"])
    ctx.write_section(NAME, report(ctx, records))


def fastest(records, case, solver):
    good = [r for r in records if r["case"] == case and r["solver"] == solver
            and math.isfinite(r["per_step_s"])]
    return min(good, key=lambda r: r["per_step_s"]) if good else None


def report(ctx, records):
    lines = ["## three_d: the per-body solver in 3D and the cost per dof "
             "against 2D (prm/compaction-3d.prm, 8 spheres)", "",
             ctx.header(NAME, records), ""]
    lines += [
        "**What was run.** (a) prm/compaction-3d.prm on the 8 spheres of "
        "prm/packings/spheres-8.txt (two layers of 2 x 2, R = 0.46-0.5 mm, "
        "a box 2.04 mm wide; neo-Hookean, h = R/4, dt = 2.5 us, the top wall "
        "at 5 m/s, `Tangent update = when needed`, `Minimum node volume = "
        "0.01`), 16 steps of the wall's first 40 us, one thread, with each "
        "per-body solver; (b) prm/compaction.prm (30 disks, 2D, the "
        "scene's settings) on %d fixed steps of its time step. Cost of a step: timer sections "
        "1-5 over the steps, the fastest of %d repetitions; 'same physics': "
        "the largest relative difference of %s against the first solver's "
        "run." % (STEPS_2D, max(r["repeat"] for r in records) + 1,
                  ", ".join(COMPARED)), ""]
    base = fastest(records, "3D, 8 spheres", SOLVERS[0][0])
    table = []
    for label, _ in SOLVERS:
        r = fastest(records, "3D, 8 spheres", label)
        if r is None:
            table.append([label, "failed", "-", "-", "-", "-", "-", "-"])
            continue
        table.append([label, r["status"], "%d" % r["steps"],
                      fmt(r["newton_mean"]), "%.0f" % r["dofs_mean"],
                      fmt(r["per_step_s"]), "%.2e" % r["per_dof_s"],
                      fmt(r["per_step_s"] / base["per_step_s"])
                      if base else "-",
                      "%.1e" % difference(r, base) if base else "-"])
    lines += ["### (a) The per-body solver", "", bl.markdown_table(
        ["solver", "status", "steps", "Newton/step", "dofs", "s/step",
         "s/step/dof", "against band built-in", "same physics"], table), ""]
    ok = [(label, fastest(records, "3D, 8 spheres", label))
          for label, _ in SOLVERS]
    ok = [(label, r) for label, r in ok if r is not None]
    best = min(ok, key=lambda x: x[1]["per_step_s"]) if ok else None
    two = fastest(records, "2D, 30 disks", "band built-in")
    if best and two:
        lines += [
            "### (b) Cost per step per dof, 3D against 2D", "",
            bl.markdown_table(
                ["case", "solver", "dofs", "Newton/step", "s/step",
                 "s/step/dof"],
                [["3D, 8 spheres", best[0], "%.0f" % best[1]["dofs_mean"],
                  fmt(best[1]["newton_mean"]), fmt(best[1]["per_step_s"]),
                  "%.2e" % best[1]["per_dof_s"]],
                 ["2D, 30 disks", "band built-in", "%.0f" % two["dofs_mean"],
                  fmt(two["newton_mean"]), fmt(two["per_step_s"]),
                  "%.2e" % two["per_dof_s"]]]), "",
            "A 3D step costs **%s times** a 2D step per degree of freedom "
            "(%s, the fastest here). A body's band factorisation grows as "
            "n kd^2, and kd, the half bandwidth, is a layer of the body's "
            "nodes: about its width in 2D, its cross-section in 3D. "
            "`direct` chooses the band Cholesky for these bodies (n (kd+1)^2 "
            "<= 4e8, source/body/tangent.cc) and CHOLMOD above, as in 2D; "
            "the 3D scenes set `Band factorisation = LAPACK`." % (
                fmt(best[1]["per_dof_s"] / two["per_dof_s"]), best[0]), ""]
    return "\n".join(lines)
