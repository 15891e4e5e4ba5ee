#!/usr/bin/python3
"""Figures 8 and 9 of step-2: a soft disk rolling down an incline
(prm/rolling.prm, the paper's Sec. 5.2).

Usage:
  /usr/bin/python3 doc/step-2/rolling_figures.py --out DIR \
      --run METHOD:XI:RUNDIR [--run METHOD:XI:RUNDIR ...] \
      [--angle 45] [--R 5e-4] [--g 10] [--early 0.01] [--spin-from 0.002]

METHOD is the run's 'Physics/Incline method' ("rotate geometry" or
"rotate gravity"), XI its resolution xi = dr / R, RUNDIR its output
directory: statistics.csv (read by rolling_analysis.analyse) and, if present,
wall_seconds (the run's wall-clock time in seconds, one number).

Writes into --out:
  fig8_rotate_geometry.png, fig8_rotate_gravity.png
      x_cm - x_0 along the slope [mm] against t [ms] for each xi, with the
      rigid rolling answer (1/3) g t^2 sin(theta) (bold) and the frictionless
      answer (1/2) g t^2 sin(theta) (dashed); below, the same as
      s(t) = (x_cm - x_0) / (g t^2 sin(theta)) against t.
  lift_contact.png
      the centre's lift-off normal to the incline / R against t (with the
      radial growth sum (omega dt)^2 / 2 of the finest run), and the
      fraction of steps with a closed contact (100-step windows), for all
      runs; the dotted line is where the rigid rolling speed reaches
      sqrt(g R cos(theta)).
  fig9.png
      s (least-squares fit over the run) against xi for both methods, with
      the rigid value 1/3.
  rolling_table.csv
      method, xi, s_end, s_fit, omegaR_over_v (at the end),
      omegaR_over_v_fit (least squares sum(omega R v) / sum(v^2) over
      t >= --spin-from: the instantaneous value swings by a few per cent
      at coarse xi), lift_over_R,
      sink_over_R (largest lift-off and sinking of the centre normal to the
      incline over the run), lift_over_R_early (lift-off over the first
      --early seconds), growth_over_R (sum over the steps of
      (omega dt)^2 / 2: the radial growth of a body whose points are moved
      each step along the tangent of their rotation), hop_over_R (the
      largest lift-off less that growth: the centre's rise that the disk's
      growth does not explain), newton_mean,
      sweeps_mean (Gauss-Seidel sweeps per step, summed over the Newton
      iterations), contact_nodes_mean,
      sticking_mean, touching_fraction (fraction of the steps with at least
      one closed contact), wall_seconds
and prints the table.
"""

import argparse
import csv
import math
import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rolling_analysis  # noqa: E402

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METHODS = ["rotate geometry", "rotate gravity"]
STYLE = {"rotate geometry": dict(color="C0", marker="o"),
         "rotate gravity": dict(color="C3", marker="s")}


def fail(message):
    sys.stderr.write("rolling_figures.py: error: %s\n" % message)
    sys.exit(1)


def history(filename, angle_degrees, method, radius, spin_from):
    """The time series that rolling_analysis.analyse does not return: the
    centre's displacement normal to the incline (same frame as analyse),
    whether a step has a closed contact, and the least-squares
    omega R / v = sum(omega R v) / sum(v^2) over t >= spin_from."""
    theta = math.radians(angle_degrees)
    if method == "rotate geometry":
        down = (-math.cos(theta), -math.sin(theta))
        normal = (-math.sin(theta), math.cos(theta))
    else:
        down = (-1.0, 0.0)
        normal = (0.0, 1.0)
    rows = list(csv.DictReader(open(filename)))
    cx = [float(r["body_0_cx"]) for r in rows]
    cy = [float(r["body_0_cy"]) for r in rows]
    t = [float(r["time"]) for r in rows]
    off = [(x - cx[0]) * normal[0] + (y - cy[0]) * normal[1]
           for x, y in zip(cx, cy)]
    v = [float(r["body_0_vx"]) * down[0] + float(r["body_0_vy"]) * down[1]
         for r in rows]
    w = [float(r["body_0_omega"]) * radius for r in rows]
    num = sum(wi * vi for ti, wi, vi in zip(t, w, v) if ti >= spin_from)
    den = sum(vi * vi for ti, vi in zip(t, v) if ti >= spin_from)
    touch = [float(r["contact_nodes"]) > 0 for r in rows]
    # The radial growth of a body turned each step along the tangent of its
    # rotation: a point at radius r moved by dt omega r perpendicular to its
    # radius ends at r sqrt(1 + (omega dt)^2), about r (1 + (omega dt)^2 / 2).
    growth, total = [], 0.0
    for r in rows:
        total += 0.5 * (float(r["body_0_omega"]) * float(r["dt"])) ** 2
        growth.append(total)
    return dict(t=t, off=off, touch=touch, growth=growth,
                touching=sum(touch[1:]) / max(len(rows) - 1, 1),
                spin_fit=num / den if den > 0 else float("nan"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--run", action="append", default=[],
                        help="METHOD:XI:RUNDIR")
    parser.add_argument("--angle", type=float, default=45.0)
    parser.add_argument("--R", type=float, default=5e-4)
    parser.add_argument("--g", type=float, default=10.0)
    parser.add_argument("--early", type=float, default=0.01,
                        help="time [s] up to which lift_over_R_early is taken")
    parser.add_argument("--spin-from", type=float, default=0.002,
                        help="time [s] from which omegaR_over_v_fit is fitted")
    args = parser.parse_args()
    if not args.run:
        fail("no --run given")
    os.makedirs(args.out, exist_ok=True)
    theta = math.radians(args.angle)

    results = {m: [] for m in METHODS}
    for spec in args.run:
        parts = spec.split(":", 2)
        if len(parts) != 3:
            fail("--run '%s' is not METHOD:XI:RUNDIR" % spec)
        method, xi, rundir = parts[0], float(parts[1]), parts[2]
        if method not in METHODS:
            fail("unknown method '%s'" % method)
        stats = os.path.join(rundir, "statistics.csv")
        if not os.path.isfile(stats):
            fail("no %s" % stats)
        a = rolling_analysis.analyse(stats, args.angle, method, args.R, args.g)
        h = history(stats, args.angle, method, args.R, args.spin_from)
        early = [o for ti, o in zip(h["t"], h["off"]) if ti <= args.early + 1e-12]
        a["lift_early"] = max(early) / args.R
        a["touching"] = h["touching"]
        a["spin_fit"] = h["spin_fit"]
        a["growth"] = h["growth"][-1]
        a["hop"] = max(o / args.R - gr for o, gr in zip(h["off"], h["growth"]))
        a["history"] = h
        a["xi"] = xi
        wall = os.path.join(rundir, "wall_seconds")
        a["wall"] = float(open(wall).read()) if os.path.isfile(wall) else float("nan")
        results[method].append(a)
    for m in METHODS:
        results[m].sort(key=lambda a: -a["xi"])

    # Table.
    columns = ["method", "xi", "s_end", "s_fit", "omegaR_over_v",
               "omegaR_over_v_fit", "lift_over_R", "sink_over_R", "lift_over_R_early", "growth_over_R",
               "hop_over_R",
               "newton_mean", "sweeps_mean", "contact_nodes_mean",
               "sticking_mean", "touching_fraction", "wall_seconds"]
    table = os.path.join(args.out, "rolling_table.csv")
    with open(table, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for m in METHODS:
            for a in results[m]:
                w.writerow([m, "%g" % a["xi"], "%.4f" % a["s_end"],
                            "%.4f" % a["s_fit"], "%.4f" % a["spin"],
                            "%.4f" % a["spin_fit"],
                            "%.3e" % a["lift"], "%.3e" % a["sink"],
                            "%.3e" % a["lift_early"], "%.3e" % a["growth"],
                            "%.3e" % a["hop"],
                            "%.2f" % a["newton"],
                            "%.2f" % a["sweeps"], "%.2f" % a["contacts"],
                            "%.2f" % a["sticking"], "%.3f" % a["touching"],
                            "%.1f" % a["wall"]])
    print("%-16s %7s %7s %7s %9s %9s %10s %10s %10s %6s %7s %7s %6s %8s"
          % ("method", "xi", "s_end", "s_fit", "omegaR/v", "(fit)", "lift/R",
             "sink/R", "lift/R<10ms", "newton", "sweeps", "contact",
             "touch", "wall[s]"))
    for m in METHODS:
        for a in results[m]:
            print("%-16s %7g %7.4f %7.4f %9.4f %9.4f %10.2e %10.2e %10.2e "
                  "%6.2f %7.2f %7.2f %6.3f %8.1f"
                  % (m, a["xi"], a["s_end"], a["s_fit"], a["spin"],
                     a["spin_fit"], a["lift"],
                     a["sink"], a["lift_early"], a["newton"], a["sweeps"],
                     a["contacts"], a["touching"], a["wall"]))
    print("wrote %s" % table)

    # Fig. 8, one per method; one colour per xi in both.
    all_xi = sorted({a["xi"] for m in METHODS for a in results[m]}, reverse=True)
    for m in METHODS:
        if not results[m]:
            continue
        fig, (ax, bx) = plt.subplots(
            2, 1, figsize=(6.4, 7.0), sharex=True,
            gridspec_kw=dict(height_ratios=[2.2, 1]))
        t_end = max(a["t"][-1] for a in results[m])
        tt = [t_end * i / 200 for i in range(201)]
        tau = [args.g * math.sin(theta) * ti * ti for ti in tt]
        ax.plot([1e3 * ti for ti in tt], [1e3 * x / 3 for x in tau], "k-",
                lw=3.0, label=r"rigid rolling $\frac{1}{3} g t^2 \sin\theta$")
        ax.plot([1e3 * ti for ti in tt], [1e3 * x / 2 for x in tau], "k--",
                lw=1.2, label=r"frictionless $\frac{1}{2} g t^2 \sin\theta$")
        for a in results[m]:
            i = all_xi.index(a["xi"])
            ax.plot([1e3 * ti for ti in a["t"]], [1e3 * x for x in a["along"]],
                    color="C%d" % (i + 1), lw=1.4,
                    label=r"$\xi$ = %g  (s = %.4f)" % (a["xi"], a["s_fit"]))
            # s(t) from 1 ms on (before, x_cm - x_0 is too small to divide).
            ts = [(ti, x / (args.g * math.sin(theta) * ti * ti))
                  for ti, x in zip(a["t"], a["along"]) if ti >= 1e-3]
            bx.plot([1e3 * p[0] for p in ts], [p[1] for p in ts],
                    color="C%d" % (i + 1), lw=1.2,
                    label=r"$\xi$ = %g" % a["xi"])
        bx.axhline(1.0 / 3.0, color="k", lw=2.0)
        ax.set_ylabel(r"$x_{cm} - x_0$ along the slope [mm]")
        ax.set_xlim(0, 1e3 * t_end)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", fontsize=9)
        ax.set_title("Rolling disk, %g° incline, $\\mu$ = 0.6, '%s'\n"
                     r"$\xi$ = %s" % (args.angle, m, ", ".join(
                         "%g" % a["xi"] for a in results[m])), fontsize=10)
        bx.set_xlabel("t [ms]")
        bx.set_ylabel(r"$(x_{cm}-x_0)\,/\,(g t^2 \sin\theta)$")
        bx.grid(alpha=0.3)
        lo = min(min(p for p in [a["s_end"] for a in results[m]]), 0.30)
        bx.set_ylim(lo - 0.01, 0.345)
        bx.text(0.99, 0.05, "rigid rolling: 1/3", transform=bx.transAxes,
                ha="right", va="bottom", fontsize=8)
        fig.tight_layout()
        name = os.path.join(args.out, "fig8_%s.png" % m.replace(" ", "_"))
        fig.savefig(name, dpi=120)
        plt.close(fig)
        print("wrote %s" % name)

    # Lift-off and contact over time (not in the paper).
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(6.4, 7.0), sharex=True)
    v_hop = math.sqrt(args.g * args.R * math.cos(theta))
    t_hop = v_hop / (2.0 / 3.0 * args.g * math.sin(theta))
    window = 100
    for m, ls in zip(METHODS, ["-", "--"]):
        for a in results[m]:
            h = a["history"]
            c = "C%d" % (all_xi.index(a["xi"]) + 1)
            ax.plot([1e3 * ti for ti in h["t"]], [o / args.R for o in h["off"]],
                    color=c, ls=ls, lw=1.0,
                    label=r"%s, $\xi$ = %g" % (m, a["xi"]))
            tw, fw = [], []
            for k in range(1, len(h["t"]) - window + 1, window):
                tw.append(1e3 * 0.5 * (h["t"][k] + h["t"][k + window - 1]))
                fw.append(sum(h["touch"][k:k + window]) / window)
            bx.plot(tw, fw, color=c, ls=ls, lw=1.2, marker=".", ms=4)
    for x in (ax, bx):
        x.axvline(1e3 * t_hop, color="k", ls=":", lw=1.0)
        x.grid(alpha=0.3)
    ax.axhline(1e-3, color="gray", lw=0.8)
    finest = min((a for m in METHODS for a in results[m]), key=lambda a: a["xi"])
    ax.plot([1e3 * ti for ti in finest["history"]["t"]],
            finest["history"]["growth"], color="k", ls="-.", lw=1.2,
            label=r"radial growth $\sum (\omega\,dt)^2/2$ ($\xi$ = %g)"
            % finest["xi"])
    ax.text(1e3 * t_hop, 0.55, " rigid rolling reaches\n"
            r" $v = \sqrt{g R \cos\theta}$",
            transform=ax.get_xaxis_transform(), va="top", fontsize=8)
    ax.set_ylabel("centre's lift-off normal to the incline / R")
    ax.set_title("Lift-off and contact of the rolling disk", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", ncol=2)
    bx.set_ylabel("fraction of steps with a closed contact\n(%d-step windows)"
                  % window)
    bx.set_xlabel("t [ms]")
    bx.set_ylim(0, 1.02)
    bx.set_xlim(0, 1e3 * max(a["t"][-1] for m in METHODS for a in results[m]))
    fig.tight_layout()
    name = os.path.join(args.out, "lift_contact.png")
    fig.savefig(name, dpi=120)
    plt.close(fig)
    print("wrote %s" % name)

    # Fig. 9.
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    xi_max = 0.0
    for m in METHODS:
        if not results[m]:
            continue
        xs = [a["xi"] for a in results[m]]
        xi_max = max(xi_max, max(xs))
        ax.plot(xs, [a["s_fit"] for a in results[m]], ls="-", ms=7,
                label="%s (fit over the run)" % m, **STYLE[m])
        ax.plot(xs, [a["s_end"] for a in results[m]], ls=":", ms=5,
                mfc="none", color=STYLE[m]["color"],
                marker=STYLE[m]["marker"], label="%s (at t = end)" % m)
    ax.axhline(1.0 / 3.0, color="k", lw=2.0, label="rigid rolling, 1/3")
    ax.set_xlim(0, 1.1 * xi_max)
    ax.set_xlabel(r"$\xi = \Delta r / R$")
    ax.set_ylabel(r"$s = (x_{cm} - x_0) / (g t^2 \sin\theta)$")
    ax.set_title(r"Rolling disk: s against $\xi$ (%g°, $\mu$ = 0.6)"
                 % args.angle, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    name = os.path.join(args.out, "fig9.png")
    fig.savefig(name, dpi=120)
    plt.close(fig)
    print("wrote %s" % name)


if __name__ == "__main__":
    main()
