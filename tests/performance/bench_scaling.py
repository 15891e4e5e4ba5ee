"""Benchmark 'scaling': the cost of a compaction step on 1 and 2 MPI ranks,
and on 1 and 2 threads of one rank.

 (a) strong scaling: prm/compaction-200.prm and prm/compaction-1000.prm, a
     fixed number of steps of 1 us (Time/Adaptive = false), on 1 and 2
     ranks; efficiency t1 / (2 t2);
 (b) weak scaling: slabs of the 1000-disk packing (the N lowest disks of
     prm/packings/compaction-1000.txt, the top wall put just above them,
     the rest of prm/compaction-1000.prm unchanged), N disks on 1 rank
     against 2N on 2 ranks; efficiency t(N, 1) / t(2N, 2);
 (c) seconds per step per degree of freedom (column dofs of
     statistics.csv) of the 1000-disk run against the 30-disk run
     (prm/compaction.prm, 1 rank);
 (e) threads: prm/compaction-1000.prm on 1 rank with 2 threads (--threads
     2) against 1 thread, and against 2 ranks of 1 thread (the issue's
     targets: 2 threads >= 1.7 times faster than 1, 2 ranks >= 1.6 times);
     every other run has one thread per rank;
 (f) prm/compaction-5000.prm against prm/compaction-1000.prm on 1 rank of
     1 and of 2 threads (the issue's target: the 5000-disk step at most
     5.5 times the 1000-disk step);
 (d) the full 1000-disk compaction to phi = 0.9 on 2 ranks: not rerun by
     `scripts/bench scaling` (some 10-40 minutes); its row of
     tests/performance/results/scaling.csv is kept, and
     `/usr/bin/python3 tests/performance/bench_scaling.py --full` runs it
     again and rewrites the row and the section.

The time of a step is the time of the timer sections 1-5 of mpmcd (rank 0's
TimerOutput summary) over the run's steps: the setup (reading the packing,
making the points) and the output are left out. The machine (two cores) is
shared: each short run is repeated (the repetitions of different settings
interleaved) and the FASTEST repetition kept (on a shared machine a run can
only be slowed down by others); each run's 1-minute load average at its
start and its CPU share (CPU time of mpirun and its ranks over wall time
times ranks) are recorded. On a two-core machine the 2-rank runs can only
be fast when nothing else runs.
"""

import csv
import datetime
import math
import os
import sys

import benchlib as bl
from benchlib import fmt, pct, seconds
from slabs import slab_sets

NAME = "scaling"
PACKING = os.path.join(bl.TOP, "prm", "packings", "compaction-1000-tiled.txt")
SCENE_1000 = "prm/compaction-1000.prm"
SCENE_5000 = "prm/compaction-5000.prm"
H_1000 = None          # read from the scene file
DT = 1e-6              # fixed step of the short runs
STEPS = 10             # steps of the 30- and 200-disk runs
STEPS_1000 = 4         # of the 1000-disk and slab runs (some 30 s a step here)
REPEAT = 2
SLAB = 500             # (b): SLAB disks on 1 rank against 2 SLAB on 2
QUICK = {"STEPS": 3, "STEPS_1000": 2, "REPEAT": 1}

CSV_COLUMNS = ["group", "case", "disks", "ranks", "threads", "repeat",
               "status",
               "message", "wall_s", "cpu_s", "cpu_share", "steps",
               "newton_mean", "newton_max", "sweeps_mean", "dofs_mean",
               "step_compute_s", "per_step_s", "per_step_per_dof",
               "cpu_per_step_s",
               "t_transfer_to_grid", "t_contact_detection",
               "t_assembly_and_factorisation", "t_linear_solve",
               "t_contact_compliance", "t_contact_solve",
               "t_transfer_to_points", "t_output", "timer_total_s",
               "phi_start", "phi_end", "eps_end", "sim_time", "cuts",
               "dt_min", "dt_max", "energy_excess_max", "load", "started",
               "commit", "exe_time", "settings"]

MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1",
           "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1"}


class MpiRunner(bl.Runner):
    """bl.Runner that starts a run on run.params['ranks'] ranks with
    mpirun (one rank: the executable alone)."""

    def command(self, run, out_dir, extra_sets=()):
        cmd = bl.Runner.command(self, run, out_dir, extra_sets)
        ranks = run.params.get("ranks", 1)
        if ranks > 1:
            cmd = ["mpirun", "-np", str(ranks)] + cmd
        return cmd


def short_run(case, scene, disks, ranks, repeat, steps, extra=(), threads=1):
    # Newton's method in every case, so that the scenes' steps compare
    # (prm/compaction-1000.prm keeps its tangents over the steps, the other
    # scenes do not).
    sets = [("Time/Adaptive", "false"), ("Time/Time step", "%g" % DT),
            ("Time/End time", "%.9g" % (steps * DT * (1 + 1e-6))),
            ("Solver/Tangent update", "every iteration")] + list(extra)
    params = {"case": case, "disks": disks, "ranks": ranks,
              "threads": threads, "repeat": repeat}
    group = "weak" if case.startswith("slab") else \
        "threads" if threads > 1 else "short"
    name = "%s_np%d_r%d" % (case, ranks, repeat) if threads == 1 else \
        "%s_np%d_t%d_r%d" % (case, ranks, threads, repeat)
    return bl.Run(name, scene, sets, params, group)


def finish(rec):
    """Per-step figures, and what the run did to the packing."""
    st = rec.get("stats") or {}
    rec["cpu_share"] = rec["cpu_s"] / (rec["wall_s"] * rec["ranks"]) \
        if rec["wall_s"] > 0 else float("nan")
    ok = rec["status"] == "ok" and rec["steps"] > 0 and \
        math.isfinite(rec["step_compute_s"])
    rec["per_step_s"] = rec["step_compute_s"] / rec["steps"] if ok \
        else float("nan")
    rec["per_step_per_dof"] = rec["per_step_s"] / rec["dofs_mean"] if ok \
        else float("nan")
    # CPU seconds of a step, summed over the ranks: the run's CPU time
    # times the steps' share of its wall time (timer sections 1-5 over the
    # timer's total), an estimate that assumes the run had the same share
    # of the CPU in its setup as in its steps; less dependent on the load
    # than the wall time (MPI ranks waiting for each other spin, and count)
    rec["cpu_per_step_s"] = rec["cpu_s"] * rec["step_compute_s"] / \
        rec["timer_total_s"] / rec["steps"] if ok and \
        rec["timer_total_s"] > 0 else float("nan")
    nan = float("nan")
    if st and "step" in st and st["step"].size > 0:
        after = st["step"] > 0
        phi = st.get("packing_fraction")
        rec["phi_start"] = float(phi[0]) if phi is not None else nan
        rec["phi_end"] = float(phi[-1]) if phi is not None else nan
        eps = st.get("vertical_strain")
        rec["eps_end"] = float(eps[-1]) if eps is not None else nan
        rec["sim_time"] = float(st["time"][-1])
        cuts = st.get("time_step_cuts")
        rec["cuts"] = float(sum(cuts[after])) if cuts is not None else nan
        rec["dt_min"] = float(min(st["dt"][after])) if after.any() else nan
        rec["dt_max"] = float(max(st["dt"][after])) if after.any() else nan
        ee = st.get("energy_excess")
        rec["energy_excess_max"] = float(max(ee[after])) \
            if ee is not None and after.any() else nan
    else:
        for k in ("phi_start", "phi_end", "eps_end", "sim_time", "cuts",
                  "dt_min", "dt_max", "energy_excess_max"):
            rec[k] = nan
    rec["started"] = rec["started"].isoformat(timespec="seconds") \
        if isinstance(rec["started"], datetime.datetime) else rec["started"]
    return rec


# ---------------------------------------------------------------------------
# the CSV: the short runs are rewritten, the full run's row kept
# ---------------------------------------------------------------------------

def read_csv(path):
    if not os.path.isfile(path):
        return []
    out = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rec = {}
            for k, v in row.items():
                try:
                    rec[k] = float(v) if k not in (
                        "group", "case", "status", "message", "started",
                        "commit", "exe_time", "settings") else v
                except (TypeError, ValueError):
                    rec[k] = float("nan") if v in ("", "nan") else v
            # rows from before the threads: one thread per rank
            if not isinstance(rec.get("threads"), float) or \
                    not math.isfinite(rec["threads"]):
                rec["threads"] = 1.
            for k in ("disks", "ranks", "threads", "repeat", "steps"):
                if isinstance(rec.get(k), float) and math.isfinite(rec[k]):
                    rec[k] = int(rec[k])
            out.append(rec)
    return out


def write(ctx, records):
    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    for r in records:
        if isinstance(r.get("started"), str):
            r["started"] = datetime.datetime.fromisoformat(r["started"])
        r["finished"] = r["started"] + datetime.timedelta(seconds=r["wall_s"])
    ctx.write_section(NAME, section(ctx, records))


def fastest(records, case, ranks, threads=1):
    good = [r for r in records if r["case"] == case and r["ranks"] == ranks
            and r.get("threads", 1) == threads
            and r["status"] == "ok" and math.isfinite(r["per_step_s"])]
    return min(good, key=lambda r: r["per_step_s"]) if good else None


def section(ctx, records):
    short = [r for r in records if r["group"] in ("short", "weak")]
    threaded = [r for r in records if r["group"] == "threads"]
    full = [r for r in records if r["group"] == "full"]
    header = ctx.header(NAME, records).replace(
        "one mpmcd process at a time, serial (no MPI)",
        "one mpmcd run (1 or 2 MPI ranks) at a time from the driver (other "
        "work, other runs of mpmcd included, may have run beside it: see "
        "the loads)")
    lines = ["## Scaling: 1 and 2 MPI ranks", "", header,
             "- The runs on 2 ranks: `mpirun -np 2 build/mpmcd ...`; the "
             "machine's two cores are shared with other work (`load`: the "
             "1-minute load average at a run's start; `CPU share`: CPU time "
             "of the run's processes over wall time times ranks)", "",
             "Short runs of fixed steps of %g us (`Time/Adaptive = false`, "
             "Newton's method, `Solver/Tangent update = every iteration`, in "
             "every scene; "
             "steps: %s), up to %d repetitions of each, interleaved; the "
             "fastest repetition is kept (the others only add the machine's "
             "other work). s/step: timer sections 1-5 over the steps (setup "
             "and output left out). The 1000-disk scene reads the random "
             "packing `prm/packings/compaction-1000.txt` made by "
             "`prm/packing-1000.prm` (before 2026-12-21 a stand-in, the "
             "jammed 200-disk packing tiled 2 x 3 times, which the slab runs "
             "(b) still cut). Its first steps are before "
             "the wall touches the packing: the cost of a step of grains "
             "pressed together at sigma_0, not of the deep compaction."
             % (DT * 1e6, ", ".join(sorted(set(
                 "%s %d" % (r["case"], r["steps"]) for r in short))),
                max([r["repeat"] for r in short] or [0]) + 1), ""]
    rows = []
    cases = []
    for r in short:
        if (r["case"], r["ranks"]) not in cases:
            cases.append((r["case"], r["ranks"]))
    for case, ranks in cases:
        reps = [r for r in short if r["case"] == case and r["ranks"] == ranks]
        b = fastest(short, case, ranks)
        if b is None:
            rows.append([case, "%d" % ranks, "failed: " + reps[0]["message"][:80]]
                        + ["-"] * 9)
            continue
        rows.append([case, "%d" % ranks, "%d" % b["disks"],
                     fmt(b["dofs_mean"], 5), fmt(b["newton_mean"]),
                     fmt(b["per_step_s"]),
                     ", ".join(fmt(r["per_step_s"]) for r in reps),
                     fmt(b["cpu_per_step_s"]),
                     "%.3g" % b["per_step_per_dof"],
                     pct(b["t_assembly_and_factorisation"] / b["step_compute_s"]),
                     pct(b["t_contact_compliance"] / b["step_compute_s"]),
                     ", ".join(fmt(r["load"], 2) for r in reps) + " / " +
                     ", ".join(pct(r["cpu_share"]) for r in reps)])
    lines += [bl.markdown_table(
        ["case", "ranks", "disks", "dofs", "Newton/step", "s/step (fastest)",
         "s/step, all repetitions", "CPU s/step (all ranks)", "s/step/dof",
         "assembly+factorisation",
         "contact compliance", "load / CPU share of the repetitions"],
        rows), ""]

    # (a)
    lines += ["### (a) Strong scaling", ""]
    rows = []
    for case in ("compaction-200", "compaction-1000", "slab-%d" % SLAB):
        t1, t2 = fastest(short, case, 1), fastest(short, case, 2)
        if t1 and t2:
            rows.append([case, fmt(t1["per_step_s"]), fmt(t2["per_step_s"]),
                         fmt(t1["per_step_s"] / t2["per_step_s"]),
                         pct(t1["per_step_s"] / (2 * t2["per_step_s"])),
                         "%s / %s" % (pct(t1["cpu_share"]),
                                      pct(t2["cpu_share"])),
                         "%s, %s" % (fmt(t1["cpu_per_step_s"]),
                                     fmt(t2["cpu_per_step_s"]))])
    lines += [bl.markdown_table(["case", "t1 [s/step]", "t2 [s/step]",
                                 "speed-up t1/t2", "efficiency t1/(2 t2)",
                                 "CPU share 1 / 2 ranks",
                                 "CPU s/step 1, 2 ranks"],
                                rows), "",
              "With the machine shared, a run gets a CPU share well below "
              "100% and its wall time measures the load as much as the code: "
              "the efficiency is that of the wall times as measured, under the "
              "loads and CPU shares listed.", ""]
    slow = [c for c in ("compaction-200", "compaction-1000", "slab-%d" % SLAB)
            if fastest(short, c, 1) and fastest(short, c, 2) and
            fastest(short, c, 2)["cpu_per_step_s"] >
            2 * fastest(short, c, 1)["cpu_per_step_s"]]
    if slow:
        lines += ["Where 2 ranks spend more than twice the CPU seconds of 1 "
                  "rank on a step (%s), the second rank does not share the "
                  "work, it adds to it. Each body's tangent is factorised "
                  "and solved on one owner rank (doc/design.md, 'one owner "
                  "per body's matrix'), but the contact detection, the "
                  "Gauss-Seidel contact solve and the assembly of the "
                  "compliance from the owners' blocks are replicated on "
                  "every rank, the bodies' owners are not balanced by their "
                  "cost, and a rank waiting for the other in a reduction "
                  "spins (its CPU time counts). "
                  "That this is the cause is a reading of the code and of "
                  "these numbers, not a measurement of each part."
                  % ", ".join(slow), ""]

    # (b)
    lines += ["### (b) Weak scaling", "",
              "The N lowest disks of the 1000-disk packing (a slab 20 mm wide, "
              "its top the rough free surface of the slab, the top wall 0.2 mm "
              "above it) on 1 rank against 2N on 2 ranks, at the resolution "
              "and settings of prm/compaction-1000.prm; N = %d, and 2N is the "
              "whole packing." % SLAB, ""]
    t1, t2 = fastest(short, "slab-%d" % SLAB, 1), \
        fastest(short, "compaction-1000", 2)
    if t1 and t2:
        lines += [bl.markdown_table(
            ["run", "disks per rank", "dofs per rank", "s/step",
             "efficiency t(N,1)/t(2N,2)"],
            [["%d disks, 1 rank" % t1["disks"], "%d" % t1["disks"],
              fmt(t1["dofs_mean"], 5), fmt(t1["per_step_s"]), ""],
             ["%d disks, 2 ranks" % t2["disks"], "%d" % (t2["disks"] // 2),
              fmt(t2["dofs_mean"] / 2, 5), fmt(t2["per_step_s"]),
              pct(t1["per_step_s"] / t2["per_step_s"])]]), ""]
        lines += ["Per degree of freedom and rank: %.3g s on 1 rank, %.3g s "
                  "on 2 ranks (%s)." % (
                      t1["per_step_per_dof"], 2 * t2["per_step_per_dof"],
                      pct(t1["per_step_per_dof"] / (2 * t2["per_step_per_dof"]))),
                  ""]

    # (c)
    lines += ["### (c) Time per step per degree of freedom, 1000 against 30 "
              "disks", ""]
    rows = []
    ref = fastest(short, "compaction-30", 1)
    for case, ranks in (("compaction-30", 1), ("compaction-200", 1),
                        ("compaction-200", 2), ("compaction-1000", 1),
                        ("compaction-1000", 2)):
        b = fastest(short, case, ranks)
        if b:
            rows.append([case, "%d" % ranks, fmt(b["dofs_mean"], 5),
                         fmt(b["per_step_s"]), "%.3g" % b["per_step_per_dof"],
                         "%.3g" % (b["per_step_per_dof"] * ranks),
                         fmt(b["per_step_per_dof"] * ranks /
                             ref["per_step_per_dof"]) if ref else "-"])
    lines += [bl.markdown_table(
        ["case", "ranks", "dofs", "s/step", "s/step/dof",
         "s/step/dof x ranks", "against 30 disks (x ranks)"], rows), "",
              "The scenes differ in resolution: the 30- and 200-disk ones at "
              "h = R/5 (about 230 dofs a disk), the 1000-disk one at h = R/2.5 "
              "(about 80 a disk). The bodies' systems are factorised one by "
              "one, so the cost per dof falls with smaller bodies; the ratio "
              "is not that of the same grains in a larger packing.", ""]

    # (e)
    lines += threads_section(short, threaded)

    # (f)
    lines += larger_section(short, threaded)

    # (d)
    lines += ["### (d) The 1000-disk compaction to phi = 0.9", ""]
    for f in full:
        lines += ["%d rank%s:" % (f["ranks"], "s" if f["ranks"] > 1 else ""),
                  ""]
        lines += [bl.markdown_table(
            ["status", "wall", "load at start", "CPU share", "steps",
             "simulated time", "dt", "cuts", "Newton/step (max)",
             "sweeps/step", "dofs", "phi_0", "phi at the end",
             "eps at the end", "s/step", "largest energy_excess"],
            [[f["status"] + (": " + f["message"][:100] if f["message"] else ""),
              seconds(f["wall_s"]), fmt(f["load"], 2), pct(f["cpu_share"]),
              "%d" % f["steps"], "%.4g ms" % (f["sim_time"] * 1e3),
              "%.3g-%.3g us" % (f["dt_min"] * 1e6, f["dt_max"] * 1e6),
              fmt(f["cuts"]),
              "%s (%s)" % (fmt(f["newton_mean"]), fmt(f["newton_max"])),
              fmt(f["sweeps_mean"]), fmt(f["dofs_mean"], 5),
              fmt(f["phi_start"], 4), fmt(f["phi_end"], 4),
              fmt(f["eps_end"], 3), fmt(f["per_step_s"]),
              fmt(f["energy_excess_max"], 3)]]), "",
            "Run %s (`bench_scaling.py --full`), commit `%s`." % (
                f["started"].strftime("%Y-%m-%d %H:%M")
                if isinstance(f["started"], datetime.datetime)
                else f["started"], f["commit"]), ""]
    if any(f["status"] != "ok" for f in full):
        lines += ["A run stopped by hand (mpirun killed) has no timer "
                  "summary, and the CPU time of its ranks is not counted.", ""]
    if not full:
        lines += ["Not run yet (`/usr/bin/python3 "
                  "tests/performance/bench_scaling.py --full`).", ""]
    failed = [r for r in records if r["status"] != "ok"]
    for r in failed:
        lines.append("- %s on %d rank(s) (repetition %d) failed: \"%s\"." % (
            r["case"], r["ranks"], r["repeat"] + 1, r["message"][:400]))
    return "\n".join(lines)


def larger_section(short, threaded):
    """(f): the 5000-disk step against the 1000-disk step, the same
    resolution and settings, on 1 rank of 1 and of 2 threads."""
    lines = ["### (f) 5000 disks against 1000", "",
             "prm/compaction-5000.prm (the packing of prm/packing-5000.prm, "
             "a box five times as wide as the 1000-disk one and as tall) "
             "against prm/compaction-1000.prm, the same resolution and "
             "settings, the short runs above. Target of the issue: the "
             "5000-disk step at most 5.5 times the 1000-disk step.", ""]
    rows = []
    for threads in (1, 2):
        pool = short if threads == 1 else threaded
        a = fastest(pool, "compaction-1000", 1, threads)
        b = fastest(pool, "compaction-5000", 1, threads)
        if not (a and b):
            continue
        ratio = b["per_step_s"] / a["per_step_s"]
        rows.append(["%d" % threads, fmt(a["dofs_mean"], 5),
                     fmt(b["dofs_mean"], 5), fmt(a["per_step_s"]),
                     fmt(b["per_step_s"]), fmt(ratio),
                     fmt(b["dofs_mean"] / a["dofs_mean"]),
                     "5.5: %s" % ("met" if ratio <= 5.5 else "NOT met"),
                     "%s / %s" % (fmt(a["load"], 2), fmt(b["load"], 2))])
    if not rows:
        return lines + ["Not run yet (`/usr/bin/python3 tests/performance/"
                        "bench_scaling.py --cases compaction-1000,"
                        "compaction-5000 --short-ranks 1`).", ""]
    lines += [bl.markdown_table(
        ["threads", "dofs, 1000 disks", "dofs, 5000 disks",
         "s/step, 1000", "s/step, 5000", "5000 / 1000", "dofs 5000 / 1000",
         "target", "load at start, 1000 / 5000"], rows), ""]
    return lines


def threads_section(short, threaded):
    """(e): 2 threads on 1 rank and 2 ranks of 1 thread against 1 rank of
    1 thread, the 1000-disk step."""
    lines = ["### (e) Threads: 2 threads on 1 rank, 2 ranks of 1 thread", "",
             "prm/compaction-1000.prm, the short runs above: 1 rank with "
             "`--threads 2` (the bodies' work on two threads, "
             "doc/design.md, 'Threads') against 1 rank of 1 thread, and 2 "
             "ranks of 1 thread. Targets of the issue: 2 threads at least "
             "1.7 times faster than 1, 2 ranks at least 1.6 times.", ""]
    t1 = fastest(short, "compaction-1000", 1)
    t2 = fastest(short, "compaction-1000", 2)
    tt = fastest(threaded, "compaction-1000", 1, 2)
    if not (t1 and tt):
        return lines + ["Not run yet (`/usr/bin/python3 tests/performance/"
                        "bench_scaling.py --cases compaction-1000`).", ""]
    rows = []
    for label, r, target in (("1 rank, 1 thread", t1, None),
                             ("1 rank, 2 threads", tt, 1.7),
                             ("2 ranks, 1 thread each", t2, 1.6)):
        if r is None:
            continue
        reps = [x for x in short + threaded if x["case"] == r["case"] and
                x["ranks"] == r["ranks"] and
                x.get("threads", 1) == r.get("threads", 1)]
        speed = t1["per_step_s"] / r["per_step_s"]
        rows.append([label, fmt(r["per_step_s"]),
                     ", ".join(fmt(x["per_step_s"]) for x in reps),
                     fmt(speed) if target else "1",
                     ("%g: %s" % (target, "met" if speed >= target else
                                  "NOT met")) if target else "-",
                     pct(r["t_assembly_and_factorisation"] /
                         r["step_compute_s"]),
                     ", ".join(fmt(x["load"], 2) for x in reps) + " / " +
                     ", ".join(pct(x["cpu_share"]) for x in reps)])
    lines += [bl.markdown_table(
        ["run", "s/step (fastest)", "s/step, all repetitions",
         "speed-up against 1 rank, 1 thread", "target", 
         "assembly+factorisation", "load / CPU share of the repetitions"],
        rows), "",
        "`CPU share` is CPU time over wall time times ranks: with 2 "
        "threads on 1 rank it can reach 200%. The load is the 1-minute "
        "load average at a run's start; on this 2-core machine a speed-up "
        "of 2 threads or 2 ranks needs both cores free, and a load above 2 "
        "makes the ratio a measure of the machine's other work as much as "
        "of the code.", ""]
    return lines


def main(ctx, only=None, repeat=None, ranks=None):
    """(a)-(c); with `only` (a set of case names) just those cases, the
    CSV's rows of the other cases kept."""
    steps = QUICK["STEPS"] if ctx.quick else STEPS
    steps_1000 = QUICK["STEPS_1000"] if ctx.quick else STEPS_1000
    repeat = repeat or (QUICK["REPEAT"] if ctx.quick else REPEAT)
    os.environ.update(MPI_ENV)
    runner = MpiRunner(ctx.exe, NAME, ctx.run_root, reuse=ctx.reuse,
                       timeout=ctx.timeout)
    ctx.started[NAME] = datetime.datetime.now()
    ctx.commit[NAME] = bl.git_commit()
    slab = (slab_sets(SLAB, runner.folder, SCENE_1000, PACKING)
            if os.path.isfile(PACKING) else ())
    plan = [("compaction-30", "prm/compaction.prm", 30, 1, (), 1),
            ("compaction-200", "prm/compaction-200.prm", 200, 1, (), 1),
            ("compaction-200", "prm/compaction-200.prm", 200, 2, (), 1),
            ("compaction-1000", SCENE_1000, 1000, 1, (), 1),
            ("compaction-1000", SCENE_1000, 1000, 1, (), 2),
            ("compaction-1000", SCENE_1000, 1000, 2, (), 1),
            ("compaction-5000", SCENE_5000, 5000, 1, (), 1),
            ("compaction-5000", SCENE_5000, 5000, 1, (), 2),
            ("slab-%d" % SLAB, SCENE_1000, SLAB, 1, slab, 1),
            ("slab-%d" % SLAB, SCENE_1000, SLAB, 2, slab, 1)]
    if only:
        plan = [p for p in plan if p[0] in only]
    if ranks:
        plan = [p for p in plan if p[3] in ranks]
    runner.expected = repeat * len(plan)
    records = []
    for k in range(repeat):
        for case, scene, disks, ranks, extra, threads in plan:
            rec = runner.run(short_run(case, scene, disks, ranks, k,
                                       steps if disks < SLAB else steps_1000,
                                       extra, threads))
            records.append(finish(rec))
    ctx.n_runs[NAME] = len(records)
    old = read_csv(ctx.results_csv(NAME))
    done = set((r["case"], r["ranks"], r["threads"], r["repeat"])
               for r in records)
    write(ctx, records + [r for r in old if r["group"] == "full" or
                          ((only or ranks) and
                           (r["case"], r["ranks"], r["threads"], r["repeat"])
                           not in done)])


def run_full(ctx, ranks=2):
    """(d): prm/compaction-1000.prm as it is, on `ranks` ranks (2; the row
    of another rank count is kept)."""
    os.environ.update(MPI_ENV)
    runner = MpiRunner(ctx.exe, NAME, ctx.run_root, reuse=ctx.reuse,
                       timeout=ctx.timeout)
    ctx.started[NAME] = datetime.datetime.now()
    ctx.commit[NAME] = bl.git_commit()
    run = bl.Run("full_compaction-1000_np%d" % ranks, SCENE_1000,
                 [("Output/Interval", "100")],
                 {"case": "compaction-1000", "disks": 1000, "ranks": ranks,
                  "threads": 1, "repeat": 0}, "full")
    rec = finish(runner.run(run))
    old = read_csv(ctx.results_csv(NAME))
    write(ctx, [r for r in old if r["group"] != "full" or
                r["ranks"] != ranks] + [rec])


if __name__ == "__main__":
    import argparse
    sys.dont_write_bytecode = True
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bench  # noqa: E402
    p = argparse.ArgumentParser(description="Parts of the scaling "
                                "benchmark: --full (d), the full 1000-disk "
                                "compaction on 2 ranks; --cases the short "
                                "runs of some cases only")
    p.add_argument("--full", action="store_true")
    p.add_argument("--cases", default="",
                   help="comma-separated cases (compaction-30, "
                        "compaction-200, compaction-1000, compaction-5000, "
                        "slab-%d)" % SLAB)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--ranks", type=int, default=2,
                   help="ranks of the --full run (default 2)")
    p.add_argument("--short-ranks", default="",
                   help="with --cases: only the runs on these rank counts "
                        "(e.g. 1)")
    p.add_argument("--repeat", type=int, default=0,
                   help="repetitions of each short run (default %d)" % REPEAT)
    p.add_argument("--exe", default=os.path.join(bl.TOP, "build", "mpmcd"))
    p.add_argument("--timeout", type=float, default=3600)
    p.add_argument("--reuse", action="store_true",
                   help="only remake the row and section from the run's "
                        "earlier result")
    a = p.parse_args()
    if a.full == bool(a.cases):
        p.error("give either --full or --cases")
    ctx = bench.Context(a.exe, a.quick, a.reuse, a.timeout)
    if a.full:
        run_full(ctx, a.ranks)
    else:
        main(ctx, only=set(a.cases.split(",")), repeat=a.repeat,
             ranks=set(int(x) for x in a.short_ranks.split(",") if x))
