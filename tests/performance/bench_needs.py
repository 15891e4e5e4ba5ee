"""Benchmark 'needs': a scene models only what it needs, and what each
'only' saves.

mpmcd leaves out by itself the work a scene does not need:
  (1) friction: with every friction coefficient 0 the tangential directions
      of the contacts stay out of the contact compliance and the projected
      Gauss-Seidel;
  (2) contact detection: with one body there is no body-body search, with no
      walls no wall search;
  (3) body force: without gravity;
  (4) nodal fields only on the cells that hold material points (a body's
      dofs are the nodes its points reach, not the whole grid);
  (5) output only of the fields asked for ('Output/Fields');
  (6) rigid bodies among soft ones, each with its 3 degrees of freedom
      ('Rigid' per body): no tangent to assemble and factorise;
  (7) contact compliance only for the contacts that take a force
      ('Contact/Compliance = as needed', the default): no solves for the
      candidates that stay open.

Since the code skips the work automatically, each item is measured as a
pair of runs (or a small set): the scene that can skip the work (A) against
an equivalent scene that forces it (B), e.g. a friction coefficient of 1e-9
instead of 0 (the same physics to about 1e-9, but the tangential directions
are in), a far wall that is never touched, a gravity of 1e-30 m/s^2, the
grid's extent 4x around the same bodies, 'Contact/Compliance = all
candidates'. (5) compares the fields written at every step, (6) all soft, half rigid and all rigid (a different model,
the same scene).

Most items run on the 30-disk compaction (prm/compaction.prm, from its
start) at the paper's settings (dt = 0.1 us, eps1 = 1e-1, eps2 = 1e-3, as
in 'cost'); (2) on the disk of prm/hertz.prm alone in a grid without walls
(the scene's file has walls that cannot be removed by --set: the disk is
given entirely by --set on an empty parameter file, written by this
benchmark into its run directory). Every setting runs STEPS steps; the
settings are interleaved within each of REPEAT repetitions, and the median
over the repetitions of each timer section's time per step counts (the
range over the repetitions is the spread the savings are compared with).
The time of a section is that of mpmcd's TimerOutput table, over the steps
of the run (the setup before the first step is left out).
"""

import math
import os

import numpy as np

import benchlib as bl
from benchlib import fmt, pct, seconds
import bench_cost

NAME = "needs"
SCENE = "prm/compaction.prm"
PACKING = "prm/packings/compaction-30.txt"
PAPER = [("Time/Time step", "1e-7"),
         ("Solver/Displacement tolerance", "1e-1"),
         ("Solver/Energy tolerance", "1e-3")]
DT = 1e-7
WALLS = ["left", "right", "bottom", "top"]   # the walls of compaction.prm
TINY_FRICTION = "1e-9"
TINY_GRAVITY = "0, -1e-30"
EXTENT = 4
ALL_FIELDS = "particles, grid, contacts, outlines, bodies"  # the default
# (setting, 'Output/Fields') of the output item, each written every step
OUTPUTS = [("out_all", ALL_FIELDS), ("out_particles", "particles"),
           ("out_grid", "grid"), ("out_bodies", "bodies")]
STEPS = 30
REPEAT = 5
QUICK = {"STEPS": 5, "REPEAT": 1}

# The disk of prm/hertz.prm (R = 0.5 mm, linear elastic E = 10 MPa,
# nu = 0.45, plane stress, rho = 990: the defaults of a body), h = 2.5e-5,
# GIMP, moving down at 0.025 m/s, alone in a grid with no walls. The grid
# reaches 4 cells below the disk and 18 to its right, where the far body
# of 'disk_body' sits.
DISK_SCENE = "single-disk.prm"
DISK = [("Time/Time step", "1e-7"),
        ("Solver/Displacement tolerance", "1e-1"),
        ("Solver/Energy tolerance", "1e-3"),
        ("Grid/Cell size", "2.5e-5"),
        ("Grid/Shape functions", "gimp"),
        ("Grid/Lower corner", "-1e-4, -1e-4"),
        ("Grid/Upper corner", "1.5e-3, 1.1e-3"),
        ("Contact/Tolerance", "1e-8"),
        ("Bodies/Number of bodies", "1"),
        ("Bodies/Body 0/Center", "5.5e-4, 5e-4"),
        ("Bodies/Body 0/Radius", "5e-4"),
        ("Bodies/Body 0/Velocity", "0, -0.025")]
DISK_FAR_WALL = [("Walls/Names", "far"),
                 ("Walls/far/Point", "0, -1e-4"),
                 ("Walls/far/Normal", "0, 1")]
DISK_FAR_BODY = [("Bodies/Number of bodies", "2"),
                 ("Bodies/Body 1/Center", "1.35e-3, 1.5e-4"),
                 ("Bodies/Body 1/Radius", "1e-4")]

CSV_COLUMNS = ["item", "setting", "repeat", "status", "message", "wall_s",
               "cpu_s", "steps", "newton_mean", "sweeps_mean", "dofs_mean",
               "candidates_mean", "contacts_mean", "rigid_bodies", "step_compute_s",
               "per_step_s", "per_step_with_output_s",
               "t_transfer_to_grid", "t_contact_detection",
               "t_assembly_and_factorisation", "t_linear_solve",
               "t_contact_compliance", "t_contact_solve",
               "t_transfer_to_points", "t_output", "timer_total_s", "load",
               "exe_time", "commit", "settings"]

# The doc section goes after 'cost' (benchlib's order list is extended here,
# in memory).
if NAME not in bl.SECTION_ORDER:
    bl.SECTION_ORDER.insert(bl.SECTION_ORDER.index("cost") + 1
                            if "cost" in bl.SECTION_ORDER
                            else len(bl.SECTION_ORDER), NAME)


# --------------------------------------------------------------------------
# the settings
# --------------------------------------------------------------------------

class ListRun(bl.Run):
    """A Run whose long override list (30 bodies given one by one) is
    summarised in the CSV."""

    def __init__(self, name, scene, sets, params, group, summary):
        bl.Run.__init__(self, name, scene, sets, params, group)
        self.summary = summary

    def settings_text(self):
        return self.summary


def read_packing(path):
    """The disks (x, y, r) of a packing file."""
    disks = []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            x, y, r = (float(v) for v in s.replace(",", " ").split()[:3])
            disks.append((x, y, r))
    return disks


def explicit_bodies(rigid):
    """The compaction's 30 disks given one by one as 'Bodies/Body k' (in the
    packing file's order, with the scene's grain entries), body k rigid if
    rigid(k), instead of 'Packing/Source = file' (whose grains all share one
    'Rigid'); the top wall put where 'Packing/Top wall' puts it (touching
    the highest disk), computed as mpmcd does."""
    prm = bl.read_prm(os.path.join(bl.TOP, SCENE))
    disks = read_packing(os.path.join(bl.TOP, PACKING))
    g = "Packing/Grains/"
    grain = [("Density", prm.get(g + "Density", "990")),
             ("Material", prm.get(g + "Material", "linear elastic"))]
    law = {"neo-Hookean": "Neo-Hookean",
           "linear elastic": "Linear elastic"}[grain[1][1]]
    for e in ("Young's modulus", "Poisson's ratio", "Plane"):
        if g + law + "/" + e in prm:
            grain.append((law + "/" + e, prm[g + law + "/" + e]))
    # the top wall: moved along its normal (0, -1) by
    # min_b (c_b - p) . n - r_b, as Parameters::parse_parameters does
    px, py = (float(v) for v in prm["Walls/top/Point"].split(","))
    shift = min(-(y - py) - r for _, y, r in disks)
    sets = [("Packing/Source", "none"), ("Packing/Top wall", ""),
            ("Walls/top/Point", "%r, %r" % (px, py - shift)),
            ("Bodies/Number of bodies", "%d" % len(disks))]
    n_rigid = 0
    for k, (x, y, r) in enumerate(disks):
        b = "Bodies/Body %d/" % k
        sets += [(b + "Shape", "disk"), (b + "Center", "%r, %r" % (x, y)),
                 (b + "Radius", "%r" % r)]
        sets += [(b + e, v) for e, v in grain]
        sets.append((b + "Rigid", "true" if rigid(k) else "false"))
        n_rigid += bool(rigid(k))
    return sets, n_rigid


def compaction_settings():
    """[(setting, item, description, overrides, rigid bodies)] on the
    compaction; 'base' is the scene as written (every mu 0, no gravity,
    the scene's grid, no field output, all soft)."""
    mu = [("Contact/Friction coefficient", TINY_FRICTION)] + \
        [("Walls/%s/Friction coefficient" % w, TINY_FRICTION) for w in WALLS]
    lo, hi = bench_cost.grid_corners(bench_cost.H0, EXTENT)
    grid = [("Grid/Lower corner", "%.6g, %.6g" % tuple(lo)),
            ("Grid/Upper corner", "%.6g, %.6g" % tuple(hi))]
    mix, n_mix = explicit_bodies(lambda k: k % 2 == 1)
    disks = read_packing(os.path.join(bl.TOP, PACKING))
    top = max(range(len(disks)), key=lambda k: disks[k][1] + disks[k][2])
    soft, _ = explicit_bodies(lambda k: False)
    s = [("base", "all", "the scene as written: every mu = 0, no gravity, "
          "the scene's grid, no field output, all 30 disks soft", [], 0),
         ("friction", "friction", "mu = %s between the disks and at each "
          "wall" % TINY_FRICTION, mu, 0),
         ("gravity", "gravity", "`Physics/Gravity` = %s" % TINY_GRAVITY,
          [("Physics/Gravity", TINY_GRAVITY)], 0),
         ("extent%d" % EXTENT, "grid", "the grid's extent %dx in each "
          "direction around the same box (%s to %s)" % (
              EXTENT, grid[0][1], grid[1][1]), grid, 0)]
    for key, fields in OUTPUTS:
        s.append((key, "output", "`Output/Interval` = 1, `Output/Fields` = "
                  "%s" % fields, [("Output/Interval", "1"),
                                  ("Output/Fields", fields)], 0))
    s.append(("compliance_all", "compliance", "`Contact/Compliance` = all "
              "candidates", [("Contact/Compliance", "all candidates")], 0))
    s.append(("rigid_mix", "rigid", "the 30 disks given one by one "
              "(`Bodies/Body k`), the odd-numbered %d rigid (among them "
              "disk %d, the highest, which the top wall pushes first)"
              % (n_mix, top), mix,
              n_mix))
    s.append(("rigid_all", "rigid", "`Packing/Grains/Rigid` = true: all 30 "
              "rigid", [("Packing/Grains/Rigid", "true")], 30))
    s.append(("soft_list", "rigid", "the 30 disks given one by one "
              "(`Bodies/Body k`), all soft: the scene as written, built the "
              "way `rigid_mix` is", soft, 0))
    return s


def disk_settings():
    return [("disk", "detection", "the disk alone, no walls", [], 0),
            ("disk_wall", "detection", "the disk and one wall, 4 cells "
             "below it, never touched (%s)" % ", ".join(
                 "`%s` = %s" % kv for kv in DISK_FAR_WALL), DISK_FAR_WALL, 0),
            ("disk_body", "detection", "the disk and a second, small disk "
             "(R = 0.1 mm) 8 cells to its right, never touched (%s)"
             % ", ".join("`%s` = %s" % kv for kv in DISK_FAR_BODY[1:]),
             DISK_FAR_BODY, 0)]


def end_time(steps):
    return [("Time/End time", "%.6g" % (steps * DT * (1 + 1e-6)))]


def make_run(setting, item, sets, steps, repeat, scene, n_rigid, summary):
    params = {"item": item, "setting": setting, "repeat": repeat,
              "rigid_bodies": n_rigid}
    name = "%s_r%d" % (setting, repeat)
    if summary:
        return ListRun(name, scene, sets, params, item, summary)
    return bl.Run(name, scene, sets, params, item)


def finish(rec):
    """Per-step figures of a run."""
    ok = rec["status"] == "ok" and rec["steps"] > 0 and \
        math.isfinite(rec["step_compute_s"])
    n = rec["steps"] if ok else float("nan")
    rec["per_step_s"] = rec["step_compute_s"] / n if ok else float("nan")
    out = rec["t_output"] if math.isfinite(rec["t_output"]) else 0.0
    rec["per_step_with_output_s"] = (rec["step_compute_s"] + out) / n \
        if ok else float("nan")
    st = rec.get("stats") or {}
    if ok and "contact_nodes" in st and st["step"].size > 1:
        after = st["step"] > 0
        rec["contacts_mean"] = float(np.mean(st["contact_nodes"][after]))
        rec["candidates_mean"] = float(np.mean(st["contact_candidates"][after]))
    else:
        rec["contacts_mean"] = rec["candidates_mean"] = float("nan")
    return rec


# --------------------------------------------------------------------------
# running
# --------------------------------------------------------------------------

def main(ctx):
    cfg = dict(STEPS=STEPS, REPEAT=REPEAT)
    if ctx.quick:
        cfg.update(QUICK)
    runner = ctx.runner(NAME)
    # the disk's scene: an empty parameter file, everything by --set
    disk_file = os.path.join(runner.folder, DISK_SCENE)
    with open(disk_file, "w") as f:
        f.write("# The disk of prm/hertz.prm alone, without walls: every "
                "parameter is given\n# by --set "
                "(tests/performance/bench_needs.py, benchmark 'needs').\n")
    comp = compaction_settings()
    disk = disk_settings()
    runner.expected = cfg["REPEAT"] * (len(comp) + len(disk))
    records = []
    for k in range(cfg["REPEAT"]):
        for setting, item, _, sets, n_rigid in comp:
            summary = None
            if setting in ("rigid_mix", "soft_list"):
                summary = ("the 30 disks of %s as Bodies/Body 0-29 "
                           "(Packing/Source=none, Walls/top/Point=%s), %d "
                           "rigid (the odd-numbered); %s" % (
                               PACKING, dict(sets)["Walls/top/Point"],
                               n_rigid, "; ".join(
                                   "%s=%s" % kv for kv in PAPER
                                   + end_time(cfg["STEPS"]))))
            records.append(finish(runner.run(make_run(
                setting, item, PAPER + sets + end_time(cfg["STEPS"]),
                cfg["STEPS"], k, SCENE, n_rigid, summary))))
        for setting, item, _, sets, n_rigid in disk:
            records.append(finish(runner.run(make_run(
                setting, item, DISK + sets + end_time(cfg["STEPS"]),
                cfg["STEPS"], k, disk_file, n_rigid, None))))
    ctx.n_runs[NAME] = len(records)
    bl.write_csv(ctx.results_csv(NAME), records, CSV_COLUMNS)
    descriptions = {s: d for s, _, d, _, _ in comp + disk}
    res = evaluate(records)
    fig = make_figure(ctx, res)
    ctx.write_section(NAME, report(ctx, records, res, descriptions, cfg, fig))


# --------------------------------------------------------------------------
# evaluation
# --------------------------------------------------------------------------

S1, S2, S3A, S3S, S4C, S4S, S5, S6 = bl.TIMER_SECTIONS

# Each item: its title, the settings shown, the timer sections that do the
# work in question, whether the step total includes the output, and the
# pairs (lean, forced) whose difference is what the item saves.
ITEMS = [
    {"key": "friction",
     "title": "(1) No friction work when every mu is 0",
     "rows": [("base", "mu = 0 (as written)"),
              ("friction", "mu = %s" % TINY_FRICTION)],
     "sections": [S4C, S4S], "output": False,
     "pairs": [("base", "friction")]},
    {"key": "detection",
     "title": "(2) No contact detection with one body and no walls",
     "rows": [("disk", "one disk, no walls"),
              ("disk_wall", "one disk, one far wall"),
              ("disk_body", "one disk, a far second body")],
     "sections": [S2], "output": False,
     "pairs": [("disk", "disk_wall"), ("disk", "disk_body")]},
    {"key": "gravity",
     "title": "(3) No body force without gravity",
     "rows": [("base", "gravity 0, 0 (as written)"),
              ("gravity", "gravity %s m/s^2" % TINY_GRAVITY)],
     "sections": [S1], "output": False,
     "pairs": [("base", "gravity")]},
    {"key": "grid",
     "title": "(4) Nodal fields only on occupied cells",
     "rows": [("base", "grid extent 1x (as written)"),
              ("extent%d" % EXTENT, "grid extent %dx (%dx the cells)"
               % (EXTENT, EXTENT ** 2))],
     "sections": [S1, S2, S5], "output": False,
     "pairs": [("base", "extent%d" % EXTENT)]},
    {"key": "output",
     "title": "(5) Output only of the fields asked for",
     "rows": [("base", "no field output (`Interval` = 0)")] +
             [(k, "every step: %s" % f) for k, f in OUTPUTS],
     "sections": [S6], "output": True,
     "pairs": [(k, "out_all") for k, _ in OUTPUTS[1:]] +
              [("base", "out_all")]},
    {"key": "rigid",
     "title": "(6) Rigid bodies among soft ones: 3 dofs each",
     "rows": [("base", "30 soft (as written)"),
              ("soft_list", "30 soft, given one by one"),
              ("rigid_mix", "15 rigid, 15 soft"),
              ("rigid_all", "30 rigid")],
     "sections": [S3A, S3S, S4C], "output": False,
     "pairs": [("rigid_mix", "base"), ("rigid_all", "base")]},
    {"key": "compliance",
     "title": "(7) Contact compliance only where a contact takes a force",
     "rows": [("base", "as needed (default)"),
              ("compliance_all", "all candidates")],
     "sections": [S4C, S4S], "output": False,
     "pairs": [("base", "compliance_all")]},
]


# Labels of the settings in the figure.
SHORT = {"base": "as written", "friction": "mu = %s" % TINY_FRICTION,
         "gravity": "g = 1e-30", "extent%d" % EXTENT: "extent %dx" % EXTENT,
         "out_all": "all fields", "out_particles": "particles",
         "out_grid": "grid", "out_bodies": "bodies",
         "rigid_mix": "15 rigid\n15 soft", "rigid_all": "30 rigid",
         "soft_list": "30 soft,\none by one", "disk": "disk alone",
         "disk_wall": "far wall", "disk_body": "far body",
         "compliance_all": "all\ncandidates"}


def section_time(rec, sections):
    """Seconds per step of the sum of `sections` in a run."""
    t = [rec[bl.timer_key(s)] for s in sections]
    t = [x if math.isfinite(x) else 0.0 for x in t]   # a section not entered
    return sum(t) / rec["steps"]


def stat(values):
    v = sorted(x for x in values if math.isfinite(x))
    if not v:
        return None
    return {"median": float(np.median(v)), "min": v[0], "max": v[-1],
            "n": len(v)}


def summarise(records, setting, item):
    """The medians (and ranges) over a setting's repetitions of the item's
    sections, of each section, of the step (sections 1-5, or 1-6 for the
    output item) and of the run's counts."""
    runs = [r for r in records if r["setting"] == setting
            and r["status"] == "ok" and r["steps"] > 0]
    if not runs:
        return None
    total = "per_step_with_output_s" if item["output"] else "per_step_s"
    s = {"runs": runs, "n": len(runs),
         "work": stat([section_time(r, item["sections"]) for r in runs]),
         "step": stat([r[total] for r in runs]),
         "steps": runs[0]["steps"],
         "dofs": runs[0]["dofs_mean"], "newton": runs[0]["newton_mean"],
         "sweeps": runs[0]["sweeps_mean"],
         "contacts": runs[0]["contacts_mean"],
         "candidates": runs[0]["candidates_mean"],
         "wall": stat([r["wall_s"] for r in runs]),
         "cpu": stat([r["cpu_s"] for r in runs]),
         "cpu_step": stat([r["cpu_s"] / r["steps"] for r in runs]),
         "load": [r["load"] for r in runs]}
    for sec in item["sections"]:
        s[sec] = stat([section_time(r, [sec]) for r in runs])
    return s


def saving(a, b, key):
    """What A saves against B in the quantity `key`: (b - a) in s/step,
    (b - a) / b, and whether the repetitions' ranges overlap."""
    x, y = a[key], b[key]
    d = y["median"] - x["median"]
    rel = d / y["median"] if y["median"] > 0 else float("nan")
    overlap = not (x["max"] < y["min"] or y["max"] < x["min"])
    return {"diff": d, "rel": rel, "overlap": overlap,
            "single": x["n"] < 2 or y["n"] < 2}


def differences(a, b):
    """Between two runs' statistics: the largest relative difference over
    the columns that are not zero in A (relative to the column's largest
    value in A), its column, and the columns zero in A and not in B (their
    largest value in B)."""
    worst, where, extra = 0.0, "-", []
    n = min(a["step"].size, b["step"].size)
    for c in a:
        if c not in b or c in ("step", "time"):
            continue
        x, y = a[c][:n], b[c][:n]
        sx = np.nanmax(np.abs(x)) if x.size else 0
        sy = np.nanmax(np.abs(y)) if y.size else 0
        if sx < 1e-300:
            if sy > 0:
                extra.append((c, float(sy)))
            continue
        d = float(np.nanmax(np.abs(x - y)) / sx)
        if d > worst:
            worst, where = d, c
    newton = (int(np.nansum(a["newton_iterations"])),
              int(np.nansum(b["newton_iterations"])))
    steps = [int(t) for t, x, y in zip(a["step"][:n],
                                       a["newton_iterations"][:n],
                                       b["newton_iterations"][:n]) if x != y]
    return worst, where, extra, a["step"].size == b["step"].size, newton, \
        steps


def evaluate(records):
    res = {}
    for item in ITEMS:
        rows = {s: summarise(records, s, item) for s, _ in item["rows"]}
        pairs = []
        for lean, forced in item["pairs"]:
            a, b = rows.get(lean), rows.get(forced)
            if a is None or b is None:
                pairs.append((lean, forced, None, None, None))
                continue
            pairs.append((lean, forced, saving(a, b, "work"),
                          saving(a, b, "step"), saving(a, b, "cpu_step")))
        res[item["key"]] = {"rows": rows, "pairs": pairs}
    # the same physics? (first repetitions)
    first = {}
    for r in records:
        if r["status"] == "ok" and r["setting"] not in first:
            first[r["setting"]] = r
    res["same"] = {}
    for lean, forced in [("base", "friction"), ("base", "gravity"),
                         ("base", "extent%d" % EXTENT), ("base", "soft_list"),
                         ("disk", "disk_wall"), ("base", "rigid_mix"),
                         ("base", "compliance_all")]:
        if lean in first and forced in first and first[lean]["stats"] \
                and first[forced]["stats"]:
            res["same"][forced] = differences(first[lean]["stats"],
                                              first[forced]["stats"])
    return res


# --------------------------------------------------------------------------
# figure
# --------------------------------------------------------------------------

def make_figure(ctx, res):
    """Per item, a stacked bar per setting: the median time per step of the
    item's sections (with the range over the repetitions) and, above it,
    the rest of the step (sections 1-5, or 1-6 for the output)."""
    import matplotlib.pyplot as plt
    path = ctx.figure("needs_savings.png")
    fig, axes = plt.subplots(3, 3, figsize=(12, 10.5))
    for ax in axes.flat[len(ITEMS):]:
        ax.axis("off")
    for ax, item in zip(axes.flat, ITEMS):
        rows = res[item["key"]]["rows"]
        labels, med, lo, hi, rest = [], [], [], [], []
        for s, _ in item["rows"]:
            r = rows.get(s)
            if r is None:
                continue
            labels.append("no field\noutput" if item["key"] == "output"
                          and s == "base" else SHORT.get(s, s))
            w = r["work"]
            med.append(1e3 * w["median"])
            lo.append(1e3 * (w["median"] - w["min"]))
            hi.append(1e3 * (w["max"] - w["median"]))
            rest.append(max(0.0, 1e3 * (r["step"]["median"] - w["median"])))
        x = np.arange(len(labels))
        ax.bar(x, med, 0.6, yerr=[lo, hi], capsize=3, color="C0",
               label=" + ".join(item["sections"]))
        ax.bar(x, rest, 0.6, bottom=med, color="C7", alpha=0.45,
               label="rest of the step (sections 1-%d)"
               % (6 if item["output"] else 5))
        for xi, m in zip(x, med):
            ax.annotate("%.3g" % m, (xi + 0.3, m), textcoords="offset points",
                        xytext=(2, 2), ha="left", fontsize=6.5,
                        color="C0")
        ax.set_xticks(x)
        ax.set_xticklabels(labels, fontsize=6.5)
        ax.set_xlim(-0.6, len(labels) - 0.15)
        ax.set_ylabel("ms per step", fontsize=8)
        ax.tick_params(axis="y", labelsize=7)
        ax.set_title(item["title"], fontsize=8.5)
        ax.legend(fontsize=6, loc="upper right", framealpha=0.85)
        top = max(m + r for m, r in zip(med, rest)) if med else 1
        ax.set_ylim(0, 1.3 * top)
    fig.suptitle("What each 'only what it needs' saves: median ms per step "
                 "(error bars: the range over the repetitions)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


# --------------------------------------------------------------------------
# the section of doc/benchmarks.md
# --------------------------------------------------------------------------

def ms(x):
    return "-" if x is None or not math.isfinite(x) else "%.3g" % (1e3 * x)


def ms_range(s):
    if s is None:
        return "-"
    if s["n"] < 2:
        return ms(s["median"])
    return "%s (%s-%s)" % (ms(s["median"]), ms(s["min"]), ms(s["max"]))


def verdict(sv):
    if sv["single"]:
        return "one repetition: no spread"
    return "**within the spread**" if sv["overlap"] else "beyond the spread"


def item_table(item, res):
    rows = []
    for s, label in item["rows"]:
        r = res["rows"].get(s)
        if r is None:
            rows.append([label, "failed"] + ["-"] * (8 + len(item["sections"])))
            continue
        row = [label, "%d" % r["steps"], fmt(r["dofs"], 5), fmt(r["newton"]),
               fmt(r["sweeps"]), fmt(r["candidates"]), fmt(r["contacts"])]
        if len(item["sections"]) > 1:
            row += [ms_range(r[sec]) for sec in item["sections"]]
            row.append(ms_range(r["work"]))
        else:
            row.append(ms_range(r["work"]))
        row += [ms_range(r["step"]), seconds(r["wall"]["median"]),
                "%s (%s-%s)" % (fmt(r["cpu"]["median"]), fmt(r["cpu"]["min"]),
                                fmt(r["cpu"]["max"]))
                if r["cpu"] and r["cpu"]["n"] > 1
                else fmt(r["cpu"]["median"]) if r["cpu"] else "-"]
        rows.append(row)
    header = ["setting", "steps", "dofs", "Newton/step", "sweeps/step",
              "candidates/step", "closed contacts/step"]
    if len(item["sections"]) > 1:
        header += ["%s [ms/step]" % sec for sec in item["sections"]]
        header.append("sum [ms/step]")
    else:
        header.append("%s [ms/step]" % item["sections"][0])
    header += ["sections 1-%d [ms/step]" % (6 if item["output"] else 5),
               "wall (setup incl.)", "CPU of the run [s]"]
    return bl.markdown_table(header, rows)


def pair_table(item, res, labels):
    rows = []
    for lean, forced, w, s, c in res["pairs"]:
        if w is None:
            rows.append(["%s against %s" % (labels[lean], labels[forced]),
                         "not measured"] + ["-"] * 6)
            continue
        rows.append(["%s against %s" % (labels[lean], labels[forced]),
                     "%s ms (%s)" % (ms(w["diff"]), pct(w["rel"])),
                     verdict(w),
                     "%.3g" % (1 - w["rel"]) if math.isfinite(w["rel"])
                     else "-",
                     "%s ms (%s)" % (ms(s["diff"]), pct(s["rel"])),
                     verdict(s),
                     "%s ms (%s)" % (ms(c["diff"]), pct(c["rel"])),
                     verdict(c)])
    return bl.markdown_table(
        ["A against B", "saved per step in %s: B - A ((B - A)/B)"
         % " + ".join(item["sections"]), "",
         "ratio A/B (%s)" % " + ".join(item["sections"]),
         "saved per step in sections 1-%d" % (6 if item["output"] else 5),
         "", "saved CPU time per step (whole runs, setup included)", ""],
        rows)


def same_text(res, key, label):
    d = res["same"].get(key)
    if d is None:
        return ""
    worst, where, extra, same_len, newton, steps = d
    text = ("%s against the scene as written (first repetitions): the "
            "largest difference of a statistics.csv column, relative to the "
            "column's largest value, is %.2g (%s)" % (label, worst, where))
    if newton[0] != newton[1]:
        text += ("; Newton iterations in all: %d against %d (they differ in "
                 "step%s %s)" % (newton[1], newton[0],
                                 "s" if len(steps) > 1 else "",
                                 ", ".join("%d" % t for t in steps[:10])))
    if extra:
        text += "; columns that are zero as written and not here: %s" % (
            ", ".join("%s (up to %.2g)" % e for e in extra))
    if not same_len:
        text += "; the runs have different numbers of rows"
    return text + "."


def report(ctx, records, res, descriptions, cfg, fig):
    lines = ["## needs: a scene models only what it needs, and what that "
             "saves", "", ctx.header(NAME, records), ""]
    used = next((bl.run_parameters(r) for r in records
                 if r["status"] == "ok" and r["setting"] == "base"), {})
    loads = [r["load"] for r in records if math.isfinite(r["load"])]
    shares = [r["cpu_s"] / r["wall_s"] for r in records
              if r["status"] == "ok" and r["wall_s"] > 0
              and math.isfinite(r["cpu_s"])]
    lines += [
        "**What was run.** Each way in which mpmcd leaves out work a scene "
        "does not need, measured as a pair (or a small set) of runs: the "
        "scene that can skip the work (A) against an equivalent scene "
        "that forces it (B). Items (1), (3)-(6) run on the 30-disk "
        "compaction `%s` from its start with the paper's %s (the scene's "
        "contact tolerance %s, %s shape functions, %s grains, `Tangent "
        "update` = %s); item (2) on the disk of `prm/hertz.prm` (R = 0.5 "
        "mm, h = 2.5e-5 m, GIMP, linear elastic) alone in a grid without "
        "walls: `prm/hertz.prm` declares its two walls, which `--set` "
        "cannot remove, so the disk is given entirely by `--set` (%s) on "
        "an empty parameter file that the benchmark writes into its run "
        "directory (`%s`). Every run: %d steps, serial, no field output "
        "unless stated. The %d settings below were run one after the other "
        "in each of %d repetitions (interleaved, so that a slow spell of "
        "the machine does not favour one); the tables give the median over "
        "the repetitions of each timer section's time per step and, in "
        "brackets, its range (slowest and fastest repetition). A saving "
        "is called **within the spread** when the two settings' ranges "
        "overlap. The time of a step is that of the timer sections 1-5 "
        "(transfer to grid ... transfer to points; with the output, 1-6) "
        "over the run's steps: the setup before the first step is left "
        "out. Each pair also gives the difference of the two runs' CPU "
        "time (user + system of the whole process, setup included, as "
        "the driver measures it) over the steps: other work on the "
        "machine inflates it less than the timer's wall-clock times, but "
        "it includes any difference of the setup (the 4x grid, the bodies "
        "given one by one)." % (
            SCENE, ", ".join("`%s` = %s" % kv for kv in PAPER),
            used.get("Contact/Tolerance", "?"),
            used.get("Grid/Shape functions", "?"),
            used.get("Packing/Grains/Material", "?"),
            used.get("Solver/Tangent update", "?"),
            ", ".join("`%s` = %s" % kv for kv in DISK),
            DISK_SCENE, cfg["STEPS"], len(descriptions), cfg["REPEAT"]), ""]
    if loads:
        lines += [
            "**The machine** (two cores) was shared with other work: the "
            "1-minute load average at the runs' starts was %s to %s "
            "(median %s), and the runs had the CPU for %s to %s of their "
            "wall time (median %s)." % (
                fmt(min(loads), 2), fmt(max(loads), 2),
                fmt(float(np.median(loads)), 2),
                pct(min(shares)), pct(max(shares)),
                pct(float(np.median(shares)))), ""]
        spreads = []
        for setting in descriptions:
            v = [r["per_step_s"] for r in records if r["setting"] == setting
                 and r["status"] == "ok" and math.isfinite(r["per_step_s"])]
            if len(v) > 1:
                spreads.append(max(v) / min(v) - 1)
        if spreads:
            text = ("The repetitions of one setting differ in their time per "
                    "step (sections 1-5) by %s (slowest over fastest, median "
                    "over the settings; up to %s)." % (
                        pct(float(np.median(spreads))), pct(max(spreads))))
            a = res["rigid"]["rows"].get("base")
            b = res["rigid"]["rows"].get("soft_list")
            if a and b:
                text += (" The scene as written and the same scene with its "
                         "disks given one by one (`soft_list`: the same "
                         "statistics to the last bit, the same work) took "
                         "%s and %s ms per step (medians), %s apart: the "
                         "scale of a difference that is noise alone in this "
                         "run." % (ms(a["step"]["median"]),
                                   ms(b["step"]["median"]),
                                   pct(abs(b["step"]["median"]
                                           / a["step"]["median"] - 1))))
            lines += [text, ""]
    rows = [["`%s`" % s, d] for s, d in descriptions.items()]
    lines += ["The settings (each on top of its scene; the overrides of "
              "every run are in the CSV's `settings` column):", "",
              bl.markdown_table(["setting", "what it is"], rows), ""]

    labels = {}
    for item in ITEMS:
        for s, label in item["rows"]:
            labels.setdefault(s, label)
    summary = []
    for item in ITEMS:
        r = res[item["key"]]
        lab = {s: l for s, l in item["rows"]}
        lines += ["### %s" % item["title"], "", item_table(item, r), "",
                  pair_table(item, r, lab), ""]
        lines += item_text(item, r, res, lab)
        for lean, forced, w, s, c in r["pairs"]:
            if w is not None:
                summary.append([item["title"].split(")")[0] + ")",
                                "%s against %s" % (lab[lean], lab[forced]),
                                "%s ms (%s)" % (ms(w["diff"]), pct(w["rel"])),
                                verdict(w),
                                "%s ms (%s)" % (ms(s["diff"]), pct(s["rel"])),
                                verdict(s),
                                "%s ms (%s)" % (ms(c["diff"]), pct(c["rel"]))])
    lines += ["### Summary", "", bl.markdown_table(
        ["item", "A against B", "saved per step in the item's sections",
         "", "saved per step, whole step", "",
         "saved CPU time per step (whole runs)"], summary), ""]
    lines += ["![savings](%s)" % ctx.figure_link(fig), ""]
    failed = [r for r in records if r["status"] != "ok"]
    for r in failed:
        lines.append("- `%s` (repetition %d) failed: \"%s\"." % (
            r["setting"], r["repeat"] + 1, r["message"][:200]))
    if failed:
        lines.append("")
    return "\n".join(lines)


def item_text(item, r, res, lab):
    """What an item's numbers say."""
    key = item["key"]
    rows = r["rows"]
    out = []

    def pair(lean, forced):
        for p in r["pairs"]:
            if p[0] == lean and p[1] == forced:
                return p[2], p[3]
        return None, None

    def cpu(lean, forced):
        for p in r["pairs"]:
            if p[0] == lean and p[1] == forced:
                return p[4]
        return None

    def said(w, what):
        if w is None:
            return "not measured"
        return "%s ms per step (%s of %s%s)" % (
            ms(w["diff"]), pct(w["rel"]), what,
            "" if w["single"] else ("; **within the repetitions' spread**"
                                    if w["overlap"] else
                                    "; beyond the repetitions' spread"))

    if key == "friction":
        w, s = pair("base", "friction")
        text = ("With every friction coefficient 0 the contacts enter the "
                "compliance and the Gauss-Seidel sweeps with their normal "
                "direction only; with mu = %s the tangential directions are "
                "in too (each body computes the compliance entries of twice "
                "the directions: one more solve with its factor per contact "
                "that takes a force, four times the entries). Saved in the contact "
                "compliance and solve: %s; in the whole step: %s." % (
                    TINY_FRICTION, said(w, "those sections"),
                    said(s, "the step")))
        t = same_text(res, "friction", "mu = %s" % TINY_FRICTION)
        out += [text + " " + t if t else text, ""]
    elif key == "detection":
        w1, s1 = pair("disk", "disk_wall")
        w2, s2 = pair("disk", "disk_body")
        text = ("With one body and no walls `find_contacts` searches "
                "nothing. Against one far wall (the wall search runs over "
                "the body's nodes and the grid lines it spans) it saves %s; "
                "against a far second body (the body-body search sorts every "
                "node where a body has mass) %s, of which the second body's "
                "own nodes are a small part (its dofs: %s against %s). In "
                "the whole step, which is mostly the disk's assembly and "
                "factorisation: against the far wall %s; against the far "
                "body (which brings its own assembly too) %s." % (
                    said(w1, "contact detection"),
                    said(w2, "contact detection"),
                    fmt(rows["disk_body"]["dofs"] - rows["disk"]["dofs"], 4)
                    if rows.get("disk_body") and rows.get("disk") else "-",
                    fmt(rows["disk"]["dofs"], 4) if rows.get("disk") else "-",
                    said(s1, "the step"), said(s2, "the step")))
        t = same_text(res, "disk_wall", "The disk with the far wall")
        out += [text + (" " + t.replace("against the scene as written",
                                         "against the disk alone")
                        if t else ""), ""]
    elif key == "gravity":
        w, s = pair("base", "gravity")
        text = ("Without gravity the transfer to the grid leaves the "
                "nodal external force at zero instead of setting it to m g "
                "(source/simulator/transfer.cc, `particles_to_grid`): one "
                "multiplication per nodal dof, so little to save. Measured "
                "in the transfer to the grid: %s; in the whole step: %s. %s" % (
                    said(w, "that section"), said(s, "the step"),
                    "One multiplication per dof is far below what this "
                    "measurement resolves: the difference is the "
                    "measurement's noise%s." % (
                        " (within the repetitions' spread)"
                        if w is not None and w["overlap"] and not w["single"]
                        else ", even though it is beyond the spread of the "
                        "few repetitions" if w is not None and not w["single"]
                        else "")))
        t = same_text(res, "gravity", "Gravity %s" % TINY_GRAVITY)
        out += [text + (" " + t if t else ""), ""]
    elif key == "grid":
        w, s = pair("base", "extent%d" % EXTENT)
        a = rows.get("base")
        b = rows.get("extent%d" % EXTENT)
        nodes = []
        for x in (1, EXTENT):
            lo, hi = bench_cost.grid_corners(bench_cost.H0, x)
            nx = int(round((hi[0] - lo[0]) / bench_cost.H0))
            ny = int(math.ceil((hi[1] - lo[1]) / bench_cost.H0 - 1e-9))
            nodes.append((nx, ny, (nx + 1) * (ny + 1)))
        text = ("A body's nodal fields live on the nodes its points reach: "
                "the dofs are %s with the scene's grid (%dx%d cells) and %s "
                "with the %dx extent (%dx%d cells). Fields on the whole grid "
                "would be 30 bodies x 2 x %d nodes = %s dofs at 1x and %s at "
                "%dx. What the %d-fold grid adds per step, in the phases "
                "that walk the grid or the points' cells (transfer to grid, "
                "contact detection, transfer to points): %s; in the whole "
                "step: %s%s. The "
                "setup (the grid and its cell lists) is not in these; the "
                "whole runs, setup included, took %s (1x) and %s (%dx). "
                "Compare `cost` (iii), which measures 1x, 2x and 4x with 5 "
                "repetitions." % (
                    fmt(a["dofs"], 5) if a else "-", nodes[0][0], nodes[0][1],
                    fmt(b["dofs"], 5) if b else "-", EXTENT, nodes[1][0],
                    nodes[1][1], nodes[0][2], fmt(60 * nodes[0][2], 4),
                    fmt(60 * nodes[1][2], 4), EXTENT, EXTENT ** 2,
                    said(w, "those phases at %dx" % EXTENT),
                    said(s, "the step at %dx" % EXTENT),
                    " (negative: the larger grid's steps were faster)"
                    if s is not None and s["diff"] < 0 else "",
                    seconds(a["wall"]["median"]) if a else "-",
                    seconds(b["wall"]["median"]) if b else "-", EXTENT))
        if a and b:
            growth = sorted(((b[sec]["median"] - a[sec]["median"], sec)
                             for sec in item["sections"]), reverse=True)
            d, sec = growth[0]
            if d > 0:
                text += (" Of the three phases, `%s` grows the most: %s -> "
                         "%s ms per step%s%s." % (
                             sec, ms(a[sec]["median"]), ms(b[sec]["median"]),
                             " (medians; ranges %s and %s)" % (
                                 ms_range(a[sec]), ms_range(b[sec]))
                             if a[sec]["n"] > 1 and b[sec]["n"] > 1 else "",
                             "; it ends with deal.II's sort of the points "
                             "into the cells of the grid "
                             "(`ParticleHandler::sort_particles_into_"
                             "subdomains_and_cells`), whose cost may grow "
                             "with the grid" if sec == S5 else ""))
        t = same_text(res, "extent%d" % EXTENT, "The %dx grid" % EXTENT)
        out += [text + (" " + t if t else ""), ""]
    elif key == "output":
        parts = []
        for k, f in OUTPUTS[1:]:
            w, s = pair(k, "out_all")
            parts.append("only `%s`: %s" % (f, said(w, "the output")))
        w, s = pair("base", "out_all")
        text = ("Each field output writes every field asked for; what "
                "asking for fewer saves, against all of them (`%s`, the "
                "default) written at every step: %s; no field output at all "
                "(`Interval` = 0): %s, %s of the step with the output. "
                "`6 output` is not zero without field output: it also "
                "computes the statistics and writes statistics.csv at every "
                "step." % (
                    ALL_FIELDS, "; ".join(parts), said(w, "the output"),
                    said(s, "sections 1-6")))
        out += [text, ""]
    elif key == "rigid":
        w1, s1 = pair("rigid_mix", "base")
        w2, s2 = pair("rigid_all", "base")
        text = ("A rigid body moves with its 3 degrees of freedom (2D): no "
                "tangent to assemble and factorise, no solve with it, its "
                "compliance from its mass and inertia; its points still "
                "carry its mass to the grid and give the contact normals "
                "(the `dofs` column counts the nodal dofs of every body, "
                "rigid ones included). Half rigid saves, in assembly, "
                "factorisation, solve and contact compliance: %s; in the "
                "whole step: %s. All rigid: %s; in the whole step: %s. Rigid disks are a "
                "different model (the paper's limit of frozen internal "
                "degrees of freedom), so the Newton iterations and the "
                "contacts differ from the soft runs'." % (
                    said(w1, "those sections"), said(s1, "the step"),
                    said(w2, "those sections"), said(s2, "the step")))
        t = same_text(res, "soft_list", "The disks given one by one, all "
                      "soft,")
        d = res["same"].get("rigid_mix")
        if d is not None:
            t += (" The half-rigid run's statistics differ from the all-soft "
                  "run's (largest relative difference %.2g, in %s; Newton "
                  "iterations in all %d against %d): the rigid disks take "
                  "part in the contacts." % (d[0], d[1], d[4][1], d[4][0])
                  if d[0] > 0 else
                  " The half-rigid run's statistics are those of the "
                  "all-soft run to the last bit: in these steps no rigid "
                  "disk was touched.")
        out += [text + (" " + t if t else ""), ""]
    elif key == "compliance":
        w, s = pair("base", "compliance_all")
        a = res["compliance"]["rows"].get("base")
        text = ("With `Contact/Compliance` = as needed (the default) G gets "
                "the columns of the contacts that take a force, found by an "
                "active set around the Gauss-Seidel solve: one solve with "
                "the body's factor per such contact direction. With all "
                "candidates every contact within `Activation distance` "
                "gets its column, one forward solve each, and the dense "
                "block of dot products. In these first steps of the "
                "compaction%s. Saved in the contact compliance and solve: "
                "%s; in the whole step: %s." % (
                    (" %s candidates are open for %s closed a step "
                     "(medians)" % (fmt(a["candidates"] - a["contacts"]),
                                   fmt(a["contacts"])))
                    if a and a.get("candidates") is not None else "",
                    said(w, "those sections"), said(s, "the step")))
        t = same_text(res, "compliance_all", "All candidates")
        out += [text + " " + t if t else text, ""]
    return out
