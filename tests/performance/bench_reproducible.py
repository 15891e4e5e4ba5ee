"""Benchmark 'reproducible': what 'Solver/Reproducible sums' costs and what
it buys, on the 30-disk compaction (prm/compaction.prm) at the paper's
settings (dt = 0.1 us, eps1 = 1e-1, eps2 = 1e-3).

(a) cost: STEPS steps, serial, for each tangent update in MODES with
    floating-point sums (the default) and with exact sums, the four runs
    interleaved, REPEAT times; the median repetition's time per step (timer
    sections 1-5, as in 'cost') and the ratio exact over floating point.
(b) agreement: AGREE_STEPS steps on 1 and on 2 MPI ranks with each kind of
    sum ('when needed'); the largest relative difference between the two
    runs' statistics.csv over every column and row (columns whose values
    stay below 1e-14 in size left out), and whether they are the same bits.
"""

import math
import os

import numpy as np

import benchlib as bl
from benchlib import fmt

NAME = "reproducible"
SCENE = "prm/compaction.prm"
PAPER = [("Solver/Displacement tolerance", "1e-1"),
         ("Solver/Energy tolerance", "1e-3"),
         ("Time/Time step", "1e-7")]
MODES = ["when needed", "every iteration"]
STEPS = 40
REPEAT = 5
AGREE_STEPS = 200
QUICK = {"STEPS": 5, "REPEAT": 1, "AGREE_STEPS": 10}

CSV_COLUMNS = ["group", "mode", "exact", "ranks", "repeat", "status",
               "message", "wall_s", "steps", "newton_mean", "dofs_mean",
               "per_step_s", "step_compute_s", "load", "exe_time", "settings"]

MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1",
           "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1"}


class MpiRunner(bl.Runner):
    """bl.Runner that starts a run on run.params['ranks'] ranks."""

    def command(self, run, out_dir, extra_sets=()):
        cmd = bl.Runner.command(self, run, out_dir, extra_sets)
        if run.params.get("ranks", 1) > 1:
            cmd = ["mpirun", "-np", str(run.params["ranks"])] + cmd
        return cmd


def make_run(group, mode, exact, steps, ranks=1, repeat=0):
    sets = PAPER + [("Solver/Tangent update", mode),
                    ("Solver/Reproducible sums", "true" if exact else "false"),
                    ("Time/End time", "%.6g" % (steps * 1e-7 * (1 + 1e-6)))]
    params = {"mode": mode, "exact": exact, "ranks": ranks, "repeat": repeat}
    name = "%s_%s_%s_np%d_r%d" % (group, mode.split()[0],
                                  "exact" if exact else "fp", ranks, repeat)
    return bl.Run(name, SCENE, sets, params, group)


def per_step(rec):
    ok = rec["status"] == "ok" and rec["steps"] > 0 and \
        math.isfinite(rec["step_compute_s"])
    rec["per_step_s"] = rec["step_compute_s"] / rec["steps"] if ok \
        else float("nan")
    return rec


def median(records):
    good = sorted([r for r in records if math.isfinite(r["per_step_s"])],
                  key=lambda r: r["per_step_s"])
    return good[(len(good) - 1) // 2] if good else None


def difference(a, b):
    """Largest relative difference of two runs' statistics, its column, and
    whether every value is the same."""
    worst, where, same = 0.0, "-", True
    n = min(a["step"].size, b["step"].size)
    same = a["step"].size == b["step"].size
    for c in a:
        if c not in b:
            same = False
            continue
        x, y = a[c][:n], b[c][:n]
        same = same and np.array_equal(x, y)
        if np.max(np.abs(x), initial=0) < 1e-14:
            continue
        d = np.abs(x - y) / np.maximum(np.abs(x), 1e-300)
        d[(np.abs(x) < 1e-14) & (np.abs(y) < 1e-14)] = 0
        k = int(np.argmax(d))
        if d[k] > worst:
            worst, where = float(d[k]), "%s in step %d" % (c, int(a["step"][k]))
    return worst, where, same


def main(ctx):
    cfg = dict(STEPS=STEPS, REPEAT=REPEAT, AGREE_STEPS=AGREE_STEPS)
    if ctx.quick:
        cfg.update(QUICK)
    os.environ.update(MPI_ENV)
    base = ctx.runner(NAME)
    runner = MpiRunner(base.exe, NAME, os.path.dirname(base.folder),
                       reuse=base.reuse, timeout=base.timeout)
    runner.expected = cfg["REPEAT"] * 2 * len(MODES) + 4
    records = []
    for k in range(cfg["REPEAT"]):
        for mode in MODES:
            for exact in (False, True):
                records.append(per_step(runner.run(make_run(
                    "cost", mode, exact, cfg["STEPS"], 1, k))))
    agree = {}
    for exact in (False, True):
        for ranks in (1, 2):
            rec = per_step(runner.run(make_run(
                "agreement", "when needed", exact, cfg["AGREE_STEPS"], ranks)))
            records.append(rec)
            agree[(exact, ranks)] = rec
    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    cost = {(m, e): median([r for r in records if r["group"] == "cost"
                            and r["mode"] == m and r["exact"] == e])
            for m in MODES for e in (False, True)}
    fig = make_figure(ctx, cost)
    ctx.write_section(NAME, report(ctx, records, cost, agree, cfg, fig))


def make_figure(ctx, cost):
    import matplotlib.pyplot as plt
    path = ctx.figure("reproducible_cost.png")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    x = np.arange(len(MODES))
    for j, exact in enumerate((False, True)):
        y = [cost[(m, exact)]["per_step_s"] * 1e3 if cost[(m, exact)]
             else float("nan") for m in MODES]
        ax.bar(x + (j - 0.5) * 0.38, y, 0.38, color="C%d" % j,
               label="exact sums" if exact else "floating-point sums")
    ax.set_xticks(x)
    ax.set_xticklabels(["Tangent update = %s" % m for m in MODES])
    ax.set_ylabel("time per step [ms] (timer sections 1-5)")
    ax.set_title("30 disks at the paper's settings: the cost of exact sums",
                 fontsize=9)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def report(ctx, records, cost, agree, cfg, fig):
    lines = ["## reproducible: the cost of exact sums "
             "(prm/compaction.prm, the paper's settings)", "",
             ctx.header(NAME, records), ""]
    lines += [
        "**What was run.** The 30-disk compaction with the paper's "
        "settings (%s), serial, %d steps, for each `Solver/Tangent update` "
        "with `Solver/Reproducible sums` = false (floating-point sums, the "
        "default) and true (exact sums: every term of a sum over the "
        "material points rounded to a multiple of 2^-96 of the largest and "
        "added as an integer), the runs interleaved, %d repetitions: the "
        "median repetition's time per step. Then %d steps on 1 and on 2 "
        "MPI ranks with each kind of sum (`when needed`): the largest "
        "relative difference between the two runs' statistics.csv." % (
            ", ".join("`%s` = %s" % kv for kv in PAPER), cfg["STEPS"],
            cfg["REPEAT"], cfg["AGREE_STEPS"]), ""]
    rows = []
    for m in MODES:
        a, b = cost[(m, False)], cost[(m, True)]
        if a is None or b is None:
            rows.append([m, "-", "-", "-"])
            continue
        rows.append([m, "%.3g ms" % (1e3 * a["per_step_s"]),
                     "%.3g ms" % (1e3 * b["per_step_s"]),
                     "%.2f" % (b["per_step_s"] / a["per_step_s"])])
    lines += ["### Cost", "", bl.markdown_table(
        ["tangent update", "floating-point sums, per step",
         "exact sums, per step", "exact / floating point"], rows), ""]
    rows = []
    for exact in (False, True):
        a, b = agree[(exact, 1)], agree[(exact, 2)]
        if a["status"] != "ok" or b["status"] != "ok":
            rows.append(["exact" if exact else "floating point",
                         "failed", "-", "-"])
            continue
        worst, where, same = difference(a["stats"], b["stats"])
        rows.append(["exact" if exact else "floating point",
                     "%d" % a["steps"], "%.2g (%s)" % (worst, where),
                     "yes" if same else "no"])
    lines += ["### 1 rank against 2", "", bl.markdown_table(
        ["sums", "steps", "largest relative difference", "the same bits"],
        rows), ""]
    lines += ["![cost of exact sums](%s)" % ctx.figure_link(fig), ""]
    return "\n".join(lines)
