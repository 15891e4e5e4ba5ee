#!/usr/bin/python3
"""Check a run of the 30-disk compaction (prm/compaction.prm) against the
acceptance figures of its issue; run by scripts/long, not by scripts/test.

Usage:
  /usr/bin/python3 tests/long/check_compaction.py LABEL:RUNDIR [LABEL:RUNDIR ...]
      [--phi 0.97] [--overlap 1e-3]

RUNDIR holds the run's statistics.csv and its log mpmcd.log. For each run
it prints one line per check, 'PASS' or 'FAIL' with the measured number:
  * the run ended without an error (no failed step: mpmcd.log has no
    "error:" and the last step reached the scene's end time);
  * the packing fraction reached --phi;
  * overlap_area (area covered by two bodies' outlines at once, over the box
    area) stayed below --overlap at every step (the largest value and the
    step and packing fraction where it first exceeded the bound are
    printed).
Exit status: 0 if every check of every run passed, 1 otherwise.
"""

import argparse
import csv
import os
import sys


def read_statistics(path):
    if not os.path.isfile(path):
        sys.exit("check_compaction.py: no statistics file '%s'" % path)
    with open(path) as f:
        return list(csv.DictReader(f))


def check_run(label, directory, phi_target, overlap_bound):
    rows = read_statistics(os.path.join(directory, "statistics.csv"))
    log = os.path.join(directory, "mpmcd.log")
    error = ""
    if os.path.isfile(log):
        with open(log, errors="replace") as f:
            for line in f:
                if "error:" in line:
                    error = line.strip()[:200]
                    break
    end_time = None
    prm = os.path.join(directory, "parameters.prm")
    if os.path.isfile(prm):
        section = []
        with open(prm) as f:
            for line in f:
                words = line.split("#")[0].split()
                if words[:1] == ["subsection"]:
                    section.append(" ".join(words[1:]))
                elif words[:1] == ["end"] and section:
                    section.pop()
                elif (section == ["Time"] and words[:3] == ["set", "End", "time"]):
                    end_time = float(line.split("#")[0].split("=")[1])
    last = rows[-1]
    if not error and end_time is not None and \
            float(last["time"]) < end_time - 0.5 * float(last["dt"]):
        error = "stopped before the end time %g s" % end_time
    results = []
    results.append(("no failed step", not error,
                    "ended at step %s, t = %s s%s" %
                    (last["step"], last["time"],
                     (": " + error) if error else "")))
    phi = [float(r["packing_fraction"]) for r in rows]
    results.append(("packing fraction reaches %g" % phi_target,
                    max(phi) >= phi_target,
                    "phi_0 = %.4f, largest phi = %.4f at eps = %.3f" %
                    (phi[0], max(phi),
                     float(rows[phi.index(max(phi))]["vertical_strain"]))))
    overlap = [float(r["overlap_area"]) for r in rows]
    first = next((i for i, a in enumerate(overlap) if a >= overlap_bound),
                 None)
    detail = "largest overlap_area = %.3g" % max(overlap)
    if first is not None:
        detail += ", first above %g at step %s (eps = %.3f, phi = %.4f)" % (
            overlap_bound, rows[first]["step"],
            float(rows[first]["vertical_strain"]), phi[first])
    results.append(("overlap_area below %g throughout" % overlap_bound,
                    first is None, detail))
    ok = True
    for what, passed, detail in results:
        print("%s: %s: %s (%s)" % (label, what, "PASS" if passed else "FAIL",
                                   detail))
        ok = ok and passed
    return ok


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="LABEL:RUNDIR")
    parser.add_argument("--phi", type=float, default=0.97)
    parser.add_argument("--overlap", type=float, default=1e-3)
    args = parser.parse_args()
    ok = True
    for run in args.runs:
        if ":" not in run:
            sys.exit("check_compaction.py: '%s' is not LABEL:RUNDIR" % run)
        label, directory = run.split(":", 1)
        ok = check_run(label, directory, args.phi, args.overlap) and ok
    print("all checks passed" if ok else "some checks FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
