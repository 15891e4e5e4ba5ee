"""Benchmark 'hertz': prm/hertz.prm (a disk between two plates, doc/step-1)
against Johnson's law, over resolution, time step, the Newton tolerances and
the contact tolerance.

The error of a run (as tests/hertz and doc/step-1 measure it): F is the
mean of the two plates' forces, 0.5 (wall_top_fy - wall_bottom_fy), d half
the plates' approach, wall_top_position / 2. E_n is the slope of the
least-squares line F = (pi/4) E_n d through the origin over the samples
with 0 < d <= 0.02 R; Johnson's law (scripts/johnson.py, with the E* of
the scene's plane) fitted the same way over the same d gives E_J; the error
is |E_n / E_J - 1|. Beside it, as tests/hertz/johnson_plane_*.cc do, the
largest |F / F_Johnson - 1| at d = 0.005, 0.01, 0.015, 0.02 R, F averaged
over all samples within 0.001 R of each (interpolated linearly from (0, 0)
where a large step leaves none there).
"""

import math
import os
import sys

import numpy as np

import benchlib as bl
from benchlib import fmt, pct, seconds

sys.path.insert(0, os.path.join(bl.TOP, "scripts"))
import johnson  # noqa: E402

NAME = "hertz"
SCENE = "prm/hertz.prm"
# The scene's values, read from its file (they define the base of the sweeps).
SCENE_VALUES = bl.read_prm(os.path.join(bl.TOP, SCENE))
R = float(SCENE_VALUES["Bodies/Body 0/Radius"])
E = float(SCENE_VALUES["Bodies/Body 0/Linear elastic/Young's modulus"])
NU = float(SCENE_VALUES["Bodies/Body 0/Linear elastic/Poisson's ratio"])
PLANE = SCENE_VALUES["Bodies/Body 0/Linear elastic/Plane"]
# the top plate's speed; d (half the approach) grows at half of it
WALL_SPEED = abs(float(SCENE_VALUES["Walls/top/Velocity"].split(",")[1]))
DT_SCENE = float(SCENE_VALUES["Time/Time step"])
EPS1_SCENE = float(SCENE_VALUES["Solver/Displacement tolerance"])
EPS2_SCENE = float(SCENE_VALUES["Solver/Energy tolerance"])
CONTACT_TOL_SCENE = float(SCENE_VALUES["Contact/Tolerance"])
D_MAX = 0.02        # largest d / R used
END_TIME = 4.22e-4  # d = 0.0211 R, as doc/step-1/make_figures.sh
POINT_D = [0.005, 0.01, 0.015, 0.02]

# The sweeps. Resolution xi = dr / R, dr = h / (points per cell).
XI_LIST = [0.1, 0.05, 0.025, 0.0125]
# Time steps tried at each xi, from the scene's 1e-7 (where affordable) up;
# the ladder stops at the first run that fails. 4e-4 s is the largest step
# that still has a sample in d <= 0.02 R (one step covers the range).
DT_LADDER = [1e-7, 1e-6, 3e-6, 1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 4e-4]
# The smallest dt run at each xi (a run at xi = 0.025 and dt = 1e-7 would
# take about 9 minutes, at xi = 0.0125 and 1e-6 about 10).
DT_MIN = {0.1: 1e-7, 0.05: 1e-7, 0.025: 1e-6, 0.0125: 1e-5}
# Same xi from a coarser cell with more points: (cell size, points per cell).
PPC_RUNS = [(5e-5, 1), (1e-4, 4), (5e-5, 4), (2.5e-5, 4)]
PPC_DT = 1e-5
# Newton tolerances (the paper's Fig. 1) and the contact tolerance, at one
# resolution and time step.
TOL_XI, TOL_DT = 0.05, 1e-6
EPS1_LIST = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6]
EPS2_LIST = [1e-3, 1e-6, 1e-9, 1e-12]
CONTACT_TOL_LIST = [1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12]

QUICK = {"XI_LIST": [0.1, 0.05], "DT_LADDER": [1e-5, 1e-4],
         "DT_MIN": {0.1: 1e-5, 0.05: 1e-5}, "PPC_RUNS": [(1e-4, 4)],
         "TOL_XI": 0.1, "TOL_DT": 1e-5, "EPS1_LIST": [1e-1, 1e-4],
         "EPS2_LIST": [1e-3, 1e-9], "CONTACT_TOL_LIST": [1e-4, 1e-8]}

GROUPS = ["xi x dt", "points per cell", "eps1 x eps2", "contact tolerance"]

CSV_COLUMNS = ["group", "xi", "cell_size", "points_per_cell", "dt", "eps1",
               "eps2", "contact_tol", "status", "message", "wall_s", "cpu_s",
               "steps",
               "newton_mean", "newton_max", "sweeps_mean", "dofs_mean",
               "samples", "E_n", "E_johnson", "En_error", "error",
               "F_error_max", "step_compute_s", "t_transfer_to_grid",
               "t_contact_detection", "t_assembly_and_factorisation",
               "t_linear_solve", "t_contact_compliance", "t_contact_solve",
               "t_transfer_to_points", "t_output", "timer_total_s", "load",
               "exe_time", "settings"]


def make_run(group, xi, ppc, dt, eps1=EPS1_SCENE, eps2=EPS2_SCENE,
             tol=CONTACT_TOL_SCENE):
    h = xi * R * ppc
    sets = [("Grid/Cell size", "%.6g" % h),
            ("Bodies/Body 0/Points per cell", str(ppc)),
            ("Time/Time step", "%.6g" % dt),
            ("Time/End time", "%.6g" % END_TIME),
            ("Solver/Displacement tolerance", "%.6g" % eps1),
            ("Solver/Energy tolerance", "%.6g" % eps2),
            ("Contact/Tolerance", "%.6g" % tol)]
    params = {"xi": xi, "cell_size": h, "points_per_cell": ppc, "dt": dt,
              "eps1": eps1, "eps2": eps2, "contact_tol": tol}
    name = "xi%g_ppc%d_dt%g_e1%g_e2%g_tol%g" % (xi, ppc, dt, eps1, eps2, tol)
    return bl.Run(name, SCENE, sets, params, group)


def analyse(rec):
    """Adds E_n, E_johnson, En_error (signed), error, F_error_max, samples."""
    for k in ("E_n", "E_johnson", "En_error", "error", "F_error_max"):
        rec[k] = float("nan")
    rec["samples"] = 0
    s = rec["stats"]
    if rec["status"] != "ok" or not s or "wall_top_position" not in s:
        return rec
    after = s["step"] > 0
    d = 0.5 * s["wall_top_position"][after]
    F = 0.5 * (s["wall_top_fy"][after] - s["wall_bottom_fy"][after])
    finite = np.isfinite(F) & (d > 0)
    d_all, F_all = d[finite], F[finite]   # for the pointwise measure
    inside = d_all <= D_MAX * R * (1 + 1e-9)
    d, F = d_all[inside], F_all[inside]   # for the fit
    rec["samples"] = int(d.size)
    if d.size == 0:
        return rec
    E_star = johnson.e_star(E, NU, PLANE)
    rec["E_n"] = johnson.fit_linear_modulus(d, F)
    rec["E_johnson"] = johnson.fit_linear_modulus(
        d, johnson.johnson_force(d, R, E_star))
    rec["En_error"] = rec["E_n"] / rec["E_johnson"] - 1
    rec["error"] = abs(rec["En_error"])
    # the tests' pointwise measure
    worst = 0.0
    d0 = np.concatenate([[0.0], d_all])
    F0 = np.concatenate([[0.0], F_all])
    for f in POINT_D:
        window = np.abs(d_all / R - f) <= 0.001
        if np.any(window):
            Fp = float(np.mean(F_all[window]))
        elif d_all[-1] >= f * R * (1 - 1e-9):
            Fp = float(np.interp(f * R, d0, F0))
        else:
            continue
        worst = max(worst, abs(Fp / johnson.johnson_force(f * R, R, E_star) - 1))
    rec["F_error_max"] = worst
    return rec


def describe(r):
    """A run's settings, short, for the tables."""
    text = "xi = %g (h = %g, %dx%d points), dt = %g" % (
        r["xi"], r["cell_size"], r["points_per_cell"], r["points_per_cell"],
        r["dt"])
    extra = []
    if r["eps1"] != EPS1_SCENE:
        extra.append("eps1 = %g" % r["eps1"])
    if r["eps2"] != EPS2_SCENE:
        extra.append("eps2 = %g" % r["eps2"])
    if r["contact_tol"] != CONTACT_TOL_SCENE:
        extra.append("tol = %g" % r["contact_tol"])
    return text + (", " + ", ".join(extra) if extra else "")


def main(ctx):
    cfg = dict(XI_LIST=XI_LIST, DT_LADDER=DT_LADDER, DT_MIN=DT_MIN,
               PPC_RUNS=PPC_RUNS, TOL_XI=TOL_XI, TOL_DT=TOL_DT,
               EPS1_LIST=EPS1_LIST, EPS2_LIST=EPS2_LIST,
               CONTACT_TOL_LIST=CONTACT_TOL_LIST)
    if ctx.quick:
        cfg.update(QUICK)
    runner = ctx.runner(NAME)
    ladder = {xi: [dt for dt in cfg["DT_LADDER"] if dt >= cfg["DT_MIN"][xi]]
              for xi in cfg["XI_LIST"]}
    runner.expected = (sum(len(v) for v in ladder.values())
                       + len(cfg["PPC_RUNS"])
                       + len(cfg["EPS1_LIST"]) * len(cfg["EPS2_LIST"])
                       + len(cfg["CONTACT_TOL_LIST"]))
    done = {}     # run name -> record, so that a run shared by two sweeps
    records = []  # is made once

    def get(run):
        if run.name not in done:
            done[run.name] = analyse(runner.run(run))
            records.append(done[run.name])
        rec = done[run.name]
        rec.setdefault("groups", set()).add(run.group)
        return rec

    # 1. resolution x time step: each xi up its dt ladder until a failure
    first_failure = {}
    for xi in cfg["XI_LIST"]:
        for dt in ladder[xi]:
            rec = get(make_run("xi x dt", xi, 2, dt))
            if rec["status"] != "ok":
                first_failure[xi] = rec
                break
    # 2. the same xi with more points in coarser cells
    for h, ppc in cfg["PPC_RUNS"]:
        get(make_run("points per cell", h / (ppc * R), ppc, PPC_DT))
    # 3. Newton tolerances eps1 x eps2 (Fig. 1)
    for eps2 in cfg["EPS2_LIST"]:
        for eps1 in cfg["EPS1_LIST"]:
            get(make_run("eps1 x eps2", cfg["TOL_XI"], 2, cfg["TOL_DT"],
                         eps1=eps1, eps2=eps2))
    # 4. contact tolerance
    for tol in cfg["CONTACT_TOL_LIST"]:
        get(make_run("contact tolerance", cfg["TOL_XI"], 2, cfg["TOL_DT"],
                     tol=tol))
    ctx.n_runs[NAME] = len(records)
    # a run shared by two sweeps is listed (and coloured) under the first
    for r in records:
        r["group"] = min(r["groups"], key=GROUPS.index)

    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    figures = make_figures(ctx, records, cfg)
    ctx.write_section(NAME, report(ctx, records, cfg, first_failure, figures))


# --------------------------------------------------------------------------

def in_group(records, group):
    return [r for r in records if group in r["groups"]]


def make_figures(ctx, records, cfg):
    import matplotlib.pyplot as plt
    files = {}
    files["pareto"] = ctx.figure("hertz_pareto.png")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(14, 5.4))
    label = lambda r: "xi %g/%d, dt %g" % (r["xi"], r["points_per_cell"],
                                           r["dt"])
    bl.pareto_axes(a1, records, "Hertz: E_n against Johnson's law (the paper's"
                   " measure)", r"$|E_n / E_{n,\mathrm{Johnson}} - 1|$",
                   groups=GROUPS, label_of=label, key="error")
    bl.pareto_axes(a2, records, "Hertz: F(d) against Johnson's law at d = "
                   "0.005-0.02 R (the tests' measure)",
                   r"max $|F / F_\mathrm{Johnson} - 1|$", groups=GROUPS,
                   label_of=label, key="F_error_max")
    fig.tight_layout()
    fig.savefig(files["pareto"], dpi=120)
    plt.close(fig)

    # Fig. 1 of the paper: Newton iterations per step against eps1
    files["newton"] = ctx.figure("hertz_newton.png")
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    tol_runs = in_group(records, "eps1 x eps2")
    for k, eps2 in enumerate(cfg["EPS2_LIST"]):
        rs = sorted([r for r in tol_runs if r["eps2"] == eps2
                     and r["status"] == "ok"], key=lambda r: r["eps1"])
        ax.plot([r["eps1"] for r in rs], [r["newton_mean"] for r in rs],
                "-" + bl.MARKERS[k], color="C%d" % k,
                label=r"$\epsilon_2$ = %g" % eps2)
    ax.set_xscale("log")
    ax.invert_xaxis()
    ax.set_xlabel(r"$\epsilon_1$ (Solver/Displacement tolerance)")
    ax.set_ylabel("mean Newton iterations per step")
    ax.set_title(r"Hertz, $\xi$ = %g, dt = %g s" % (cfg["TOL_XI"],
                                                    cfg["TOL_DT"]))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(files["newton"], dpi=130)
    plt.close(fig)

    # error and cost against dt, one line per xi
    files["dt"] = ctx.figure("hertz_dt.png")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.4))
    ladder_runs = in_group(records, "xi x dt")
    for k, xi in enumerate(cfg["XI_LIST"]):
        rs = sorted([r for r in ladder_runs if r["xi"] == xi
                     and r["status"] == "ok"], key=lambda r: r["dt"])
        if not rs:
            continue
        a1.plot([r["dt"] for r in rs], [100 * r["En_error"] for r in rs],
                "-" + bl.MARKERS[k], color="C%d" % k, label=r"$\xi$ = %g" % xi)
        a2.plot([r["dt"] for r in rs], [r["wall_s"] for r in rs],
                "-" + bl.MARKERS[k], color="C%d" % k, label=r"$\xi$ = %g" % xi)
    a1.axhline(0, color="k", linewidth=0.8)
    a1.set_xscale("log")
    a1.set_xlabel("time step dt [s]")
    a1.set_ylabel(r"$E_n / E_{n,\mathrm{Johnson}} - 1$ [%]")
    a1.set_title("Error of E_n")
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.set_xlabel("time step dt [s]")
    a2.set_ylabel("wall time [s]")
    a2.set_title("Cost of the run (d up to 0.021 R)")
    for a in (a1, a2):
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(files["dt"], dpi=130)
    plt.close(fig)

    # the paper's Fig. 6: E_n against xi at each xi's smallest dt, with the
    # linear extrapolation to xi = 0 and Johnson's value
    files["modulus"] = ctx.figure("hertz_modulus.png")
    per_xi, fit = extrapolation(records)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    if per_xi:
        xs = sorted(per_xi)
        ax.plot(xs, [per_xi[x]["E_n"] / 1e6 for x in xs], "o", color="C0",
                label=r"$E_n$, 2x2 points, smallest dt of each $\xi$")
        ppc = [r for r in in_group(records, "points per cell")
               if r["status"] == "ok" and math.isfinite(r["E_n"])]
        if ppc:
            ax.plot([r["xi"] for r in ppc], [r["E_n"] / 1e6 for r in ppc], "s",
                    color="C1", label=r"$E_n$, 1x1 or 4x4 points, dt = %g s"
                    % PPC_DT)
        EJ = per_xi[xs[0]]["E_johnson"]
        ax.axhline(EJ / 1e6, color="k", linestyle="--",
                   label="Johnson, same fit: %.4g MPa" % (EJ / 1e6))
        if fit:
            slope, intercept, used = fit
            xx = np.array([0.0, max(used)])
            ax.plot(xx, (intercept + slope * xx) / 1e6, ":", color="C0",
                    label=r"extrapolation from $\xi$ = %s: %.4g MPa" % (
                        ", ".join("%g" % x for x in used), intercept / 1e6))
    ax.set_xlim(left=0)
    ax.set_xlabel(r"$\xi = \Delta r / R$")
    ax.set_ylabel(r"$E_n$ [MPa]")
    ax.set_title("Effective modulus (the paper's Fig. 6), plane %s" % PLANE)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="lower right")
    fig.tight_layout()
    fig.savefig(files["modulus"], dpi=130)
    plt.close(fig)
    return files


def extrapolation(records):
    """({xi: the ladder's run at the smallest dt of that xi}, (slope,
    intercept, [xi used]) of the line E_n(xi) through the three finest, or
    None)."""
    per_xi = {}
    for r in in_group(records, "xi x dt"):
        if r["status"] != "ok" or not math.isfinite(r["E_n"]):
            continue
        if r["xi"] not in per_xi or r["dt"] < per_xi[r["xi"]]["dt"]:
            per_xi[r["xi"]] = r
    used = sorted(per_xi)[:3]
    if len(used) < 2:
        return per_xi, None
    slope, intercept = np.polyfit(np.array(used),
                                  np.array([per_xi[v]["E_n"] for v in used]), 1)
    return per_xi, (slope, intercept, used)


def report(ctx, records, cfg, first_failure, figures):
    ej = [r["E_johnson"] for r in records if math.isfinite(r["E_johnson"])]
    lines = ["## hertz: a disk between two plates (prm/hertz.prm)", "",
             ctx.header(NAME, records), ""]
    lines += [
        "**What was run.** `prm/hertz.prm` (plane %s, linear elastic, "
        "%s shape functions, %s solver, scene time step %g s) with "
        "`Time/End time` = %g s (d up to %.3g R) and, as `--set` overrides:"
        % (PLANE, SCENE_VALUES["Grid/Shape functions"],
           SCENE_VALUES["Solver/Linear solver"], DT_SCENE, END_TIME,
           END_TIME * WALL_SPEED / 2 / R), "",
        "- *xi x dt*: resolution xi = dr/R = %s (2x2 points per cell, "
        "`Grid/Cell size` = 2 xi R), each with the time steps %s s from %s "
        "up, until the first run that fails (dt = 4e-4 s is one step over "
        "the whole range d <= 0.02 R);" % (
            ", ".join("%g" % x for x in cfg["XI_LIST"]),
            ", ".join("%g" % x for x in cfg["DT_LADDER"]),
            ", ".join("%g at xi = %g" % (cfg["DT_MIN"][x], x)
                      for x in cfg["XI_LIST"])),
        "- *points per cell*: the same xi from coarser cells with more points "
        "(`Bodies/Body 0/Points per cell`, xi = h / (n R)): %s, dt = %g s;" % (
            ", ".join("h = %g with %dx%d" % (h, n, n)
                      for h, n in cfg["PPC_RUNS"]), PPC_DT),
        "- *eps1 x eps2*: `Solver/Displacement tolerance` eps1 = %s against "
        "`Solver/Energy tolerance` eps2 = %s at xi = %g, dt = %g s;" % (
            ", ".join("%g" % x for x in cfg["EPS1_LIST"]),
            ", ".join("%g" % x for x in cfg["EPS2_LIST"]),
            cfg["TOL_XI"], cfg["TOL_DT"]),
        "- *contact tolerance*: `Contact/Tolerance` = %s at the same xi and "
        "dt." % ", ".join("%g" % x for x in cfg["CONTACT_TOL_LIST"]),
        "",
        "Otherwise the scene's values: eps1 = %g, eps2 = %g, contact "
        "tolerance %g." % (EPS1_SCENE, EPS2_SCENE, CONTACT_TOL_SCENE), "",
        "**Error.** F = the mean of the two plates' forces, d = half the "
        "plates' approach; E_n = the slope of the least-squares line "
        "F = (pi/4) E_n d through the origin over the samples with "
        "0 < d <= 0.02 R (doc/step-1's Fig. 6), against Johnson's law fitted "
        "the same way over the same d (E_J = %s to %s MPa over the runs' "
        "samples; E* = %s MPa in plane %s): error = |E_n / E_J - 1|. The "
        "column max|F/F_J - 1| "
        "is the tests' pointwise measure (tests/hertz: F averaged over "
        "+-0.001 R around d = 0.005, 0.01, 0.015, 0.02 R, interpolated "
        "linearly from (0, 0) where a large step leaves no sample there). "
        "The E_n error is the benchmark's `error` column (the Pareto plot's "
        "left panel, the first table below); the pointwise one is given "
        "beside it everywhere, because a run with few samples can have a "
        "good slope and a wrong curve. Wall time: the whole run, setup "
        "included." % (
            fmt(min(ej) / 1e6, 4) if ej else "-",
            fmt(max(ej) / 1e6, 4) if ej else "-",
            fmt(johnson.e_star(E, NU, PLANE) / 1e6, 4), PLANE), ""]

    # the table
    rows = []
    for r in sorted(records, key=lambda r: (
            ["xi x dt", "points per cell", "eps1 x eps2",
             "contact tolerance"].index(r["group"]),
            r["eps2"], -r["eps1"], -r["contact_tol"], -r["xi"], r["dt"])):
        rows.append([r["group"], fmt(r["xi"]), "%dx%d" % (
            r["points_per_cell"], r["points_per_cell"]), fmt(r["dt"]),
            fmt(r["eps1"]), fmt(r["eps2"]), fmt(r["contact_tol"]),
            "ok" if r["status"] == "ok" else "failed: " + r["message"][:80],
            seconds(r["wall_s"]), fmt(r["steps"]), fmt(r["newton_mean"]),
            fmt(r["sweeps_mean"]), fmt(r["dofs_mean"], 4), fmt(r["samples"]),
            fmt(r["E_n"] / 1e6 if math.isfinite(r["E_n"]) else None, 4),
            pct(r["En_error"]), pct(r["F_error_max"])])
    lines += ["### Runs", "", bl.markdown_table(
        ["sweep", "xi", "points", "dt [s]", "eps1", "eps2", "contact tol",
         "status", "wall", "steps", "Newton/step", "sweeps/step", "dofs",
         "samples", "E_n [MPa]", "E_n/E_J - 1", "max abs(F/F_J - 1)"], rows),
        ""]

    lines += ["### Figures", "",
              "Error against wall time, by E_n (left) and pointwise "
              "(right); ringed: the Pareto-optimal runs (no other run is "
              "both cheaper and more accurate):", "",
              "![Hertz Pareto](%s)" % ctx.figure_link(figures["pareto"]), "",
              "The paper's Fig. 1, mean Newton iterations per step against "
              "eps1, one curve per eps2:", "",
              "![Hertz Newton](%s)" % ctx.figure_link(figures["newton"]), "",
              "Error of E_n and wall time against the time step, one line "
              "per resolution:", "",
              "![Hertz dt](%s)" % ctx.figure_link(figures["dt"]), "",
              "E_n against the resolution, extrapolated to xi = 0 (the "
              "paper's Fig. 6):", "",
              "![Hertz modulus](%s)" % ctx.figure_link(figures["modulus"]),
              ""]

    lines += ["### What the runs say", ""]
    lines += conclusions(records, cfg, first_failure)
    lines += ["", "### What to choose (hertz)", "",
              "The cheapest run of the sweep that reaches each error level, "
              "by E_n against Johnson's law (the paper's measure):", "",
              bl.choose_table(records, describe), "",
              "and by the largest pointwise error of F at d = 0.005, 0.01, "
              "0.015, 0.02 R (the tests' measure, which also sees the shape "
              "of F(d)):", "",
              bl.choose_table(records, describe, key="F_error_max"), ""]
    return "\n".join(lines)


def spread(values):
    """'stays at x' or 'is between x and y' for relative errors."""
    lo, hi = pct(min(values), 3), pct(max(values), 3)
    return "stays at %s" % lo if lo == hi else "is between %s and %s" % (lo, hi)


def conclusions(records, cfg, first_failure):
    out = []
    def good(r):
        return r["status"] == "ok" and math.isfinite(r["error"])

    ok = [r for r in records if good(r)]
    ladder = [r for r in in_group(records, "xi x dt") if good(r)]
    if not ok:
        return ["- No run succeeded."]
    # finest resolution, smallest dt
    finest_xi = min(r["xi"] for r in ladder) if ladder else None
    if ladder:
        fine = min([r for r in ladder if r["xi"] == finest_xi],
                   key=lambda r: r["dt"])
        out.append("- The finest run of the ladder, %s, has E_n = %s MPa, "
                   "%s against Johnson's %s MPa; its pointwise error is at "
                   "most %s; %s of wall time." % (
                       describe(fine), fmt(fine["E_n"] / 1e6, 4),
                       pct(fine["En_error"]), fmt(fine["E_johnson"] / 1e6, 4),
                       pct(fine["F_error_max"]), seconds(fine["wall_s"])))
    best = min(ok, key=lambda r: r["error"])
    text = ("- The smallest E_n error is that of %s: %s with %d sample%s "
            "of F in d <= 0.02 R, %s." % (describe(best), pct(best["error"]),
                                          best["samples"],
                                          "" if best["samples"] == 1 else "s",
                                          seconds(best["wall_s"])))
    if best["samples"] < 8:
        text += (" With so few samples E_n is the slope of a secant and "
                 "does not see the shape of F(d): the pointwise error of that "
                 "run is %s." % pct(best["F_error_max"]))
    out.append(text)
    bestp = min([r for r in ok if math.isfinite(r["F_error_max"])],
                key=lambda r: r["F_error_max"], default=None)
    if bestp:
        out.append("- The smallest pointwise error is that of %s: %s (E_n "
                   "error %s), %s." % (describe(bestp),
                                       pct(bestp["F_error_max"]),
                                       pct(bestp["En_error"]),
                                       seconds(bestp["wall_s"])))
    for key, name in (("error", "E_n"), ("F_error_max", "pointwise")):
        for t in (0.1, 0.01, 0.001):
            c = bl.cheapest_within(records, t, key=key)
            out.append("- %s error within %s: %s." % (
                name, pct(t, 3), "no run" if c is None else
                "the cheapest run is %s, %s (E_n error %s, pointwise %s)" % (
                    describe(c), seconds(c["wall_s"]), pct(c["En_error"]),
                    pct(c["F_error_max"]))))
    # extrapolation of E_n in xi from the smallest dt of each xi
    per_xi, fit = extrapolation(records)
    if fit:
        slope, intercept, xis = fit
        EJ = per_xi[xis[0]]["E_johnson"]
        out.append("- E_n extrapolated linearly to xi = 0 from the %d finest "
                   "resolutions (xi = %s, each at its smallest dt): %s MPa, "
                   "%s against Johnson's %s MPa (E_n at these xi: %s MPa)." % (
                       len(xis), ", ".join("%g" % v for v in xis),
                       fmt(intercept / 1e6, 4), pct(intercept / EJ - 1),
                       fmt(EJ / 1e6, 4),
                       ", ".join(fmt(per_xi[v]["E_n"] / 1e6, 4) for v in xis)))
    # time step: the spread over dt at each xi, and the largest converging
    for xi in cfg["XI_LIST"]:
        rs = sorted([r for r in ladder if r["xi"] == xi], key=lambda r: r["dt"])
        if not rs:
            continue
        err = [r["En_error"] for r in rs]
        text = ("- xi = %g: over dt = %g to %g s the E_n error goes from %s "
                "to %s (range %s to %s), the wall time from %s to %s; " % (
                    xi, rs[0]["dt"], rs[-1]["dt"], pct(err[0]), pct(err[-1]),
                    pct(min(err)), pct(max(err)), seconds(rs[0]["wall_s"]),
                    seconds(rs[-1]["wall_s"])))
        if xi in first_failure:
            f = first_failure[xi]
            text += ("the largest dt that converged is %g s; dt = %g s "
                     "failed: \"%s\"." % (rs[-1]["dt"], f["dt"],
                                         f["message"][:160]))
        else:
            text += ("every dt up to %g s converged (the largest step with "
                     "a sample in d <= 0.02 R), so the limit is the scene's "
                     "range, not convergence." % rs[-1]["dt"])
        out.append(text)
    # points per cell against cell size at equal xi
    ppc = [r for r in in_group(records, "points per cell") if good(r)]
    for r in ppc:
        twin = [q for q in ladder if abs(q["xi"] - r["xi"]) < 1e-12
                and q["dt"] == r["dt"] and q["points_per_cell"] == 2]
        if twin:
            q = twin[0]
            out.append("- xi = %g from h = %g with %dx%d points: error %s, "
                       "%s, %s dofs; from h = %g with 2x2: error %s, %s, "
                       "%s dofs (dt = %g s)." % (
                           r["xi"], r["cell_size"], r["points_per_cell"],
                           r["points_per_cell"], pct(r["En_error"]),
                           seconds(r["wall_s"]), fmt(r["dofs_mean"], 4),
                           q["cell_size"], pct(q["En_error"]),
                           seconds(q["wall_s"]), fmt(q["dofs_mean"], 4),
                           r["dt"]))
        else:
            out.append("- xi = %g from h = %g with %dx%d points: error %s, "
                       "%s, %s dofs (dt = %g s)." % (
                           r["xi"], r["cell_size"], r["points_per_cell"],
                           r["points_per_cell"], pct(r["En_error"]),
                           seconds(r["wall_s"]), fmt(r["dofs_mean"], 4),
                           r["dt"]))
    # at equal cell size: more points per cell
    for r in ppc:
        twin = [q for q in ladder if abs(q["cell_size"] - r["cell_size"]) < 1e-15
                and q["dt"] == r["dt"] and q["points_per_cell"] == 2]
        if twin:
            q = twin[0]
            out.append("- At h = %g: %dx%d points per cell give E_n error %s "
                       "(pointwise %s), 2x2 give %s (pointwise %s)." % (
                           r["cell_size"], r["points_per_cell"],
                           r["points_per_cell"], pct(r["En_error"]),
                           pct(r["F_error_max"]), pct(q["En_error"]),
                           pct(q["F_error_max"])))
    # Newton tolerances
    tol = [r for r in in_group(records, "eps1 x eps2") if good(r)]
    if tol:
        lo = min(tol, key=lambda r: r["newton_mean"])
        hi = max(tol, key=lambda r: r["newton_mean"])
        errs = [r["En_error"] for r in tol]
        walls = [r["wall_s"] for r in tol]
        out.append("- Newton tolerances (xi = %g, dt = %g s): from %s "
                   "iterations a step (eps1 = %g, eps2 = %g) to %s (eps1 = %g, "
                   "eps2 = %g); the E_n error %s, the wall time is between "
                   "%s and %s." % (
                       cfg["TOL_XI"], cfg["TOL_DT"], fmt(lo["newton_mean"]),
                       lo["eps1"], lo["eps2"], fmt(hi["newton_mean"]),
                       hi["eps1"], hi["eps2"], spread(errs),
                       seconds(min(walls)), seconds(max(walls))))
    nfail = [r for r in in_group(records, "eps1 x eps2") if not good(r)]
    if nfail:
        out.append("- Newton tolerances that failed: %s." % "; ".join(
            "eps1 = %g, eps2 = %g: \"%s\"" % (r["eps1"], r["eps2"],
                                              r["message"][:100])
            for r in nfail))
    ct = sorted([r for r in in_group(records, "contact tolerance") if good(r)],
                key=lambda r: -r["contact_tol"])
    if ct:
        out.append("- Contact tolerance %s: errors %s, Gauss-Seidel sweeps "
                   "per step %s, wall times %s." % (
                       ", ".join("%g" % r["contact_tol"] for r in ct),
                       ", ".join(pct(r["En_error"]) for r in ct),
                       ", ".join(fmt(r["sweeps_mean"]) for r in ct),
                       ", ".join(seconds(r["wall_s"]) for r in ct)))
    cfail = [r for r in in_group(records, "contact tolerance") if not good(r)]
    for r in cfail:
        out.append("- Contact tolerance %g failed: \"%s\"." % (
            r["contact_tol"], r["message"][:120]))
    return out
