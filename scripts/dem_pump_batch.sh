#!/usr/bin/env bash
# The nine-mix DEM batch (docs/dem-model.md): the `dem` model beside kaplan, jgj and
# the paper's Table 7 rows, over the 18 measured rows (nine mixes x 15 and 20 m3/h, i.e. piston
# speeds 0.531 and 0.707 m/s in the 100 mm pipe):
#
#   pumpsim validate --models kaplan,jgj,dem --out out/report-dem
#
# Each row runs the reduced pump case of its mix, horizontal stage only (full 0.935 m plug, front
# before the bend, start-up excluded), or takes it from the DEM result cache when an identical run
# is there. Every finished run is cached at once (out/cache/dem/, or $PUMPSIM_CACHE_DIR), so an
# interrupted batch loses only the runs in progress: run the script again and it goes on. The
# report is written only when all 18 rows have a result. `pumpsim dem cache --list` shows what is
# cached.
#
# Cost: one row is several CPU-minutes or more (docs/dem-model.md has the measured figure).
# Rows run OMP_NUM_THREADS at a time (default 2, on a 2-core machine: at most 2 rows at once, each
# on one engine thread), under `nice -n 5`.
#
# Usage: scripts/dem_pump_batch.sh [--bundle] [extra `pumpsim validate` flags]
#   --bundle: when all 18 rows have a result, copy them to data/dem/pump_results (`pumpsim dem cache
#             --bundle`), the results the main job (scripts/run.sh) reads; only with the defaults.
#   PUMPSIM_BUILD=build-model scripts/dem_pump_batch.sh     # another build folder (default: build)
#   OUT=out/report-dem2 scripts/dem_pump_batch.sh           # another report folder
#   OMP_NUM_THREADS=1 scripts/dem_pump_batch.sh             # one row at a time
#   OUT=out/report-dem-seed2 scripts/dem_pump_batch.sh --model-option dem.seed=2   # another reduction
#     (keys, SI: mp_diameter_m, shear_modulus_scale, seed, threads, end_time_s, startup_s, plug_length_m)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${PUMPSIM_BUILD:-build}"
out="${OUT:-out/report-dem}"
pumpsim="$build/pumpsim"
if [[ ! -x "$pumpsim" ]]; then
  echo "dem_pump_batch: $pumpsim not found; build first (scripts/run.sh, or cmake --build $build)" >&2
  exit 1
fi
export PUMPSIM_CACHE_DIR="${PUMPSIM_CACHE_DIR:-out/cache/dem}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
echo "dem_pump_batch: cache $PUMPSIM_CACHE_DIR, $OMP_NUM_THREADS row(s) at a time, report -> $out" >&2
bundle=0
if [[ "${1:-}" == "--bundle" ]]; then
  bundle=1
  shift
fi
if [[ $bundle == 1 && $# -gt 0 ]]; then
  echo "dem_pump_batch: --bundle takes the dem model's defaults only (got: $*)" >&2
  exit 2
fi
status=0
nice -n 5 "$pumpsim" validate --models kaplan,jgj,dem --run-dem --out "$out" "$@" || status=$?
"$pumpsim" dem cache --list
if [[ $status == 0 && $bundle == 1 ]]; then
  "$pumpsim" dem cache --bundle || status=$?
  if [[ $status == 0 ]]; then
    commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
    if ! git diff --quiet HEAD -- models src 2>/dev/null; then commit="$commit with uncommitted changes in models/ or src/"; fi
    printf 'Computed by pumpsim (not paper data): scripts/dem_pump_batch.sh --bundle, %s UTC, build of commit %s.\nOne file per row of data/pumping_test.csv: the pump summary of the dem model at its defaults and the cache key in clear (docs/dem-model.md).\n' \
      "$(date -u '+%Y-%m-%d %H:%M')" "$commit" > data/dem/pump_results/PROVENANCE.txt
  fi
fi
exit "$status"
