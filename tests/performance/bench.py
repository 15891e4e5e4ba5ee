#!/usr/bin/python3
"""mpmcd's benchmarks: what accuracy costs (called by scripts/bench).

Usage:
  /usr/bin/python3 tests/performance/bench.py [BENCHMARK ...] [--quick]
      [--exe PATH] [--reuse] [--timeout SECONDS]

BENCHMARK is any of hertz, rolling, compaction, cost, needs, adaptive,
scaling, growth, reproducible, plates, factorisation, three_d
(default: all,
in this order; scaling runs on 1 and 2 MPI ranks). Each runs mpmcd on a scene of prm/ with --set overrides, one run at
a time, into build/bench/<benchmark>/<run>/, and then writes
  tests/performance/results/<benchmark>.csv   one row per run
  doc/benchmarks/<benchmark>_*.png            its figures
  doc/benchmarks.md                           its own section, between
                                              <!-- bench:<name> begin/end -->
--quick runs a small sweep of each (a smoke check of a few minutes) into
build/bench/quick/, with its CSVs, figures and page there too; the
committed results and doc/benchmarks.md are left alone.
--reuse takes a run's earlier result from its run directory if the command
is the same (to remake tables and figures without running again); the
default runs everything afresh.
"""

import argparse
import datetime
import os
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ beside the sources
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import benchlib as bl  # noqa: E402
import bench_hertz  # noqa: E402
import bench_rolling  # noqa: E402
import bench_compaction  # noqa: E402
import bench_cost  # noqa: E402
import bench_needs  # noqa: E402
import bench_adaptive  # noqa: E402
import bench_scaling  # noqa: E402
import bench_growth  # noqa: E402
import bench_reproducible  # noqa: E402
import bench_plates  # noqa: E402
import bench_factorisation  # noqa: E402
import bench_three_d  # noqa: E402

BENCHMARKS = {m.NAME: m for m in (bench_hertz, bench_rolling,
                                  bench_compaction, bench_cost,
                                  bench_needs, bench_adaptive, bench_scaling,
                                  bench_growth,
                                  bench_reproducible, bench_plates,
                                  bench_factorisation, bench_three_d)}


class Context:
    """What a benchmark needs: its runner, where its outputs go, the header
    of its section."""

    def __init__(self, exe, quick, reuse, timeout):
        self.exe = os.path.abspath(exe)
        self.quick = quick
        self.reuse = reuse
        self.timeout = timeout
        self.run_root = os.path.join(bl.TOP, "build", "bench")
        if quick:
            self.run_root = os.path.join(self.run_root, "quick")
            self.results_dir = os.path.join(self.run_root, "results")
            self.figure_dir = os.path.join(self.run_root, "figures")
            self.doc_file = os.path.join(self.run_root, "benchmarks.md")
        else:
            self.results_dir = bl.RESULTS_DIR
            self.figure_dir = bl.FIGURE_DIR
            self.doc_file = bl.DOC_FILE
        self.started = {}
        self.commit = {}
        self.n_runs = {}

    def runner(self, name):
        self.started[name] = datetime.datetime.now()
        self.commit[name] = bl.git_commit()
        return bl.Runner(self.exe, name, self.run_root, reuse=self.reuse,
                         timeout=self.timeout)

    def results_csv(self, name):
        return os.path.join(self.results_dir, name + ".csv")

    def figure(self, filename):
        os.makedirs(self.figure_dir, exist_ok=True)
        return os.path.join(self.figure_dir, filename)

    def figure_link(self, path):
        """A figure's path relative to the page that shows it."""
        return os.path.relpath(path, os.path.dirname(self.doc_file))

    def header(self, name, records=()):
        # the period of the runs themselves (earlier ones with --reuse)
        start = min([r["started"] for r in records] or [self.started[name]])
        end = max([r["finished"] for r in records] or
                  [datetime.datetime.now()])
        text = bl.machine_header(self.exe, start, end, self.commit[name],
                                 records)
        if self.quick:
            text += "\n- **--quick**: a reduced sweep (a smoke check)"
        return text

    def write_section(self, name, text):
        bl.write_doc_section(name, text, self.doc_file)


def main():
    p = argparse.ArgumentParser(
        description="Run mpmcd's speed-accuracy benchmarks and write their "
                    "results, figures and doc/benchmarks.md sections.")
    p.add_argument("benchmarks", nargs="*", metavar="BENCHMARK",
                   help="any of %s (default: all)" % ", ".join(BENCHMARKS))
    p.add_argument("--quick", action="store_true",
                   help="a small sweep of each, into build/bench/quick/")
    p.add_argument("--exe", default=os.path.join(bl.TOP, "build", "mpmcd"),
                   help="the mpmcd executable (default build/mpmcd)")
    p.add_argument("--reuse", action="store_true",
                   help="reuse earlier results of identical runs")
    p.add_argument("--timeout", type=float, default=1800,
                   help="seconds after which a run is stopped and recorded "
                        "as failed (default 1800)")
    args = p.parse_args()

    names = args.benchmarks or list(BENCHMARKS)
    unknown = [n for n in names if n not in BENCHMARKS]
    if unknown:
        p.error("unknown benchmark %s (known: %s)"
                % (", ".join(unknown), ", ".join(BENCHMARKS)))
    if not (os.path.isfile(args.exe) and os.access(args.exe, os.X_OK)):
        p.error("no executable %s" % args.exe)

    ctx = Context(args.exe, args.quick, args.reuse, args.timeout)
    times = {}
    for name in names:
        print("=== benchmark %s%s ===" % (name, " (quick)" if args.quick
                                         else ""), flush=True)
        start = time.time()
        BENCHMARKS[name].main(ctx)
        times[name] = time.time() - start
        print("=== %s: %d runs, %s; results %s, section in %s ===" % (
            name, ctx.n_runs.get(name, 0), bl.seconds(times[name]),
            os.path.relpath(ctx.results_csv(name), bl.TOP),
            os.path.relpath(ctx.doc_file, bl.TOP)), flush=True)
    print("total: %s (%s)" % (bl.seconds(sum(times.values())), ", ".join(
        "%s %s" % (n, bl.seconds(t)) for n, t in times.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
