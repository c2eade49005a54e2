#!/usr/bin/env bash
# The slump test in the DEM for the nine mixes of Hao et al. (2021), one after the other, and the
# comparison with the measured slump and slump-flow (Table 5) and the paper's DEM (Table 8):
#   out/slump/<mix>/summary.json, history.csv, profile.svg/png, vtk/   per mix
#   out/slump/slump_table.csv (schema: README section dem-slump), slump_table.md
# Extra arguments go to every run, e.g. the reduction used for the README table:
#   scripts/slump_batch.sh --shear-modulus-scale 0.001
# The table is rewritten after each mix, so an interrupted batch keeps the mixes it finished.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${PUMPSIM_BUILD:-build}"
OUT="${PUMPSIM_SLUMP_OUT:-out/slump}"
if [ ! -x "$BUILD/pumpsim" ]; then
  ./scripts/setup.sh
  cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$BUILD" -j2
fi
"$BUILD/pumpsim" dem slump --mix all --out "$OUT" "$@"
echo "table: $OUT/slump_table.csv ($OUT/slump_table.md)"
