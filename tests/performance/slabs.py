"""Slabs of a packing for the benchmarks 'scaling' and 'growth': the n
lowest disks of a packing file, and the --set overrides that make a
compaction scene read them (the top wall put just above them)."""

import math
import os

import benchlib as bl


def scene_value(scene, key):
    return bl.read_prm(os.path.join(bl.TOP, scene))[key]


def read_packing(path):
    """The disks of a packing file: [(x, y, r)], and its header lines."""
    disks, header = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                header.append(line.rstrip("\n"))
            elif line.strip():
                x, y, r = (float(v) for v in line.split())
                disks.append((x, y, r))
    return disks, header


def make_slab(n, out_root, packing):
    """The n lowest disks (by their top) of `packing`,
    written to out_root/slab-<n>.txt; returns (path, top of the highest
    disk)."""
    disks, header = read_packing(packing)
    disks = sorted(disks, key=lambda d: d[1] + d[2])[:n]
    top = max(d[1] + d[2] for d in disks)
    path = os.path.join(out_root, "slab-%d.txt" % n)
    os.makedirs(out_root, exist_ok=True)
    with open(path, "w") as f:
        f.write("# the %d lowest disks of %s (tests/performance/slabs.py)\n"
                % (n, os.path.relpath(packing, bl.TOP)))
        for line in header:
            f.write(line + "\n")
        for d in disks:
            f.write("%.17g %.17g %.17g\n" % d)
    return path, top


def slab_sets(n, out_root, scene, packing):
    """--set overrides that make `scene` (a compaction scene such as
    prm/compaction-1000.prm) read the slab of n disks of `packing`: the file,
    the top wall 0.2 mm above the highest disk (as the compaction scenes
    have it above their packing's box), the grid's top 3 cells above the
    wall."""
    path, top = make_slab(n, out_root, packing)
    h = float(scene_value(scene, "Grid/Cell size"))
    lower = [float(v) for v in
             scene_value(scene, "Grid/Lower corner").split(",")]
    upper = [float(v) for v in
             scene_value(scene, "Grid/Upper corner").split(",")]
    wall = top + 2e-4
    cells = math.ceil((wall + 3 * h - lower[1]) / h - 1e-9)
    return [("Packing/File", path),
            ("Walls/top/Point", "0, %.9g" % wall),
            ("Grid/Upper corner", "%.9g, %.9g" % (upper[0],
                                                  lower[1] + cells * h))]
