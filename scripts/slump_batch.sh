#!/usr/bin/env bash
# The slump test in the DEM for the nine mixes of Hao et al. (2021), one after the other, and the
# comparison with the measured slump and slump-flow (Table 5) and the paper's DEM (Table 8):
#   out/slump/<mix>/summary.json, history.csv, profile.svg/png, vtk/   per mix
#   out/slump/slump_table.csv (schema: docs/dem-slump.md), slump_table.md
# At the shared default reduction (models/dem/cases/reduction.hpp); extra arguments go to every
# run, e.g. to finish an interrupted batch into the same table:
#   scripts/slump_batch.sh --mix C2,C3 --merge-table
# The table is rewritten after each mix, so an interrupted batch keeps the mixes it finished. The
# source column records the command, the reduction and the git commit of the tree.
# With --bundle as the first argument, the finished table is then copied to
# data/dem/slump_table.csv, the table `pumpsim validate` and `pumpsim diagnose` show by default.
# Environment: PUMPSIM_BUILD (build folder, default build), PUMPSIM_SLUMP_OUT (default out/slump).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${PUMPSIM_BUILD:-build}"
OUT="${PUMPSIM_SLUMP_OUT:-out/slump}"
BUNDLE=0
if [ "${1:-}" = "--bundle" ]; then
  BUNDLE=1
  shift
fi
MIX=(--mix all)
for a in "$@"; do
  if [ "$a" = "--mix" ]; then MIX=(); fi
done
if [ ! -x "$BUILD/pumpsim" ]; then
  ./scripts/setup.sh
  cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$BUILD" -j2
fi
COMMIT="commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
if ! git diff --quiet HEAD -- models src 2>/dev/null; then COMMIT="$COMMIT with uncommitted changes in models/ or src/"; fi
"$BUILD/pumpsim" dem slump "${MIX[@]}" --out "$OUT" --source-note "$COMMIT" "$@"
echo "table: $OUT/slump_table.csv ($OUT/slump_table.md)"
if [ "$BUNDLE" = 1 ]; then
  mkdir -p data/dem
  cp "$OUT/slump_table.csv" data/dem/slump_table.csv
  echo "bundled: data/dem/slump_table.csv"
fi
