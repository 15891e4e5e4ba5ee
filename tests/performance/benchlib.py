"""Shared machinery of the benchmarks (tests/performance/bench.py).

What is here:
  Run            one invocation of mpmcd: a scene, its --set overrides and
                 the swept values that label it in the tables
  Runner         runs a Run (one at a time), times it, parses its
                 statistics.csv and its TimerOutput table, records failures
                 (and retries a run that crashed while build/mpmcd was being
                 relinked), prints one progress line per run
  read_statistics, parse_timer
                 the two parsers
  pareto_front, cheapest_within
                 reading the speed-accuracy trade off a list of records
  write_csv, markdown_table, format helpers
  machine_header, write_doc_section
                 the header of each section of doc/benchmarks.md and the
                 rewriting of one section between its markers
  plot_pareto    the error-against-wall-time plot with its Pareto front

Only the standard library, numpy and matplotlib.
"""

import csv
import datetime
import json
import math
import os
import platform
import re
import resource
import subprocess
import time

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The repository: tests/performance/../..
TOP = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                   "..", ".."))
RESULTS_DIR = os.path.join(TOP, "tests", "performance", "results")
DOC_FILE = os.path.join(TOP, "doc", "benchmarks.md")
FIGURE_DIR = os.path.join(TOP, "doc", "benchmarks")

# The order of the sections in doc/benchmarks.md.
SECTION_ORDER = ["hertz", "plates", "rolling", "compaction", "cost",
                 "adaptive", "scaling", "growth", "reproducible",
                 "factorisation"]

# The parts of a step that the benchmarks report, in its order. mpmcd's
# TimerOutput sections are named like the simulator's functions that run
# them (doc/design.md, "One step"); TIMER_PARTS maps each to its part
# (detection and the start impacts were one section before 2026-12-20).
TIMER_SECTIONS = ["1 transfer to grid", "2 contact detection",
                  "3 assembly and factorisation", "3 linear solve",
                  "4 contact compliance", "4 contact solve",
                  "5 transfer to points", "6 output"]
TIMER_PARTS = {"transfer_to_grid": "1 transfer to grid",
               "detect_contacts": "2 contact detection",
               "apply_impacts": "2 contact detection",
               "assemble_and_factorise": "3 assembly and factorisation",
               "solve_linear": "3 linear solve",
               "assemble_compliance": "4 contact compliance",
               "solve_contacts": "4 contact solve",
               "transfer_to_points": "5 transfer to points",
               "record_output": "6 output"}


def timer_key(section):
    """CSV column name of a timer section: '3 linear solve' -> t_linear_solve."""
    return "t_" + re.sub(r"[^a-z0-9]+", "_", section.split(" ", 1)[1].lower())


# --------------------------------------------------------------------------
# formatting
# --------------------------------------------------------------------------

def fmt(x, digits=3):
    """A number for a table: %g with `digits` significant digits, '-' for
    None or NaN."""
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if not math.isfinite(x):
        return "-"
    return "%.*g" % (digits, x)


def pct(x, digits=2):
    """A relative error as a percentage: 0.0123 -> '1.23%'."""
    if x is None or not math.isfinite(x):
        return "-"
    return "%.*g%%" % (digits, 100.0 * x)


def seconds(x):
    """A wall time: 3.2 s, 95 s, 12.5 min."""
    if x is None or not math.isfinite(x):
        return "-"
    if x < 10:
        return "%.2g s" % x
    if x < 600:
        return "%.0f s" % x
    return "%.1f min" % (x / 60.0)


def sanitize(text):
    """A directory name from a label."""
    return re.sub(r"[^A-Za-z0-9_.+-]+", "_", text).strip("_")


# --------------------------------------------------------------------------
# parsing mpmcd's output
# --------------------------------------------------------------------------

def read_statistics(path):
    """statistics.csv as {column: numpy array}, read by column name.

    Empty fields become NaN; an empty or missing file gives {}.
    """
    if not os.path.isfile(path):
        return {}
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            return {}
        rows = [r for r in reader if r and any(x.strip() for x in r)]
    columns = {h: [] for h in header}
    for r in rows:
        if len(r) < len(header):
            continue  # a row cut short (the run was killed while writing)
        for h, x in zip(header, r):
            try:
                columns[h].append(float(x))
            except ValueError:
                columns[h].append(float("nan"))
    return {h: np.array(v) for h, v in columns.items()}


_TIMER_ROW = re.compile(r"^\|\s*(.+?)\s*\|\s*(\d+)\s*\|\s*([0-9.eE+-]+)s\s*\|")
_TIMER_TOTAL = re.compile(r"Total wallclock time elapsed since start\s*\|\s*"
                          r"([0-9.eE+-]+)s")


def parse_timer(text):
    """deal.II's TimerOutput summary on stdout -> ({part: (calls,
    seconds)}, total seconds or None), the sections summed by their part
    (TIMER_PARTS)."""
    sections = {}
    total = None
    for line in text.splitlines():
        m = _TIMER_TOTAL.search(line)
        if m:
            total = float(m.group(1))
            continue
        m = _TIMER_ROW.match(line.strip())
        if m and m.group(1) != "Section":
            part = TIMER_PARTS.get(m.group(1), m.group(1))
            calls, seconds = sections.get(part, (0, 0.))
            sections[part] = (calls + int(m.group(2)),
                              seconds + float(m.group(3)))
    return sections, total


def first_line(text):
    """The first line of an error message: a line with 'error' if there is
    one, else the first non-empty line."""
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    for l in lines:
        if "error" in l.lower():
            return l[:300]
    return lines[0][:300] if lines else ""


def read_prm(path):
    """The values of a deal.II parameter file as {'Section/Sub/Name': value}
    (comments after '#' dropped). Works on a scene file of prm/ (only what
    it sets) and on a run's parameters.prm (every value the run used)."""
    values = {}
    stack = []
    with open(path) as f:
        for raw in f:
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            words = line.split(None, 1)
            if words[0] == "subsection" and len(words) == 2:
                stack.append(words[1].strip())
            elif words[0] == "end":
                if stack:
                    stack.pop()
            elif words[0] == "set" and len(words) == 2 and "=" in words[1]:
                name, value = words[1].split("=", 1)
                values["/".join(stack + [name.strip()])] = value.strip()
    return values


def run_parameters(record):
    """Every parameter value a run used (its parameters.prm), or {}."""
    path = os.path.join(record["dir"], "parameters.prm")
    return read_prm(path) if os.path.isfile(path) else {}


# --------------------------------------------------------------------------
# running
# --------------------------------------------------------------------------

class Run:
    """One invocation of mpmcd.

    name    directory name of the run under build/bench/<benchmark>/
    scene   parameter file, relative to the repository (e.g. prm/hertz.prm)
    sets    [(parameter path, value), ...] given as --set "path=value"
    params  {column: value}: the swept values that label the run in the CSV
    group   the sweep the run belongs to (a CSV column, a plot colour)
    """

    def __init__(self, name, scene, sets, params, group):
        self.name = sanitize(name)
        self.scene = scene
        self.sets = list(sets)
        self.params = dict(params)
        self.group = group

    def settings_text(self):
        """The overrides as one string for the CSV: 'a=1; b=2'."""
        return "; ".join("%s=%s" % (p, v) for p, v in self.sets)


def build_stamp(exe):
    """Modification times of the executable and the libraries beside it: a
    change means the other build has relinked it."""
    stamp = []
    folder = os.path.dirname(os.path.abspath(exe))
    for f in [exe] + sorted(os.path.join(folder, x) for x in os.listdir(folder)
                            if x.startswith("lib") and ".so" in x):
        try:
            stamp.append((os.path.basename(f), os.stat(f).st_mtime))
        except OSError:
            stamp.append((os.path.basename(f), None))
    return stamp


def load_average():
    try:
        with open("/proc/loadavg") as f:
            return float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return float("nan")


class Runner:
    """Runs the Runs of one benchmark, one at a time, into
    <out_root>/<benchmark>/<run.name>/.

    exe      the mpmcd executable
    reuse    take a run's earlier result (result.json with the same command)
             instead of running it again (for remaking the documents)
    timeout  seconds after which a run is stopped and recorded as failed
    """

    def __init__(self, exe, benchmark, out_root, reuse=False, timeout=1800):
        self.exe = os.path.abspath(exe)
        self.benchmark = benchmark
        self.folder = os.path.join(out_root, benchmark)
        self.reuse = reuse
        self.timeout = timeout
        self.count = 0
        self.expected = None  # number of runs planned, for the progress line
        self.started = time.time()
        os.makedirs(self.folder, exist_ok=True)

    # -- the executable may be relinked by another build at any time -------
    def _wait_for_stable_exe(self, quiet_seconds=20, limit=900):
        """Waits until the executable exists and has not changed for
        quiet_seconds (at most `limit` seconds)."""
        waited = 0
        while waited < limit:
            stamp = build_stamp(self.exe)
            times = [t for _, t in stamp]
            if None not in times and os.access(self.exe, os.X_OK) \
                    and time.time() - max(times) >= quiet_seconds:
                return
            if waited == 0:
                print("  (waiting for %s to be relinked)" % self.exe,
                      flush=True)
            time.sleep(5)
            waited += 5

    def command(self, run, out_dir, extra_sets=()):
        # one thread per rank unless the run asks for more (run.params
        # 'threads'): mpmcd's default takes the node's cores
        cmd = [self.exe, os.path.join(TOP, run.scene),
               "--threads", str(run.params.get("threads", 1))]
        sets = list(run.sets) + [("Output/Directory", out_dir),
                                 ("Output/Progress", "false"),
                                 ("Output/Timer summary", "true")]
        if not any(p == "Output/Interval" for p, _ in run.sets):
            sets.append(("Output/Interval", "0"))
        for p, v in list(sets) + list(extra_sets):
            cmd += ["--set", "%s=%s" % (p, v)]
        return cmd

    def run(self, run):
        """Runs `run` and returns its record: run.params plus
        group, settings, status ('ok' or 'failed'), message, wall_s, steps,
        newton_mean, newton_max, sweeps_mean, dofs_mean, the timer sections
        (t_<section> seconds, timer_total_s), load (1-minute load average at
        the start), exe_time (modification time of the executable),
        and, not for the CSV: stats (statistics.csv as arrays), dir."""
        self.count += 1
        out_dir = os.path.join(self.folder, run.name)
        os.makedirs(out_dir, exist_ok=True)
        cmd = self.command(run, out_dir)
        result_file = os.path.join(out_dir, "result.json")

        info = None
        if self.reuse and os.path.isfile(result_file):
            with open(result_file) as f:
                old = json.load(f)
            if old.get("command") == cmd:
                info = old
                info["reused_from_disk"] = True
        if info is None:
            info = self._execute(cmd, out_dir)
            with open(result_file, "w") as f:
                json.dump(info, f, indent=1)
            info["reused_from_disk"] = False

        record = self._record(run, info, out_dir)
        self._progress(run, record, reused=info.get("reused_from_disk", False))
        return record

    def _execute(self, cmd, out_dir):
        """Runs cmd; retries (up to 3 times) a failure during which, or
        shortly before which, the executable changed."""
        for attempt in range(4):
            self._wait_for_stable_exe()
            stamp = build_stamp(self.exe)
            stats_file = os.path.join(out_dir, "statistics.csv")
            if os.path.exists(stats_file):
                os.remove(stats_file)
            load = load_average()
            commit = git_commit()
            start = time.time()
            started = datetime.datetime.now().isoformat(timespec="seconds")
            usage = resource.getrusage(resource.RUSAGE_CHILDREN)
            try:
                p = subprocess.run(cmd, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True,
                                   timeout=self.timeout, cwd=TOP)
                rc, out, err = p.returncode, p.stdout, p.stderr
            except subprocess.TimeoutExpired as e:
                rc = "timeout"
                out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
                err = "timeout after %g s" % self.timeout
            wall = time.time() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            # CPU time (user + system) of the run: on a machine shared with
            # other work it grows far less than the wall time
            cpu = (after.ru_utime - usage.ru_utime) + \
                (after.ru_stime - usage.ru_stime)
            with open(os.path.join(out_dir, "mpmcd.stdout"), "w") as f:
                f.write(out)
            with open(os.path.join(out_dir, "mpmcd.stderr"), "w") as f:
                f.write(err)
            relinked = build_stamp(self.exe) != stamp
            if rc != 0 and rc != "timeout" and relinked and attempt < 3:
                print("  (%s changed during the run, rc %s: retrying in 60 s)"
                      % (self.exe, rc), flush=True)
                time.sleep(60)
                continue
            break
        return {"command": cmd, "rc": rc, "wall_s": wall, "load": load,
                "started": started, "cpu_s": cpu, "commit": commit,
                "exe_time": datetime.datetime.fromtimestamp(
                    os.stat(self.exe).st_mtime).strftime("%Y-%m-%d %H:%M:%S"),
                "stdout": out[-20000:], "stderr": err[-5000:],
                "attempts": attempt + 1}

    def _record(self, run, info, out_dir):
        stats = read_statistics(os.path.join(out_dir, "statistics.csv"))
        rec = dict(run.params)
        rec["group"] = run.group
        rec["settings"] = run.settings_text()
        ok = info["rc"] == 0
        rec["status"] = "ok" if ok else "failed"
        if ok:
            rec["message"] = ""
        elif info["rc"] == "timeout":
            rec["message"] = info["stderr"]
        else:
            msg = first_line(info["stderr"]) or first_line(info["stdout"])
            rec["message"] = msg or "exit status %s" % info["rc"]
        rec["wall_s"] = info["wall_s"]
        rec["cpu_s"] = info.get("cpu_s", float("nan"))
        if "started" in info:
            rec["started"] = datetime.datetime.fromisoformat(info["started"])
        else:  # a result written before the start was recorded
            rec["started"] = datetime.datetime.fromtimestamp(
                os.stat(os.path.join(out_dir, "result.json")).st_mtime
                - info["wall_s"])
        rec["finished"] = rec["started"] + datetime.timedelta(
            seconds=info["wall_s"])
        rec["load"] = info["load"]
        rec["exe_time"] = info["exe_time"]
        # the commit checked out when the run started (results written
        # before it was recorded: the one the git log gives for that time)
        rec["commit"] = info.get("commit") or head_at(rec["started"])
        # per-step figures over the steps after the initial row (step 0)
        if stats and "step" in stats and stats["step"].size > 1:
            after = stats["step"] > 0
            rec["steps"] = int(stats["step"][after].size)
            rec["newton_mean"] = float(np.mean(stats["newton_iterations"][after]))
            rec["newton_max"] = float(np.max(stats["newton_iterations"][after]))
            rec["sweeps_mean"] = float(np.mean(stats["nlgs_sweeps"][after]))
            rec["dofs_mean"] = float(np.mean(stats["dofs"][after]))
        else:
            rec["steps"] = 0
            for k in ("newton_mean", "newton_max", "sweeps_mean", "dofs_mean"):
                rec[k] = float("nan")
        sections, total = parse_timer(info["stdout"])
        for s in TIMER_SECTIONS:
            rec[timer_key(s)] = sections.get(s, (0, float("nan")))[1]
        rec["timer_total_s"] = total if total is not None else float("nan")
        # the step's work: timer sections 1-5 (6 is the output)
        step_work = [sections[s][1] for s in TIMER_SECTIONS[:-1] if s in sections]
        rec["step_compute_s"] = float(sum(step_work)) if step_work else float("nan")
        rec["stats"] = stats
        rec["dir"] = out_dir
        return rec

    def _progress(self, run, rec, reused=False):
        total = "/%d" % self.expected if self.expected else ""
        label = ", ".join("%s=%s" % (k, fmt(v)) for k, v in run.params.items())
        status = rec["status"]
        if status != "ok":
            status = "FAILED: " + rec["message"][:120]
        print("[%s %d%s] %s: %s, %d steps, %s%s" %
              (self.benchmark, self.count, total, label, status, rec["steps"],
               seconds(rec["wall_s"]), " (reused)" if reused else ""),
              flush=True)


# --------------------------------------------------------------------------
# reading the trade
# --------------------------------------------------------------------------

def usable(records, key="error"):
    """Records that ran and have a finite error (and a positive wall time)."""
    return [r for r in records if r["status"] == "ok"
            and r.get(key) is not None and math.isfinite(r[key])
            and r["wall_s"] > 0]


def pareto_front(records, cost="wall_s", key="error"):
    """The Pareto-optimal records (no other is both cheaper and at least as
    accurate), sorted by cost."""
    pts = sorted(usable(records, key), key=lambda r: (r[cost], r[key]))
    front = []
    best = float("inf")
    for r in pts:
        if r[key] < best:
            front.append(r)
            best = r[key]
    return front


def cheapest_within(records, threshold, cost="wall_s", key="error"):
    """The cheapest record with error <= threshold, or None."""
    good = [r for r in usable(records, key) if r[key] <= threshold]
    return min(good, key=lambda r: r[cost]) if good else None


# --------------------------------------------------------------------------
# tables and files
# --------------------------------------------------------------------------

def write_csv(path, records, columns):
    """The records' `columns` (missing ones empty) into a CSV file."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in records:
            row = []
            for c in columns:
                x = r.get(c, "")
                if isinstance(x, float):
                    x = "" if not math.isfinite(x) else "%.6g" % x
                row.append(x)
            w.writerow(row)


def markdown_table(header, rows):
    """A markdown table from a header list and rows of strings."""
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---" for _ in header) + "|"]
    for row in rows:
        lines.append("| " + " | ".join(str(x) for x in row) + " |")
    return "\n".join(lines)


def _git(*args):
    try:
        return subprocess.run(["git"] + list(args), cwd=TOP, text=True,
                              stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL).stdout.strip()
    except OSError:
        return ""


def git_commit():
    """`git rev-parse --short HEAD`, with -dirty if tracked files differ."""
    commit = _git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = subprocess.run(["git", "diff", "--quiet", "HEAD", "--"],
                           cwd=TOP).returncode != 0
    return commit + ("-dirty" if dirty else "")


def head_at(when):
    """The commit of HEAD's history at the datetime `when`, from the git
    log (whether the tree was dirty then is not known: marked '?')."""
    commit = _git("log", "-1", "--format=%h",
                  "--until=" + when.strftime("%Y-%m-%d %H:%M:%S"))
    return (commit or "unknown") + "(?)"


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def nproc():
    try:
        return int(subprocess.run(["nproc"], text=True,
                                  stdout=subprocess.PIPE).stdout.strip())
    except (OSError, ValueError):
        return os.cpu_count()


def machine_header(exe, started, finished, commit_start, records=()):
    """The lines under a section's title: machine, date, the commit(s) the
    runs were made at (else the commit at the start of the benchmark and
    now), the build(s) of the executable that the runs used."""
    try:
        uname = subprocess.run(["uname", "-a"], text=True,
                               stdout=subprocess.PIPE).stdout.strip()
    except OSError:
        uname = " ".join(platform.uname())
    commits = {}
    for r in records:
        commits[r.get("commit", "?")] = commits.get(r.get("commit", "?"), 0) + 1
    if commits:
        commit = ", ".join("`%s` (%d runs)" % kv for kv in commits.items()) \
            if len(commits) > 1 else "`%s`" % next(iter(commits))
        if any(c.endswith("(?)") for c in commits):
            commit += (" (`(?)`: taken from the git log at the run's start; "
                       "whether the tree was dirty is not known)")
    else:
        commit_end = git_commit()
        commit = "`%s`" % commit_end if commit_end == commit_start else \
            "`%s` at the start, `%s` at the end" % (commit_start, commit_end)
    builds = {}
    for r in records:
        builds[r.get("exe_time", "?")] = builds.get(r.get("exe_time", "?"), 0) + 1
    if not builds:
        builds = {datetime.datetime.fromtimestamp(os.stat(exe).st_mtime)
                  .strftime("%Y-%m-%d %H:%M:%S"): 0}
    name = os.path.relpath(exe, TOP) if exe.startswith(TOP) else exe
    if len(builds) == 1:
        build = "executable `%s` built %s" % (name, next(iter(builds)))
    else:
        build = ("runs from more than one build of `%s` (relinked during "
                 "the benchmark by work in the repository, or rows kept from "
                 "an earlier run of it); runs per build: %s" % (
                     name, ", ".join("%s: %d" % kv
                                     for kv in sorted(builds.items()))))
    return "\n".join([
        "- Machine: `%s`; `nproc` = %d; CPU: %s" % (uname, nproc(),
                                                    cpu_model()),
        "- Run: %s to %s (%s), one mpmcd process at a time, serial (no MPI)"
        % (started.strftime("%Y-%m-%d %H:%M"), finished.strftime("%H:%M"),
           seconds((finished - started).total_seconds())),
        "- Commit: %s; %s" % (commit, build),
    ])


DOC_INTRO = """# Benchmarks: what accuracy costs

Generated by `scripts/bench` (`tests/performance/bench.py`): each benchmark
rewrites its own section, from its own runs, when it is run (`scripts/bench
hertz` remakes the Hertz section only), and this introduction with it; do
not edit the page by hand. The runs' tables are in
`tests/performance/results/<benchmark>.csv`, the figures in
`doc/benchmarks/`, the runs themselves (statistics.csv, parameters.prm, the
logs) in `build/bench/<benchmark>/`. Wall times are measured by the driver
around each run of `build/mpmcd` (setup included), one run at a time, on one
core (the scaling section: on one or two MPI ranks). The CSVs also give each run's CPU time (`cpu_s`) and the machine's
1-minute load average when it started (`load`): the machine has two cores,
so a load above 1 means that something else was running beside the run, and
its wall time may be inflated. Each section's header names the commit and
the build of the executable its runs used.

`scripts/bench --quick` runs a small sweep of each benchmark as a smoke
check; it writes into `build/bench/quick/` and leaves this page alone.
"""


def write_doc_section(name, body, doc_file=DOC_FILE):
    """Replaces the text between <!-- bench:NAME begin --> and
    <!-- bench:NAME end --> of doc_file with body (creating the file or the
    section, in SECTION_ORDER, if missing), keeping everything else."""
    begin = "<!-- bench:%s begin -->" % name
    end = "<!-- bench:%s end -->" % name
    block = "%s\n%s\n%s" % (begin, body.strip("\n"), end)
    text = DOC_INTRO
    if os.path.isfile(doc_file):
        with open(doc_file) as f:
            text = f.read()
        # the introduction (all before the first section) is regenerated
        first = text.find("<!-- bench:")
        text = DOC_INTRO + ("\n" + text[first:] if first >= 0 else "")
    if begin in text and end in text:
        i = text.index(begin)
        j = text.index(end) + len(end)
        text = text[:i] + block + text[j:]
    else:
        # insert before the first section that comes after this one
        later = SECTION_ORDER[SECTION_ORDER.index(name) + 1:] \
            if name in SECTION_ORDER else []
        positions = [text.index("<!-- bench:%s begin -->" % n) for n in later
                     if "<!-- bench:%s begin -->" % n in text]
        if positions:
            i = min(positions)
            text = text[:i] + block + "\n\n" + text[i:]
        else:
            text = text.rstrip("\n") + "\n\n" + block + "\n"
    os.makedirs(os.path.dirname(doc_file), exist_ok=True)
    with open(doc_file, "w") as f:
        f.write(text)


# --------------------------------------------------------------------------
# plots
# --------------------------------------------------------------------------

MARKERS = "osD^v<>phP*X"


def pareto_axes(ax, records, title, error_label, groups=None, label_of=None,
                reference_cost=None, key="error"):
    """Error (record[key]) against wall time into ax, log-log, one colour
    per group; the Pareto front as a step line with its points ringed.
    Records without a finite positive error are left out (a failed run has
    none)."""
    pts = [r for r in usable(records, key) if r[key] > 0]
    groups = groups or sorted({r["group"] for r in pts})
    for k, g in enumerate(groups):
        rs = [r for r in pts if r["group"] == g]
        if not rs:
            continue
        ax.plot([r["wall_s"] for r in rs], [r[key] for r in rs],
                MARKERS[k % len(MARKERS)], color="C%d" % k, markersize=5,
                alpha=0.8, label=g)
    front = pareto_front(pts, key=key)
    if front:
        xs = [r["wall_s"] for r in front]
        ys = [r[key] for r in front]
        ax.step(xs, ys, where="post", color="k", linewidth=1, alpha=0.7)
        ax.plot(xs, ys, "o", markerfacecolor="none", markeredgecolor="k",
                markersize=10, markeredgewidth=1.3, label="Pareto-optimal")
        if label_of:
            for r in front:
                ax.annotate(label_of(r), (r["wall_s"], r[key]),
                            textcoords="offset points", xytext=(6, 4),
                            fontsize=6.5)
    if reference_cost:
        ax.axvline(reference_cost, color="grey", linestyle=":", linewidth=1,
                   label="reference run")
    for level in (0.1, 0.01, 0.001):
        ax.axhline(level, color="grey", linewidth=0.6, alpha=0.5)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time of the run [s] (one core)")
    ax.set_ylabel(error_label)
    ax.set_title(title, fontsize="medium")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize="small", loc="best")


def plot_pareto(path, records, title, error_label, groups=None,
                label_of=None, reference_cost=None, key="error"):
    """One Pareto plot (pareto_axes) into the file path."""
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    pareto_axes(ax, records, title, error_label, groups, label_of,
                reference_cost, key)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def choose_table(records, describe, thresholds=(0.1, 0.01, 0.001),
                 key="error", note=None):
    """The 'what to choose' rows: for each error level the cheapest run that
    reaches it (its settings, wall time, error record[key]), or 'not
    reached'. note(record, threshold), if given, adds a remark to the
    settings."""
    rows = []
    for t in thresholds:
        r = cheapest_within(records, t, key=key)
        if r is None:
            rows.append([pct(t, 3), "not reached", "-", "-", "-"])
        else:
            remark = note(r, t) if note else ""
            rows.append([pct(t, 3), describe(r) + (" (%s)" % remark
                                                   if remark else ""),
                         seconds(r["wall_s"]),
                         fmt(r.get("steps")), pct(r[key], 3)])
    return markdown_table(["error within", "cheapest run (settings)",
                           "wall time", "steps", "its error"], rows)
