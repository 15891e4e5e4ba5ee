#!/usr/bin/python3
"""Figures 10, 11, 13 and 14 of step-3: compaction of a packing of soft disks
in a box by its top wall (the compaction scene, the paper's Sec. 5.3).

Usage:
  /usr/bin/python3 doc/step-3/compaction_figures.py --out DIR \
      --run LABEL:RUNDIR [--run LABEL:RUNDIR ...] \
      [--sigma0 1e4] [--snapshots 0,0.15,0.3,0.45] [--box-width 5e-3] \
      [--slope-window 0.1,0.3] [--median 11]

LABEL names a run in the legends and the table (e.g. "mu = 0.5"), RUNDIR is
its output directory: statistics.csv (one row per step, read by column
name), particles.pvd (particles-NNNNN.vtu, or .pvtu with pieces: the
material points with point arrays body_id and von_mises), outlines.pvd
(outlines-NNNNN.vtu: one closed polyline per body). A field output is mapped
to a strain through the statistics row whose time is nearest to the time the
pvd gives it. The box spans 0 <= x <= --box-width, 0 <= y <= box_height
(the top wall, from statistics.csv).

Writes into --out:
  fig10.png
      the first run only: the material points (dots coloured by body_id,
      a qualitative colour map cycled) and the body outlines (thin black) at
      the field outputs whose vertical strain is nearest to each of
      --snapshots, side by side, in the box of the first snapshot [mm]; the
      top wall is the horizontal line; titles give eps and the packing
      fraction phi.
  fig11.png
      ln(V_s / V_s0) (V_s = solid_volume) against the vertical strain
      eps = ln(h0 / h), one line per run, with the least-squares slope over
      --slope-window (dashed).
  fig13.png
      phi / phi_0 against sigma / sigma_0 (sigma = top_stress, log axis,
      rows with sigma <= 0 left out): the raw values as small markers, and
      as a line phi / phi_0 against the moving median of sigma over --median
      steps (the raw top stress jumps with the impacts). Dashed: the
      continuous two-segment fit of phi against ln(sigma) over the smoothed
      curve for sigma >= sigma_0 (break point by brute force over the data),
      the break marked by a cross.
  fig14.png
      the von Mises stress of the material points at the last field output
      of each run, one panel per run, on a shared linear colour scale from 0
      to the 99th percentile over all panels, with the outlines (thin black);
      titles give LABEL and phi.
  compaction_table.csv
      label, steps (the last step), phi_0, phi_end, eps_end,
      max_overlap_area (largest overlap_area over the run, as
      statistics.csv gives it: over the box area), lnVs_slope_0.1_0.3
      (named after --slope-window; slope of ln(V_s/V_s0) against eps over --slope-window; NaN if the run
      does not reach the window's end), phi_lnsigma_slope_low,
      phi_lnsigma_slope_high (d phi / d ln sigma below and above the break),
      sigma_break_over_sigma0, newton_mean, newton_max, sweeps_mean (Newton
      iterations and Gauss-Seidel sweeps per step), dofs_mean,
      coordination_end (means over the steps after step 0),
and prints the table.
"""

import argparse
import csv
import math
import os
import sys
import xml.etree.ElementTree as ElementTree

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

import vtk  # noqa: E402
from vtk.util import numpy_support  # noqa: E402

STAT_COLUMNS = ["step", "time", "newton_iterations", "nlgs_sweeps", "dofs",
                "solid_volume", "box_height", "vertical_strain", "top_stress",
                "packing_fraction", "overlap_area", "coordination"]


def fail(message):
    sys.stderr.write("compaction_figures.py: error: %s\n" % message)
    sys.exit(1)


def float_list(text, name):
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        fail("%s '%s' is not a comma separated list of numbers" % (name, text))


def read_statistics(filename):
    """The columns STAT_COLUMNS of statistics.csv as numpy arrays."""
    if not os.path.isfile(filename):
        fail("no %s" % filename)
    with open(filename, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail("%s has no data rows" % filename)
    missing = [c for c in STAT_COLUMNS if c not in rows[0]]
    if missing:
        fail("%s has no column %s" % (filename, ", ".join(missing)))
    return {c: np.array([float(r[c]) for r in rows]) for c in STAT_COLUMNS}


def read_pvd(filename):
    """[(time, [file, ...]), ...] of a pvd collection, sorted by time; the
    files of one time (several parts) are grouped."""
    if not os.path.isfile(filename):
        fail("no %s" % filename)
    try:
        root = ElementTree.parse(filename).getroot()
    except ElementTree.ParseError as e:
        fail("cannot parse %s: %s" % (filename, e))
    folder = os.path.dirname(filename)
    groups = {}
    for d in root.iter("DataSet"):
        t = float(d.get("timestep", "0"))
        groups.setdefault(t, []).append(os.path.join(folder, d.get("file")))
    if not groups:
        fail("%s lists no data set" % filename)
    return sorted(groups.items())


def read_grid(filename):
    """A vtkUnstructuredGrid from a .vtu or .pvtu file (all pieces)."""
    if not os.path.isfile(filename):
        fail("no %s" % filename)
    if filename.endswith(".pvtu"):
        reader = vtk.vtkXMLPUnstructuredGridReader()
    else:
        reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(filename)
    reader.Update()
    return reader.GetOutput()


def point_array(grid, name, filename):
    array = grid.GetPointData().GetArray(name)
    if array is None:
        fail("%s has no point array '%s'" % (filename, name))
    return numpy_support.vtk_to_numpy(array)


def read_particles(files):
    """Points (n x 2), body_id and von_mises of the material points."""
    xy, body, vm = [], [], []
    for name in files:
        grid = read_grid(name)
        if grid.GetNumberOfPoints() == 0:
            continue
        xy.append(numpy_support.vtk_to_numpy(grid.GetPoints().GetData())[:, :2])
        body.append(point_array(grid, "body_id", name))
        vm.append(point_array(grid, "von_mises", name))
    if not xy:
        return np.zeros((0, 2)), np.zeros(0), np.zeros(0)
    return (np.concatenate(xy).astype(float),
            np.concatenate(body).astype(int),
            np.concatenate(vm).astype(float))


def read_outlines(files):
    """The polylines of the outline files, a list of (k x 2) arrays."""
    lines = []
    for name in files:
        grid = read_grid(name)
        if grid.GetNumberOfPoints() == 0:
            continue
        points = numpy_support.vtk_to_numpy(grid.GetPoints().GetData())[:, :2]
        cells = grid.GetCells()
        offsets = numpy_support.vtk_to_numpy(cells.GetOffsetsArray())
        connectivity = numpy_support.vtk_to_numpy(cells.GetConnectivityArray())
        for a, b in zip(offsets[:-1], offsets[1:]):
            if b - a >= 2:
                lines.append(points[connectivity[a:b]].astype(float))
    return lines


def field_outputs(rundir, stats):
    """The field outputs of a run: a list of dicts with the particle and
    outline files and the index of the statistics row nearest in time."""
    particles = read_pvd(os.path.join(rundir, "particles.pvd"))
    outlines = dict(read_pvd(os.path.join(rundir, "outlines.pvd")))
    outputs = []
    for t, files in particles:
        near = min(outlines, key=lambda s: abs(s - t))
        row = int(np.argmin(np.abs(stats["time"] - t)))
        outputs.append(dict(time=t, particles=files, outlines=outlines[near],
                            row=row))
    return outputs


def moving_median(values, window):
    """Centred moving median, the window shortened at the ends."""
    half = window // 2
    n = len(values)
    return np.array([np.median(values[max(0, i - half):min(n, i + half + 1)])
                     for i in range(n)])


def window_slope(x, y, lo, hi):
    """Least-squares slope of y against x over lo <= x <= hi; NaN if x does
    not reach hi or fewer than 2 points are in the window."""
    inside = (x >= lo) & (x <= hi)
    if len(x) == 0 or np.max(x) < hi or np.count_nonzero(inside) < 2:
        return float("nan")
    return float(np.polyfit(x[inside], y[inside], 1)[0])


def two_segment_fit(x, y, min_points=3):
    """Continuous two-segment least-squares fit y = a + b x + c max(x - xb, 0)
    with the break xb chosen by brute force among the data x that leave
    min_points on either side. Returns (b, b + c, xb, a) or NaNs."""
    nan = (float("nan"),) * 4
    order = np.argsort(x)
    x, y = x[order], y[order]
    if len(x) < 2 * min_points + 1:
        return nan
    best = None
    for xb in np.unique(x[min_points - 1:len(x) - min_points]):
        if np.count_nonzero(x < xb) < min_points or \
                np.count_nonzero(x > xb) < min_points:
            continue
        design = np.column_stack([np.ones_like(x), x, np.maximum(x - xb, 0.0)])
        coef, _, _, _ = np.linalg.lstsq(design, y, rcond=None)
        error = float(np.sum((design @ coef - y) ** 2))
        if best is None or error < best[0]:
            best = (error, coef, xb)
    if best is None:
        return nan
    _, (a, b, c), xb = best
    return float(b), float(b + c), float(xb), float(a)


def analyse(label, rundir, sigma0, window, median):
    """Everything the figures and the table need of one run."""
    stats = read_statistics(os.path.join(rundir, "statistics.csv"))
    outputs = field_outputs(rundir, stats)
    eps = stats["vertical_strain"]
    lnvs = np.log(stats["solid_volume"] / stats["solid_volume"][0])
    sigma = stats["top_stress"]
    phi = stats["packing_fraction"]
    smooth = moving_median(sigma, median)
    fit_rows = smooth >= sigma0
    low, high, xb, a = two_segment_fit(np.log(smooth[fit_rows]), phi[fit_rows])
    later = stats["step"] > 0
    if not np.any(later):
        later = np.ones_like(later)
    return dict(label=label, rundir=rundir, stats=stats, outputs=outputs,
                eps=eps, lnvs=lnvs, sigma=sigma, smooth=smooth, phi=phi,
                lnvs_slope=window_slope(eps, lnvs, window[0], window[1]),
                fit=dict(low=low, high=high, xb=xb, a=a,
                         lo=np.log(np.min(smooth[fit_rows]))
                         if np.any(fit_rows) else float("nan"),
                         hi=np.log(np.max(smooth[fit_rows]))
                         if np.any(fit_rows) else float("nan")),
                newton_mean=float(np.mean(stats["newton_iterations"][later])),
                newton_max=float(np.max(stats["newton_iterations"])),
                sweeps_mean=float(np.mean(stats["nlgs_sweeps"][later])),
                dofs_mean=float(np.mean(stats["dofs"][later])))


def table_rows(runs, sigma0, window):
    columns = ["label", "steps", "phi_0", "phi_end", "eps_end",
               "max_overlap_area", "lnVs_slope_%g_%g" % tuple(window),
               "phi_lnsigma_slope_low", "phi_lnsigma_slope_high",
               "sigma_break_over_sigma0", "newton_mean", "newton_max",
               "sweeps_mean", "dofs_mean", "coordination_end"]
    rows = []
    for r in runs:
        s, f = r["stats"], r["fit"]
        rows.append([r["label"], "%d" % s["step"][-1], "%.4f" % s["packing_fraction"][0],
                     "%.4f" % s["packing_fraction"][-1],
                     "%.4f" % s["vertical_strain"][-1],
                     "%.3e" % np.max(s["overlap_area"]),
                     "%.4f" % r["lnvs_slope"], "%.4f" % f["low"],
                     "%.4f" % f["high"], "%.3g" % (math.exp(f["xb"]) / sigma0
                                                   if f["xb"] == f["xb"] else f["xb"]),
                     "%.2f" % r["newton_mean"], "%d" % r["newton_max"],
                     "%.1f" % r["sweeps_mean"], "%.0f" % r["dofs_mean"],
                     "%.3f" % s["coordination"][-1]])
    return columns, rows


def write_table(filename, columns, rows):
    with open(filename, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        w.writerows(rows)
    widths = [max(len(c), *(len(r[i]) for r in rows)) for i, c in enumerate(columns)]
    for r in [columns] + rows:
        print("  ".join(v.rjust(n) for v, n in zip(r, widths)))
    print("wrote %s" % filename)


def points_per_mm(fig, axes):
    """For each of the axes (equal aspect, limits in mm) the length of one
    millimetre in points, once the figure is laid out."""
    fig.canvas.draw()
    scale = []
    for ax in axes:
        ax.apply_aspect()
        x0, x1 = ax.get_xlim()
        scale.append(ax.get_window_extent().width * 72.0 / fig.dpi / (x1 - x0))
    return scale


def dot_size(per_mm, area_per_point, fraction):
    """Marker size s [pt^2] of a dot whose diameter is fraction times the
    side of the square area_per_point [m^2]."""
    return max((fraction * 1e3 * math.sqrt(area_per_point) * per_mm) ** 2, 0.05)


def draw_box(ax, width, height):
    """The box walls [mm]; the top wall bold."""
    ax.plot([0, 0, 1e3 * width, 1e3 * width], [1e3 * height, 0, 0, 1e3 * height],
            color="0.5", lw=0.8)
    ax.axhline(1e3 * height, color="k", lw=1.5)


def draw_outlines(ax, lines):
    ax.add_collection(LineCollection([1e3 * l for l in lines], colors="k",
                                     linewidths=0.5, zorder=3))


def nearest_outputs(run, strains):
    """For each strain the field output whose strain is nearest."""
    eps = [run["eps"][o["row"]] for o in run["outputs"]]
    return [run["outputs"][int(np.argmin([abs(e - s) for e in eps]))]
            for s in strains]


def figure10(run, strains, box_width, filename):
    chosen = nearest_outputs(run, strains)
    stats = run["stats"]
    height0 = stats["box_height"][chosen[0]["row"]]
    n = len(chosen)
    panel = 3.0
    fig, axes = plt.subplots(1, n, figsize=(panel * n * box_width / height0 + 0.8,
                                            panel + 0.9), squeeze=False)
    axes = axes[0]
    cmap = plt.get_cmap("tab10")
    for ax, out in zip(axes, chosen):
        i = out["row"]
        ax.set_xlim(-0.02 * 1e3 * box_width, 1.02 * 1e3 * box_width)
        ax.set_ylim(-0.02 * 1e3 * height0, 1.02 * 1e3 * height0)
        ax.set_aspect("equal")
        ax.set_title("eps = %.2f, phi = %.2f" % (stats["vertical_strain"][i],
                                                  stats["packing_fraction"][i]),
                     fontsize=10)
        ax.set_xlabel("x [mm]")
    axes[0].set_ylabel("y [mm]")
    for ax in axes[1:]:
        ax.tick_params(labelleft=False)
    fig.suptitle("%s: material points and outlines" % run["label"], fontsize=10)
    fig.tight_layout()
    scale = points_per_mm(fig, axes)
    for ax, out, per_mm in zip(axes, chosen, scale):
        i = out["row"]
        xy, body, _ = read_particles(out["particles"])
        draw_box(ax, box_width, stats["box_height"][i])
        if len(xy):
            s = dot_size(per_mm, stats["solid_volume"][i] / len(xy), 0.55)
            ax.scatter(1e3 * xy[:, 0], 1e3 * xy[:, 1], s=s, lw=0,
                       c=[cmap(b % cmap.N) for b in body], zorder=2)
        draw_outlines(ax, read_outlines(out["outlines"]))
    fig.savefig(filename, dpi=150)
    plt.close(fig)
    print("wrote %s" % filename)


def figure11(runs, window, filename):
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for k, r in enumerate(runs):
        c = "C%d" % k
        ax.plot(r["eps"], r["lnvs"], color=c, lw=1.4,
                label="%s (slope %.3f)" % (r["label"], r["lnvs_slope"]))
        inside = (r["eps"] >= window[0]) & (r["eps"] <= window[1])
        if r["lnvs_slope"] == r["lnvs_slope"]:
            e, v = r["eps"][inside], r["lnvs"][inside]
            p = np.polyfit(e, v, 1)
            ax.plot(window, np.polyval(p, window), color=c, ls="--", lw=1.0)
    for w in window:
        ax.axvline(w, color="0.6", lw=0.7, ls=":")
    ax.set_xlabel(r"vertical strain $\varepsilon = \ln(h_0/h)$")
    ax.set_ylabel(r"$\ln(V_s / V_{s0})$")
    ax.set_title("Solid volume during compaction (dashed: fit over "
                 "%g <= eps <= %g)" % tuple(window), fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(filename, dpi=120)
    plt.close(fig)
    print("wrote %s" % filename)


def figure13(runs, sigma0, median, filename):
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for k, r in enumerate(runs):
        c = "C%d" % k
        phi0 = r["phi"][0]
        raw = r["sigma"] > 0
        ax.plot(r["sigma"][raw] / sigma0, r["phi"][raw] / phi0, ls="none",
                marker=".", ms=3, color=c, alpha=0.5)
        smooth = r["smooth"] > 0
        ax.plot(r["smooth"][smooth] / sigma0, r["phi"][smooth] / phi0,
                color=c, lw=1.4, label=r["label"])
        f = r["fit"]
        if f["xb"] == f["xb"]:
            xs = np.array([f["lo"], f["xb"], f["hi"]])
            ys = f["a"] + f["low"] * xs + (f["high"] - f["low"]) * \
                np.maximum(xs - f["xb"], 0.0)
            ax.plot(np.exp(xs) / sigma0, ys / phi0, color=c, ls="--", lw=1.0,
                    label=r"fit: $d\phi/d\ln\sigma$ = %.3f, %.3f, "
                    r"break at $\sigma/\sigma_0$ = %.3g"
                    % (f["low"], f["high"], math.exp(f["xb"]) / sigma0))
            ax.plot([math.exp(f["xb"]) / sigma0], [ys[1] / phi0], marker="x",
                    ms=8, color=c)
    ax.axvline(1.0, color="0.6", lw=0.7, ls=":")
    ax.set_xscale("log")
    ax.set_xlabel(r"$\sigma / \sigma_0$  (top stress, $\sigma_0$ = %g Pa)" % sigma0)
    ax.set_ylabel(r"$\phi / \phi_0$")
    ax.set_title("Packing fraction against top stress (dots: raw; lines: "
                 "moving median over %d steps)" % median, fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(filename, dpi=120)
    plt.close(fig)
    print("wrote %s" % filename)


def figure14(runs, box_width, filename):
    data = []
    for r in runs:
        out = r["outputs"][-1]
        data.append((r, out, read_particles(out["particles"]),
                     read_outlines(out["outlines"])))
    values = np.concatenate([d[2][2] for d in data])
    vmax = float(np.percentile(values, 99)) if len(values) else 1.0
    if not vmax > 0:
        vmax = 1.0
    height = max(r["stats"]["box_height"][out["row"]] for r, out, _, _ in data)
    n = len(data)
    panel = 3.2
    fig = plt.figure(figsize=(panel * n * box_width / height + 1.4, panel + 0.9))
    grid = fig.add_gridspec(1, n + 1, width_ratios=[1.0] * n + [0.06])
    axes = [fig.add_subplot(grid[0, k]) for k in range(n)]
    cax = fig.add_subplot(grid[0, n])
    norm = matplotlib.colors.Normalize(vmin=0.0, vmax=vmax)
    mappable = matplotlib.cm.ScalarMappable(norm=norm, cmap="viridis")
    bar = fig.colorbar(mappable, cax=cax, extend="max")
    bar.set_label("von Mises stress [Pa]")
    for ax, (r, out, _, _) in zip(axes, data):
        i = out["row"]
        ax.set_xlim(-0.02 * 1e3 * box_width, 1.02 * 1e3 * box_width)
        ax.set_ylim(-0.02 * 1e3 * height, 1.02 * 1e3 * height)
        ax.set_aspect("equal")
        ax.set_title("%s, phi = %.3f\n(eps = %.3f)"
                     % (r["label"], r["stats"]["packing_fraction"][i],
                        r["stats"]["vertical_strain"][i]), fontsize=10)
        ax.set_xlabel("x [mm]")
    axes[0].set_ylabel("y [mm]")
    for ax in axes[1:]:
        ax.tick_params(labelleft=False)
    fig.tight_layout()
    scale = points_per_mm(fig, axes)
    for ax, (r, out, (xy, _, vm), lines), per_mm in zip(axes, data, scale):
        i = out["row"]
        draw_box(ax, box_width, r["stats"]["box_height"][i])
        if len(xy):
            s = dot_size(per_mm, r["stats"]["solid_volume"][i] / len(xy), 1.0)
            ax.scatter(1e3 * xy[:, 0], 1e3 * xy[:, 1], s=s, lw=0, c=vm,
                       norm=norm, cmap="viridis", zorder=2)
        draw_outlines(ax, lines)
    fig.savefig(filename, dpi=150)
    plt.close(fig)
    print("wrote %s" % filename)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--run", action="append", default=[],
                        help="LABEL:RUNDIR")
    parser.add_argument("--sigma0", type=float, default=1e4,
                        help="preparation stress sigma_0 [Pa]")
    parser.add_argument("--snapshots", default="0,0.15,0.3,0.45",
                        help="vertical strains of the panels of fig10")
    parser.add_argument("--box-width", type=float, default=5e-3,
                        help="width of the box [m]")
    parser.add_argument("--slope-window", default="0.1,0.3",
                        help="strain range of the ln(V_s/V_s0) slope")
    parser.add_argument("--median", type=int, default=11,
                        help="steps of the moving median of the top stress")
    args = parser.parse_args()
    if not args.run:
        fail("no --run given")
    strains = float_list(args.snapshots, "--snapshots")
    if not strains:
        fail("no --snapshots given")
    window = float_list(args.slope_window, "--slope-window")
    if len(window) != 2 or window[0] >= window[1]:
        fail("--slope-window must be LOW,HIGH with LOW < HIGH")
    if args.median < 1:
        fail("--median must be at least 1")
    if not args.box_width > 0:
        fail("--box-width must be positive")

    runs = []
    for spec in args.run:
        parts = spec.split(":", 1)
        if len(parts) != 2 or not parts[1]:
            fail("--run '%s' is not LABEL:RUNDIR" % spec)
        runs.append(analyse(parts[0], parts[1], args.sigma0, window,
                            args.median))
    os.makedirs(args.out, exist_ok=True)

    columns, rows = table_rows(runs, args.sigma0, window)
    write_table(os.path.join(args.out, "compaction_table.csv"), columns, rows)
    figure10(runs[0], strains, args.box_width, os.path.join(args.out, "fig10.png"))
    figure11(runs, window, os.path.join(args.out, "fig11.png"))
    figure13(runs, args.sigma0, args.median, os.path.join(args.out, "fig13.png"))
    figure14(runs, args.box_width, os.path.join(args.out, "fig14.png"))


if __name__ == "__main__":
    main()
