#!/usr/bin/python3
"""Which wall-contact rule passes which scene (issue 23, doc/design.md "One
wall-contact rule"): the Hertz scene and the rolling disk with each rule.

Usage: /usr/bin/python3 scripts/wall_rule_sweep.py [--xi-hertz 0.05,0.025]
           [--xi-rolling 0.05] [--rules NAME,...]

Rules: 'grid lines', 'outline', 'allowance=A' ('Wall contacts = lines and
outline' with 'Wall sag allowance = A').

Hertz: prm/hertz.prm in plane stress at dt = 1 us, F/F_Johnson - 1 at
d = 0.005, 0.01, 0.015, 0.02 R (scripts/hertz_sweep.py, the tests' measure).
Rolling: prm/rolling.prm over 0.01 s (mu = 0.6), both incline methods, the
tests' measures (tests/rolling/rolling_common.h): s / (1/3) - 1, omega R / v
(least squares over t >= 2 ms), the largest rise and fall of the centre
normal to the incline over R (the tests ask for < 1e-3). A run that fails
is reported with mpmcd's first error line. Uses build/mpmcd as it is.
"""
import csv, math, os, subprocess, sys, tempfile

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
mpmcd = os.environ.get("MPMCD", os.path.join(top, "build", "mpmcd"))
R = 5e-4


def rule_settings(rule):
    if rule.startswith("allowance="):
        return ["--set", "Contact/Wall contacts=lines and outline",
                "--set", "Contact/Wall sag allowance=" + rule.split("=")[1]]
    return ["--set", "Contact/Wall contacts=" + rule]


def hertz(rule, xi):
    p = subprocess.run([sys.executable, os.path.join(top, "scripts", "hertz_sweep.py"),
                        "stress", str(xi), "1e-6"] + rule_settings(rule),
                       capture_output=True, text=True)
    if p.returncode != 0:
        err = [l for l in p.stderr.splitlines() if "error" in l]
        return "failed: " + (err[0][:160] if err else "?")
    return p.stdout.split(":")[-1].strip()


def rolling(rule, xi, method):
    out = tempfile.mkdtemp(prefix="rolling_", dir="/tmp")
    cmd = [mpmcd, os.path.join(top, "prm", "rolling.prm"),
           "--set", "Grid/Cell size=%g" % (2 * xi * R), "--set", "Time/End time=0.01",
           "--set", "Physics/Incline method=" + method,
           "--set", "Output/Directory=" + out, "--set", "Output/Interval=0",
           "--set", "Output/Progress=false", "--set", "Output/Timer summary=false"] + rule_settings(rule)
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        err = [l for l in (p.stderr + p.stdout).splitlines() if "error" in l]
        return "failed: " + (err[0][:160] if err else "?")
    rows = list(csv.DictReader(open(os.path.join(out, "statistics.csv"))))
    th = math.pi / 4
    if method == "rotate geometry":
        down, normal = (-math.cos(th), -math.sin(th)), (-math.sin(th), math.cos(th))
    else:
        down, normal = (-1.0, 0.0), (0.0, 1.0)
    c = lambda r: (float(r["body_0_cx"]), float(r["body_0_cy"]))
    dot = lambda a, b: a[0] * b[0] + a[1] * b[1]
    c0, t = c(rows[0]), float(rows[-1]["time"])
    s = dot((c(rows[-1])[0] - c0[0], c(rows[-1])[1] - c0[1]), down) / (10 * t * t * math.sin(th))
    num = den = 0.0
    for r in rows:
        if float(r["time"]) >= 2e-3:
            vd = dot((float(r["body_0_vx"]), float(r["body_0_vy"])), down)
            num += float(r["body_0_omega"]) * R * vd
            den += vd * vd
    off = [dot((c(r)[0] - c0[0], c(r)[1] - c0[1]), normal) / R for r in rows]
    return "s/(1/3)-1 %+.2f%%, omega R/v %.3f, lift %.1e R, sink %.1e R" % (
        100 * (3 * s - 1), num / den, max(off), -min(off))


def main():
    args = dict(zip(sys.argv[1::2], sys.argv[2::2]))
    xi_hertz = [float(x) for x in args.get("--xi-hertz", "0.05,0.025").split(",") if x]
    xi_rolling = [float(x) for x in args.get("--xi-rolling", "0.05").split(",") if x]
    rules = args.get("--rules", "grid lines,outline,allowance=0,allowance=0.5,allowance=1").split(",")
    for rule in rules:
        for xi in xi_hertz:
            print("%-14s Hertz   xi = %-6g %s" % (rule, xi, hertz(rule, xi)), flush=True)
        for xi in xi_rolling:
            for method in ("rotate geometry", "rotate gravity"):
                print("%-14s rolling xi = %-6g %-15s %s" % (rule, xi, method, rolling(rule, xi, method)),
                      flush=True)


main()
