"""Benchmark 'compaction': prm/compaction.prm (30 neo-Hookean disks
compressed by the top wall at 5 m/s, doc/step-3), truncated, over cell size
and time step.

The full run (End time 4.5e-4 s) takes minutes per setting; the sweep stops
at END_TIME, eps = ln(h0/h) of about 0.08, the dynamic first regime of the
compaction.

The error of a run is that of its curve phi(sigma) against the reference
run's (the finest cell size at the smallest time step). Its top stress jumps
with the impacts and is not monotonic over this part of the run, so phi is
not a function of sigma there; both runs' curves are instead compared along
their common parameter, the vertical strain eps = ln(h0/h) (statistics
column vertical_strain: the same for every run, since the top wall moves at
a prescribed speed): phi (packing_fraction) of the run is interpolated
linearly against vertical_strain at the reference's samples, and

    error = max over eps of |phi_run(eps) / phi_ref(eps) - 1|,

over 0 < eps <= the smaller of the two runs' last eps. The stress side of
the curve is given beside it: sigma_error = |<sigma>_run / <sigma>_ref - 1|,
<sigma> the mean of top_stress over the same eps range (trapezoidal rule in
eps).
"""

import math
import os

import numpy as np

import benchlib as bl
from benchlib import fmt, pct, seconds

NAME = "compaction"
SCENE = "prm/compaction.prm"
R_MEAN = 5e-4
BOX_WIDTH = 5e-3
MARGIN = 3e-4       # the scene's grid margin around the box
END_TIME = 1e-4     # eps = ln(h0 / (h0 - 5 m/s * END_TIME)) ~ 0.08

# (cell size, [time steps]): the cell sizes divide the box width, so that the
# side walls lie on grid lines at every resolution, as in the scene.
PLAN = [(2e-4, [2e-6, 1e-6, 0.5e-6]),
        (1.25e-4, [2e-6, 1e-6, 0.5e-6]),
        (1e-4, [2e-6, 1e-6, 0.5e-6]),
        (6.25e-5, [1e-6]),
        (5e-5, [2e-6, 1e-6, 0.5e-6])]
QUICK_PLAN = [(2e-4, [2e-6, 1e-6]), (1.25e-4, [2e-6])]
QUICK_END_TIME = 2e-5

CSV_COLUMNS = ["group", "cell_size", "h_over_R", "dt", "end_time", "status",
               "message", "wall_s", "cpu_s", "steps", "newton_mean", "newton_max",
               "sweeps_mean", "dofs_mean", "eps_end", "phi_end", "reference",
               "error", "phi_error_rms", "sigma_mean", "sigma_error",
               "step_compute_s", "t_transfer_to_grid", "t_contact_detection",
               "t_assembly_and_factorisation", "t_linear_solve",
               "t_contact_compliance", "t_contact_solve",
               "t_transfer_to_points", "t_output", "timer_total_s", "load",
               "exe_time", "settings"]


def make_run(h, dt, end_time):
    cells = math.ceil(MARGIN / h - 1e-9)
    lo = -cells * h
    sets = [("Grid/Cell size", "%.6g" % h),
            ("Grid/Lower corner", "%.6g, %.6g" % (lo, lo)),
            ("Grid/Upper corner", "%.6g, 6.6e-3" % (BOX_WIDTH - lo)),
            ("Time/Time step", "%.6g" % dt),
            ("Time/End time", "%.6g" % end_time)]
    params = {"cell_size": h, "h_over_R": h / R_MEAN, "dt": dt,
              "end_time": end_time}
    return bl.Run("h%g_dt%g_end%g" % (h, dt, end_time), SCENE, sets, params,
                  "h = %g (R/%.3g)" % (h, R_MEAN / h))


def curve(rec):
    """(eps, phi, sigma) of a run's steps, eps increasing."""
    s = rec["stats"]
    eps = s["vertical_strain"]
    order = np.argsort(eps, kind="stable")
    return eps[order], s["packing_fraction"][order], s["top_stress"][order]


def mean_over(eps, y, lo, hi):
    """Mean of y(eps) over [lo, hi] by the trapezoidal rule on the samples
    inside, with linearly interpolated end points."""
    inside = (eps > lo) & (eps < hi)
    x = np.concatenate([[lo], eps[inside], [hi]])
    v = np.concatenate([[np.interp(lo, eps, y)], y[inside],
                        [np.interp(hi, eps, y)]])
    return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(x)) / (hi - lo))


def analyse(records):
    """Adds eps_end, phi_end, and the errors against the reference run."""
    for r in records:
        for k in ("eps_end", "phi_end", "error", "phi_error_rms",
                  "sigma_mean", "sigma_error"):
            r[k] = float("nan")
        r["reference"] = ""
        if r["status"] == "ok" and r["stats"] and "vertical_strain" in r["stats"]:
            eps, phi, _ = curve(r)
            r["eps_end"], r["phi_end"] = float(eps[-1]), float(phi[-1])
    ok = [r for r in records if r["status"] == "ok"
          and math.isfinite(r["eps_end"]) and r["eps_end"] > 0]
    if not ok:
        return None
    ref = min(ok, key=lambda r: (r["cell_size"], r["dt"]))
    ref["reference"] = "yes"
    e_ref, phi_ref, sig_ref = curve(ref)
    for r in ok:
        e, phi, sig = curve(r)
        top = min(e[-1], e_ref[-1])
        at = (e_ref > 0) & (e_ref <= top * (1 + 1e-12))
        if not np.any(at):
            continue
        rel = np.interp(e_ref[at], e, phi) / phi_ref[at] - 1
        r["sigma_mean"] = mean_over(e, sig, 0.0, top)
        if r is ref:
            continue  # its error is zero by definition: not a data point
        r["error"] = float(np.max(np.abs(rel)))
        r["phi_error_rms"] = float(np.sqrt(np.mean(rel ** 2)))
        r["sigma_error"] = abs(r["sigma_mean"] / mean_over(e_ref, sig_ref,
                                                           0.0, top) - 1)
    return ref


def _count_bodies():
    """The number of disks of the run: lines of its packing file."""
    path = os.path.join(bl.TOP, "prm", bl.read_prm(os.path.join(
        bl.TOP, SCENE))["Packing/File"])
    with open(path) as f:
        return sum(1 for line in f if line.strip()
                   and not line.lstrip().startswith("#"))


def monotonicity(ref):
    """A sentence on how far the reference's top stress falls below its
    running maximum (the reason phi is compared against the strain)."""
    if not ref:
        return "The top stress is not monotonic in general"
    eps, _, sig = curve(ref)
    peak = np.maximum.accumulate(sig)
    drop = np.where(peak > 0, (peak - sig) / np.where(peak > 0, peak, 1), 0)
    k = int(np.argmax(drop))
    return ("The top stress jumps with the impacts: in the reference it "
            "falls to %s below its running maximum (at eps = %.3g, from "
            "%.3g kPa to %.3g kPa; see the figure)" % (
                pct(drop[k]), eps[k], peak[k] / 1e3, sig[k] / 1e3))


def ref_scale(records, ref):
    """A sentence on the size of the reference's own error: the difference
    of the next finest runs from it."""
    if not ref:
        return "no reference ran."
    near = [r for r in records if r["status"] == "ok" and r is not ref
            and math.isfinite(r["error"])
            and (r["cell_size"] == ref["cell_size"] or r["dt"] == ref["dt"])]
    if not near:
        return "no run at its cell size or time step to compare it with."
    best = min(near, key=lambda r: r["error"])
    return ("the closest run to it, %s, differs from it by %s in phi, a "
            "rough scale of the reference's own error." % (
                describe(best), pct(best["error"], 3)))


def describe(r):
    return "h = %g (R/%.3g), dt = %g" % (r["cell_size"], R_MEAN / r["cell_size"],
                                         r["dt"])


def main(ctx):
    plan = QUICK_PLAN if ctx.quick else PLAN
    end_time = QUICK_END_TIME if ctx.quick else END_TIME
    runner = ctx.runner(NAME)
    runner.expected = sum(len(dts) for _, dts in plan)
    records = []
    for h, dts in plan:
        for dt in dts:
            records.append(runner.run(make_run(h, dt, end_time)))
    ref = analyse(records)
    ctx.n_runs[NAME] = len(records)
    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    figures = make_figures(ctx, records, ref, plan)
    ctx.write_section(NAME, report(ctx, records, ref, plan, end_time, figures))


def make_figures(ctx, records, ref, plan):
    import matplotlib.pyplot as plt
    files = {"pareto": ctx.figure("compaction_pareto.png"),
             "curves": ctx.figure("compaction_curves.png")}
    groups = ["h = %g (R/%.3g)" % (h, R_MEAN / h) for h, _ in plan]
    bl.plot_pareto(files["pareto"], records,
                   "Compaction (prm/compaction.prm, to eps = %.2g): error "
                   "against cost" % (ref["eps_end"] if ref else float("nan")),
                   r"max $|\phi/\phi_\mathrm{ref} - 1|$ at equal $\varepsilon$",
                   groups=groups,
                   label_of=lambda r: "h %g, dt %g" % (r["cell_size"], r["dt"]),
                   reference_cost=ref["wall_s"] if ref else None)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    if ref:
        e_ref, phi_ref, sig_ref = curve(ref)
    for k, (h, dts) in enumerate(plan):
        for j, dt in enumerate(dts):
            rs = [r for r in records if r["cell_size"] == h and r["dt"] == dt
                  and r["status"] == "ok" and math.isfinite(r["eps_end"])]
            if not rs:
                continue
            r = rs[0]
            e, phi, sig = curve(r)
            style = ["-", "--", ":"][j % 3]
            label = "h %g, dt %g%s" % (h, dt, " (ref)" if r is ref else "")
            axes[0].plot(e, sig / 1e3, style, color="C%d" % k, linewidth=1,
                         label=label)
            if ref:
                at = (e_ref > 0) & (e_ref <= min(e[-1], e_ref[-1]))
                axes[1].plot(e_ref[at], 100 * (np.interp(e_ref[at], e, phi)
                                               / phi_ref[at] - 1), style,
                             color="C%d" % k, linewidth=1, label=label)
            pos = sig > 0
            axes[2].plot(sig[pos] / 1e4, phi[pos], style, color="C%d" % k,
                         linewidth=1, label=label)
    axes[0].set_xlabel(r"vertical strain $\varepsilon = \ln(h_0/h)$")
    axes[0].set_ylabel("top stress [kPa]")
    axes[0].set_title("Top stress")
    axes[1].set_xlabel(r"vertical strain $\varepsilon$")
    axes[1].set_ylabel(r"$\phi / \phi_\mathrm{ref} - 1$ [%]")
    axes[1].set_title("Packing fraction against the reference")
    axes[2].set_xscale("log")
    axes[2].set_xlabel(r"$\sigma / \sigma_0$ ($\sigma_0$ = 1e4 Pa)")
    axes[2].set_ylabel(r"packing fraction $\phi$")
    axes[2].set_title(r"$\phi(\sigma)$ (the paper's Fig. 13, truncated)")
    for a in axes:
        a.grid(True, which="both", alpha=0.3)
    axes[1].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(files["curves"], dpi=120)
    plt.close(fig)
    return files


def report(ctx, records, ref, plan, end_time, figures):
    lines = ["## compaction: 30 soft disks compressed (prm/compaction.prm, "
             "truncated)", "", ctx.header(NAME, records), ""]
    used = bl.run_parameters(ref) if ref else {}
    scene = bl.read_prm(os.path.join(bl.TOP, SCENE))
    speed = abs(float(scene["Walls/top/Velocity"].split(",")[1]))
    full_end = float(scene["Time/End time"])
    eps_full = float("nan")
    if ref and "box_height" in ref["stats"]:
        h0 = ref["stats"]["box_height"][0]
        if h0 > speed * full_end:
            eps_full = math.log(h0 / (h0 - speed * full_end))
    lines += [
        "**What was run.** `prm/compaction.prm` (%s disks, friction %s, %s, "
        "%s shape functions, the top wall at %g m/s, eps1 = %s, eps2 = %s, "
        "contact tolerance %s, up to %s step halvings) stopped at "
        "`Time/End time` = %g s instead of the scene's %g s, i.e. at "
        "eps = ln(h0/h) = %s (the scene's end: %s), with `Grid/Cell size` "
        "and `Time/Time step`: %s. The "
        "grid keeps a margin of at least 3e-4 m around the box, in whole "
        "cells, so that the side walls lie on grid lines as in the scene "
        "(`Grid/Lower corner`, `Upper corner` set accordingly)." % (
            _count_bodies(),
            used.get("Contact/Friction coefficient", "?"),
            used.get("Packing/Grains/Material", "?"),
            used.get("Grid/Shape functions", "?"), speed,
            used.get("Solver/Displacement tolerance", "?"),
            used.get("Solver/Energy tolerance", "?"),
            used.get("Contact/Tolerance", "?"),
            used.get("Time/Max step halvings", "?"),
            end_time, full_end, fmt(ref["eps_end"]) if ref else "-",
            fmt(eps_full),
            "; ".join("h = %g (R/%.3g): dt = %s" % (
                h, R_MEAN / h, ", ".join("%g" % d for d in dts))
                for h, dts in plan)), "",
        "**Error.** Against the reference, the finest run (%s). %s, so "
        "phi(sigma) is not a function there: the two "
        "curves are compared along their common parameter, the vertical "
        "strain (the wall's motion is prescribed, so `vertical_strain` is the "
        "same in every run): **packing_fraction is interpolated against "
        "vertical_strain**, error = max |phi/phi_ref - 1| over the "
        "reference's steps. The stress side: sigma error = |<sigma> / "
        "<sigma>_ref - 1|, <sigma> the mean top stress over the same strain "
        "range." % (describe(ref) if ref else "none ran",
                    monotonicity(ref)), ""]
    rows = []
    for r in sorted(records, key=lambda r: (-r["cell_size"], r["dt"])):
        rows.append([fmt(r["cell_size"]), "R/%.3g" % (R_MEAN / r["cell_size"]),
                     fmt(r["dt"]),
                     ("ok" if r["status"] == "ok" else
                      "failed: " + r["message"][:90]) +
                     (" (reference)" if r["reference"] else ""),
                     seconds(r["wall_s"]), fmt(r["steps"]),
                     fmt(r["newton_mean"]), fmt(r["sweeps_mean"]),
                     fmt(r["dofs_mean"], 4), fmt(r["phi_end"], 5),
                     pct(r["error"]), pct(r["phi_error_rms"]),
                     fmt(r["sigma_mean"] / 1e3 if math.isfinite(
                         r["sigma_mean"]) else None, 4),
                     pct(r["sigma_error"])])
    lines += ["### Runs", "", bl.markdown_table(
        ["h [m]", "h", "dt [s]", "status", "wall", "steps", "Newton/step",
         "sweeps/step", "dofs", "phi (end)", "max phi error", "rms phi error",
         "<sigma> [kPa]", "sigma error"], rows), ""]
    lines += ["### Figures", "",
              "![Compaction Pareto](%s)" % ctx.figure_link(figures["pareto"]),
              "", "Top stress and packing fraction against the vertical "
              "strain, and phi against sigma:", "",
              "![Compaction curves](%s)" % ctx.figure_link(figures["curves"]),
              ""]
    lines += ["### What the runs say", ""]
    ok = [r for r in records if r["status"] == "ok" and math.isfinite(r["error"])]
    if ref:
        lines.append("- The reference, %s, took %s (%d steps, %s Newton "
                     "iterations and %s Gauss-Seidel sweeps a step, %s dofs); "
                     "it reaches phi = %s at eps = %s." % (
                         describe(ref), seconds(ref["wall_s"]), ref["steps"],
                         fmt(ref["newton_mean"]), fmt(ref["sweeps_mean"]),
                         fmt(ref["dofs_mean"], 4), fmt(ref["phi_end"], 4),
                         fmt(ref["eps_end"], 3)))
    for t in (0.01, 0.001):
        c = bl.cheapest_within(records, t)
        lines.append("- Within %s in phi: %s." % (
            pct(t, 3), "no run" if c is None else
            "the cheapest run is %s, %s (error %s, sigma error %s)" % (
                describe(c), seconds(c["wall_s"]), pct(c["error"]),
                pct(c["sigma_error"]))))
    if ok:
        worst = max(ok, key=lambda r: r["error"])
        lines.append("- The largest phi error, %s, is that of %s; its mean "
                     "stress is off by %s." % (
                         pct(worst["error"]), describe(worst),
                         pct(worst["sigma_error"])))
        # the effect of dt at a fixed h, and of h at a fixed dt
        for h, dts in plan:
            rs = sorted([r for r in records if r["cell_size"] == h
                         and r["status"] == "ok"], key=lambda r: r["dt"])
            if len(rs) >= 2:
                lines.append("- h = %g: dt = %s gives phi errors %s, sigma "
                             "errors %s, wall times %s." % (
                                 h, ", ".join("%g" % r["dt"] for r in rs),
                                 ", ".join(pct(r["error"]) if math.isfinite(
                                     r["error"]) else "(ref)" for r in rs),
                                 ", ".join(pct(r["sigma_error"]) if
                                           math.isfinite(r["sigma_error"])
                                           else "(ref)" for r in rs),
                                 ", ".join(seconds(r["wall_s"]) for r in rs)))
    for r in records:
        if r["status"] != "ok":
            lines.append("- %s failed: \"%s\"." % (describe(r), r["message"][:160]))
    sig = [r for r in ok if math.isfinite(r["sigma_error"])]
    if sig:
        for t in (0.1, 0.01):
            c = min([r for r in sig if r["sigma_error"] <= t],
                    key=lambda r: r["wall_s"], default=None)
            lines.append("- Mean stress within %s: %s." % (
                pct(t, 3), "no run" if c is None else "cheapest %s, %s" % (
                    describe(c), seconds(c["wall_s"]))))
    lines += ["", "### What to choose (compaction)", "",
              "The cheapest run that reaches each error level in phi (the "
              "reference run itself left out). The errors are against the "
              "reference, whose own error is not known; %s" % ref_scale(
                  records, ref), "",
              bl.choose_table(records, describe), ""]
    return "\n".join(lines)
