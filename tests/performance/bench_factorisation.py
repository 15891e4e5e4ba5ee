"""Benchmark 'factorisation': the factorisations of a body's tangent against
the body's size, which decide the solver of 'Solver/Linear solver = direct'.

Builds and runs build/mpmcd_bench_factorisation (tests/performance/
factorisation.cc): the Hertz disk's tangent at the resolutions XI, factorised
by the built-in band Cholesky, LAPACK's band dpbtrf, CHOLMOD's sparse
Cholesky and UMFPACK's sparse LU, each the fastest of three in CPU time,
with the time of a solve and of a contact compliance column (the forward
half of a solve of a unit load). Writes the CSV, a figure and the section.
"""

import csv
import io
import os
import subprocess

import benchlib as bl
from benchlib import fmt

NAME = "factorisation"
XI = [0.05, 0.025, 0.02, 0.0167, 0.014, 0.0125, 0.00625]
QUICK = {"XI": [0.05, 0.025]}
TARGET = "mpmcd_bench_factorisation"
METHODS = ["band built-in", "band LAPACK", "CHOLMOD", "UMFPACK"]
# tangent.cc: a band Cholesky while n (kd + 1)^2 <= this, CHOLMOD above
BAND_LIMIT = 4e8


def main(ctx):
    xi = QUICK["XI"] if ctx.quick else XI
    build = os.path.dirname(ctx.exe)
    subprocess.run(["cmake", "--build", build, "--target", TARGET],
                   check=True, stdout=subprocess.DEVNULL)
    folder = os.path.join(ctx.run_root, NAME)
    os.makedirs(folder, exist_ok=True)
    ctx.runner(NAME)
    load = bl.load_average()
    out = subprocess.run([os.path.join(build, TARGET)] + ["%g" % x for x in xi],
                         cwd=folder, check=True, text=True,
                         stdout=subprocess.PIPE).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    for r in rows:
        for k in ("xi", "factorise_s", "solve_s", "column_s",
                  "factor_entries", "residual"):
            r[k] = float(r[k])
        r["dofs"] = int(r["dofs"])
        r["half_bandwidth"] = int(r["half_bandwidth"])
        r["load"] = load
    ctx.n_runs[NAME] = len(xi)
    bl.write_csv(ctx.results_csv(NAME), rows, list(rows[0].keys()))
    fig = figure(ctx, rows)
    ctx.write_section(NAME, report(ctx, rows, load, fig))


def by(rows, method):
    return sorted([r for r in rows if r["method"] == method],
                  key=lambda r: r["dofs"])


def figure(ctx, rows):
    import matplotlib.pyplot as plt
    path = ctx.figure("factorisation.png")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, key, title in ((axes[0], "factorise_s", "factorisation"),
                           (axes[1], "solve_s", "one solve")):
        for i, m in enumerate(METHODS):
            rs = by(rows, m)
            ax.loglog([r["dofs"] for r in rs], [r[key] for r in rs],
                      bl.MARKERS[i] + "-", label=m)
        ax.set_xlabel("dofs of the body")
        ax.set_ylabel("CPU time [s]")
        ax.set_title("Hertz disk's tangent: %s" % title, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def report(ctx, rows, load, fig):
    lines = ["## factorisation: a body's tangent, band against sparse "
             "(tests/performance/factorisation.cc)", "",
             ctx.header(NAME), "- Load average at the start: %.2g (the "
             "times are CPU times of the process, the fastest of three; a "
             "busy machine inflates them less than wall times)" % load, ""]
    lines += [
        "**What was run.** The tangent K = K_material + 4/dt^2 M of "
        "prm/hertz.prm's disk (R = 0.5 mm, E = 10 MPa, nu = 0.45, plane "
        "stress, GIMP, 2x2 points per cell, dt = 0.1 us) as BodySystem "
        "assembles it at xi = h / (2 R) = %s, factorised by the built-in "
        "band Cholesky (`Solver/Band factorisation = built-in`), LAPACK's "
        "band `dpbtrf` (`= LAPACK`, on the LAPACK that Debian's alternatives "
        "select: OpenBLAS after scripts/setup), CHOLMOD's supernodal sparse "
        "Cholesky with its fill-reducing ordering, and UMFPACK's sparse LU. "
        "'column' is the forward half of a solve of one unit load (a "
        "contact compliance column; UMFPACK: a whole solve). Every method "
        "solved K x = f to the residual given." % ", ".join(
            "%g" % x for x in sorted({r["xi"] for r in rows}, reverse=True)),
        ""]
    table = []
    for r in sorted(rows, key=lambda r: (r["dofs"], METHODS.index(r["method"]))):
        table.append([fmt(r["xi"]), "%d" % r["dofs"], "%d" % r["half_bandwidth"],
                      "%.2g" % (r["dofs"] * (r["half_bandwidth"] + 1) ** 2),
                      r["method"], fmt(r["factorise_s"]), fmt(r["solve_s"]),
                      fmt(r["column_s"]),
                      fmt(r["factor_entries"]) if r["factor_entries"] else "-",
                      "%.1e" % r["residual"]])
    lines += ["### Runs", "", bl.markdown_table(
        ["xi", "dofs n", "half bandwidth kd", "n (kd+1)^2", "method",
         "factorise [s]", "solve [s]", "column [s]", "factor entries",
         "|K x - f| / |f|"], table), ""]
    band, cholmod = by(rows, "band built-in"), by(rows, "CHOLMOD")
    lapack = by(rows, "band LAPACK")
    says = []
    for b, c, l in zip(band, cholmod, lapack):
        says.append("%d dofs (n (kd+1)^2 = %.2g): CHOLMOD / built-in band "
                    "%.2f in the factorisation, %.2f in a solve; LAPACK band "
                    "/ CHOLMOD %.2f in the factorisation" % (
                        b["dofs"], b["dofs"] * (b["half_bandwidth"] + 1) ** 2,
                        c["factorise_s"] / b["factorise_s"],
                        c["solve_s"] / b["solve_s"],
                        l["factorise_s"] / c["factorise_s"]))
    lines += ["### What the runs say", ""] + ["- " + s for s in says] + [
        "", "**The choice** (source/body/tangent.cc): a band Cholesky while "
        "n (kd+1)^2 <= %.0e, CHOLMOD above it, UMFPACK only for a tangent "
        "that is not symmetric positive definite. The limit is where CHOLMOD's "
        "factorisation becomes as fast as the built-in band's (the default); "
        "above it CHOLMOD's solves, which the contact compliance and every "
        "Newton iteration with a kept tangent repeat, are faster as well. "
        "With `Band factorisation = LAPACK`, LAPACK's band factorisation is "
        "faster than CHOLMOD's at every size here, its solves are not; the "
        "same limit is used." % BAND_LIMIT, "",
        "![factorisations](%s)" % ctx.figure_link(fig), ""]
    return "\n".join(lines)
