#!/usr/bin/python3
"""Figures 5 and 6 of step-1: a 2D elastic cylinder between two rigid plates.

Usage:
  /usr/bin/python3 doc/step-1/hertz_figures.py --out DIR --plane strain|stress \
      --run XI:RUNDIR [--run XI:RUNDIR ...] [--R 0.5e-3] [--E 10e6] [--nu 0.45] \
      [--d-max 0.02] [--fit origin|affine]

Each RUNDIR holds the statistics.csv of one run (comma separated, one header
line, columns found by name) made with the value XI of the parameter xi.
Used columns:
  time               simulated time
  wall_bottom_fy     force ON the bottom wall from the body per unit
                     thickness (negative in compression): F = -wall_bottom_fy
  wall_top_position  displacement of the top plate along its normal since the
                     start (positive downwards): d = wall_top_position / 2

Only the loading branch (rows up to the first time the largest d is reached)
with 0 < d <= d_max R is used; the unloaded state (d, F) = (0, 0) is taken as
the first point when interpolating.

Writes into --out:
  fig5_force_displacement.png  F against d/R for each xi, with Johnson's law
                               (solid black) and the linear law
                               F = (pi/4) E* d (dashed)
  fig6_effective_modulus.png   E_n against xi, E_n being the slope of the
                               least-squares line F = (pi/4) E_n d through the
                               origin (--fit affine: with a free intercept)
                               fitted over d <= d_max R; with E*, the same
                               fit of Johnson's law over the runs' d samples,
                               and the runs' E_n extrapolated linearly to xi=0
  hertz_table.csv              xi,d_over_R,F,F_johnson,rel_error at
                               d/R = 0.002, 0.005, 0.01, 0.02 (rows a run did
                               not reach are left out)
and prints the table and E_n per xi.
"""

import argparse
import csv
import math
import os
import sys

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.dont_write_bytecode = True  # no __pycache__ in scripts/
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "..", "scripts"))
import johnson  # noqa: E402

TABLE_D_OVER_R = [0.002, 0.005, 0.01, 0.02]


def fail(message):
    sys.stderr.write("hertz_figures.py: error: %s\n" % message)
    sys.exit(1)


def parse_run(text):
    """'XI:DIR' -> (xi, dir); DIR may itself contain ':'."""
    xi_text, sep, directory = text.partition(":")
    if not sep or not directory:
        raise argparse.ArgumentTypeError("--run wants XI:DIR, got %r" % text)
    try:
        xi = float(xi_text)
    except ValueError:
        raise argparse.ArgumentTypeError("--run %r: XI is not a number" % text)
    return xi, directory


def read_statistics(path, columns):
    """Columns (by name) of a CSV file with one header line, as float arrays.

    Rows where any of the wanted columns is empty or NaN are dropped.
    """
    if not os.path.isfile(path):
        fail("%s does not exist" % path)
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            fail("%s is empty" % path)
        index = {}
        for c in columns:
            if c not in header:
                fail("%s has no column '%s' (columns: %s)"
                     % (path, c, ", ".join(header)))
            index[c] = header.index(c)
        values = {c: [] for c in columns}
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not x.strip() for x in row):
                continue
            try:
                v = [float(row[index[c]]) for c in columns]
            except (IndexError, ValueError):
                fail("%s:%d: bad row %r" % (path, lineno, row))
            if any(math.isnan(x) for x in v):
                continue
            for c, x in zip(columns, v):
                values[c].append(x)
    return {c: np.array(values[c]) for c in columns}


def loading_curve(stats, R, d_max_over_R):
    """(d, F) of the loading branch, d strictly increasing in (0, d_max R]."""
    order = np.argsort(stats["time"], kind="stable")
    d = 0.5 * stats["wall_top_position"][order]
    F = -stats["wall_bottom_fy"][order]
    if d.size == 0:
        return np.zeros(0), np.zeros(0)
    last = int(np.argmax(d))  # first time the largest d is reached
    d, F = d[:last + 1], F[:last + 1]
    keep = []
    top = 0.0
    for i, di in enumerate(d):
        if di > top:
            keep.append(i)
            top = di
    d, F = d[keep], F[keep]
    inside = d <= d_max_over_R * R * (1.0 + 1e-9)
    return d[inside], F[inside]


def fit_modulus(d, F, how):
    """E_n of F = (pi/4) E_n d (+ c if how == 'affine') by least squares."""
    if how == "origin":
        return johnson.fit_linear_modulus(d, F)
    slope, _ = np.polyfit(d, F, 1)
    return 4.0 / math.pi * slope


def main():
    p = argparse.ArgumentParser(
        description="Figures 5 and 6 (cylinder between two plates) of step-1.")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--plane", required=True, choices=["strain", "stress"])
    p.add_argument("--run", required=True, action="append", type=parse_run,
                   metavar="XI:DIR", help="xi value and run directory")
    p.add_argument("--R", type=float, default=0.5e-3, help="radius [m]")
    p.add_argument("--E", type=float, default=10e6, help="Young's modulus [Pa]")
    p.add_argument("--nu", type=float, default=0.45, help="Poisson's ratio")
    p.add_argument("--d-max", type=float, default=0.02,
                   help="largest d/R used (default 0.02)")
    p.add_argument("--fit", choices=["origin", "affine"], default="origin",
                   help="line fitted for E_n: through the origin (default) "
                        "or with a free intercept")
    args = p.parse_args()

    R = args.R
    E_star = johnson.e_star(args.E, args.nu, args.plane)
    os.makedirs(args.out, exist_ok=True)

    runs = []
    for xi, directory in sorted(args.run, key=lambda r: r[0]):
        stats = read_statistics(os.path.join(directory, "statistics.csv"),
                                ["time", "wall_bottom_fy", "wall_top_position"])
        d, F = loading_curve(stats, R, args.d_max)
        if d.size < 1:
            fail("run xi=%g (%s): no rows with 0 < d <= %g R"
                 % (xi, directory, args.d_max))
        E_n = fit_modulus(d, F, args.fit)
        E_j = fit_modulus(d, johnson.johnson_force(d, R, E_star), args.fit) \
            if (args.fit == "origin" or d.size >= 2) else float("nan")
        runs.append({"xi": xi, "d": d, "F": F, "E_n": E_n, "E_johnson": E_j})

    # Johnson's law fitted the same way over all runs' d samples together.
    d_all = np.sort(np.concatenate([r["d"] for r in runs]))
    F_all = johnson.johnson_force(d_all, R, E_star)
    E_johnson = fit_modulus(d_all, F_all, args.fit) \
        if (args.fit == "origin" or d_all.size >= 2) else float("nan")
    E_johnson_origin = johnson.fit_linear_modulus(d_all, F_all)

    # table
    rows = []
    for r in runs:
        d0 = np.concatenate([[0.0], r["d"]])
        F0 = np.concatenate([[0.0], r["F"]])
        for dr in TABLE_D_OVER_R:
            target = dr * R
            if target > r["d"][-1] * (1.0 + 1e-9):
                continue
            F = float(np.interp(target, d0, F0))
            Fj = johnson.johnson_force(target, R, E_star)
            rows.append((r["xi"], dr, F, Fj, (F - Fj) / Fj))
    table_path = os.path.join(args.out, "hertz_table.csv")
    with open(table_path, "w") as f:
        f.write("xi,d_over_R,F,F_johnson,rel_error\n")
        for row in rows:
            f.write("%g,%g,%.6g,%.6g,%.4e\n" % row)

    print("plane %s: R = %g m, E = %g Pa, nu = %g, E* = %.6g Pa"
          % (args.plane, R, args.E, args.nu, E_star))
    print("%10s %10s %12s %12s %11s"
          % ("xi", "d/R", "F [N/m]", "F_johnson", "rel_error"))
    for row in rows:
        print("%10g %10g %12.5g %12.5g %+11.3e" % row)
    print()
    print("E_n from the least-squares line F = (pi/4) E_n d%s, d <= %g R:"
          % (" through the origin" if args.fit == "origin"
             else " + c (free intercept)", args.d_max))
    print("%10s %8s %12s %14s %14s"
          % ("xi", "samples", "E_n [MPa]", "E_n/E*", "Johnson [MPa]"))
    for r in runs:
        print("%10g %8d %12.5g %14.5g %14.5g"
              % (r["xi"], r["d"].size, r["E_n"] / 1e6, r["E_n"] / E_star,
                 r["E_johnson"] / 1e6))
    print("E* = %.5g MPa; Johnson's law fitted the same way over all runs' "
          "d samples: %.5g MPa" % (E_star / 1e6, E_johnson / 1e6))
    if args.fit != "origin":
        print("  (through the origin it would be %.5g MPa)"
              % (E_johnson_origin / 1e6))

    xis = np.array([r["xi"] for r in runs])
    E_ns = np.array([r["E_n"] for r in runs])
    extrapolated = None
    if np.unique(xis).size >= 2:
        slope, intercept = np.polyfit(xis, E_ns, 1)
        extrapolated = (slope, intercept)
        print("linear extrapolation of E_n to xi = 0: %.5g MPa (%.4g E*)"
              % (intercept / 1e6, intercept / E_star))
    else:
        print("linear extrapolation of E_n to xi = 0: needs two xi values")

    # fig 5
    d_top = min(max(r["d"][-1] for r in runs), args.d_max * R)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    markers = "os^vD<>phx*"
    for k, r in enumerate(runs):
        ax.plot(r["d"] / R, r["F"], marker=markers[k % len(markers)],
                markersize=4, linewidth=1, label=r"$\xi$ = %g" % r["xi"])
    dd = np.linspace(0.0, d_top, 201)
    ax.plot(dd / R, johnson.johnson_force(dd, R, E_star), "k-", linewidth=1.5,
            label="Johnson")
    ax.plot(dd / R, math.pi / 4.0 * E_star * dd, "k--", linewidth=1.2,
            label=r"$F = \frac{\pi}{4} E^* d$")
    ax.set_xlim(0.0, d_top / R)
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel(r"$d/R$")
    ax.set_ylabel(r"$F$ [N/m]")
    ax.set_title("Cylinder between two plates, plane %s" % args.plane)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize="small")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "fig5_force_displacement.png"), dpi=150)
    plt.close(fig)

    # fig 6
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    ax.plot(xis, E_ns / 1e6, "o", color="C0", label=r"runs: $E_n$")
    ax.axhline(E_star / 1e6, color="k", linestyle="-", linewidth=1.2,
               label=r"$E^*$ = %.4g MPa" % (E_star / 1e6))
    ax.axhline(E_johnson / 1e6, color="k", linestyle="--", linewidth=1.2,
               label="Johnson, same fit = %.4g MPa" % (E_johnson / 1e6))
    if extrapolated is not None:
        slope, intercept = extrapolated
        xx = np.array([0.0, xis.max()])
        ax.plot(xx, (intercept + slope * xx) / 1e6, ":", color="C0",
                label=r"linear extrapolation: $E_n(\xi=0)$ = %.4g MPa"
                      % (intercept / 1e6))
    ax.set_xlim(left=0.0)
    # room above the data for the legend
    top = max(E_star, E_johnson if math.isfinite(E_johnson) else 0.0,
              float(E_ns.max())) / 1e6
    ax.set_ylim(0.0, 1.45 * top)
    ax.set_xlabel(r"$\xi$")
    ax.set_ylabel(r"$E_n$ [MPa]")
    ax.set_title("Effective modulus, plane %s" % args.plane)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize="small")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "fig6_effective_modulus.png"), dpi=150)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
