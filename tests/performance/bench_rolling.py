"""Benchmark 'rolling': prm/rolling.prm (a soft disk rolling down a 45 degree
incline with mu = 0.6, doc/step-2) over resolution and time step.

The error of a run: s = (x_cm - x_0) / (g t^2 sin(theta)) by the least-
squares fit over the run that doc/step-2/rolling_analysis.py makes (its
function analyse(), imported), against the rigid disk's rolling without
slip, s = 1/3: error = |s - 1/3| / (1/3) = |3 s - 1|.
"""

import importlib.util
import math
import os


import benchlib as bl
from benchlib import fmt, pct, seconds

NAME = "rolling"
SCENE = "prm/rolling.prm"
SCENE_VALUES = bl.read_prm(os.path.join(bl.TOP, SCENE))
R = float(SCENE_VALUES["Bodies/Body 0/Radius"])
ANGLE = float(SCENE_VALUES["Physics/Incline angle"])
METHOD = SCENE_VALUES["Physics/Incline method"]
GRAVITY = math.hypot(*[float(x) for x in
                       SCENE_VALUES["Physics/Gravity"].split(",")])
DT_SCENE = float(SCENE_VALUES["Time/Time step"])
END_TIME = float(SCENE_VALUES["Time/End time"])   # the paper's 0.02 s
S_EXACT = 1.0 / 3.0

XI_LIST = [0.1, 0.05, 0.025, 0.0125]
# Time steps from below the scene's 10 us up; each xi's ladder stops at its
# first failure.
DT_LADDER = [2.5e-6, 5e-6, 1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3]
# smallest dt per xi (xi = 0.0125 at dt = 1e-5 would take about 10 minutes)
DT_MIN = {0.1: 2.5e-6, 0.05: 5e-6, 0.025: 1e-5, 0.0125: 5e-5}
QUICK = {"XI_LIST": [0.1], "DT_LADDER": [1e-5, 1e-4, 1e-3],
         "DT_MIN": {0.1: 1e-5}, "END_TIME": 0.005}

CSV_COLUMNS = ["group", "xi", "cell_size", "dt", "end_time", "status",
               "message", "wall_s", "cpu_s", "steps", "newton_mean", "newton_max",
               "sweeps_mean", "dofs_mean", "s_fit", "s_end", "s_error",
               "error", "spin", "lift_over_R", "step_compute_s",
               "t_transfer_to_grid", "t_contact_detection",
               "t_assembly_and_factorisation", "t_linear_solve",
               "t_contact_compliance", "t_contact_solve",
               "t_transfer_to_points", "t_output", "timer_total_s", "load",
               "exe_time", "settings"]


def _rolling_analysis():
    """doc/step-2/rolling_analysis.py as a module."""
    path = os.path.join(bl.TOP, "doc", "step-2", "rolling_analysis.py")
    spec = importlib.util.spec_from_file_location("rolling_analysis", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def make_run(xi, dt, end_time):
    h = 2 * xi * R
    sets = [("Grid/Cell size", "%.6g" % h), ("Time/Time step", "%.6g" % dt),
            ("Time/End time", "%.6g" % end_time)]
    params = {"xi": xi, "cell_size": h, "dt": dt, "end_time": end_time}
    return bl.Run("xi%g_dt%g_end%g" % (xi, dt, end_time), SCENE, sets, params,
                  "xi = %g" % xi)


def analyse(rec, module):
    for k in ("s_fit", "s_end", "s_error", "error", "spin", "lift_over_R"):
        rec[k] = float("nan")
    if rec["status"] != "ok":
        return rec
    path = os.path.join(rec["dir"], "statistics.csv")
    try:
        a = module.analyse(path, ANGLE, METHOD, R, GRAVITY)
    except (ValueError, ZeroDivisionError, KeyError, IndexError) as e:
        rec["status"] = "failed"
        rec["message"] = "analysis: %s" % e
        return rec
    rec["s_fit"] = a["s_fit"]
    rec["s_end"] = a["s_end"]
    rec["s_error"] = a["s_fit"] / S_EXACT - 1
    rec["error"] = abs(rec["s_error"])
    rec["spin"] = a["spin"]
    rec["lift_over_R"] = a["lift"]
    return rec


def missed_by_neighbours(c, ok, threshold):
    """The two runs next to c in dt (same xi) if both miss the threshold
    that c reaches, else None: the error then crosses zero at c, which is
    luck of the sampling, not convergence."""
    same = sorted([r for r in ok if r["xi"] == c["xi"]], key=lambda r: r["dt"])
    k = next(i for i, r in enumerate(same) if r is c)
    near = [same[j] for j in (k - 1, k + 1) if 0 <= j < len(same)]
    if len(near) == 2 and all(r["error"] > threshold for r in near):
        return near
    return None


def isolated(c, ok, threshold):
    """The warning of missed_by_neighbours() as a sentence, or ''."""
    near = missed_by_neighbours(c, ok, threshold)
    if not near:
        return ""
    return ("; but its neighbours in dt at the same xi, %s, have %s: "
            "3s - 1 changes sign there, so this is a zero crossing, not "
            "a converged result" % (
                " and ".join("%g s" % r["dt"] for r in near),
                " and ".join(pct(r["s_error"]) for r in near)))


def short_note(c, ok, threshold):
    """The warning of missed_by_neighbours() for a table cell, or ''."""
    near = missed_by_neighbours(c, ok, threshold)
    if not near:
        return ""
    return "a zero crossing: the neighbouring dt give %s" % " and ".join(
        pct(r["s_error"]) for r in near)


def describe(r):
    return "xi = %g (h = %g), dt = %g" % (r["xi"], r["cell_size"], r["dt"])


def main(ctx):
    xi_list = QUICK["XI_LIST"] if ctx.quick else XI_LIST
    dt_ladder = QUICK["DT_LADDER"] if ctx.quick else DT_LADDER
    dt_min = QUICK["DT_MIN"] if ctx.quick else DT_MIN
    end_time = QUICK["END_TIME"] if ctx.quick else END_TIME
    module = _rolling_analysis()
    runner = ctx.runner(NAME)
    ladders = {xi: [dt for dt in dt_ladder if dt >= dt_min[xi]]
               for xi in xi_list}
    runner.expected = sum(len(v) for v in ladders.values())
    records, first_failure = [], {}
    for xi in xi_list:
        for dt in ladders[xi]:
            rec = analyse(runner.run(make_run(xi, dt, end_time)), module)
            records.append(rec)
            if rec["status"] != "ok":
                first_failure[xi] = rec
                break
    ctx.n_runs[NAME] = len(records)
    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    figures = make_figures(ctx, records, xi_list)
    ctx.write_section(NAME, report(ctx, records, xi_list, dt_ladder, dt_min,
                                   end_time, first_failure, figures))


def make_figures(ctx, records, xi_list):
    import matplotlib.pyplot as plt
    files = {"pareto": ctx.figure("rolling_pareto.png"),
             "dt": ctx.figure("rolling_dt.png")}
    bl.plot_pareto(files["pareto"], records,
                   "Rolling disk (prm/rolling.prm): error against cost",
                   r"$|s/(1/3) - 1|$",
                   groups=["xi = %g" % x for x in xi_list],
                   label_of=lambda r: "xi %g, dt %g" % (r["xi"], r["dt"]))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.4))
    for k, xi in enumerate(xi_list):
        rs = sorted([r for r in records if r["xi"] == xi and r["status"] == "ok"],
                    key=lambda r: r["dt"])
        if not rs:
            continue
        a1.plot([r["dt"] for r in rs], [100 * r["s_error"] for r in rs],
                "-" + bl.MARKERS[k], color="C%d" % k, label=r"$\xi$ = %g" % xi)
        a2.plot([r["dt"] for r in rs], [r["wall_s"] for r in rs],
                "-" + bl.MARKERS[k], color="C%d" % k, label=r"$\xi$ = %g" % xi)
    a1.axhline(0, color="k", linewidth=0.8)
    a1.set_xscale("log")
    a1.set_xlabel("time step dt [s]")
    a1.set_ylabel(r"$3 s - 1$ [%]")
    a1.set_title("Error of s (least-squares fit over the run)")
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.set_xlabel("time step dt [s]")
    a2.set_ylabel("wall time [s]")
    a2.set_title("Cost of the run")
    for a in (a1, a2):
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(files["dt"], dpi=130)
    plt.close(fig)
    return files


def report(ctx, records, xi_list, dt_ladder, dt_min, end_time, first_failure,
           figures):
    lines = ["## rolling: a disk rolling down an incline (prm/rolling.prm)",
             "", ctx.header(NAME, records), ""]
    used = next((bl.run_parameters(r) for r in records
                 if r["status"] == "ok"), {})
    lines += [
        "**What was run.** `prm/rolling.prm` (%g degrees, `%s`, wall "
        "friction %s, wall contacts on the `%s`) to `Time/End time` = %g s, "
        "at xi = %s (`Grid/Cell size` = 2 xi R), each with the time steps "
        "%s s from %s up until the first failure. The scene's values "
        "otherwise (eps1 = %s, eps2 = %s, contact tolerance %s, scene time "
        "step %g s)." % (
            ANGLE, METHOD,
            used.get("Walls/incline/Friction coefficient", "?"),
            used.get("Contact/Wall contacts", "?"),
            end_time, ", ".join("%g" % x for x in xi_list),
            ", ".join("%g" % x for x in dt_ladder),
            ", ".join("%g at xi = %g" % (dt_min[x], x) for x in xi_list),
            used.get("Solver/Displacement tolerance", "?"),
            used.get("Solver/Energy tolerance", "?"),
            used.get("Contact/Tolerance", "?"), DT_SCENE), "",
        "**Error.** s = (x_cm - x_0) / (g t^2 sin theta) by "
        "`doc/step-2/rolling_analysis.py` (least squares over all steps), "
        "against 1/3, the rigid disk rolling without slip: error = "
        "|3 s - 1|. omega R / v at the end and the largest lift of the "
        "centre off the plane are listed beside it.", ""]
    rows = []
    for r in sorted(records, key=lambda r: (-r["xi"], r["dt"])):
        rows.append([fmt(r["xi"]), fmt(r["dt"]),
                     "ok" if r["status"] == "ok" else "failed: " + r["message"][:90],
                     seconds(r["wall_s"]), fmt(r["steps"]),
                     fmt(r["newton_mean"]), fmt(r["sweeps_mean"]),
                     fmt(r["dofs_mean"], 4), fmt(r["s_fit"], 5),
                     pct(r["s_error"]), fmt(r["spin"], 4),
                     fmt(r["lift_over_R"], 2)])
    lines += ["### Runs", "", bl.markdown_table(
        ["xi", "dt [s]", "status", "wall", "steps", "Newton/step",
         "sweeps/step", "dofs", "s (fit)", "3s - 1", "omega R/v (end)",
         "lift / R"], rows), ""]
    lines += ["### Figures", "",
              "![Rolling Pareto](%s)" % ctx.figure_link(figures["pareto"]), "",
              "![Rolling dt](%s)" % ctx.figure_link(figures["dt"]), ""]
    lines += ["### What the runs say", ""]
    ok = [r for r in records if r["status"] == "ok" and math.isfinite(r["error"])]
    if ok:
        best = min(ok, key=lambda r: r["error"])
        lines.append("- The most accurate run: %s, s = %s (%s), %s." % (
            describe(best), fmt(best["s_fit"], 5), pct(best["s_error"]),
            seconds(best["wall_s"])))
        for t in (0.1, 0.01, 0.001):
            c = bl.cheapest_within(records, t)
            lines.append("- Within %s: %s." % (
                pct(t, 3), "no run" if c is None else
                "the cheapest run is %s, %s (s = %s, error %s)%s" % (
                    describe(c), seconds(c["wall_s"]), fmt(c["s_fit"], 5),
                    pct(c["error"]), isolated(c, ok, t))))
        # at the scene's dt: s against xi
        scene = sorted([r for r in ok if r["dt"] == DT_SCENE],
                       key=lambda r: -r["xi"])
        if scene:
            lines.append("- At the scene's dt = %g s, 3s - 1 is %s at xi = "
                         "%s." % (DT_SCENE,
                                  ", ".join(pct(r["s_error"]) for r in scene),
                                  ", ".join("%g" % r["xi"] for r in scene)))
        for xi in xi_list:
            rs = sorted([r for r in ok if r["xi"] == xi], key=lambda r: r["dt"])
            if not rs:
                continue
            if len(rs) == 1:
                text = ("- xi = %g: only dt = %g s ran, 3s - 1 = %s, %s; " % (
                    xi, rs[0]["dt"], pct(rs[0]["s_error"]),
                    seconds(rs[0]["wall_s"])))
            else:
                text = ("- xi = %g: dt = %s s give 3s - 1 = %s, wall times "
                        "%s; " % (xi, ", ".join("%g" % r["dt"] for r in rs),
                                  ", ".join(pct(r["s_error"]) for r in rs),
                                  ", ".join(seconds(r["wall_s"]) for r in rs)))
            if xi in first_failure:
                f = first_failure[xi]
                text += ("the largest dt that ran is %g s (at the end of "
                         "the run, rolling at v = (2/3) g sin(theta) t, the "
                         "disk moves %.2g cells a step); dt = %g s failed: "
                         "\"%s\"." % (
                             rs[-1]["dt"],
                             rs[-1]["dt"] * (2.0 / 3.0) * GRAVITY *
                             math.sin(math.radians(ANGLE)) * end_time
                             / rs[-1]["cell_size"], f["dt"],
                             f["message"][:150]))
            else:
                text += "no dt of the ladder failed."
            lines.append(text)
    else:
        lines.append("- No run succeeded.")
    lines += ["", "### What to choose (rolling)", "",
              "The cheapest run that reaches each error level in s:", "",
              bl.choose_table(records, describe, note=lambda r, t: short_note(
                  r, [q for q in records if q["status"] == "ok"
                      and math.isfinite(q["error"])], t)), ""]
    return "\n".join(lines)
