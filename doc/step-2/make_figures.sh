#!/usr/bin/env bash
# Step-2's results: runs prm/rolling.prm (a soft disk rolling down a 45 degree
# incline, mu = 0.6, dt = 10 us, 0.02 s) at xi = 0.1, 0.05, 0.025 with both
# 'Physics/Incline method's ("rotate geometry" and "rotate gravity") and makes
# the paper's Fig. 8 (x_cm - x_0 against t, one figure per method) and Fig. 9
# (s against xi) and the table rolling_table.csv in doc/step-2/figures/ with
# rolling_figures.py.
#
# Usage: doc/step-2/make_figures.sh [run-directory]   (default output/step-2)
#   --xi-list "0.1 0.05 0.025 0.0125"   the resolutions to run (or XI_LIST=...)
#   FORCE=1                             rerun runs that already have results
# Figures: fig8_rotate_geometry.png, fig8_rotate_gravity.png, fig9.png,
# lift_contact.png and rolling_table.csv (see rolling_figures.py).
#
# Each run goes into <run-directory>/<method>_<xi>/: statistics.csv, the log
# mpmcd.log, the wall-clock seconds in wall_seconds, and in mpmcd_build the
# date and size of build/mpmcd and build/libmpmcd.so at the start and the end
# of the run (a warning is printed if they changed during it). A run that
# already has its statistics.csv and wall_seconds is not repeated. Runs one
# simulation at a time: the six runs at xi = 0.1, 0.05, 0.025 take about
# 2.5 minutes on one core (about 3, 12 and 60 s per method), xi = 0.0125
# 8-12 minutes more per method. This script does not build mpmcd: it uses
# build/mpmcd as it is (scripts/run builds it).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
top="$(cd "$here/../.." && pwd)"
mpmcd="$here/../../build/mpmcd"
library="$here/../../build/libmpmcd.so"
scene="$here/../../prm/rolling.prm"
python=/usr/bin/python3

xi_list="${XI_LIST:-0.1 0.05 0.025}"
runs=""
while [ $# -gt 0 ]; do
  case "$1" in
    --xi-list) [ $# -ge 2 ] || { echo "make_figures.sh: --xi-list needs a value" >&2; exit 1; }
               xi_list="$2"; shift 2 ;;
    --xi-list=*) xi_list="${1#--xi-list=}"; shift ;;
    -h|--help) sed -n '2,/^set -euo/{/^#/s/^# \{0,1\}//p}' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) [ -z "$runs" ] || { echo "make_figures.sh: one run directory only" >&2; exit 1; }
       runs="$1"; shift ;;
  esac
done
runs="${runs:-$top/output/step-2}"
mkdir -p "$runs"
runs="$(cd "$runs" && pwd)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# Waits for build/mpmcd if it is being relinked (at most 10 minutes).
wait_for_mpmcd() {
  local tries=0
  until [ -x "$mpmcd" ] && "$mpmcd" --help > /dev/null 2>&1; do
    tries=$((tries + 1))
    [ "$tries" -le 20 ] || { echo "make_figures.sh: $mpmcd does not run" >&2; exit 1; }
    echo "waiting for $mpmcd ..."
    sleep 30
  done
}

# Date and size of the executable and its library.
build_stamp() {
  stat -c '%n %y %s' "$mpmcd" "$library" 2>/dev/null | sed "s|$here/../../||" | tr '\n' ';'
}

mkdir -p "$runs" "$here/figures"
args=()
for method in "rotate geometry" "rotate gravity"; do
  tag="${method// /_}"
  for xi in $xi_list; do
    h=$("$python" -c "print('%.6g' % (2 * $xi * 5e-4))")
    dir="$runs/${tag}_$xi"
    if [ ! -f "$dir/statistics.csv" ] || [ ! -f "$dir/wall_seconds" ] || [ "${FORCE:-0}" = 1 ]; then
      mkdir -p "$dir"
      rm -f "$dir/wall_seconds"
      wait_for_mpmcd
      echo "running $method, xi = $xi (Cell size $h)"
      build_start="$(build_stamp)"
      start=$(date +%s.%N)
      status=0
      "$mpmcd" "$scene" \
        --set "Grid/Cell size=$h" --set "Physics/Incline method=$method" \
        --set "Output/Directory=$dir" --set "Output/Interval=0" \
        --set "Output/Progress=false" > "$dir/mpmcd.log" 2>&1 || status=$?
      end=$(date +%s.%N)
      if [ "$status" -ne 0 ]; then
        echo "make_figures.sh: mpmcd failed ($status), see $dir/mpmcd.log" >&2
        tail -n 20 "$dir/mpmcd.log" >&2
        exit 1
      fi
      "$python" -c "print('%.1f' % ($end - $start))" > "$dir/wall_seconds"
      # Which build of mpmcd made the run (it may be rebuilt between runs).
      build_end="$(build_stamp)"
      { echo "start: $build_start"; echo "end:   $build_end"
        echo "git HEAD: $(git -C "$top" rev-parse --short HEAD 2>/dev/null || echo unknown)"
      } > "$dir/mpmcd_build"
      [ "$build_start" = "$build_end" ] ||
        echo "  warning: build/mpmcd or libmpmcd.so changed during this run" >&2
      echo "  $(cat "$dir/wall_seconds") s"
    fi
    args+=(--run "$method:$xi:$dir")
  done
done
"$python" "$here/rolling_figures.py" --out "$here/figures" "${args[@]}"
