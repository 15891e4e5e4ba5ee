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
plate moves at 0.05 m/s, d is half the plates' approach), and two such
disks stacked between the plates (both plates moving, d a quarter of their
approach: by symmetry each disk is the one disk between plates, so the same
reference holds), for each (scene, outline motion) in SCENES, cell size in
CELL_SIZES and time step in TIME_STEPS. F is the mean of the two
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
# 'points' first: with 'nodes' (the default) a marker next to the top plate
# follows a node of little mass where the plate crosses a grid row and is
# flung by cells (R/20: 4 cells in step 256, d = 0.026 R; the outline then
# refined itself without end: the stall of 2026-12-18); such a step now
# fails with a message
# (scene, outline motion, cell sizes, the fraction of END_TIME run) for
# every step in TIME_STEPS. Two disks stacked without friction are an
# unstable column: at h = R/10 the upper disk slid off the lower one from
# d = 0.07 R (the force fell, then points left the grid at d = 0.076 R),
# and with the gap over the node's patch (2026-12-18) points left the
# grid at d = 0.048 R (R/10) and 0.056 R (R/20). The disks therefore touch with friction
# TWO_DISK_FRICTION, which the symmetric solution does not engage (the
# interface is a plane of symmetry: no relative slip), and run to
# d = 0.06 R
SCENES = [("one disk", "points", CELL_SIZES, 1.0),
          ("one disk, mu = 1", "points", CELL_SIZES[:1], 1.0),
          ("two disks", "points", CELL_SIZES, 0.3),
          ("one disk", "nodes", CELL_SIZES, 1.0)]
TIME_STEPS = [2e-6]
TWO_DISK_FRICTION = 0.5
CHECK_D = [0.05, 0.1, 0.15, 0.2]
WINDOW = 0.002
# the push-out of overlaps limited to the plate's speed: without the limit
# (prm/hertz.prm's default) the runs stop on the energy check as the top
# plate crosses a grid row (R/10: at d = 0.056 R, R/20: at d = 0.027 R);
# with 0.5 m/s R/20 gains 9% energy in that step and goes on
RECOVERY_SPEED = 0.05
TIMEOUT = 600
# the same program with the plates' contact sticking (no slip, mu -> oo):
# within 0.07% of the frictionless curve up to d = 0.2 R, the reference of
# the frictional runs
REFERENCE_STICK = os.path.join(bl.TOP, "tests", "performance", "results",
                               "plates_fem_stick.csv")
REFERENCE = os.path.join(bl.TOP, "tests", "performance", "results",
                         "plates_fem.csv")
QUICK = {"CELL_SIZES": [5e-5], "END_TIME": END_TIME / 4,
         "CHECK_D": [0.05]}

CSV_COLUMNS = ["group", "scene", "motion", "cell_size", "dt", "status", "message", "wall_s",
               "steps", "newton_mean", "sweeps_mean", "dofs_mean"] + \
    ["F_%g" % d for d in CHECK_D] + ["error", "load", "exe_time", "settings"]


def material(body):
    prefix = "Bodies/Body %d/" % body
    return [(prefix + "Material", "neo-Hookean"),
            (prefix + "Neo-Hookean/Young's modulus", "1e7"),
            (prefix + "Neo-Hookean/Poisson's ratio", "0.45"),
            (prefix + "Neo-Hookean/Plane", "strain")]


def make_run(scene, motion, h, dt, end_time):
    # 'one disk': the disk's centre stays at 5.5e-4, 5e-4 (prm/hertz.prm);
    # the grid is widened to 0.3 R beyond the disk on each side, and below
    # the bottom plate (points that overlap it stay on the grid). 'two
    # disks': a second disk on top of the first, both plates moving at
    # 0.05 m/s: by symmetry the disks' frictionless interface is a plane
    # and each disk is the one disk between plates, at d = the plates'
    # approach / 4 (reached at the same end time)
    sets = [("Grid/Cell size", "%.6g" % h),
            ("Grid/Lower corner", "-1e-4, -1e-4")] + material(0)
    if scene.startswith("one disk"):
        sets += [("Grid/Upper corner", "1.2e-3, 1.05e-3")]
        if scene.endswith("mu = 1"):
            sets += [("Walls/bottom/Friction coefficient", "1"),
                     ("Walls/top/Friction coefficient", "1")]
    else:
        sets += [("Grid/Upper corner", "1.2e-3, 2.05e-3"),
                 ("Bodies/Number of bodies", "2"),
                 ("Bodies/Body 0/Velocity", "0, 0.025"),
                 ("Bodies/Body 1/Shape", "disk"),
                 ("Bodies/Body 1/Center", "5.5e-4, 1.5e-3"),
                 ("Bodies/Body 1/Radius", "5e-4"),
                 ("Bodies/Body 1/Density", "990"),
                 ("Bodies/Body 1/Velocity", "0, -0.025")] + material(1) + \
                [("Walls/bottom/Velocity", "0, 0.05"),
                 ("Walls/top/Point", "0, 2e-3"),
                 ("Walls/top/Velocity", "0, -0.05"),
                 ("Contact/Friction coefficient",
                  "%g" % TWO_DISK_FRICTION)]
    sets += [("Contact/Overlap recovery speed", "%g" % RECOVERY_SPEED),
             ("Contact/Outline motion", motion),
             ("Time/Time step", "%.6g" % dt),
             ("Time/End time", "%.6g" % end_time),
             ("Output/Interval", "0")]
    tag = {"two disks": "two_", "one disk, mu = 1": "mu1_"}.get(scene, "")
    return bl.Run("%s%s_h%g_dt%g" % (tag, motion, h, dt), SCENE, sets,
                  {"scene": scene, "motion": motion, "cell_size": h,
                   "dt": dt}, "mpm")


def approach(stats):
    """d / R: each contact's approach (one disk: half the plates' approach;
    two disks: a quarter of it)."""
    travel = stats["wall_top_position"] + stats["wall_bottom_position"]
    two = stats.get("body_1_mass") is not None
    return travel / (4 if two else 2) / R


def read_reference(stick=False):
    path = REFERENCE_STICK if stick else REFERENCE
    if not os.path.isfile(path):
        return None
    data = np.genfromtxt(path, delimiter=",", names=True)
    return data["d_over_R"], data["force_per_thickness"]


def force_at(stats, d_over_r):
    """The mean plate force averaged over d in [d - WINDOW R, d + WINDOW R]
    (NaN if the run has no row there)."""
    d = approach(stats)
    f = 0.5 * (np.abs(stats["wall_bottom_fy"]) + np.abs(stats["wall_top_fy"]))
    mask = np.abs(d - d_over_r) <= WINDOW
    return float(np.mean(f[mask])) if np.any(mask) else float("nan")


def last_d(rec):
    """The d / R of a run's last row, its force and the reference's there."""
    st = rec.get("stats")
    if not st or "wall_top_position" not in st or st["step"].size == 0:
        return "-"
    d = float(approach(st)[-1])
    f = 0.5 * (abs(float(st["wall_bottom_fy"][-1]))
               + abs(float(st["wall_top_fy"][-1])))
    ref = read_reference(rec.get("scene", "").endswith("mu = 1"))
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
    # a run that stalls is stopped and recorded as failed
    runner.timeout = min(runner.timeout, TIMEOUT)
    records = []
    plan = [(sc, m, h, dt, part) for sc, m, sizes, part in SCENES
            for h in sizes if h in cell_sizes for dt in TIME_STEPS]
    runner.expected = len(plan)
    for scene, motion, h, dt, part in plan:
        rec = runner.run(make_run(scene, motion, h, dt, part * end_time))
        rec["error"] = float("nan")
        for d in CHECK_D:
            rec["F_%g" % d] = float("nan")
        if rec["status"] == "ok":
            errors = []
            for d in check_d:
                if d > 0.2 * part + 1e-9:
                    continue
                rec["F_%g" % d] = force_at(rec["stats"], d)
                own = read_reference(scene.endswith("mu = 1"))
                if own is not None:
                    f_ref = float(np.interp(d, own[0], own[1]))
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
        d = approach(st)
        f = 0.5 * (np.abs(st["wall_bottom_fy"]) + np.abs(st["wall_top_fy"]))
        ax.plot(d, f, "-", color="C%d" % k, linewidth=0.8,
                label="mpmcd, %s, %s, h = R/%g, dt = %g us" % (
                    r["scene"], r["motion"], round(R / r["cell_size"]),
                    r["dt"] * 1e6))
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
        "at 0.05 m/s); and two such disks stacked between the plates, both "
        "plates moving at 0.05 m/s (d: a quarter of the plates' approach; "
        "by symmetry the disks' interface stays a plane without relative "
        "slip and each disk is the one disk between plates, so the same "
        "reference holds for the contact between two deformable bodies, as "
        "long as the column stands: without friction it is an unstable "
        "equilibrium, at h = R/10 the upper disk slid off the lower one "
        "from d = 0.07 R, and with the gap over the node's patch its points "
        "left the grid at d = 0.048 R (R/10) and 0.056 R (R/20); the disks "
        "therefore touch with "
        "`Contact/Friction coefficient` = %g, which the symmetric solution "
        "does not engage); runs: %s; "
        "dt = %s. With `nodes` (the default) a marker next to the "
        "top plate follows a node where the disk has little mass, as the "
        "plate crosses a grid row, and is flung by cells in one step; the "
        "step then fails with a message naming `Contact/Outline motion` "
        "(before that check the outline refined itself without end and the "
        "run stalled). With `points` the markers follow the points' "
        "deformed domains. F: the mean of "
        "the two plates' forces, averaged over d +- %g R. The reference: "
        "`tests/performance/reference/plates_fem.cc`, a boundary-fitted "
        "finite-element solution (deal.II, Q2 elements on a quarter disk, "
        "total Lagrangian, frictionless contact by a primal-dual active "
        "set) converged under refinement, its curve in "
        "`tests/performance/results/plates_fem.csv`; for the runs with "
        "friction coefficient 1 at both plates, the same program with "
        "sticking plates (no slip, `plates_fem 6 DIR stick`), "
        "`tests/performance/results/plates_fem_stick.csv`, within 0.07%% "
        "of the frictionless curve; error = F / F_FEM - 1 "
        "at d = %s R, the largest in size." % (
            RECOVERY_SPEED, TWO_DISK_FRICTION, ", ".join(
                "%s with `Contact/Outline motion` = `%s` at h = %s to "
                "d = %g R" % (sc, m, ", ".join("R/%g" % round(R / h)
                                               for h in sizes), 0.2 * part)
                for sc, m, sizes, part in SCENES),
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
    stick = read_reference(True)
    if stick is not None:
        rows.append(["finite elements, sticking plates (reference of mu = 1)",
                     "-", "-", "-"] +
                    [fmt(float(np.interp(d, stick[0], stick[1])), 4)
                     for d in check_d] + ["-", "-"])
    for r in records:
        rows.append([
            "mpmcd, %s, %s, h = R/%g" % (r["scene"], r["motion"],
                                          round(R / r["cell_size"])),
            "%g us" % (r["dt"] * 1e6),
            "ok" if r["status"] == "ok" else "failed: " + r["message"][:80],
            seconds(r["wall_s"])] +
            [fmt(r["F_%g" % d], 4) for d in check_d] +
            [pct(r["error"], 2) if math.isfinite(r["error"]) else "-",
             last_d(r)])
    lines += [bl.markdown_table(
        ["", "dt", "status", "wall"] +
        ["F at d = %g R [N/m]" % d for d in check_d] +
        ["largest error", "d reached / R (F there; FEM)"],
        rows), ""]
    lines += ["![plate force against d](%s)" % ctx.figure_link(fig), ""]
    return "\n".join(lines)
