"""Benchmark 'growth': how the setup and the parts of a step grow with the
number of bodies.

The issue's target (issue 21): the setup, the assembly and the output of a
step grow linearly with the number of bodies, the slope fitted over 30, 200,
1000 and 5000 disks.

What is run: prm/compaction-5000.prm (5000 disks) and slabs of its packing,
the N lowest disks (by their top) of prm/packings/compaction-5000.txt for
N = 30, 200, 1000, with the top wall 0.2 mm above the highest of them and
the grid's top 3 cells above the wall (the slabs of tests/performance/slabs.py; the rest
of the scene unchanged). So every case has the same disks, material, cell
size and points per cell: the bodies are the only thing that grows (a slab
of 30 disks is a sparse bottom row across the full 100 mm width, so its
grid has more empty cells per body than the full box: empty cells must
cost nothing). Each case: STEPS fixed steps of 1 us (`Time/Adaptive =
false`) on one rank of one thread, the fields written at every step
(`Output/Interval = 1`); REPEAT repetitions, interleaved, and for each
quantity the fastest repetition kept (on a shared machine a run can only be
slowed down by others).

The quantities: the setup, the wall time of the process outside mpmcd's
timer (the start, reading the scene and the packing, making the grid and
the points, the first partition, and the exit); and per step each timer
section (TimerOutput, rank 0) over the steps: the transfers, the contact
detection (with the start impacts), the assembly and factorisation of the
tangents, the contact compliance, the contact solve, and the output (the
statistics row and the VTU/PVD files); and one assembly and factorisation
of all tangents, the section's time per step over the Newton iterations
per step (a step has one per iteration, and their number differs between
the cases: 2 to 2.7 here). The slope is the least-squares
slope of log(time) against log(N) over the four cases: 1 is linear.
"""

import math
import os

import numpy as np

import benchlib as bl
from benchlib import fmt
from slabs import slab_sets

NAME = "growth"
SCENE = "prm/compaction-5000.prm"
PACKING = os.path.join(bl.TOP, "prm", "packings", "compaction-5000.txt")
DISKS = [30, 200, 1000, 5000]
STEPS = 3
REPEAT = 2
QUICK = {"DISKS": [30, 200], "STEPS": 2, "REPEAT": 1}
TARGET = 1.1          # a slope at most this is 'linear' here
DT = 1e-6

# (label, CSV column or None for the setup, whether the issue names it)
PARTS = [("setup", "setup_s", True),
         ("transfer to grid", "t_transfer_to_grid", False),
         ("contact detection", "t_contact_detection", False),
         ("assembly and factorisation", "t_assembly_and_factorisation",
          False),
         ("one assembly and factorisation (per Newton iteration)",
          "assembly_per_iteration_s", True),
         ("contact detection per candidate", "detection_per_candidate_s",
          False),
         ("contact compliance", "t_contact_compliance", False),
         ("contact solve", "t_contact_solve", False),
         ("transfer to points", "t_transfer_to_points", False),
         ("output", "t_output", True),
         ("whole step (sections 1-6)", "step_s", False)]

CSV_COLUMNS = ["disks", "repeat", "status", "message", "wall_s", "cpu_s",
               "steps", "dofs_mean", "newton_mean", "sweeps_mean",
               "timer_total_s", "setup_s", "step_s",
               "assembly_per_iteration_s", "candidates_mean",
               "detection_per_candidate_s"] + \
    [bl.timer_key(s) for s in bl.TIMER_SECTIONS] + \
    ["load", "started", "commit", "settings"]


def run_of(n, repeat, steps, folder):
    sets = [("Time/Adaptive", "false"), ("Time/Time step", "%g" % DT),
            ("Time/End time", "%.9g" % (steps * DT)),
            ("Output/Interval", "1")]
    if n < DISKS[-1]:
        sets += slab_sets(n, folder, SCENE, PACKING)
    return bl.Run("disks-%d_r%d" % (n, repeat), SCENE, sets,
                  {"disks": n, "repeat": repeat}, "growth")


def finish(rec):
    ok = rec["status"] == "ok" and rec["steps"] > 0
    nan = float("nan")
    rec["setup_s"] = rec["wall_s"] - rec["timer_total_s"] if ok else nan
    sections = [rec[bl.timer_key(s)] for s in bl.TIMER_SECTIONS]
    rec["step_s"] = sum(x for x in sections if math.isfinite(x)) if ok \
        else nan
    for s in bl.TIMER_SECTIONS:
        k = bl.timer_key(s)
        rec[k] = rec[k] / rec["steps"] if ok else nan
    rec["step_s"] = rec["step_s"] / rec["steps"] if ok else nan
    # one assembly and factorisation of every tangent: a step has as many
    # as Newton iterations, and those differ between the scenes
    rec["assembly_per_iteration_s"] = \
        rec["t_assembly_and_factorisation"] / rec["newton_mean"] if ok \
        else nan
    # the slabs' lowest disks touch fewer neighbours than the full box's:
    # the candidates (node contacts examined) per disk grow with N here
    st = rec.get("stats") or {}
    cand = st.get("contact_candidates")
    rec["candidates_mean"] = float(np.mean(cand[st["step"] > 0])) \
        if ok and cand is not None else nan
    rec["detection_per_candidate_s"] = \
        rec["t_contact_detection"] / rec["candidates_mean"] \
        if ok and rec["candidates_mean"] > 0 else nan
    return rec


def fastest(records, n, key):
    vals = [r[key] for r in records if r["disks"] == n and
            r["status"] == "ok" and math.isfinite(r[key])]
    return min(vals) if vals else float("nan")


def slope(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys)
           if x > 0 and y > 0 and math.isfinite(y)]
    if len(pts) < 2:
        return float("nan")
    return float(np.polyfit([p[0] for p in pts], [p[1] for p in pts], 1)[0])


def figure(ctx, disks, table):
    import matplotlib.pyplot as plt
    path = ctx.figure("growth.png")
    fig, ax = plt.subplots(figsize=(7, 5))
    for i, (label, key, _) in enumerate(PARTS):
        ys = table[key]
        ax.loglog(disks, ys, bl.MARKERS[i % len(bl.MARKERS)] + "-",
                  label="%s (slope %.2f)" % (label, slope(disks, ys)))
    ref = table["step_s"][0]
    ax.loglog(disks, [ref * n / disks[0] for n in disks], "k:", lw=1,
              label="slope 1")
    ax.set_xlabel("disks N")
    ax.set_ylabel("time [s] (setup: once; the rest: per step)")
    ax.set_title("prm/compaction-5000.prm and slabs of its packing, "
                 "1 rank, 1 thread", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="x-small")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def section(ctx, records, disks, steps):
    dofs = [fastest(records, n, "dofs_mean") for n in disks]
    table = {key: [fastest(records, n, key) for n in disks]
             for _, key, _ in PARTS}
    fig = figure(ctx, disks, table)
    lines = ["## growth: the setup and the parts of a step against the "
             "number of bodies", "", ctx.header(NAME, records),
             "- The runs: `/usr/bin/python3 tests/performance/bench.py "
             "growth` (its method: tests/performance/bench_growth.py)", "",
             "prm/compaction-5000.prm and the lowest N disks of its packing "
             "(the top wall 0.2 mm above them, the grid 3 cells above the "
             "wall, the rest of the scene unchanged): the same disks, cell "
             "size and points per cell at every N. %d fixed steps of 1 us "
             "on one rank of one thread, the fields written at every step; "
             "the fastest of %d repetitions of each quantity. The setup is "
             "the process's wall time outside the timer (reading the scene "
             "and packing, the grid, the points, the first partition, the "
             "exit); the rest are timer sections per step, and one "
             "assembly and factorisation (of all tangents) is the section's "
             "time per step over the step's Newton iterations (%s in the "
             "four cases: a step assembles once per iteration). The slope is "
             "fitted to log(time) against log(N) by least squares (1: "
             "linear; the target: the setup, the assembly and the output at "
             "most %.1f; a fixed cost, such as the start of the process in "
             "the setup, lowers it). The lowest disks of the packing are "
             "smaller than its mean, so the slabs have fewer dofs per disk "
             "than the full box: the slope against the dofs is given as "
             "well. The contact candidates per disk (the node contacts "
             "examined, column contact_candidates) grow with N too: a "
             "slab's lowest disks touch fewer neighbours than the full "
             "box's disks, so the detection is also given per "
             "candidate." % (steps, max(r["repeat"] for r in records) + 1,
                        ", ".join(fmt(fastest(records, n, "newton_mean"))
                                  for n in disks), TARGET), ""]
    header = ["N disks"] + ["%d" % n for n in disks] + [
        "slope against N", "linear?", "slope against dofs"]
    cands = [fastest(records, n, "candidates_mean") for n in disks]
    rows = [["dofs"] + [fmt(d, 6) for d in dofs] +
            [fmt(slope(disks, dofs)), "", ""],
            ["contact candidates per disk"] +
            [fmt(c / n) for c, n in zip(cands, disks)] +
            [fmt(slope(disks, [c / n for c, n in zip(cands, disks)])),
             "", ""]]
    for label, key, named in PARTS:
        s = slope(disks, table[key])
        verdict = ("yes" if s <= TARGET else "**no**") if named and \
            math.isfinite(s) else ""
        unit = " [s/step]" if key.startswith("t_") or key == "step_s" \
            else " [s]"
        rows.append([label + unit] +
                    [fmt(t) for t in table[key]] +
                    [fmt(s), verdict, fmt(slope(dofs, table[key]))])
    steep = ["%s (%s)" % (label, fmt(slope(disks, table[key])))
             for label, key, _ in PARTS
             if slope(disks, table[key]) > TARGET]
    lines += [bl.markdown_table(header, rows), "",
              "Growing faster than linearly (slope above %.1f): %s." % (
                  TARGET, ", ".join(steep) if steep else "none"), "",
              "![growth](%s)" % ctx.figure_link(fig), ""]
    return "\n".join(lines)


def main(ctx):
    disks = QUICK["DISKS"] if ctx.quick else DISKS
    steps = QUICK["STEPS"] if ctx.quick else STEPS
    repeat = QUICK["REPEAT"] if ctx.quick else REPEAT
    runner = ctx.runner(NAME)
    runner.expected = repeat * len(disks)
    records = []
    for k in range(repeat):
        for n in disks:
            records.append(finish(runner.run(run_of(n, k, steps,
                                                    runner.folder))))
    ctx.n_runs[NAME] = len(records)
    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    ctx.write_section(NAME, section(ctx, records, disks, steps))
