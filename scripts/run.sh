#!/usr/bin/env bash
# Installs what is missing, builds pumpsim and runs the main job: the side-by-side validation
# report of every model on the bundled pumping test, written to out/report/: the formulas (kaplan,
# jgj) and the reduced DEM (dem) from its bundled results (data/dem/pump_results, made by
# scripts/dem_pump_batch.sh --bundle; dem.cached_only=1: nothing is simulated here, and a case the
# bundle does not hold, after an edit of the data, is refused with what to run).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
# Only the program this job runs; the tests are built and run by scripts/test.sh.
cmake --build build -j"$(nproc)" --target pumpsim
models=(--models kaplan,jgj)
if [[ -d data/dem/pump_results ]]; then models=(--models kaplan,jgj,dem --model-option dem.cached_only=1); fi
./build/pumpsim validate "${models[@]}" --out out/report "$@"
echo "report: out/report/report.md"
