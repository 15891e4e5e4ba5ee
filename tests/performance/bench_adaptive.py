"""Benchmark 'adaptive': the 30-disk compaction (prm/compaction.prm,
frictionless) to phi = 0.95, at the paper's fixed step against adaptive
steps, the performance target of its issue: at least 20 times less wall
time than at the paper's fixed step, with phi(sigma) within 1% of the
fixed-step run. Every run limits the push-out of outline overlaps to
0.5 m/s ('Contact/Overlap recovery speed', see CONTACT).

Runs, one at a time, serial, all with the paper's Newton tolerances
(eps1 = 1e-1, eps2 = 1e-3) and the scene's contact tolerance, to END_TIME
(phi = 0.95 is reached before it; each run's last phi is listed):
  - "fixed": 'Time/Time step' = 1e-7 s, the paper's, for each tangent
    update in FIXED_MODES;
  - "adaptive": 'Time/Adaptive' = true from 1e-7 s, growing by the scene's
    factor after quick Newton convergence, for each 'Maximum time step' in
    MAX_STEPS and each tangent update in ADAPTIVE_MODES.

The error of phi(sigma): sigma is the stress on the top wall (column
top_stress), which jumps with the impacts and is not monotonic in time. A
run's phi(sigma) is read as its first passage: phi at the first row where
top_stress reaches sigma (linear interpolation between rows). It is compared
with the fixed-step run's (Newton's method) at SIGMA_LEVELS log-spaced
stresses between those that the fixed run first reaches at phi = PHI_LO and
at phi = 0.95:
    error = max over the levels of |phi_run(sigma) / phi_fixed(sigma) - 1|.
Two supplementary measures (the target is judged on the first): the same
on the top stress averaged over AVERAGE_WINDOW before each row, and the
largest |phi_run(t) / phi_fixed(t) - 1|.
"""

import math

import numpy as np

import benchlib as bl
from benchlib import fmt, pct, seconds

NAME = "adaptive"
SCENE = "prm/compaction.prm"
PAPER = [("Solver/Displacement tolerance", "1e-1"),
         ("Solver/Energy tolerance", "1e-3")]
# every run: overlaps of the outlines pushed apart at most at 0.5 m/s (a
# tenth of the wall's speed); without the limit the fixed 0.1 us runs gain
# energy at every step and fail at t = 0.28 ms, before phi = 0.95
CONTACT = [("Contact/Overlap recovery speed", "0.5")]
END_TIME = 3.6e-4           # phi ~ 0.955 frictionless
PHI_TARGET = 0.95
PHI_LO = 0.85
SIGMA_LEVELS = 25
# the window of the averaged stress, a supplementary measure (see report)
AVERAGE_WINDOW = 1e-5
FIXED_MODES = ["every iteration", "when needed"]
MAX_STEPS = [1e-6, 1.5e-6, 2e-6, 2.5e-6, 3e-6, 5e-6]
ADAPTIVE_MODES = ["every iteration", "when needed"]
TARGET_SPEEDUP = 20
TARGET_ERROR = 0.01
QUICK = {"END_TIME": 3e-5, "FIXED_MODES": ["when needed"],
         "MAX_STEPS": [2e-6], "ADAPTIVE_MODES": ["when needed"]}

CSV_COLUMNS = ["group", "mode", "max_dt", "status", "message", "wall_s",
               "cpu_s", "steps", "newton_mean", "newton_max", "sweeps_mean",
               "dofs_mean", "phi_end", "eps_end", "t_phi", "wall_to_phi",
               "energy_excess_end", "energy_excess_max",
               "error", "error_averaged", "error_phi_t", "speedup",
               "speedup_kept", "step_compute_s", "load", "exe_time",
               "settings"]


def make_run(group, end_time, mode="every iteration", max_dt=None):
    sets = PAPER + CONTACT + [("Time/End time", "%.6g" % end_time),
                    ("Solver/Tangent update", mode),
                    ("Output/Interval", "0")]
    if group == "fixed":
        sets += [("Time/Time step", "1e-7"), ("Time/Adaptive", "false")]
        name = "fixed_%s" % mode.split()[0]
    else:
        sets += [("Time/Time step", "1e-7"), ("Time/Adaptive", "true"),
                 ("Time/Maximum time step", "%.6g" % max_dt)]
        name = "adaptive_%s_max%g" % (mode.split()[0], max_dt)
    params = {"mode": mode, "max_dt": max_dt if max_dt else float("nan")}
    return bl.Run(name, SCENE, sets, params, group)


def first_passage(stats, sigma):
    """phi where top_stress first reaches each of @p sigma (NaN where it
    never does)."""
    s = stats["top_stress"]
    phi = stats["packing_fraction"]
    out = []
    for level in sigma:
        idx = np.nonzero(s >= level)[0]
        if idx.size == 0:
            out.append(float("nan"))
            continue
        k = int(idx[0])
        if k == 0:
            out.append(float(phi[0]))
            continue
        t = (level - s[k - 1]) / (s[k] - s[k - 1])
        out.append(float((1 - t) * phi[k - 1] + t * phi[k]))
    return np.array(out)


def averaged_stress(stats, window):
    """The top stress averaged over the time @p window before each row
    (over the run so far where it is shorter), from its trapezoidal
    integral: the quasi-static stress without the impacts' peaks, the same
    for rows 0.1 us or 2 us apart."""
    t = np.asarray(stats["time"], dtype=float)
    s = np.asarray(stats["top_stress"], dtype=float)
    integral = np.concatenate(([0.], np.cumsum(0.5 * (s[1:] + s[:-1])
                                                * np.diff(t))))
    start = np.maximum(t - window, t[0])
    before = np.interp(start, t, integral)
    span = t - start
    out = s.copy()
    mask = span > 0
    out[mask] = (integral[mask] - before[mask]) / span[mask]
    return out


def phi_t_error(stats, ref):
    """Largest |phi(t) / phi_ref(t) - 1| at the run's rows, phi_ref
    interpolated in time."""
    t = np.asarray(stats["time"], dtype=float)
    keep = t <= ref["time"][-1]
    phi_ref = np.interp(t[keep], ref["time"], ref["packing_fraction"])
    return float(np.max(np.abs(stats["packing_fraction"][keep] / phi_ref
                               - 1)))


def stress_at_phi(stats, target):
    """The top stress at the first row where phi reaches @p target."""
    phi = stats["packing_fraction"]
    idx = np.nonzero(phi >= target)[0]
    return float(stats["top_stress"][idx[0]]) if idx.size else float("nan")


def finish(rec):
    rec["phi_end"] = rec["eps_end"] = rec["t_phi"] = float("nan")
    rec["wall_to_phi"] = float("nan")
    if rec["status"] == "ok" and rec["steps"] > 0:
        st = rec["stats"]
        rec["phi_end"] = float(st["packing_fraction"][-1])
        rec["eps_end"] = float(st["vertical_strain"][-1])
        idx = np.nonzero(st["packing_fraction"] >= PHI_TARGET)[0]
        if idx.size:
            rec["t_phi"] = float(st["time"][idx[0]])
    rec["energy_excess_end"] = rec["energy_excess_max"] = float("nan")
    if rec["status"] == "ok" and rec["steps"] > 0:
        e = rec["stats"]["energy_excess"]
        rec["energy_excess_end"] = float(e[-1])
        rec["energy_excess_max"] = float(np.max(e))
    rec["error"] = rec["speedup"] = rec["speedup_kept"] = float("nan")
    rec["error_averaged"] = rec["error_phi_t"] = float("nan")
    return rec


def main(ctx):
    end_time, fixed_modes, max_steps = END_TIME, FIXED_MODES, MAX_STEPS
    adaptive_modes = ADAPTIVE_MODES
    if ctx.quick:
        end_time = QUICK["END_TIME"]
        fixed_modes, max_steps = QUICK["FIXED_MODES"], QUICK["MAX_STEPS"]
        adaptive_modes = QUICK["ADAPTIVE_MODES"]
    runner = ctx.runner(NAME)
    runner.expected = len(fixed_modes) + len(max_steps) * len(adaptive_modes)
    records = []
    for mode in fixed_modes:
        records.append(finish(runner.run(make_run("fixed", end_time, mode))))
    for mode in adaptive_modes:
        for m in max_steps:
            records.append(finish(runner.run(make_run(
                "adaptive", end_time, mode, max_dt=m))))
    ref = next((r for r in records if r["group"] == "fixed"
                and r["status"] == "ok"), None)
    levels = None
    if ref is not None:
        lo = stress_at_phi(ref["stats"], PHI_LO)
        hi = stress_at_phi(ref["stats"], PHI_TARGET)
        if ctx.quick or not (math.isfinite(lo) and math.isfinite(hi)):
            s = ref["stats"]["top_stress"]
            lo, hi = max(float(np.max(s)) * 0.1, 1.0), float(np.max(s))
        levels = np.geomspace(lo, hi, SIGMA_LEVELS)
        phi_ref = first_passage(ref["stats"], levels)
        # the same on the stress averaged over AVERAGE_WINDOW
        smooth_ref = dict(ref["stats"])
        smooth_ref["top_stress"] = averaged_stress(ref["stats"],
                                                   AVERAGE_WINDOW)
        lo_s = stress_at_phi(smooth_ref, PHI_LO)
        hi_s = stress_at_phi(smooth_ref, PHI_TARGET)
        smooth_levels = np.geomspace(lo_s, hi_s, SIGMA_LEVELS) \
            if math.isfinite(lo_s) and math.isfinite(hi_s) and lo_s > 0 \
            else levels
        phi_smooth_ref = first_passage(smooth_ref, smooth_levels)
        for r in records:
            if r["status"] != "ok":
                continue
            phi = first_passage(r["stats"], levels)
            r["error"] = float(np.nanmax(np.abs(phi / phi_ref - 1))) \
                if np.any(np.isfinite(phi)) else float("nan")
            smooth = dict(r["stats"])
            smooth["top_stress"] = averaged_stress(r["stats"],
                                                   AVERAGE_WINDOW)
            phi_s = first_passage(smooth, smooth_levels)
            r["error_averaged"] = float(np.nanmax(np.abs(
                phi_s / phi_smooth_ref - 1))) \
                if np.any(np.isfinite(phi_s)) else float("nan")
            r["error_phi_t"] = phi_t_error(r["stats"], ref["stats"])
            r["speedup"] = ref["wall_s"] / r["wall_s"]
            fast = [f for f in records if f["group"] == "fixed"
                    and f["mode"] == "when needed" and f["status"] == "ok"]
            r["speedup_kept"] = fast[0]["wall_s"] / r["wall_s"] if fast \
                else float("nan")
    ctx.n_runs[NAME] = len(records)
    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    fig = make_figure(ctx, records, levels)
    ctx.write_section(NAME, report(ctx, records, ref, levels, fig,
                                   end_time))


def make_figure(ctx, records, levels):
    import matplotlib.pyplot as plt
    path = ctx.figure("adaptive_phi_sigma.png")
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for k, r in enumerate(records):
        if r["status"] != "ok":
            continue
        st = r["stats"]
        s = np.maximum.accumulate(st["top_stress"])
        label = ("fixed 0.1 us, %s" % r["mode"] if r["group"] == "fixed"
                 else "adaptive, max %g us, %s" % (r["max_dt"] * 1e6,
                                                   r["mode"]))
        ax.semilogx(np.maximum(s, 1.0), st["packing_fraction"],
                    "-", color="C%d" % k, label=label)
    if levels is not None:
        ax.axvspan(levels[0], levels[-1], color="0.9", zorder=0,
                   label="where the error is measured")
    ax.set_xlim(left=1e4)
    ax.set_xlabel("sigma: top-wall stress, running maximum [Pa]")
    ax.set_ylabel("packing fraction phi")
    ax.set_title("30 disks, mu = 0: phi(sigma), fixed and adaptive steps",
                 fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def report(ctx, records, ref, levels, fig, end_time):
    lines = ["## adaptive: the compaction to phi = 0.95 on adaptive steps "
             "(prm/compaction.prm)", "", ctx.header(NAME, records), ""]
    lines += [
        "**What was run.** The 30-disk compaction, `prm/compaction.prm` "
        "(frictionless, neo-Hookean, h = R/5), with the paper's Newton "
        "tolerances %s, serial, to t = %s s: at the paper's fixed step "
        "0.1 us (`Tangent update` = %s) and on adaptive steps from 0.1 us "
        "(`Time/Adaptive`, the scene's growth and cut factors and "
        "displacement limit; `Maximum time step` = %s us; `Tangent "
        "update` = %s). The error of "
        "phi(sigma): phi where the top-wall stress first reaches sigma, at "
        "%d stresses log-spaced between those the fixed run (Newton's "
        "method) first reaches at phi = %g and %g, against that run's: the "
        "largest relative difference. The speed-up: the fixed run's wall "
        "time (setup included) over the run's, against the fixed run with "
        "Newton's method and with `when needed`." % (
            ", ".join("`%s` = %s" % kv for kv in PAPER), fmt(end_time),
            " and ".join("`%s`" % m for m in sorted(
                {r["mode"] for r in records if r["group"] == "fixed"})),
            ", ".join("%g" % m for m in sorted(
                {r["max_dt"] * 1e6 for r in records
                 if r["group"] == "adaptive"})),
            " and ".join("`%s`" % m for m in sorted(
                {r["mode"] for r in records if r["group"] == "adaptive"})),
            SIGMA_LEVELS, PHI_LO, PHI_TARGET), "",
        "Every run sets `Contact/Overlap recovery speed` = 0.5 m/s. "
        "With the gap measured at the node only (`Contact/Gap patch` = 0, "
        "the only way before 2026-12-18; measured then) and without the "
        "limit the fixed 0.1 us runs stopped on "
        "the energy check at t = 67 us (step 673, energy_excess 0.2505), "
        "and without the check they fail at t = 0.28 ms (step 2889: a "
        "nodal displacement beyond a cell), before phi = 0.95. The energy "
        "they gain is not the time step's error: it grows as the step "
        "shrinks (energy_excess at t = 40 us: -0.004 at 1 us steps, +0.010 "
        "at 0.4 us, +0.099 at 0.1 us, the same with the tolerances "
        "1e-3/1e-6); it is the gap rule's: 'Contact/Gap rule = inelastic' "
        "(and 'displacement') close a negative gap, an overlap of the "
        "outlines, within one step, a speed of order |g|/dt; with "
        "'clipped' (no correction of overlaps) energy_excess stays "
        "negative (-0.055 at 40 us). With the recovery speed limited to "
        "0.5 m/s: +0.0055 at 40 us, overlap_area 1.2e-4 (unlimited: "
        "6.4e-5; clipped 6.1e-4). The column 'largest energy_excess' "
        "gives each run's.", ""]
    if levels is not None:
        lines += ["Stresses compared: %s to %s Pa." % (fmt(levels[0]),
                                                      fmt(levels[-1])), ""]
    lines += [
        "Two more measures, supplementary (the target is judged on the "
        "first one): the same first passage of the top stress averaged "
        "over the %g us before each row (the quasi-static stress without "
        "the impacts' peaks, which a run on 2 us steps samples 20 times "
        "more coarsely than one on 0.1 us steps; levels between its values "
        "at phi = %g and %g of the fixed run), and phi(t): the largest "
        "relative difference of phi against the fixed run's at the same "
        "time. The first-passage measure is ill-conditioned where the "
        "stress sits on a plateau: there phi changes by a per cent or more "
        "while the stress stays below the next level, so a few per cent "
        "of stress in one peak moves the first passage by that much; "
        "averaging takes out the peaks, not the plateaus."
        % (AVERAGE_WINDOW * 1e6, PHI_LO, PHI_TARGET), ""]
    rows = []
    for r in records:
        rows.append([
            "fixed 0.1 us" if r["group"] == "fixed"
            else "adaptive, max %g us" % (r["max_dt"] * 1e6),
            r["mode"], "ok" if r["status"] == "ok"
            else "failed: " + r["message"][:100],
            "%d" % r["steps"], fmt(r["newton_mean"]), seconds(r["wall_s"]),
            fmt(r["phi_end"], 4), fmt(r["t_phi"]),
            fmt(r["energy_excess_max"]),
            pct(r["error"], 2) if math.isfinite(r["error"]) else "-",
            pct(r["error_averaged"], 2)
            if math.isfinite(r["error_averaged"]) else "-",
            pct(r["error_phi_t"], 2)
            if math.isfinite(r["error_phi_t"]) else "-",
            fmt(r["speedup"]) if math.isfinite(r["speedup"]) else "-",
            fmt(r["speedup_kept"]) if math.isfinite(r["speedup_kept"])
            else "-"])
    lines += [bl.markdown_table(
        ["steps", "tangent update", "status", "steps", "Newton/step",
         "wall", "phi at the end", "t where phi = 0.95 [s]",
         "largest energy_excess",
         "phi(sigma) error", "phi(sigma) error, stress averaged over "
         "%g us" % (AVERAGE_WINDOW * 1e6), "phi(t) error",
         "speed-up against fixed (Newton)",
         "speed-up against fixed (when needed)"], rows), ""]
    good = [r for r in records if r["group"] == "adaptive"
            and r["status"] == "ok" and math.isfinite(r["speedup"])]
    if good and ref is not None:
        ok = [r for r in good if r["error"] <= TARGET_ERROR]
        best = max(ok or good, key=lambda r: r["speedup"])
        met = (best["speedup"] >= TARGET_SPEEDUP
               and best["error"] <= TARGET_ERROR
               and math.isfinite(best["t_phi"]))
        lines += ["### The target", "", bl.markdown_table(
            ["target", "measured", "target value", ""],
            [["wall time to phi = 0.95, fixed 0.1 us steps over adaptive",
              "%.3g (adaptive, max %g us, %s; phi(sigma) within %s; "
              "%.3g against the fixed step with 'when needed')" % (
                  best["speedup"], best["max_dt"] * 1e6, best["mode"],
                  pct(best["error"], 2), best["speedup_kept"]),
              ">= %d with phi(sigma) within %s" % (TARGET_SPEEDUP,
                                                   pct(TARGET_ERROR, 1)),
              "**met**" if met else "**not met**"]]), ""]
    lines += ["![phi against sigma](%s)" % ctx.figure_link(fig), ""]
    return "\n".join(lines)
