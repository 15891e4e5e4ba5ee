#!/usr/bin/env bash
# Step-1's results: runs prm/hertz.prm at xi = 0.1, 0.05, 0.025, 0.0125
# (dt = 1 us, plane stress and plane strain) and writes the paper's Fig. 5
# and Fig. 6 with Johnson's law, and the table of F against Johnson's law,
# into doc/step-1/figures/. Usage: doc/step-1/make_figures.sh [run-directory]
# (default output/step-1). Takes about 10 minutes on 2 cores.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
runs="${1:-$top/output/step-1}"
source "$top/scripts/common.sh"
mpmcd_build
mkdir -p "$runs" "$top/doc/step-1/figures"
for plane in stress strain; do
  args=()
  for xi in 0.1 0.05 0.025 0.0125; do
    h=$(/usr/bin/python3 -c "print(2 * $xi * 5e-4)")
    dir="$runs/${plane}_$xi"
    if [ ! -f "$dir/statistics.csv" ] || [ "${FORCE:-0}" = 1 ]; then
      echo "running plane $plane, xi = $xi"
      "$build_dir/mpmcd" "$top/prm/hertz.prm" \
        --set "Grid/Cell size=$h" --set "Time/Time step=1e-6" \
        --set "Time/End time=4.22e-4" \
        --set "Bodies/Body 0/Linear elastic/Plane=$plane" \
        --set "Output/Directory=$dir" --set "Output/Interval=0" \
        --set "Output/Progress=false" > "$dir.log" 2>&1
    fi
    args+=(--run "$xi:$dir")
  done
  /usr/bin/python3 "$top/doc/step-1/hertz_figures.py" \
    --out "$top/doc/step-1/figures/plane_$plane" --plane "$plane" "${args[@]}"
done
