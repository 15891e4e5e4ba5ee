#!/usr/bin/python3
"""Write prm/packings/spheres-66.txt, the initial packing of prm/compaction-3d.prm.

Three layers of soft spheres in the box [0, 5.1 mm]^2 x [0, ...]: 5 x 5, then
4 x 4 in the hollows of the first, then 5 x 5 again (a body-centred stack,
66 spheres). Radii uniform in [0.9, 1] x 0.5 mm; each centre moved off its
lattice site in x and y by up to its radius's shortfall from 0.5 mm, so that
no two spheres, and no sphere and wall, are closer than the lattice's gap of
20 um. Deterministic (seeded): run it again to get the same file.

    /usr/bin/python3 prm/packings/spheres-bcc.py
"""
import math
import os
import random

R = 5e-4  # largest radius [m]
GAP = 2e-5  # least clearance [m]
A = 2 * R + GAP  # in-plane spacing
DZ = A / math.sqrt(2)  # layer spacing: a sphere in a hollow touches its four

rng = random.Random(1)
spheres = []
for layer, (n, shift) in enumerate([(5, 0.0), (4, A / 2), (5, 0.0)]):
    for j in range(n):
        for i in range(n):
            r = R * (0.9 + 0.1 * rng.random())
            slack = R - r
            angle = 2 * math.pi * rng.random()
            x = R + GAP / 2 + shift + i * A + slack * math.cos(angle)
            y = R + GAP / 2 + shift + j * A + slack * math.sin(angle)
            z = R + GAP / 2 + layer * DZ
            spheres.append((x, y, z, r))

name = os.path.join(os.path.dirname(os.path.abspath(__file__)), "spheres-66.txt")
with open(name, "w") as f:
    f.write("# prm/packings/spheres-bcc.py: 66 spheres, layers of 5 x 5, 4 x 4 and 5 x 5\n")
    f.write("# box 5.1 mm x 5.1 mm, top of the highest sphere at most %.6g m\n"
            % (R + GAP / 2 + 2 * DZ + R))
    f.write("# x y z r\n")
    for s in spheres:
        f.write("%.17g %.17g %.17g %.17g\n" % s)
print(name, len(spheres))
