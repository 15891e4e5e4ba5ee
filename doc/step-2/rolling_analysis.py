#!/usr/bin/python3
"""Reads the statistics.csv of a rolling run (prm/rolling.prm) and prints
s = (x_cm - x_0) / (g t^2 sin(theta)) (end of the run, and a least-squares
fit over the run), omega R / v at the end, and the largest lift-off and
sinking of the centre normal to the incline, in units of R.

usage: rolling_analysis.py statistics.csv angle_degrees method radius [g]
"""
import csv
import math
import sys


def analyse(filename, angle_degrees, method, radius, g=10.0):
    theta = math.radians(angle_degrees)
    if method == "rotate geometry":
        down = (-math.cos(theta), -math.sin(theta))
        normal = (-math.sin(theta), math.cos(theta))
    else:
        down = (-1.0, 0.0)
        normal = (0.0, 1.0)
    rows = list(csv.DictReader(open(filename)))
    t = [float(r["time"]) for r in rows]
    cx = [float(r["body_0_cx"]) for r in rows]
    cy = [float(r["body_0_cy"]) for r in rows]
    vx = [float(r["body_0_vx"]) for r in rows]
    vy = [float(r["body_0_vy"]) for r in rows]
    omega = [float(r["body_0_omega"]) for r in rows]
    along = [(x - cx[0]) * down[0] + (y - cy[0]) * down[1] for x, y in zip(cx, cy)]
    off = [(x - cx[0]) * normal[0] + (y - cy[0]) * normal[1] for x, y in zip(cx, cy)]
    tau = [g * math.sin(theta) * ti * ti for ti in t]
    s_end = along[-1] / tau[-1]
    s_fit = sum(a * b for a, b in zip(along, tau)) / sum(b * b for b in tau)
    v_end = vx[-1] * down[0] + vy[-1] * down[1]
    spin = omega[-1] * radius / v_end if v_end != 0 else float("nan")
    return {
        "t": t,
        "along": along,
        "s_end": s_end,
        "s_fit": s_fit,
        "spin": spin,
        "lift": max(off) / radius,
        "sink": -min(off) / radius,
        "newton": sum(float(r["newton_iterations"]) for r in rows[1:]) / (len(rows) - 1),
        "sweeps": sum(float(r["nlgs_sweeps"]) for r in rows[1:]) / (len(rows) - 1),
        "contacts": sum(float(r["contact_nodes"]) for r in rows[1:]) / (len(rows) - 1),
        "sticking": sum(float(r["contacts_sticking"]) for r in rows[1:]) / (len(rows) - 1),
    }


if __name__ == "__main__":
    a = analyse(sys.argv[1], float(sys.argv[2]), sys.argv[3], float(sys.argv[4]),
                float(sys.argv[5]) if len(sys.argv) > 5 else 10.0)
    print("s_end %.4f  s_fit %.4f  omegaR/v %.4f  lift %.2e R  sink %.2e R  "
          "newton %.2f  sweeps %.2f  contact nodes %.2f (sticking %.2f)"
          % (a["s_end"], a["s_fit"], a["spin"], a["lift"], a["sink"],
             a["newton"], a["sweeps"], a["contacts"], a["sticking"]))
