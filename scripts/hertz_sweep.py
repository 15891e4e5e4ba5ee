#!/usr/bin/python3
"""Hertz scene (prm/hertz.prm) F/F_Johnson - 1 at d = 0.005, 0.01, 0.015, 0.02 R.

Usage: /usr/bin/python3 scripts/hertz_sweep.py PLANE XI DT [--set "a=b" ...]
Runs build/mpmcd, F as tests/hertz/hertz_common.h: the mean of the two plates'
forces over the rows with d within 0.001 R of the target (edges left out).
"""
import csv, os, subprocess, sys, tempfile, time
sys.path.insert(0, os.path.dirname(__file__))
import johnson

R, E, nu = 5e-4, 1e7, 0.45
top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
plane, xi, dt = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
extra = sys.argv[4:]
out = tempfile.mkdtemp(prefix="hertz_", dir="/tmp")
end = 2 * 0.0211 * R / 0.05 + 1e-3 * dt
cmd = [os.environ.get("MPMCD", os.path.join(top, "build", "mpmcd")), os.path.join(top, "prm", "hertz.prm"),
       "--set", "Grid/Cell size=%g" % (2 * xi * R), "--set", "Time/Time step=%g" % dt,
       "--set", "Time/End time=%.10g" % end,
       "--set", "Bodies/Body 0/Linear elastic/Plane=" + plane,
       "--set", "Output/Directory=" + out, "--set", "Output/Interval=0",
       "--set", "Output/Progress=false", "--set", "Output/Timer summary=false"] + extra
t0 = time.time()
subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
wall = time.time() - t0
rows = list(csv.DictReader(open(os.path.join(out, "statistics.csv"))))
Es = E if plane == "stress" else E / (1 - nu * nu)
res = []
for f in (0.005, 0.01, 0.015, 0.02):
    v = [0.5 * (float(r["wall_top_fy"]) - float(r["wall_bottom_fy"])) for r in rows
         if abs(0.5 * float(r["wall_top_position"]) / R - f) < 0.001 * (1 - 1e-6)]
    F = sum(v) / len(v)
    res.append(F / johnson.johnson_force(f * R, R, Es) - 1)
print("%s xi=%g dt=%g %s: %s  (%.0f s)" % (plane, xi, dt, " ".join(extra),
      " ".join("%+.2f%%" % (100 * r) for r in res), wall), flush=True)
