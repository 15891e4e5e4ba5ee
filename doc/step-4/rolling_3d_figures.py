#!/usr/bin/env python3
"""Step-4's figures from runs of prm/rolling-3d.prm.

Usage: /usr/bin/python3 rolling_3d_figures.py --out DIR --run LABEL:RUNDIR ...

For each run (its statistics.csv and wall_seconds) it computes, with
g = 10 m/s^2, theta = 45 degrees and R = 0.5 mm:
  s      the least-squares fit of x - x0 = s g t^2 sin(theta) over the run,
         and (x - x0) / (g t^2 sin(theta)) at the end;
  omega  sum(omega_y R v_x) / sum(v_x^2) over t >= 2 ms;
  lift   the largest rise of the centre normal to the incline, over the run
         and over its first 0.01 s;
  ratio  the wall's tangential impulse over its normal impulse.
Writes DIR/rolling_3d_table.csv and DIR/rolling_3d.png: s(t), omega R / v
and the centre's rise (log scale, from 1e-6 R) against t.
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

G, THETA, R = 10.0, math.radians(45), 5e-4


def read(run_dir):
    with open(os.path.join(run_dir, "statistics.csv")) as f:
        rows = list(csv.DictReader(f))
    col = {k: [float(r[k]) for r in rows] for k in rows[0]}
    seconds = float(open(os.path.join(run_dir, "wall_seconds")).read())
    return col, seconds


def measures(col):
    t, x, z = col["time"], col["body_0_cx"], col["body_0_cz"]
    vx, om = col["body_0_vx"], col["body_0_omega_y"]
    num = den = ov = vv = 0.0
    for i in range(1, len(t)):
        tau = G * t[i] ** 2 * math.sin(THETA)
        num += (x[i] - x[0]) * tau
        den += tau * tau
        if t[i] >= 2e-3:
            ov += om[i] * R * vx[i]
            vv += vx[i] ** 2
    rise = [zi - z[0] for zi in z]
    lift = max(rise)
    lift10 = max(r for ti, r in zip(t, rise) if ti <= 0.01)
    fx = sum(f * d for f, d in zip(col["wall_incline_fx"], col["dt"]))
    fz = sum(f * d for f, d in zip(col["wall_incline_fz"], col["dt"]))
    s_end = (x[-1] - x[0]) / (G * t[-1] ** 2 * math.sin(THETA))
    return {"s_fit": num / den, "s_end": s_end, "omega_R_over_v": ov / vv,
            "lift_over_R": lift / R, "lift_over_R_first_10ms": lift10 / R,
            "friction_over_normal": abs(fx / fz), "steps": len(t) - 1,
            "end_time": t[-1]}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--out", required=True)
    p.add_argument("--run", action="append", required=True,
                   help="LABEL:RUNDIR")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    fig, ax = plt.subplots(3, 1, figsize=(6.5, 9), sharex=True)
    table = []
    for spec in a.run:
        label, run_dir = spec.split(":", 1)
        col, seconds = read(run_dir)
        m = measures(col)
        m.update(run=label, wall_seconds=seconds)
        table.append(m)
        t = col["time"]
        x, z = col["body_0_cx"], col["body_0_cz"]
        s = [float("nan")] + [(x[i] - x[0]) / (G * t[i] ** 2 * math.sin(THETA))
                              for i in range(1, len(t))]
        ratio = [o * R / v if abs(v) > 1e-6 else float("nan")
                 for o, v in zip(col["body_0_omega_y"], col["body_0_vx"])]
        ax[0].plot(t, s, label=label)
        ax[1].plot(t, ratio, label=label)
        ax[2].plot(t, [max((zi - z[0]) / R, 1e-6) for zi in z], label=label)
    ax[0].axhline(5 / 14, color="k", lw=2, label="rigid ball, 5/14")
    ax[0].set_ylim(0.3, 0.4)
    ax[0].set_ylabel("(x - x0) / (g t^2 sin theta)")
    ax[1].axhline(1, color="k", lw=2)
    ax[1].set_ylim(0.8, 1.2)
    ax[1].set_ylabel("omega R / v")
    ax[2].axhline(1e-3, color="k", ls=":", lw=1, label="1e-3 R")
    ax[2].set_yscale("log")
    ax[2].set_ylim(1e-6, 0.1)
    ax[2].set_ylabel("rise of the centre (z - z0) / R")
    ax[2].set_xlabel("t [s]")
    for axis in ax:
        axis.legend(fontsize=7)
        axis.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "rolling_3d.png"), dpi=110)
    keys = ["run", "s_fit", "s_end", "omega_R_over_v", "lift_over_R",
            "lift_over_R_first_10ms", "friction_over_normal", "steps",
            "end_time", "wall_seconds"]
    with open(os.path.join(a.out, "rolling_3d_table.csv"), "w") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for m in table:
            w.writerow({k: (f"{m[k]:.6g}" if isinstance(m[k], float) else m[k])
                        for k in keys})
    for m in table:
        print(f"{m['run']}: s {m['s_fit']:.5f} ({m['s_fit'] / (5 / 14) - 1:+.2%}),"
              f" omega R/v {m['omega_R_over_v']:.4f}, lift {m['lift_over_R']:.2e} R,"
              f" {m['wall_seconds']:.0f} s")


if __name__ == "__main__":
    main()
