#!/usr/bin/env bash
# Step-4's results: runs prm/rolling-3d.prm (a ball rolling down a 45
# degree incline with mu = 0.6 in 3D) at h = R/5 and R/10, with dt = 10 us
# and 100 us, then draws doc/step-4/figures/rolling_3d.png and the table
# rolling_3d_table.csv with rolling_3d_figures.py.
#
# Usage: doc/step-4/make_figures.sh [run-directory]   (default output/step-4)
#   FORCE=1    rerun runs that already have results
# Each run goes into <run-directory>/h<h>-dt<dt>/ with its log mpmcd.log
# and its wall-clock seconds in wall_seconds; a run that has them is not
# repeated. One thread a run, two at a time: about 30 minutes in all (the
# run at R/10 and 10 us takes 26). This script does not build mpmcd:
# scripts/run does.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
top="$(cd "$here/../.." && pwd)"
mpmcd="$top/build/mpmcd"
scene="$top/prm/rolling-3d.prm"
python=/usr/bin/python3
runs="${1:-$top/output/step-4}"
mkdir -p "$runs" "$here/figures"
runs="$(cd "$runs" && pwd)"
[ -x "$mpmcd" ] || { echo "make_figures.sh: no $mpmcd (run scripts/run first)" >&2; exit 1; }

run_one() {
  local h="$1" dt="$2" dir="$runs/h$1-dt$2"
  if [ -f "$dir/wall_seconds" ] && [ "${FORCE:-0}" != 1 ]; then
    return
  fi
  mkdir -p "$dir"
  rm -f "$dir/wall_seconds"
  local start end status=0
  start=$(date +%s.%N)
  "$mpmcd" "$scene" --threads 1 --set "Grid/Cell size=$h" \
    --set "Time/Time step=$dt" --set "Output/Directory=$dir" \
    --set "Output/Interval=0" --set "Output/Progress=false" \
    > "$dir/mpmcd.log" 2>&1 || status=$?
  end=$(date +%s.%N)
  if [ "$status" -ne 0 ]; then
    echo "make_figures.sh: warning: mpmcd stopped with status $status," \
      "see $dir/mpmcd.log" >&2
  fi
  "$python" -c "print('%.1f' % ($end - $start))" > "$dir/wall_seconds"
}

run_one 5e-5 1e-5 &
run_one 1e-4 1e-5
run_one 1e-4 1e-4
run_one 5e-5 1e-4
wait
"$python" "$here/rolling_3d_figures.py" --out "$here/figures" \
  --run "h = R/5, dt = 10 us:$runs/h1e-4-dt1e-5" \
  --run "h = R/10, dt = 10 us:$runs/h5e-5-dt1e-5" \
  --run "h = R/5, dt = 100 us:$runs/h1e-4-dt1e-4" \
  --run "h = R/10, dt = 100 us:$runs/h5e-5-dt1e-4"
