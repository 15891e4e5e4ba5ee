# Shared by scripts/run, scripts/test, scripts/bench: set up, configure and
# build mpmcd into build/ (Release unless BUILD_TYPE says otherwise).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$top/build}"
build_type="${BUILD_TYPE:-Release}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# Ranks that wait yield the core (the suite runs two tests at a time).
export OMPI_MCA_mpi_yield_when_idle=1

mpmcd_build() {
  "$top/scripts/setup"
  mkdir -p "$build_dir"
  if [ ! -f "$build_dir/CMakeCache.txt" ]; then
    cmake -S "$top" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" > "$build_dir/configure.log" 2>&1 \
      || { cat "$build_dir/configure.log"; echo "configure failed" >&2; exit 1; }
  fi
  cmake --build "$build_dir" -j "$(nproc)" -- --no-print-directory > "$build_dir/build.log" 2>&1 \
    || { tail -n 60 "$build_dir/build.log"; echo "build failed (log: $build_dir/build.log)" >&2; exit 1; }
  echo "built $build_dir/mpmcd ($build_type)"
}
