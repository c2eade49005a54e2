#!/usr/bin/env bash
# Installs what is missing, builds pumpsim and runs the main job: the side-by-side validation
# report of every model on the bundled pumping test, written to out/report/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/pumpsim validate --out out/report "$@"
echo "report: out/report/report.md"
