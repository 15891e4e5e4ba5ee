#!/usr/bin/python3
"""Setup time of mpmcd against the number of bodies (doc/benchmarks.md, "setup").

For N disks of a random packing (mean radius 1.2e-4 m = 1.2 h, polydispersity
0.1, one point per cell and direction: about 5 points a disk, packing
fraction 0.3) the scene is set up and stopped at its first write (the output
directory is /proc/nonexistent, refused after the setup): the wall time of
the process is the setup plus the start of the program. Two grids: one that
grows with N (the packing's box), and one fixed at the box of the largest N
(so that the bodies' part is seen apart from the grid's). Each case is run
REPS times and the fastest kept (the machine is shared).

Writes its section of doc/benchmarks.md (between the markers
<!-- bench:setup begin --> and <!-- bench:setup end -->, appended if
missing) and prints it.

Usage: scripts/bench_setup.py [build/mpmcd] [REPS]
"""
import math, os, subprocess, sys, tempfile, time

MPMCD = sys.argv[1] if len(sys.argv) > 1 else "build/mpmcd"
REPS = int(sys.argv[2]) if len(sys.argv) > 2 else 2
H, R = 1e-4, 1.2e-4


def side(n):
    return math.sqrt(n * math.pi * R * R / 0.3)


def scene(n, grid_side):
    s = side(n)
    return f"""subsection Time
  set End time  = 0
  set Time step = 1e-7
end
subsection Grid
  set Cell size    = {H}
  set Lower corner = 0, 0
  set Upper corner = {grid_side:.6g}, {grid_side:.6g}
end
subsection Bodies
  set Number of bodies = 0
end
subsection Packing
  set Source = random
  set Number of disks = {n}
  set Mean radius = {R}
  set Polydispersity = 0.1
  set Box lower corner = 0, 0
  set Box upper corner = {s:.6g}, {s:.6g}
  set Minimum gap = 1e-5
  subsection Grains
    set Points per cell = 1
  end
end
subsection Output
  set Directory = /proc/nonexistent/out
end
"""


def setup_time(text):
    with tempfile.NamedTemporaryFile("w", suffix=".prm", delete=False) as f:
        f.write(text)
    best = (float("inf"), float("inf"))
    for _ in range(REPS):
        start = time.perf_counter()
        p = subprocess.Popen([MPMCD, f.name], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
        err = p.stderr.read()
        _, _, usage = os.wait4(p.pid, 0)
        wall = time.perf_counter() - start
        assert "Output/Directory" in err, err
        best = min(best, (usage.ru_utime + usage.ru_stime, wall))
    os.unlink(f.name)
    return best


os.environ.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
counts = [1000, 10000, 100000]
largest = side(counts[-1]) * 1.0001
started = time.strftime("%Y-%m-%d %H:%M")
load_start = os.getloadavg()[0]
rows = []
for label, grid in (("grows with N", None), ("fixed", largest)):
    for n in counts:
        g = grid if grid else side(n) * 1.0001
        cells = math.ceil(g / H) ** 2
        (total, wall) = setup_time(scene(n, g))
        if grid is None or n == counts[0]:
            alone = setup_time(scene(10, g))[0]
        part = total - alone
        rows.append(f"| {n} | {label} | {cells:.3g} | {total:.2f} | {wall:.2f} | "
                    f"{alone:.2f} | {part:.2f} | {1000 * part / n:.4f} |")
        print(rows[-1], flush=True)
commit = subprocess.run(["git", "describe", "--always", "--dirty"],
                        capture_output=True, text=True).stdout.strip()
section = f"""<!-- bench:setup begin -->
## setup: the time to set a scene up against the number of bodies

- Machine: `{' '.join(os.uname()[i] for i in (0, 1, 2, 4))}`; `nproc` = {os.cpu_count()}
- Run: {started}, `scripts/bench_setup.py` (not part of `scripts/bench`), commit `{commit}`, 1-minute load {load_start:.1f} at the start and {os.getloadavg()[0]:.1f} at the end (the two cores shared with other work); the run of least CPU time of {REPS} of each case

**What was run.** N disks of a random packing (`Packing/Source = random`,
mean radius 1.2 h, polydispersity 0.1, packing fraction 0.3, `Points per
cell` = 1: about 5 material points a disk), serial, stopped at the first
write (the output directory is refused after the setup): the CPU time
(user + system) of the process, which the other work on the machine
inflates less than the wall time (also given), so the setup (parameters, packing, grid, overlap check,
seeding, partition, rigid bodies) and the start of the program (about 0.5
s). The grid either grows with the packing's box (h = 1e-4 m), or is fixed
at the box of 1e5 disks; "grid alone" is the same grid with 10 disks, and
"bodies' part" the difference.

| bodies | grid | cells | setup, CPU [s] | setup, wall [s] | grid alone (10 disks), CPU [s] | bodies' part, CPU [s] | per body [ms] |
|---|---|---|---|---|---|---|---|
""" + "\n".join(rows) + "\n<!-- bench:setup end -->\n"
doc = "doc/benchmarks.md"
text = open(doc).read()
a, b = text.find("<!-- bench:setup begin -->"), text.find("<!-- bench:setup end -->")
if a >= 0 and b > a:
    text = text[:a] + section + text[b + len("<!-- bench:setup end -->\n"):]
else:
    text = text.rstrip("\n") + "\n\n" + section
open(doc, "w").write(text)
print(section)
