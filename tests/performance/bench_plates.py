"""Benchmark 'plates': a neo-Hookean disk pressed between two rigid
frictionless plates up to d = 0.2 R, where Hertz's law no longer holds,
against a boundary-fitted finite-element reference.

The reference is tests/performance/reference/plates_fem.cc (deal.II, Q2
elements on a quarter disk, total Lagrangian neo-Hookean plane strain,
frictionless contact by a primal-dual active set, converged under
refinement): its curve F(d) is tests/performance/results/plates_fem.csv
(force per unit thickness on one plate, d = each plate's approach), made by
`tests/performance/reference/run` (not rerun by this benchmark).

mpmcd runs prm/hertz.prm with the disk's material changed to the same
neo-Hookean law in plane strain (E = 10 MPa, nu = 0.45), the grid widened so
that the flattened disk stays inside, 'Contact/Overlap recovery speed' =
RECOVERY_SPEED, to t = END_TIME (d = 0.2 R: the top
plate moves at 0.05 m/s, d is half the plates' approach), for each cell
size in CELL_SIZES and time step in TIME_STEPS. F is the mean of the two
plates' forces (columns wall_bottom_fy, wall_top_fy), averaged over a window
of +-WINDOW R in d; the error at each d in CHECK_D is F / F_FEM - 1, and a
run's error is the largest of them in size.
"""

import math
import os

import numpy as np

import benchlib as bl
from benchlib import fmt, pct, seconds

NAME = "plates"
SCENE = "prm/hertz.prm"
R = 5e-4
PLATE_SPEED = 0.05
END_TIME = 2 * 0.2 * R / PLATE_SPEED * (1 + 1e-6)
CELL_SIZES = [5e-5, 2.5e-5]
TIME_STEPS = [2e-6]
CHECK_D = [0.05, 0.1, 0.15, 0.2]
WINDOW = 0.002
# the push-out of overlaps limited to the plate's speed: without the limit
# (prm/hertz.prm's default) the runs stop on the energy check as the top
# plate crosses a grid row (R/10: at d = 0.056 R, R/20: at d = 0.027 R);
# with 0.5 m/s R/20 gains 9% energy in that step and goes on
RECOVERY_SPEED = 0.05
TIMEOUT = 600
REFERENCE = os.path.join(bl.TOP, "tests", "performance", "results",
                         "plates_fem.csv")
QUICK = {"CELL_SIZES": [5e-5], "END_TIME": END_TIME / 4,
         "CHECK_D": [0.05]}

CSV_COLUMNS = ["group", "cell_size", "dt", "status", "message", "wall_s",
               "steps", "newton_mean", "sweeps_mean", "dofs_mean"] + \
    ["F_%g" % d for d in CHECK_D] + ["error", "load", "exe_time", "settings"]


def make_run(h, dt, end_time):
    # the disk's centre stays at 5.5e-4, 5e-4 (prm/hertz.prm); the grid is
    # widened to 0.3 R beyond the disk on each side, and below the bottom
    # plate (points that overlap it stay on the grid)
    sets = [("Grid/Cell size", "%.6g" % h),
            ("Grid/Lower corner", "-1e-4, -1e-4"),
            ("Grid/Upper corner", "1.2e-3, 1.05e-3"),
            ("Bodies/Body 0/Material", "neo-Hookean"),
            ("Bodies/Body 0/Neo-Hookean/Young's modulus", "1e7"),
            ("Bodies/Body 0/Neo-Hookean/Poisson's ratio", "0.45"),
            ("Bodies/Body 0/Neo-Hookean/Plane", "strain"),
            ("Contact/Overlap recovery speed", "%g" % RECOVERY_SPEED),
            ("Time/Time step", "%.6g" % dt),
            ("Time/End time", "%.6g" % end_time),
            ("Output/Interval", "0")]
    return bl.Run("h%g_dt%g" % (h, dt), SCENE, sets,
                  {"cell_size": h, "dt": dt}, "mpm")


def read_reference():
    if not os.path.isfile(REFERENCE):
        return None
    data = np.genfromtxt(REFERENCE, delimiter=",", names=True)
    return data["d_over_R"], data["force_per_thickness"]


def force_at(stats, d_over_r):
    """The mean plate force averaged over d in [d - WINDOW R, d + WINDOW R]
    (NaN if the run has no row there)."""
    d = stats["wall_top_position"] / 2 / R
    f = 0.5 * (np.abs(stats["wall_bottom_fy"]) + np.abs(stats["wall_top_fy"]))
    mask = np.abs(d - d_over_r) <= WINDOW
    return float(np.mean(f[mask])) if np.any(mask) else float("nan")


def last_d(rec):
    """The d / R of a run's last row, its force and the reference's there."""
    st = rec.get("stats")
    if not st or "wall_top_position" not in st or st["step"].size == 0:
        return "-"
    d = float(st["wall_top_position"][-1] / 2 / R)
    f = 0.5 * (abs(float(st["wall_bottom_fy"][-1]))
               + abs(float(st["wall_top_fy"][-1])))
    ref = read_reference()
    text = "%.3f (%.4g N/m" % (d, f)
    if ref is not None:
        text += "; %.4g" % float(np.interp(d, ref[0], ref[1]))
    return text + ")"


def main(ctx):
    cell_sizes, end_time, check_d = CELL_SIZES, END_TIME, CHECK_D
    if ctx.quick:
        cell_sizes, end_time = QUICK["CELL_SIZES"], QUICK["END_TIME"]
        check_d = QUICK["CHECK_D"]
    ref = read_reference()
    runner = ctx.runner(NAME)
    runner.expected = len(cell_sizes) * len(TIME_STEPS)
    # a run that stalls (the R/20 run slowed to a minute a step at
    # d = 0.046 R on 2026-12-18) is stopped and recorded as failed
    runner.timeout = min(runner.timeout, TIMEOUT)
    records = []
    for h in cell_sizes:
        for dt in TIME_STEPS:
            rec = runner.run(make_run(h, dt, end_time))
            rec["error"] = float("nan")
            for d in CHECK_D:
                rec["F_%g" % d] = float("nan")
            if rec["status"] == "ok":
                errors = []
                for d in check_d:
                    rec["F_%g" % d] = force_at(rec["stats"], d)
                    if ref is not None:
                        f_ref = float(np.interp(d, ref[0], ref[1]))
                        errors.append(rec["F_%g" % d] / f_ref - 1)
                if errors:
                    rec["error"] = max(errors, key=abs)
            records.append(rec)
    ctx.n_runs[NAME] = len(records)
    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    fig = make_figure(ctx, records, ref)
    ctx.write_section(NAME, report(ctx, records, ref, check_d, fig))


def make_figure(ctx, records, ref):
    import matplotlib.pyplot as plt
    path = ctx.figure("plates_force.png")
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    if ref is not None:
        ax.plot(ref[0], ref[1], "k-", linewidth=2,
                label="finite-element reference (plates_fem)")
    for k, r in enumerate(records):
        if r["status"] != "ok":
            continue
        st = r["stats"]
        d = st["wall_top_position"] / 2 / R
        f = 0.5 * (np.abs(st["wall_bottom_fy"]) + np.abs(st["wall_top_fy"]))
        ax.plot(d, f, "-", color="C%d" % k, linewidth=0.8,
                label="mpmcd, h = R/%g, dt = %g us" % (
                    round(R / r["cell_size"]), r["dt"] * 1e6))
    ax.set_xlabel("d / R (each plate's approach)")
    ax.set_ylabel("plate force per unit thickness [N/m]")
    ax.set_title("Neo-Hookean disk between frictionless plates (plane "
                 "strain, E = 10 MPa, nu = 0.45)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def report(ctx, records, ref, check_d, fig):
    lines = ["## plates: a neo-Hookean disk pressed to d = 0.2 R, against a "
             "finite-element reference (prm/hertz.prm)", "",
             ctx.header(NAME, records), ""]
    lines += [
        "**What was run.** `prm/hertz.prm` with the disk's material "
        "changed to the compressible neo-Hookean law in plane strain "
        "(E = 10 MPa, nu = 0.45), the grid widened, `Contact/Overlap "
        "recovery speed` = %g m/s (the plate's speed; without a limit the "
        "runs stop on the energy check when the top plate crosses a grid "
        "row: h = R/10 at d = 0.056 R, R/20 at d = 0.027 R), to d = 0.2 R "
        "(d: each "
        "plate's approach, half the plates' approach; the top plate moves "
        "at 0.05 m/s), for cell sizes h = %s and dt = %s. F: the mean of "
        "the two plates' forces, averaged over d +- %g R. The reference: "
        "`tests/performance/reference/plates_fem.cc`, a boundary-fitted "
        "finite-element solution (deal.II, Q2 elements on a quarter disk, "
        "total Lagrangian, frictionless contact by a primal-dual active "
        "set) converged under refinement, its curve in "
        "`tests/performance/results/plates_fem.csv`; error = F / F_FEM - 1 "
        "at d = %s R, the largest in size." % (
            RECOVERY_SPEED, ", ".join("R/%g" % round(R / h) for h in sorted(
                {r["cell_size"] for r in records}, reverse=True)),
            ", ".join("%g us" % (dt * 1e6) for dt in sorted(
                {r["dt"] for r in records})),
            WINDOW, ", ".join("%g" % d for d in check_d)), ""]
    if ref is None:
        lines += ["The reference curve is missing: run "
                  "`tests/performance/reference/run` first.", ""]
    rows = []
    if ref is not None:
        rows.append(["finite elements (reference)", "-", "-", "-"] +
                    [fmt(float(np.interp(d, ref[0], ref[1])), 4)
                     for d in check_d] + ["-", "-"])
    for r in records:
        rows.append([
            "mpmcd, h = R/%g" % round(R / r["cell_size"]),
            "%g us" % (r["dt"] * 1e6),
            "ok" if r["status"] == "ok" else "failed: " + r["message"][:80],
            seconds(r["wall_s"])] +
            [fmt(r["F_%g" % d], 4) for d in check_d] +
            [pct(r["error"], 1) if math.isfinite(r["error"]) else "-",
             last_d(r)])
    lines += [bl.markdown_table(
        ["", "dt", "status", "wall"] +
        ["F at d = %g R [N/m]" % d for d in check_d] +
        ["largest error", "d reached / R (F there; FEM)"],
        rows), ""]
    lines += ["![plate force against d](%s)" % ctx.figure_link(fig), ""]
    return "\n".join(lines)
