#!/usr/bin/env bash
# Step-3's results: runs prm/compaction.prm (30 soft disks compressed by the
# top wall at 5 m/s) frictionless and with mu = 0.5 between the grains and
# on the walls, then makes the paper's Figs. 10, 11, 13 and 14 and the table
# compaction_table.csv in doc/step-3/figures/ with compaction_figures.py.
#
# Usage: doc/step-3/make_figures.sh [run-directory]   (default output/step-3)
#   NP=2       run each scene on two MPI ranks
#   FORCE=1    rerun runs that already have results
# Each run goes into <run-directory>/mu<mu>/: the run's own output
# (statistics.csv, ParaView files, bodies-NNNNN.csv, parameters.prm), its
# log mpmcd.log and its wall-clock seconds in wall_seconds. A run that has
# its wall_seconds is not repeated (a failed run also gets one, and the
# figures are drawn from what it wrote). The frictionless run takes about
# 4 minutes on one core; the run with mu = 0.5 about half an hour (its last
# steps are halved, and it stops at step 395). They run one after the
# other. This script does not build mpmcd: scripts/run does.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
top="$(cd "$here/../.." && pwd)"
mpmcd="$top/build/mpmcd"
scene="$top/prm/compaction.prm"
python=/usr/bin/python3
runs="${1:-$top/output/step-3}"
mkdir -p "$runs" "$here/figures"
runs="$(cd "$runs" && pwd)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
[ -x "$mpmcd" ] || { echo "make_figures.sh: no $mpmcd (run scripts/run first)" >&2; exit 1; }

args=()
for mu in 0 0.5; do
  dir="$runs/mu$mu"
  if [ ! -f "$dir/wall_seconds" ] || [ "${FORCE:-0}" = 1 ]; then
    mkdir -p "$dir"
    rm -f "$dir/wall_seconds"
    echo "running the compaction with mu = $mu"
    sets=(--set "Contact/Friction coefficient=$mu")
    for wall in left right bottom top; do
      sets+=(--set "Walls/$wall/Friction coefficient=$mu")
    done
    launcher=()
    [ "${NP:-1}" -gt 1 ] && launcher=(mpirun --oversubscribe -np "$NP")
    start=$(date +%s.%N)
    status=0
    "${launcher[@]}" "$mpmcd" "$scene" "${sets[@]}" \
      --set "Output/Directory=$dir" --set "Output/Progress=false" \
      > "$dir/mpmcd.log" 2>&1 || status=$?
    end=$(date +%s.%N)
    if [ "$status" -ne 0 ]; then
      # The figures show what the run wrote up to its failure.
      echo "make_figures.sh: warning: mpmcd stopped with status $status," \
        "see $dir/mpmcd.log" >&2
      tail -n 3 "$dir/mpmcd.log" | cut -c1-300 >&2
    fi
    "$python" -c "print('%.1f' % ($end - $start))" > "$dir/wall_seconds"
    echo "  $(cat "$dir/wall_seconds") s"
  fi
  args+=(--run "mu = $mu:$dir")
done
"$python" "$here/compaction_figures.py" --out "$here/figures" --sigma0 1e4 \
  --box-width 5e-3 --snapshots 0,0.15,0.3,0.45 "${args[@]}"
